"""Centroid of n image points."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.centroid import CentroidFeature
from shotkit.features.point import PointFeature
from shotkit.geometry import se3
from shotkit.geometry.primitives import PointSet

SEEDS = range(25)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("n", [1, 3, 6])
def test_interaction_matches_finite_differences(fd, seed, n):
    rng = np.random.default_rng(9000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_points(rng, n))
    fd.check_interaction(CentroidFeature(), T_wc, prim)
    assert fd.rank(fd.analytic_interaction(CentroidFeature(), T_wc, prim)) == 2


def test_mean_of_point_rows(fd):
    rng = np.random.default_rng(9100)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_points(rng, 4))
    T_cw = se3.inv(T_wc)
    s_pts = PointFeature(4).measure(T_cw, prim)
    L_pts = fd.analytic_interaction(PointFeature(4), T_wc, prim)
    f = CentroidFeature()
    np.testing.assert_allclose(f.measure(T_cw, prim), s_pts.reshape(4, 2).mean(0), rtol=1e-14)
    L = fd.analytic_interaction(f, T_wc, prim)
    np.testing.assert_allclose(L, L_pts.reshape(4, 2, 6).mean(0), rtol=1e-13, atol=1e-15)


def test_known_values():
    # a square centred on the optical axis at Z = 2: centroid at the origin
    P = np.array([[1.0, 1, 2], [-1, 1, 2], [-1, -1, 2], [1, -1, 2]])
    f = CentroidFeature()
    s = f.measure(np.eye(4), PointSet(P))
    np.testing.assert_allclose(s, [0.0, 0.0], atol=1e-15)
    L = f.interaction(s, f.depth(np.eye(4), PointSet(P)))
    # x_i = +-0.5, y_i = +-0.5: mean x y = 0, mean x^2 = 0.25
    np.testing.assert_allclose(L, [[-0.5, 0, 0, 0, -1.25, 0], [0, -0.5, 0, 1.25, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(f.image_points(s), [[0.0, 0.0]])
    assert not f.in_front(np.eye(4), PointSet(np.vstack([P, [[0, 0, -1.0]]])))


def test_point_count_is_checked():
    P = PointSet(np.array([[0.0, 0, 1], [1.0, 0, 2]]))
    assert CentroidFeature(n=2).measure(np.eye(4), P) == pytest.approx([0.25, 0.0])
    with pytest.raises(ValueError, match="centroid of 3 points"):
        CentroidFeature(n=3).measure(np.eye(4), P)
    with pytest.raises(ValueError, match="at least one"):
        CentroidFeature(n=0)


def test_depths_only_take_the_points_at_the_centroid():
    f = CentroidFeature(n=3)
    s = np.array([0.1, -0.3])
    L = f.interaction(s, np.array([2.0, 2.0, 2.0]))
    single = PointFeature().interaction(s, np.array([2.0]))
    np.testing.assert_allclose(L, single, rtol=1e-15)
    # mean of rows with different depths: 1/Z averaged
    L = f.interaction(s, np.array([1.0, 2.0, 4.0]))
    assert L[0, 0] == pytest.approx(-(1 + 0.5 + 0.25) / 3)
