"""SE(3) / SO(3) closed forms against the matrix exponential and their own identities."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.spatial.transform import Rotation as R

from shotkit.geometry import se3

# Rotation angles that exercise every branch: zero, below/at/above the small-angle
# thresholds of so3_exp (1e-8) and of the V matrix (1e-5), ordinary, and close to pi.
ANGLES = [
    0.0,
    1e-12,
    1e-9,
    3e-8,
    9.9e-6,
    1.01e-5,
    1e-4,
    0.3,
    1.0,
    2.0,
    3.0,
    np.pi - 1e-3,
    np.pi - 1e-6,
]


def _twist(rng: np.random.Generator, angle: float, lin_scale: float = 1.0) -> np.ndarray:
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return np.concatenate([rng.normal(scale=lin_scale, size=3), angle * axis])


def _twists(rng: np.random.Generator, per_angle: int = 8) -> list[np.ndarray]:
    out = [_twist(rng, a) for a in ANGLES for _ in range(per_angle)]
    out += [_twist(rng, rng.uniform(0.0, np.pi)) for _ in range(100)]
    return out


def test_skew_is_cross_product(rng):
    for _ in range(20):
        w, u = rng.normal(size=3), rng.normal(size=3)
        np.testing.assert_allclose(se3.skew(w) @ u, np.cross(w, u), rtol=0, atol=1e-14)
        np.testing.assert_array_equal(se3.skew(w), -se3.skew(w).T)


def test_hat_layout():
    xi = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    H = se3.hat(xi)
    np.testing.assert_array_equal(H[:3, 3], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(H[:3, :3], se3.skew(np.array([4.0, 5.0, 6.0])))
    np.testing.assert_array_equal(H[3], np.zeros(4))


def test_exp_matches_expm(rng):
    for xi in _twists(rng):
        np.testing.assert_allclose(se3.exp(xi), expm(se3.hat(xi)), rtol=0, atol=1e-11)


def test_exp_translation_accurate_for_small_angles(rng):
    """The translation of exp must not lose digits at small rotation angles.

    ``(1 - cos t) / t**2`` cancels for small t (relative error ~ eps / t**2); just above
    whatever series threshold exp uses it puts an error ~ eps / t on the translation per
    metre (2e-12 above 1e-5, 5e-14 above 1e-3). ``2 sin(t/2)**2 / t**2`` is the same
    number without cancellation and keeps the error ~1e-16 at every angle.
    """
    angles = np.concatenate([np.geomspace(1e-7, 1e-1, 31), [1.01e-5, 1.001e-3, 1.5e-3]])
    for a in angles:
        for _ in range(20):
            xi = _twist(rng, a)
            xi[:3] /= np.linalg.norm(xi[:3])  # 1 m of translation
            np.testing.assert_allclose(
                se3.exp(xi)[:3, 3],
                expm(se3.hat(xi))[:3, 3],
                rtol=0,
                atol=1e-14,
                err_msg=f"rotation angle {a:g}",
            )


def test_exp_at_pi_matches_expm(rng):
    for _ in range(10):
        xi = _twist(rng, np.pi)
        np.testing.assert_allclose(se3.exp(xi), expm(se3.hat(xi)), rtol=0, atol=2e-13)


def test_exp_large_translation_tiny_rotation(rng):
    # translation of 100 m with rotations around the series thresholds
    for a in (1e-9, 9.9e-6, 1.01e-5):
        xi = _twist(rng, a, lin_scale=100.0)
        np.testing.assert_allclose(se3.exp(xi), expm(se3.hat(xi)), rtol=0, atol=1e-9)


def test_exp_is_rigid(rng):
    for xi in _twists(rng, per_angle=2):
        T = se3.exp(xi)
        np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-14)
        assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0, abs=1e-14)
        np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])


def test_exp_of_pure_rotation_has_no_translation(rng):
    for a in ANGLES:
        xi = np.concatenate([np.zeros(3), _twist(rng, a)[3:]])
        np.testing.assert_array_equal(se3.exp(xi)[:3, 3], np.zeros(3))


def test_exp_of_pure_translation(rng):
    v = rng.normal(size=3)
    T = se3.exp(np.concatenate([v, np.zeros(3)]))
    np.testing.assert_array_equal(T[:3, :3], np.eye(3))
    np.testing.assert_array_equal(T[:3, 3], v)


def test_so3_exp_matches_scipy(rng):
    for a in [*ANGLES, np.pi]:
        w = _twist(rng, a)[3:]
        np.testing.assert_allclose(se3.so3_exp(w), R.from_rotvec(w).as_matrix(), rtol=0, atol=1e-14)


def test_log_exp_round_trip(rng):
    for xi in _twists(rng):
        np.testing.assert_allclose(se3.log(se3.exp(xi)), xi, rtol=0, atol=1e-9)


def test_log_exp_round_trip_tight_away_from_pi(rng):
    for a in ANGLES[:-2]:
        for _ in range(5):
            xi = _twist(rng, a)
            np.testing.assert_allclose(se3.log(se3.exp(xi)), xi, rtol=0, atol=1e-11)


def test_exp_log_round_trip(rng, make_random_pose):
    poses = [make_random_pose(rng) for _ in range(200)]
    # rotations of exactly pi and identity
    for axis in np.eye(3):
        T = np.eye(4)
        T[:3, :3] = R.from_rotvec(np.pi * axis).as_matrix()
        T[:3, 3] = rng.normal(size=3)
        poses.append(T)
    poses.append(np.eye(4))
    for T in poses:
        xi = se3.log(T)
        assert np.linalg.norm(xi[3:]) <= np.pi + 1e-12
        np.testing.assert_allclose(se3.exp(xi), T, rtol=0, atol=1e-12)


def test_log_of_identity_is_zero():
    np.testing.assert_array_equal(se3.log(np.eye(4)), np.zeros(6))


def test_so3_log_near_pi(rng):
    for eps in (1e-3, 1e-6, 1e-9, 1e-12, 0.0):
        for _ in range(10):
            u = rng.normal(size=3)
            u /= np.linalg.norm(u)
            theta = np.pi - eps
            Rm = R.from_rotvec(theta * u).as_matrix()
            w = se3.so3_log(Rm)
            assert np.linalg.norm(w) == pytest.approx(theta, abs=1e-10)
            np.testing.assert_allclose(se3.so3_exp(w), Rm, rtol=0, atol=1e-13)
            if eps >= 1e-9:  # below pi the axis sign is determined
                np.testing.assert_allclose(w, theta * u, rtol=0, atol=1e-7)
            else:  # at pi, +u and -u are the same rotation
                assert abs(w @ u) == pytest.approx(theta, abs=1e-7)


def test_so3_log_matches_scipy(rng, make_random_rotation):
    for _ in range(200):
        Rm = make_random_rotation(rng)
        np.testing.assert_allclose(
            se3.so3_log(Rm), R.from_matrix(Rm).as_rotvec(), rtol=0, atol=1e-12
        )


def test_so3_log_tiny_angles(rng):
    for a in (1e-14, 1e-10, 1e-8, 1e-6):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        w = se3.so3_log(se3.so3_exp(a * u))
        np.testing.assert_allclose(w, a * u, rtol=1e-6, atol=1e-20)


def test_inv(rng, make_random_pose):
    for _ in range(50):
        T = make_random_pose(rng, scale=3.0)
        Ti = se3.inv(T)
        np.testing.assert_allclose(T @ Ti, np.eye(4), rtol=0, atol=1e-14)
        np.testing.assert_allclose(Ti @ T, np.eye(4), rtol=0, atol=1e-14)
        np.testing.assert_allclose(Ti, np.linalg.inv(T), rtol=0, atol=1e-13)
        np.testing.assert_array_equal(Ti[3], [0.0, 0.0, 0.0, 1.0])


def test_exp_of_negated_twist_is_inverse(rng):
    for xi in _twists(rng, per_angle=1):
        np.testing.assert_allclose(se3.exp(-xi), se3.inv(se3.exp(xi)), rtol=0, atol=1e-11)


def test_adjoint_conjugation(rng, make_random_pose):
    """exp(Ad(T) xi) == T exp(xi) T^-1."""
    for _ in range(100):
        T = make_random_pose(rng, scale=2.0)
        xi = _twist(rng, rng.uniform(0.0, 3.0))
        lhs = se3.exp(se3.adjoint(T) @ xi)
        rhs = T @ se3.exp(xi) @ se3.inv(T)
        np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12)


def test_adjoint_hat_conjugation(rng, make_random_pose):
    """hat(Ad(T) xi) == T hat(xi) T^-1 (the infinitesimal version, exact)."""
    for _ in range(50):
        T = make_random_pose(rng, scale=2.0)
        xi = rng.normal(size=6)
        np.testing.assert_allclose(
            se3.hat(se3.adjoint(T) @ xi), T @ se3.hat(xi) @ se3.inv(T), rtol=0, atol=1e-13
        )


def test_adjoint_is_a_homomorphism(rng, make_random_pose):
    for _ in range(20):
        A, B = make_random_pose(rng), make_random_pose(rng)
        np.testing.assert_allclose(
            se3.adjoint(A @ B), se3.adjoint(A) @ se3.adjoint(B), rtol=0, atol=1e-13
        )
        np.testing.assert_allclose(
            se3.adjoint(se3.inv(A)), np.linalg.inv(se3.adjoint(A)), rtol=0, atol=1e-12
        )


def test_adjoint_maps_point_velocities(rng, make_random_pose):
    """A body twist xi in frame b moves a point p_b like the twist Ad(T_ab) xi in frame a."""
    for _ in range(20):
        T_ab = make_random_pose(rng)
        xi = rng.normal(size=6)
        p_b = rng.normal(size=3)
        vel_b = xi[:3] + np.cross(xi[3:], p_b)  # velocity of the point in frame b
        xa = se3.adjoint(T_ab) @ xi
        p_a = se3.transform_points(T_ab, p_b)
        vel_a = xa[:3] + np.cross(xa[3:], p_a)
        np.testing.assert_allclose(vel_a, T_ab[:3, :3] @ vel_b, rtol=0, atol=1e-13)


def test_transform_points_and_vectors(rng, make_random_pose):
    T = make_random_pose(rng)
    P = rng.normal(size=(5, 3))
    Ph = np.hstack([P, np.ones((5, 1))]) @ T.T
    np.testing.assert_allclose(se3.transform_points(T, P), Ph[:, :3], rtol=0, atol=1e-14)
    np.testing.assert_allclose(se3.transform_points(T, P[0]), Ph[0, :3], rtol=0, atol=1e-14)
    np.testing.assert_allclose(se3.transform_vectors(T, P), P @ T[:3, :3].T, rtol=0, atol=1e-14)


def test_interpolate_endpoints_and_midpoint(rng, make_random_pose):
    for _ in range(20):
        T0, T1 = make_random_pose(rng), make_random_pose(rng)
        np.testing.assert_allclose(se3.interpolate(T0, T1, 0.0), T0, rtol=0, atol=1e-14)
        np.testing.assert_allclose(se3.interpolate(T0, T1, 1.0), T1, rtol=0, atol=1e-12)
        M = se3.interpolate(T0, T1, 0.5)
        D = se3.inv(T0) @ M  # half of the relative motion: twice is the whole of it
        np.testing.assert_allclose(T0 @ D @ D, T1, rtol=0, atol=1e-11)
