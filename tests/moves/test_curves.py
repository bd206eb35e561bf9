"""Curves V(t): positions at known times, velocities against finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.moves.curves import (
    CircleCurve,
    PlacedCurve,
    PolylineCurve,
    SplineCurve,
    arc_length_times,
)
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, SceneObject, World

PTS = np.array([[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 1.0, 1.5], [0.0, 1.0, 2.0]])
TIMES = np.array([1.0, 3.0, 4.0, 8.0])


def _random_times(rng: np.random.Generator, lo: float, hi: float, n: int = 20) -> np.ndarray:
    return rng.uniform(lo, hi, size=n)


# ----------------------------------------------------------------------------- polyline


def test_polyline_positions_at_known_times():
    c = PolylineCurve(TIMES, PTS)
    for t, p in zip(TIMES, PTS, strict=True):
        np.testing.assert_allclose(c.position(t), p, atol=1e-15)
    np.testing.assert_allclose(c.position(2.0), [1.0, 0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(c.position(6.0), [1.0, 1.0, 1.75], atol=1e-15)
    np.testing.assert_allclose(c.velocity(2.0), [1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(c.velocity(3.5), [0.0, 1.0, 0.5], atol=1e-15)
    # at rest outside the time range
    np.testing.assert_array_equal(c.position(0.0), PTS[0])
    np.testing.assert_array_equal(c.position(99.0), PTS[-1])
    np.testing.assert_array_equal(c.velocity(0.5), np.zeros(3))
    np.testing.assert_array_equal(c.velocity(8.5), np.zeros(3))


def test_polyline_velocity_matches_finite_differences(rng, vel_fd):
    c = PolylineCurve(TIMES, PTS)
    for t in _random_times(rng, 1.0, 8.0):
        if np.min(np.abs(TIMES - t)) < 1e-4:
            continue
        np.testing.assert_allclose(c.velocity(t), vel_fd(c.position, t), rtol=1e-7, atol=1e-9)


def test_polyline_uniform_has_constant_speed(rng):
    c = PolylineCurve.uniform(PTS, duration=5.0, start=2.0)
    length = float(np.sum(np.linalg.norm(np.diff(PTS, axis=0), axis=1)))
    assert c.times[0] == pytest.approx(2.0) and c.times[-1] == pytest.approx(7.0)
    for t in _random_times(rng, 2.0, 7.0):
        assert np.linalg.norm(c.velocity(t)) == pytest.approx(length / 5.0, rel=1e-12)
    np.testing.assert_allclose(c.position(7.0), PTS[-1], atol=1e-15)


def test_arc_length_times():
    ts = arc_length_times(np.array([[0.0, 0, 0], [1.0, 0, 0], [1.0, 3.0, 0]]), 8.0, 1.0)
    np.testing.assert_allclose(ts, [1.0, 3.0, 9.0])


@pytest.mark.parametrize(
    ("times", "points", "match"),
    [
        ([0.0, 1.0], [[0.0, 0, 0]], "two 3-D points"),
        ([0.0, 1.0, 2.0], PTS[:2], "one time per point"),
        ([0.0, 0.0], PTS[:2], "strictly increasing"),
        ([0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]], "3-D points"),
    ],
)
def test_polyline_rejects_bad_input(times, points, match):
    with pytest.raises(ValueError, match=match):
        PolylineCurve(np.array(times), np.array(points))


def test_uniform_rejects_coincident_points_and_bad_duration():
    with pytest.raises(ValueError, match="coincide"):
        PolylineCurve.uniform(np.array([[0.0, 0, 0], [0.0, 0, 0], [1.0, 0, 0]]), 2.0)
    with pytest.raises(ValueError, match="positive"):
        PolylineCurve.uniform(PTS, 0.0)


# ----------------------------------------------------------------------------- spline


@pytest.mark.parametrize("ends", ["natural", "clamped"])
def test_spline_passes_through_points_and_rests_outside(ends):
    c = SplineCurve(TIMES, PTS, ends)
    for t, p in zip(TIMES, PTS, strict=True):
        np.testing.assert_allclose(c.position(t), p, atol=1e-12)
    np.testing.assert_allclose(c.position(-1.0), PTS[0], atol=1e-12)
    np.testing.assert_allclose(c.position(50.0), PTS[-1], atol=1e-12)
    np.testing.assert_array_equal(c.velocity(0.0), np.zeros(3))
    np.testing.assert_array_equal(c.velocity(8.001), np.zeros(3))


@pytest.mark.parametrize("ends", ["natural", "clamped", "periodic"])
def test_spline_velocity_matches_finite_differences(rng, vel_fd, ends):
    pts = PTS.copy()
    if ends == "periodic":
        pts = np.vstack([PTS, PTS[:1]])
        times = np.append(TIMES, 10.0)
    else:
        times = TIMES
    c = SplineCurve(times, pts, ends)
    hi = 25.0 if ends == "periodic" else float(times[-1])
    for t in _random_times(rng, float(times[0]) + 1e-3, hi - 1e-3):
        np.testing.assert_allclose(c.velocity(t), vel_fd(c.position, t), rtol=1e-6, atol=1e-8)


def test_spline_end_conditions():
    nat = SplineCurve(TIMES, PTS, "natural")
    np.testing.assert_allclose(nat._spline(TIMES[0], 2), 0.0, atol=1e-12)
    np.testing.assert_allclose(nat._spline(TIMES[-1], 2), 0.0, atol=1e-12)
    cl = SplineCurve(TIMES, PTS, "clamped")
    np.testing.assert_allclose(cl.velocity(TIMES[0]), 0.0, atol=1e-12)
    np.testing.assert_allclose(cl.velocity(TIMES[-1]), 0.0, atol=1e-12)


def test_periodic_spline_loops():
    pts = np.vstack([PTS, PTS[:1]])
    c = SplineCurve(np.array([0.0, 1.0, 2.0, 3.0, 4.0]), pts, "periodic")
    for t in (0.3, 1.7, 3.9):
        np.testing.assert_allclose(c.position(t + 4.0), c.position(t), atol=1e-12)
        np.testing.assert_allclose(c.position(t + 12.0), c.position(t), atol=1e-12)
        np.testing.assert_allclose(c.velocity(t + 8.0), c.velocity(t), atol=1e-12)
    # continuous velocity through the wrap
    np.testing.assert_allclose(c.velocity(4.0 - 1e-9), c.velocity(4.0 + 1e-9), atol=1e-6)
    with pytest.raises(ValueError, match="periodic"):
        SplineCurve(TIMES, PTS, "periodic")


def test_spline_uniform_timing():
    c = SplineCurve.uniform(PTS, 6.0, start=1.0, ends="clamped")
    np.testing.assert_allclose(c.times, arc_length_times(PTS, 6.0, 1.0))
    np.testing.assert_allclose(c.position(7.0), PTS[-1], atol=1e-12)


# ----------------------------------------------------------------------------- circle


def test_circle_positions_at_known_times():
    centre = np.array([1.0, 2.0, 0.5])
    c = CircleCurve(centre, 2.0, math.pi / 4, start_angle=math.pi / 2, height=1.0, start=1.0)
    np.testing.assert_allclose(c.position(0.0), [1.0, 4.0, 1.5], atol=1e-15)
    np.testing.assert_allclose(c.position(1.0), [1.0, 4.0, 1.5], atol=1e-15)
    np.testing.assert_allclose(c.position(3.0), [-1.0, 2.0, 1.5], atol=1e-14)  # quarter turn
    np.testing.assert_allclose(c.position(9.0), [1.0, 4.0, 1.5], atol=1e-14)  # full turn
    np.testing.assert_allclose(c.velocity(1.0), [-math.pi / 2, 0.0, 0.0], atol=1e-15)
    np.testing.assert_array_equal(c.velocity(0.5), np.zeros(3))


def test_circle_velocity_matches_finite_differences(rng, vel_fd):
    for sign in (1.0, -1.0):
        c = CircleCurve(rng.normal(size=3), 1.3, sign * 0.7, 0.4, -0.2, start=0.5)
        for t in _random_times(rng, 0.6, 30.0):
            np.testing.assert_allclose(c.velocity(t), vel_fd(c.position, t), rtol=1e-7, atol=1e-9)
            assert np.linalg.norm(c.position(t)[:2] - c.centre[:2]) == pytest.approx(1.3)


def test_arc_sweeps_then_rests():
    c = CircleCurve.arc(np.zeros(3), 1.0, sweep=-math.pi, duration=4.0, start_angle=0.0)
    assert c.angular_speed == pytest.approx(-math.pi / 4)
    np.testing.assert_allclose(c.position(2.0), [0.0, -1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(c.position(4.0), [-1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(c.position(10.0), [-1.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_array_equal(c.velocity(4.5), np.zeros(3))


def test_circle_rejects_bad_input():
    with pytest.raises(ValueError, match="radius"):
        CircleCurve(np.zeros(3), 0.0, 1.0)
    with pytest.raises(ValueError, match="centre"):
        CircleCurve(np.zeros(2), 1.0, 1.0)
    with pytest.raises(ValueError, match="duration"):
        CircleCurve(np.zeros(3), 1.0, 1.0, duration=0.0)


# ----------------------------------------------------------------------------- placed


def _moving_world(rng: np.random.Generator) -> World:
    T_wo = np.eye(4)
    T_wo[:3, :3] = se3.so3_exp(rng.normal(size=3))
    T_wo[:3, 3] = rng.normal(size=3)
    motion = LinePath(T_wo[:3, 3], rng.normal(size=3), 0.8)
    return World({"actor": SceneObject("actor", BoxShape(np.full(3, 0.3)), T_wo, motion=motion)})


class _SpinningWorld:
    """Stands in for World: an object turning about world z while its origin moves.

    ``T_wo(t) = [Rz(k t) R0, p(t)]``; spatial twist ``(dp/dt - w x p, w)``, ``w = k z``.
    """

    def __init__(self, rng: np.random.Generator) -> None:
        self.R0 = se3.so3_exp(rng.normal(size=3))
        self.p0, self.u, self.k = rng.normal(size=3), rng.normal(size=3), 0.9

    def pose(self, name: str, t: float) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = se3.so3_exp(np.array([0.0, 0.0, self.k * t])) @ self.R0
        T[:3, 3] = self.p0 + self.u * t
        return T

    def twist(self, name: str, t: float) -> np.ndarray:
        w = np.array([0.0, 0.0, self.k])
        return np.concatenate([self.u - np.cross(w, self.pose(name, t)[:3, 3]), w])


def test_placed_curve_in_world_is_the_curve():
    c = CircleCurve(np.zeros(3), 1.0, 0.5)
    V, dV = PlacedCurve(c).at(World({}), 1.2)
    np.testing.assert_array_equal(V, c.position(1.2))
    np.testing.assert_array_equal(dV, c.velocity(1.2))


@pytest.mark.parametrize("axes", ["object", "world"])
def test_placed_curve_relative_to_moving_object(rng, vel_fd, axes):
    world = _moving_world(rng)
    c = CircleCurve(np.array([0.0, 0.0, 0.3]), 1.5, 0.6, height=0.4)
    pc = PlacedCurve(c, "actor", axes)
    for t in _random_times(rng, 0.1, 10.0, 10):
        V, dV = pc.at(world, t)
        T = world.pose("actor", t)
        expect = (
            T[:3, :3] @ c.position(t) + T[:3, 3] if axes == "object" else T[:3, 3] + c.position(t)
        )
        np.testing.assert_allclose(V, expect, atol=1e-12)
        np.testing.assert_allclose(
            dV, vel_fd(lambda s: pc.at(world, s)[0], t), rtol=1e-7, atol=1e-8
        )


@pytest.mark.parametrize("axes", ["object", "world"])
def test_placed_curve_on_a_spinning_object_uses_the_spatial_twist(rng, vel_fd, axes):
    world = _SpinningWorld(rng)
    c = PolylineCurve(TIMES, PTS)
    pc = PlacedCurve(c, "spinner", axes)
    for t in (1.5, 2.2, 3.7, 5.0, 9.0):
        dV = pc.at(world, t)[1]  # type: ignore[arg-type]
        fd = vel_fd(lambda s: pc.at(world, s)[0], t)  # type: ignore[arg-type]
        np.testing.assert_allclose(dV, fd, rtol=1e-7, atol=1e-8)


def test_placed_curve_rejects_bad_axes():
    with pytest.raises(ValueError, match="axes"):
        PlacedCurve(CircleCurve(np.zeros(3), 1.0, 1.0), "x", "camera")  # type: ignore[arg-type]
