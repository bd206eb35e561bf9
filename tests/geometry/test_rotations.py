"""Quaternions, Euler angles, theta-u and look-at against scipy and the conventions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation as R

from shotkit.geometry import se3
from shotkit.geometry.pinhole import project, to_camera
from shotkit.geometry.rotations import (
    euler_to_matrix,
    look_at,
    pose_from,
    quat_from_matrix,
    quat_to_matrix,
    thetau_to_matrix,
)


def _random_quats(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _special_rotations() -> list[np.ndarray]:
    """Rotations that reach every branch of Shepperd's method (trace <= 0 included)."""
    mats = [np.eye(3)]
    for axis in np.eye(3):
        for ang in (np.pi, np.pi - 1e-9, 0.9 * np.pi, -0.9 * np.pi, 2.5, 1e-9):
            mats.append(R.from_rotvec(ang * axis).as_matrix())
    for u in ([1.0, 1.0, 1.0], [1.0, -1.0, 0.0], [0.0, 1.0, 1.0], [1.0, 0.0, 1.0]):
        u = np.asarray(u) / np.linalg.norm(u)
        mats.append(R.from_rotvec(np.pi * u).as_matrix())  # ties on the diagonal
    return mats


def test_quat_to_matrix_matches_scipy(rng):
    for q in _random_quats(rng, 200):
        np.testing.assert_allclose(
            quat_to_matrix(q), R.from_quat(q).as_matrix(), rtol=0, atol=1e-14
        )


def test_quat_to_matrix_normalizes(rng):
    q = _random_quats(rng, 1)[0]
    np.testing.assert_allclose(quat_to_matrix(7.5 * q), quat_to_matrix(q), rtol=0, atol=1e-15)
    np.testing.assert_allclose(quat_to_matrix(-q), quat_to_matrix(q), rtol=0, atol=1e-15)


def test_quat_to_matrix_zero_raises():
    with pytest.raises(ValueError, match="zero norm"):
        quat_to_matrix(np.zeros(4))


def test_quat_order_is_xyzw():
    # 90 degrees about z: q = (0, 0, sin 45, cos 45)
    q = np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    np.testing.assert_allclose(
        quat_to_matrix(q), [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], atol=1e-15
    )
    np.testing.assert_allclose(quat_from_matrix(quat_to_matrix(q)), q, atol=1e-15)


def test_quat_round_trip_from_quaternion(rng):
    for q in _random_quats(rng, 300):
        q_canon = q if q[3] >= 0.0 else -q
        out = quat_from_matrix(quat_to_matrix(q))
        assert out[3] >= 0.0
        assert np.linalg.norm(out) == pytest.approx(1.0, abs=1e-15)
        np.testing.assert_allclose(out, q_canon, rtol=0, atol=1e-14)


def test_quat_round_trip_from_matrix(rng):
    mats = [R.from_quat(q).as_matrix() for q in _random_quats(rng, 100)] + _special_rotations()
    for Rm in mats:
        q = quat_from_matrix(Rm)
        assert q[3] >= 0.0
        np.testing.assert_allclose(quat_to_matrix(q), Rm, rtol=0, atol=1e-14)
        ref = R.from_matrix(Rm).as_quat()
        # same rotation: q == +-ref; with w > 0 the sign is fixed
        if ref[3] > 1e-12:
            np.testing.assert_allclose(q, ref, rtol=0, atol=1e-14)
        else:
            assert abs(q @ ref) == pytest.approx(1.0, abs=1e-14)


def test_thetau_matches_scipy_rotvec(rng):
    for _ in range(50):
        tu = rng.normal(size=3)
        np.testing.assert_allclose(
            thetau_to_matrix(tu), R.from_rotvec(tu).as_matrix(), rtol=0, atol=1e-14
        )


EULER_SEQS = ["xyz", "zyx", "xzy", "yxz", "zxz", "xyx", "yzy", "XYZ", "ZYX", "YZX", "ZXZ", "XZX"]


@pytest.mark.parametrize("seq", EULER_SEQS)
def test_euler_matches_scipy(rng, seq):
    for _ in range(30):
        a = rng.uniform(-np.pi, np.pi, size=3)
        np.testing.assert_allclose(
            euler_to_matrix(a, seq), R.from_euler(seq, a).as_matrix(), rtol=0, atol=1e-14
        )


def test_euler_extrinsic_is_reversed_intrinsic(rng):
    for _ in range(20):
        a = rng.uniform(-np.pi, np.pi, size=3)
        np.testing.assert_allclose(
            euler_to_matrix(a, "xyz"), euler_to_matrix(a[::-1], "ZYX"), rtol=0, atol=1e-15
        )
        # and they differ from the same letters read intrinsically
        assert not np.allclose(euler_to_matrix(a, "xyz"), euler_to_matrix(a, "XYZ"))


def test_euler_roll_pitch_yaw_composition(rng):
    a0, a1, a2 = rng.uniform(-1.0, 1.0, size=3)
    Rx = R.from_euler("x", a0).as_matrix()
    Ry = R.from_euler("y", a1).as_matrix()
    Rz = R.from_euler("z", a2).as_matrix()
    np.testing.assert_allclose(euler_to_matrix([a0, a1, a2], "xyz"), Rz @ Ry @ Rx, atol=1e-15)
    np.testing.assert_allclose(euler_to_matrix([a0, a1, a2], "XYZ"), Rx @ Ry @ Rz, atol=1e-15)


