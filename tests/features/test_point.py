"""Image points: interaction against finite differences, ranks, known values."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.point import PointFeature
from shotkit.geometry import se3
from shotkit.geometry.primitives import PointSet

SEEDS = range(25)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("n", [1, 4])
def test_interaction_matches_finite_differences(fd, seed, n):
    rng = np.random.default_rng(1000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_points(rng, n))
    fd.check_interaction(PointFeature(n), T_wc, prim)


@pytest.mark.parametrize("seed", SEEDS)
def test_ranks(fd, seed):
    rng = np.random.default_rng(2000 + seed)
    T_wc = fd.random_pose(rng)
    one = fd.to_world(T_wc, fd.camera_points(rng, 1))
    four = fd.to_world(T_wc, fd.camera_points(rng, 4))
    assert fd.rank(fd.analytic_interaction(PointFeature(1), T_wc, one)) == 2
    assert fd.rank(fd.analytic_interaction(PointFeature(4), T_wc, four)) == 6


def test_point_on_optical_axis():
    f = PointFeature()
    T_cw = np.eye(4)
    prim = PointSet(np.array([[0.0, 0.0, 2.0]]))
    s = f.measure(T_cw, prim)
    np.testing.assert_allclose(s, [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(f.depth(T_cw, prim), [2.0])
    L = f.interaction(s, f.depth(T_cw, prim))
    expected = np.array([[-0.5, 0.0, 0.0, 0.0, -1.0, 0.0], [0.0, -0.5, 0.0, 1.0, 0.0, 0.0]])
    np.testing.assert_allclose(L, expected, atol=1e-15)


def test_known_projection_from_a_moved_camera():
    # camera at (0, 0, -2) in the world looking along world +z: the world point
    # (1, -0.5, 2) is at camera (1, -0.5, 4)
    T_wc = np.eye(4)
    T_wc[:3, 3] = [0.0, 0.0, -2.0]
    s = PointFeature().measure(se3.inv(T_wc), PointSet(np.array([[1.0, -0.5, 2.0]])))
    np.testing.assert_allclose(s, [0.25, -0.125], rtol=1e-14)


def test_finite_difference_check_detects_a_wrong_matrix(fd):
    """The check can fail: a 1 % depth error in L is far above the tolerance."""
    rng = np.random.default_rng(7)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_points(rng, 1))
    f = PointFeature()
    T_cw = se3.inv(T_wc)
    s = f.measure(T_cw, prim)
    wrong = f.interaction(s, 1.01 * f.depth(T_cw, prim))
    gap = np.max(np.abs(fd.fd_interaction(f, T_wc, prim) - wrong))
    assert gap > 1e3 * fd.RTOL


def test_behind_is_not_in_front():
    f = PointFeature(2)
    assert not f.in_front(np.eye(4), PointSet(np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])))
    assert f.in_front(np.eye(4), PointSet(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 3.0]])))
