"""Straight lines (rho, theta): interaction, plane independence, angle wrapping, ambiguity."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.line import LineFeature, line_interaction
from shotkit.geometry import se3
from shotkit.geometry.primitives import Line

SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_interaction_matches_finite_differences(fd, seed):
    rng = np.random.default_rng(4000 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_line(rng))
    fd.check_interaction(LineFeature(), T_wc, prim)


@pytest.mark.parametrize("seed", SEEDS)
def test_rank_two(fd, seed):
    rng = np.random.default_rng(4100 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_line(rng))
    assert fd.rank(fd.analytic_interaction(LineFeature(), T_wc, prim)) == 2


@pytest.mark.parametrize("seed", range(10))
def test_any_plane_containing_the_line_gives_the_same_matrix(fd, seed):
    rng = np.random.default_rng(4200 + seed)
    line = fd.camera_line(rng)
    f = LineFeature()
    s = f.measure(np.eye(4), line)
    plane = f.depth(np.eye(4), line)
    # another plane through the line: mix in the interpretation plane (D = 0), rescale
    n = np.cross(line.p, line.d)
    other = rng.uniform(0.5, 2.0) * (plane + rng.uniform(-3.0, 3.0) * np.concatenate([n, [0.0]]))
    assert abs(other[:3] @ line.p + other[3]) < 1e-12 * np.linalg.norm(other)
    np.testing.assert_allclose(
        line_interaction(s[0], s[1], other), f.interaction(s, plane), rtol=1e-9, atol=1e-12
    )


@pytest.mark.parametrize("seed", range(10))
def test_points_of_the_line_lie_on_the_image_line(fd, seed):
    rng = np.random.default_rng(4300 + seed)
    T_wc = fd.random_pose(rng)
    line_c = fd.camera_line(rng)
    rho, theta = LineFeature().measure(se3.inv(T_wc), fd.to_world(T_wc, line_c))
    assert -np.pi < theta <= np.pi
    for t in np.linspace(-0.5, 0.5, 5):
        X = line_c.p + t * line_c.d
        x, y = X[:2] / X[2]
        assert x * np.cos(theta) + y * np.sin(theta) == pytest.approx(rho, abs=1e-12)


def test_known_values():
    # the camera-frame line X = 1, Z = 2, along y: its image is x = 0.5
    f = LineFeature()
    down = f.measure(np.eye(4), Line(np.array([1.0, 0.0, 2.0]), np.array([0.0, 1.0, 0.0])))
    up = f.measure(np.eye(4), Line(np.array([1.0, 0.0, 2.0]), np.array([0.0, -1.0, 0.0])))
    np.testing.assert_allclose(down, [-0.5, np.pi], atol=1e-15)
    np.testing.assert_allclose(up, [0.5, 0.0], atol=1e-15)
    # the two representations of one line: zero error either way
    np.testing.assert_allclose(f.error(down, up), [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(f.error(up, down), [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(f.image_points(up), [[0.5, 0.0]], atol=1e-15)
    np.testing.assert_allclose(f.image_points(down), [[0.5, 0.0]], atol=1e-15)
    # plane: foot of the perpendicular (1, 0, 2), normal along it, D = -|foot|
    plane = f.depth(np.eye(4), Line(np.array([1.0, 5.0, 2.0]), np.array([0.0, 1.0, 0.0])))
    np.testing.assert_allclose(plane, [1 / np.sqrt(5), 0, 2 / np.sqrt(5), -np.sqrt(5)], rtol=1e-14)
    # L at rho = 0.5, theta = 0 with that plane: l_rho = (A rho + C) / D, l_theta = -B / D
    L = f.interaction(up, plane)
    l_rho = (0.5 / np.sqrt(5) + 2 / np.sqrt(5)) / -np.sqrt(5)
    np.testing.assert_allclose(L[0], [l_rho, 0, -0.5 * l_rho, 0, -1.25, 0], atol=1e-15)
    np.testing.assert_allclose(L[1], [0, 0, 0, -0.5, 0, -1], atol=1e-15)


def test_theta_error_is_wrapped():
    f = LineFeature()
    e = f.error(np.array([0.3, np.pi - 0.01]), np.array([0.3, -np.pi + 0.01]))
    np.testing.assert_allclose(e, [0.0, -0.02], atol=1e-12)
    e = f.error(np.array([0.2, -np.pi + 0.05]), np.array([0.25, np.pi - 0.05]))
    np.testing.assert_allclose(e, [-0.05, 0.1], atol=1e-12)


def test_ambiguity_picks_the_closest_representation():
    f = LineFeature()
    s = np.array([0.3, 0.1])
    # s_star written as (-rho, theta + pi), slightly off
    s_star = np.array([-0.28, 0.1 + np.pi - 0.02])
    np.testing.assert_allclose(f.error(s, s_star), [0.02, 0.02], atol=1e-12)
    s_star = np.array([-0.28, 0.1 - np.pi - 0.02])  # same line, theta on the other side
    np.testing.assert_allclose(f.error(s, s_star), [0.02, 0.02], atol=1e-12)
    # a genuinely different line keeps the direct representation
    np.testing.assert_allclose(f.error(s, np.array([0.1, 0.5])), [0.2, -0.4], atol=1e-12)


@pytest.mark.parametrize("seed", range(10))
def test_error_rate_is_L_v_when_s_star_is_flipped(fd, seed):
    """With s_star in the other representation, de/dt must still be L v (no sign flip)."""
    rng = np.random.default_rng(4400 + seed)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, fd.camera_line(rng))
    f = LineFeature()
    s = f.measure(se3.inv(T_wc), prim)
    s_star = np.array([-s[0] + 0.05, s[1] + np.pi - 0.03])
    assert np.linalg.norm(f.error(s, s_star)) < 0.1
    fd.check_interaction(f, T_wc, prim, s_star=s_star)


def test_line_through_the_camera_centre():
    f = LineFeature()
    through = Line(np.array([0.5, 0.2, 1.0]), np.array([1.0, 0.4, 2.0]))  # through 0
    assert not f.in_front(np.eye(4), through)
    with pytest.raises(ValueError, match="camera centre"):
        f.measure(np.eye(4), through)
    with pytest.raises(ValueError, match="camera centre"):
        f.depth(np.eye(4), through)
    # a line in the focal plane Z = 0 has no image line either
    assert not f.in_front(np.eye(4), Line(np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])))
    # parallel to the image plane: ahead is measurable, behind is not
    assert f.in_front(np.eye(4), Line(np.array([0.0, 1.0, 2.0]), np.array([1.0, 0.0, 0.0])))
    assert not f.in_front(np.eye(4), Line(np.array([0.0, 1.0, -2.0]), np.array([1.0, 0.0, 0.0])))