def test_euler_single_axis_signs():
    # +90 degrees about world z takes x to y (right-handed)
    Rz = euler_to_matrix([0.0, 0.0, np.pi / 2], "xyz")
    np.testing.assert_allclose(Rz @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)


@pytest.mark.parametrize("seq", ["xYz", "xy", "xyzx", "abc", "xyw", ""])
def test_euler_bad_sequence_raises(seq):
    with pytest.raises(ValueError, match="Euler sequence"):
        euler_to_matrix([0.1, 0.2, 0.3][: max(len(seq), 1)], seq)


def _check_look_at(eye, target, up):
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    T = look_at(eye, target, up)
    Rm = T[:3, :3]
    np.testing.assert_allclose(Rm.T @ Rm, np.eye(3), atol=1e-14)
    assert np.linalg.det(Rm) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_array_equal(T[:3, 3], eye)
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
    # optical axis (camera +z) points at the target; the target is at the image centre
    d = (target - eye) / np.linalg.norm(target - eye)
    np.testing.assert_allclose(Rm[:, 2], d, atol=1e-14)
    Pc = to_camera(se3.inv(T), target)
    assert Pc[2] == pytest.approx(np.linalg.norm(target - eye), rel=1e-13)
    np.testing.assert_allclose(project(Pc), [0.0, 0.0], atol=1e-13)
    # image x is perpendicular to up; image -y (top of the image) leans toward up
    u = up / np.linalg.norm(up)
    assert Rm[:, 0] @ u == pytest.approx(0.0, abs=1e-14)
    assert -Rm[:, 1] @ u > 0.0
    # -y is the component of up orthogonal to the viewing direction, normalized
    up_perp = u - (u @ d) * d
    np.testing.assert_allclose(-Rm[:, 1], up_perp / np.linalg.norm(up_perp), atol=1e-13)
    # a point slightly above the target along up appears above the centre (y < 0)
    above = project(to_camera(se3.inv(T), target + 0.01 * up_perp))
    assert above[1] < 0.0
    assert above[0] == pytest.approx(0.0, abs=1e-13)
    return T


def test_look_at_random(rng):
    for _ in range(100):
        eye = rng.normal(scale=3.0, size=3)
        target = rng.normal(scale=3.0, size=3)
        up = rng.normal(size=3)
        _check_look_at(eye, target, up)


def test_look_at_horizontal_view_world_up():
    # looking along +y with z up: image right is +x, image down is -z
    T = _check_look_at([0.0, -5.0, 1.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0])
    np.testing.assert_allclose(T[:3, 0], [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(T[:3, 1], [0.0, 0.0, -1.0], atol=1e-15)
    np.testing.assert_allclose(T[:3, 2], [0.0, 1.0, 0.0], atol=1e-15)


def test_look_at_default_up_is_world_z():
    T = look_at([3.0, 1.0, 2.0], [0.0, 0.0, 0.0])
    assert T[:3, 0] @ [0.0, 0.0, 1.0] == pytest.approx(0.0, abs=1e-15)
    assert -T[:3, 1] @ [0.0, 0.0, 1.0] > 0.0


def test_look_at_eye_equals_target_raises():
    with pytest.raises(ValueError, match="too close to give a viewing direction"):
        look_at([1.0, 2.0, 3.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="too close"):
        look_at([1.0, 2.0, 3.0], [1.0, 2.0, 3.0 + 1e-13])


def test_look_at_tiny_up_is_a_direction():
    """Only the direction of up matters: [0, 0, 1e-10] is world z (it used to raise)."""
    eye, target = [3.0, 1.0, 2.0], [0.0, 0.0, 0.0]
    np.testing.assert_allclose(
        look_at(eye, target, [0, 0, 1e-10]), look_at(eye, target), atol=1e-15
    )


def test_look_at_nearly_parallel_up_raises_with_the_same_rule_as_the_files():
    from shotkit.geometry.rotations import look_at_problem

    eye, target = np.zeros(3), np.array([0.0, 0.0, 1.0])
    for up in ([1e-8, 0.0, 1.0], [0.0, 1e-9, -5.0]):
        assert look_at_problem(eye, target, up) is not None
        with pytest.raises(ValueError, match="parallel"):
            look_at(eye, target, up)
    T = look_at(eye, target, [1e-5, 0.0, 1.0])  # 0.0006 degrees off: well defined
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)


@pytest.mark.parametrize("up", [[0.0, 0.0, 1.0], [0.0, 0.0, -2.0]])
def test_look_at_parallel_up_raises(up):
    with pytest.raises(ValueError, match="parallel"):
        look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], up)


def test_pose_from(rng):
    Rm = R.from_rotvec(rng.normal(size=3)).as_matrix()
    t = rng.normal(size=3)
    T = pose_from(Rm, t)
    np.testing.assert_array_equal(T[:3, :3], Rm)
    np.testing.assert_array_equal(T[:3, 3], t)
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])
