"""Spheres: (x, y, a) and ellipse moments; interaction, rank 3, known values."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.circle import CircleFeature
from shotkit.features.sphere import SphereFeature
from shotkit.geometry import se3
from shotkit.geometry.primitives import Circle, Sphere

SEEDS = range(40)
REPS = ["centre_size", "moments"]


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("rep", REPS)
def test_interaction_matches_finite_differences(fd, seed, rep):
    rng = np.random.default_rng(5000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_sphere(rng))
    fd.check_interaction(SphereFeature(rep), T_wc, prim)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("rep", REPS)
def test_rank_three(fd, seed, rep):
    rng = np.random.default_rng(5100 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_sphere(rng))
    assert fd.rank(fd.analytic_interaction(SphereFeature(rep), T_wc, prim)) == 3


def test_centred_sphere_known_values():
    R, d = 0.5, 4.0
    prim = Sphere(np.array([0.0, 0.0, d]), R)
    f = SphereFeature()
    s = f.measure(np.eye(4), prim)
    np.testing.assert_allclose(s, [0.0, 0.0, R / d], atol=1e-15)
    np.testing.assert_allclose(f.depth(np.eye(4), prim), [d])
    L = f.interaction(s, f.depth(np.eye(4), prim))
    np.testing.assert_allclose(L[2], [0, 0, R / d**2, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(L[:2], [[-1 / d, 0, 0, 0, -1, 0], [0, -1 / d, 0, 1, 0, 0]])
    # image: a circle of radius tan(asin(R/d)) = R / sqrt(d^2 - R^2)
    m = SphereFeature("moments").measure(np.eye(4), prim)
    rho2 = R**2 / (d**2 - R**2)
    np.testing.assert_allclose(m, [0, 0, rho2 / 4, 0, rho2 / 4], atol=1e-15)
    np.testing.assert_allclose(
        SphereFeature("moments").depth(np.eye(4), prim), [0, 0, d / (d**2 - R**2)]
    )


@pytest.mark.parametrize("seed", range(5))
def test_size_rows_match_the_3d_formula(fd, seed):
    # L_a = R / d^3 [X0, Y0, Z0, 0, 0, 0]
    rng = np.random.default_rng(5200 + seed)
    T_wc = fd.random_pose(rng)
    sph = fd.camera_sphere(rng)
    L = fd.analytic_interaction(SphereFeature(), T_wc, fd.to_world(T_wc, sph))
    d = np.linalg.norm(sph.c)
    np.testing.assert_allclose(L[2], np.r_[sph.r / d**3 * sph.c, 0, 0, 0], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_moments_match_the_projected_limb_polygon(fd, polygon, seed):
    rng = np.random.default_rng(5300 + seed)
    T_wc = fd.random_pose(rng)
    sph = fd.camera_sphere(rng)
    m = SphereFeature("moments").measure(se3.inv(T_wc), fd.to_world(T_wc, sph))
    # the limb circle: centre O (d^2 - R^2) / d^2, radius R sqrt(d^2 - R^2) / d, normal O / d
    O, R = sph.c, sph.r
    d2 = O @ O
    limb = Circle(O * (d2 - R * R) / d2, O, R * np.sqrt(d2 - R * R) / np.sqrt(d2))
    np.testing.assert_allclose(CircleFeature().measure(np.eye(4), limb), m, rtol=1e-9, atol=1e-12)
    u = np.cross(O, [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    w = np.cross(O / np.sqrt(d2), u)
    phi = np.linspace(0.0, 2 * np.pi, 200_000, endpoint=False)
    P = limb.c + limb.r * (np.outer(np.cos(phi), u) + np.outer(np.sin(phi), w))
    ref = polygon(P[:, :2] / P[:, 2:3])
    np.testing.assert_allclose(m, ref, rtol=1e-7, atol=1e-10)


def test_in_front_and_bad_representation():
    f = SphereFeature()
    assert f.in_front(np.eye(4), Sphere(np.array([0.0, 0.0, 2.0]), 1.0))
    assert not f.in_front(np.eye(4), Sphere(np.array([0.0, 0.0, 2.0]), 2.5))  # camera inside
    assert not f.in_front(np.eye(4), Sphere(np.array([5.0, 0.0, 0.5]), 1.0))  # crosses Z = 0
    assert not f.in_front(np.eye(4), Sphere(np.array([0.0, 0.0, -3.0]), 1.0))  # behind
    with pytest.raises(ValueError, match="representation"):
        SphereFeature("size")  # type: ignore[arg-type]
    assert SphereFeature().dim == 3 and SphereFeature("moments").dim == 5


@pytest.mark.parametrize("rep", ["centre_size", "moments"])
def test_observe_is_the_three_calls_bit_for_bit(fd, rep):
    """The loop's one-pass ``observe`` gives the very bits of measure, depth, in_front."""
    rng = np.random.default_rng(7)
    f = SphereFeature(rep)
    for _ in range(20):
        T_wc = fd.random_pose(rng)
        prim = fd.to_world(T_wc, fd.camera_sphere(rng))
        T_cw = se3.inv(T_wc)
        s, depth, ok = f.observe(T_cw, prim)
        assert ok == f.in_front(T_cw, prim) is True
        assert s.tobytes() == f.measure(T_cw, prim).tobytes()
        assert depth.tobytes() == f.depth(T_cw, prim).tobytes()
    behind = Sphere(np.array([0.0, 0.0, -3.0]), 0.5)
    assert f.observe(np.eye(4), behind)[2] is False
