"""Circles: ellipse moments in closed form; Chaumette's ellipse interaction; rank 5."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.circle import CircleFeature, ellipse_from_conic
from shotkit.geometry import se3
from shotkit.geometry.primitives import Circle

SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_interaction_matches_finite_differences(fd, seed):
    rng = np.random.default_rng(6000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_circle(rng))
    fd.check_interaction(CircleFeature(), T_wc, prim)


@pytest.mark.parametrize("seed", SEEDS)
def test_rank_five(fd, seed):
    rng = np.random.default_rng(6100 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_circle(rng))
    assert fd.rank(fd.analytic_interaction(CircleFeature(), T_wc, prim)) == 5


@pytest.mark.parametrize("seed", range(8))
def test_moments_match_the_projected_polygon(fd, polygon, seed):
    rng = np.random.default_rng(6200 + seed)
    T_wc = fd.random_pose(rng)
    circ = fd.camera_circle(rng)
    m = CircleFeature().measure(se3.inv(T_wc), fd.to_world(T_wc, circ))
    u = np.cross(circ.n, fd.unit(rng))
    u /= np.linalg.norm(u)
    w = np.cross(circ.n, u)
    phi = np.linspace(0.0, 2 * np.pi, 200_000, endpoint=False)
    P = circ.c + circ.r * (np.outer(np.cos(phi), u) + np.outer(np.sin(phi), w))
    ref = polygon(P[:, :2] / P[:, 2:3])
    np.testing.assert_allclose(m, ref, rtol=1e-7, atol=1e-10)


def test_fronto_parallel_circle_known_values():
    Z, r = 2.0, 0.5
    prim = Circle(np.array([0.0, 0.0, Z]), np.array([0.0, 0.0, 1.0]), r)
    f = CircleFeature()
    s = f.measure(np.eye(4), prim)
    q = (r / Z) ** 2 / 4
    np.testing.assert_allclose(s, [0, 0, q, 0, q], atol=1e-15)
    np.testing.assert_allclose(f.depth(np.eye(4), prim), [0, 0, 1 / Z])
    L = f.interaction(s, f.depth(np.eye(4), prim))
    # centre rows are a point at depth Z plus the 4 n_ij terms; size grows as the camera
    # approaches: d n20 / d vz = 2 n20 / Z
    np.testing.assert_allclose(L[0], [-1 / Z, 0, 0, 0, -(1 + 4 * q), 0], atol=1e-15)
    np.testing.assert_allclose(L[2], [0, 0, 2 * q / Z, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(L[3], [0, 0, 0, 0, 0, 0], atol=1e-15)


def test_conic_with_any_scale_and_sign():
    # x^2 / 4 + y^2 = 1 shifted to (1, -2): n20 = 4/4 = 1, n02 = 1/4
    Q = np.array([[0.25, 0, -0.25], [0, 1, 2], [-0.25, 2, 0.25 + 4 - 1]])
    for k in (1.0, -3.0, 1e-3):
        np.testing.assert_allclose(ellipse_from_conic(k * Q), [1, -2, 1, 0, 0.25], atol=1e-12)
    with pytest.raises(ValueError, match="not an ellipse"):
        ellipse_from_conic(np.diag([1.0, -1.0, -1.0]))  # hyperbola
    with pytest.raises(ValueError, match="imaginary"):
        ellipse_from_conic(np.diag([1.0, 1.0, 1.0]))


def test_in_front():
    f = CircleFeature()
    up = np.array([1.0, 0.0, 0.0])
    assert f.in_front(np.eye(4), Circle(np.array([0.0, 0.0, 2.0]), np.array([0, 0, 1.0]), 1.0))
    # normal along x: the circle spans Z in [1, 3]
    assert f.in_front(np.eye(4), Circle(np.array([0.5, 0.0, 2.0]), up, 0.9))
    assert not f.in_front(np.eye(4), Circle(np.array([0.5, 0.0, 2.0]), up, 2.5))
    # plane through the camera centre: the image is a segment
    assert not f.in_front(np.eye(4), Circle(np.array([0.0, 0.0, 2.0]), up, 0.5))
