"""TrajectoryFollowing: value, gradient and explicit time derivative vs finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at
from shotkit.moves.curves import CircleCurve, PlacedCurve, SplineCurve
from shotkit.moves.follow import TrajectoryFollowing
from shotkit.scene.motion import CirclePath
from shotkit.scene.world import BoxShape, SceneObject, World
from shotkit.tasks.secondary import CostEval


def _world(rng: np.random.Generator) -> World:
    T_wo = np.eye(4)
    T_wo[:3, :3] = se3.so3_exp(rng.normal(size=3))
    T_wo[:3, 3] = [0.5, 0.0, 0.2]
    motion = CirclePath(np.zeros(3), 0.5, 0.4)
    return World({"actor": SceneObject("actor", BoxShape(np.full(3, 0.3)), T_wo, motion=motion)})


def _cost(relative: bool) -> TrajectoryFollowing:
    pts = np.array([[0.0, 0.0, 1.0], [2.0, 0.5, 1.2], [1.0, 2.0, 1.5], [-1.0, 1.0, 1.0]])
    curve = SplineCurve(np.array([0.0, 2.0, 5.0, 9.0]), pts)
    return TrajectoryFollowing(PlacedCurve(curve, "actor" if relative else None))


@pytest.mark.parametrize("relative", [False, True])
def test_gradient_matches_finite_differences(rng, make_random_pose, ctx, grad_fd, relative):
    world = _world(rng)
    cost = _cost(relative)
    for _ in range(20):
        T_wc = make_random_pose(rng, scale=2.0)
        t = float(rng.uniform(0.0, 9.0))
        ev = cost.evaluate(ctx(T_wc, world, t))
        np.testing.assert_allclose(ev.gradient, grad_fd(cost, T_wc, world, t), rtol=1e-6, atol=1e-8)
        np.testing.assert_array_equal(ev.gradient[3:], np.zeros(3))
        V, _ = cost.placed.at(world, t)
        d = T_wc[:3, 3] - V
        assert ev.value == pytest.approx(0.5 * d @ d, rel=1e-14)
        assert ev.metrics == {"curve_distance": pytest.approx(float(np.linalg.norm(d)))}


@pytest.mark.parametrize("relative", [False, True])
def test_rate_is_the_explicit_time_derivative(rng, make_random_pose, ctx, rate_fd, relative):
    world = _world(rng)
    cost = _cost(relative)
    for _ in range(20):
        T_wc = make_random_pose(rng, scale=2.0)
        t = float(rng.uniform(0.01, 8.99))
        c = ctx(T_wc, world, t)
        rate = cost.rate(c)
        np.testing.assert_allclose(rate, rate_fd(cost, T_wc, world, t), rtol=1e-6, atol=1e-8)
        _, dV = cost.placed.at(world, t)
        np.testing.assert_allclose(rate[:3], -T_wc[:3, :3].T @ dV, atol=1e-14)
        np.testing.assert_array_equal(rate[3:], np.zeros(3))
        if "rate" in CostEval._fields:  # the proposed CostEval field, once it exists
            np.testing.assert_array_equal(cost.evaluate(c).rate, rate)  # type: ignore[attr-defined]


def test_feedforward_scales_the_rate(rng, ctx):
    world = _world(rng)
    curve = CircleCurve(np.zeros(3), 1.0, 0.5, height=1.0)
    T_wc = look_at([2.0, 0.0, 1.0], [0.0, 0.0, 0.5])
    full = TrajectoryFollowing(curve).rate(ctx(T_wc, world, 1.0))
    half = TrajectoryFollowing(curve, feedforward=0.5).rate(ctx(T_wc, world, 1.0))
    none = TrajectoryFollowing(curve, feedforward=0.0).rate(ctx(T_wc, world, 1.0))
    np.testing.assert_allclose(half, 0.5 * full, atol=1e-15)
    np.testing.assert_array_equal(none, np.zeros(6))
    assert np.linalg.norm(full) == pytest.approx(0.5)  # r * omega


def test_known_values_on_and_off_the_curve(ctx):
    curve = CircleCurve(np.zeros(3), 2.0, 0.0, height=1.0)  # a still point (2, 0, 1)
    cost = TrajectoryFollowing(curve)
    assert cost.name == "follow_curve"
    on = look_at([2.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    ev = cost.evaluate(ctx(on))
    assert ev.value == 0.0
    np.testing.assert_array_equal(ev.gradient, np.zeros(6))
    assert ev.metrics == {"curve_distance": 0.0}
    # 3 m behind the point along the optical axis (camera looks along world +x)
    T_wc = look_at([-1.0, 0.0, 1.0], [5.0, 0.0, 1.0])
    ev = cost.evaluate(ctx(T_wc))
    assert ev.value == pytest.approx(4.5)
    np.testing.assert_allclose(ev.gradient, [0.0, 0.0, -3.0, 0.0, 0.0, 0.0], atol=1e-15)
    assert ev.metrics == {"curve_distance": pytest.approx(3.0)}
