"""Cylinders: two limb lines with the plane of the contour generators; rank 4."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.cylinder import CylinderFeature
from shotkit.geometry import se3
from shotkit.geometry.primitives import Cylinder

SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_interaction_matches_finite_differences(fd, seed):
    rng = np.random.default_rng(7000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_cylinder(rng))
    fd.check_interaction(CylinderFeature(), T_wc, prim)


@pytest.mark.parametrize("seed", SEEDS)
def test_rank_four(fd, seed):
    rng = np.random.default_rng(7100 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_cylinder(rng))
    assert fd.rank(fd.analytic_interaction(CylinderFeature(), T_wc, prim)) == 4


@pytest.mark.parametrize("seed", range(10))
def test_limbs_are_tangent_planes(fd, seed):
    rng = np.random.default_rng(7200 + seed)
    T_wc = fd.random_pose(rng)
    cyl = fd.camera_cylinder(rng)
    s = CylinderFeature().measure(se3.inv(T_wc), fd.to_world(T_wc, cyl))
    for rho, theta in s.reshape(2, 2):
        n = np.array([np.cos(theta), np.sin(theta), -rho])  # interpretation plane n . X = 0
        n /= np.linalg.norm(n)
        assert abs(n @ cyl.d) < 1e-12  # contains the axis direction
        assert abs(n @ cyl.p) == pytest.approx(cyl.r, rel=1e-12)  # at distance r from the axis
    assert not np.allclose(s[:2], s[2:])


def test_known_values():
    # vertical (camera y) cylinder on the optical axis: limbs x = +- r / sqrt(d^2 - r^2)
    d, r = 3.0, 1.0
    prim = Cylinder(np.array([0.0, 0.0, d]), np.array([0.0, 1.0, 0.0]), r)
    f = CylinderFeature()
    s = f.measure(np.eye(4), prim)
    x = r / np.sqrt(d * d - r * r)
    feet = f.image_points(s)
    np.testing.assert_allclose(np.sort(feet[:, 0]), [-x, x], atol=1e-15)
    np.testing.assert_allclose(feet[:, 1], [0, 0], atol=1e-15)
    np.testing.assert_allclose(f.depth(np.eye(4), prim), [0, 0, 1, -(d * d - r * r) / d])
    # both limbs move apart as the camera approaches: d rho / d vz has the sign of rho
    L = f.interaction(s, f.depth(np.eye(4), prim))
    assert L[0, 2] * s[0] > 0 and L[2, 2] * s[2] > 0
    # reversing the axis direction swaps the limbs; the error resolves the ambiguity
    flipped = f.measure(np.eye(4), Cylinder(prim.p, -prim.d, r))
    np.testing.assert_allclose(f.error(flipped[[2, 3, 0, 1]], s), np.zeros(4), atol=1e-15)


def test_ambiguity_and_wrap_per_limb():
    f = CylinderFeature()
    s = np.array([0.3, np.pi - 0.01, -0.2, 0.4])
    s_star = np.array([0.3, -np.pi + 0.01, 0.2, 0.4 - np.pi])
    np.testing.assert_allclose(f.error(s, s_star), [0.0, -0.02, 0.0, 0.0], atol=1e-12)


def test_in_front():
    f = CylinderFeature()
    axis_y = np.array([0.0, 1.0, 0.0])
    assert f.in_front(np.eye(4), Cylinder(np.array([0.0, 0.0, 3.0]), axis_y, 1.0))
    assert not f.in_front(np.eye(4), Cylinder(np.array([0.0, 0.0, 0.5]), axis_y, 1.0))  # inside
    assert not f.in_front(np.eye(4), Cylinder(np.array([0.0, 0.0, -3.0]), axis_y, 1.0))  # behind
    with pytest.raises(ValueError, match="inside"):
        f.measure(np.eye(4), Cylinder(np.array([0.0, 0.0, 0.5]), axis_y, 1.0))
