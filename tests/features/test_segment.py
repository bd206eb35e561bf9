"""Segments: end points and polar (centre, length, orientation) representations."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.segment import SegmentFeature
from shotkit.geometry.primitives import PointSet

SEEDS = range(25)
REPS = ["endpoints", "polar"]


def random_segment(fd, rng):
    while True:
        seg = fd.camera_points(rng, 2)
        xy = seg.P[:, :2] / seg.P[:, 2:3]
        if np.linalg.norm(xy[1] - xy[0]) > 0.1:
            return seg


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("rep", REPS)
def test_interaction_matches_finite_differences(fd, seed, rep):
    rng = np.random.default_rng(3000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, random_segment(fd, rng))
    fd.check_interaction(SegmentFeature(rep), T_wc, prim)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("rep", REPS)
def test_rank_four(fd, seed, rep):
    rng = np.random.default_rng(3100 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, random_segment(fd, rng))
    assert fd.rank(fd.analytic_interaction(SegmentFeature(rep), T_wc, prim)) == 4


def test_known_polar_values():
    prim = PointSet(np.array([[0.0, 0.0, 1.0], [2.0, 2.0, 2.0]]))  # images (0,0), (1,1)
    s = SegmentFeature("polar").measure(np.eye(4), prim)
    np.testing.assert_allclose(s, [0.5, 0.5, np.sqrt(2.0), np.pi / 4], rtol=1e-14)
    s_end = SegmentFeature("endpoints").measure(np.eye(4), prim)
    np.testing.assert_allclose(s_end, [0.0, 0.0, 1.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(
        SegmentFeature("polar").image_points(s), [[0, 0], [1, 1]], atol=1e-15
    )


def test_polar_rows_are_the_chain_rule_of_the_endpoint_rows(fd):
    rng = np.random.default_rng(11)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, random_segment(fd, rng))
    Le = fd.analytic_interaction(SegmentFeature("endpoints"), T_wc, prim)
    Lp = fd.analytic_interaction(SegmentFeature("polar"), T_wc, prim)
    np.testing.assert_allclose(Lp[0], 0.5 * (Le[0] + Le[2]), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(Lp[1], 0.5 * (Le[1] + Le[3]), rtol=1e-12, atol=1e-12)


def test_alpha_error_is_wrapped():
    f = SegmentFeature("polar")
    s = np.array([0.1, 0.2, 0.5, np.pi - 0.01])
    s_star = np.array([0.0, 0.0, 0.4, -np.pi + 0.01])
    np.testing.assert_allclose(f.error(s, s_star), [0.1, 0.2, 0.1, -0.02], atol=1e-12)
    np.testing.assert_allclose(f.error(s_star, s), [-0.1, -0.2, -0.1, 0.02], atol=1e-12)
    # the end-point representation has no angle: plain difference
    e = SegmentFeature("endpoints").error(np.array([1.0, 2, 3, 4]), np.array([4.0, 3, 2, 1]))
    np.testing.assert_allclose(e, [-3, -1, 1, 3])


def test_measured_alpha_in_range_across_the_cut():
    # segment pointing along -x: alpha = pi exactly, never -pi
    prim = PointSet(np.array([[1.0, 0.0, 2.0], [-1.0, 0.0, 2.0]]))
    assert SegmentFeature("polar").measure(np.eye(4), prim)[3] == pytest.approx(np.pi)


def test_bad_representation_and_in_front():
    with pytest.raises(ValueError, match="representation"):
        SegmentFeature("spherical")  # type: ignore[arg-type]
    f = SegmentFeature("polar")
    assert not f.in_front(np.eye(4), PointSet(np.array([[0.0, 0, 1], [0.0, 0, -1]])))
    # both end points on one viewing ray: no orientation
    assert not f.in_front(np.eye(4), PointSet(np.array([[0.1, 0, 1], [0.2, 0, 2]])))
    assert SegmentFeature("endpoints").in_front(
        np.eye(4), PointSet(np.array([[0.1, 0, 1], [0.2, 0, 2]]))
    )
    with pytest.raises(ValueError, match="2 points"):
        f.measure(np.eye(4), PointSet(np.array([[0.0, 0, 1]])))
