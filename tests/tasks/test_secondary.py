"""Secondary costs: values and gradients against finite differences under camera twists.

The gradient convention: ``g_i = d h(T_wc @ exp(eps e_i)) / d eps`` at eps = 0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, SceneObject, World
from shotkit.tasks.secondary import KeepDistance, MoveToward, StepContext, WeightedCost

CAMERA = PinholeCamera.from_fov(60.0, 640, 480)
EPS = 1e-6


def _world(rng: np.random.Generator, moving: bool = False) -> World:
    T_wo = np.eye(4)
    T_wo[:3, :3] = se3.so3_exp(rng.normal(size=3))
    T_wo[:3, 3] = rng.normal(size=3)
    motion = LinePath(T_wo[:3, 3], rng.normal(size=3), 0.7) if moving else None
    obj = SceneObject(
        "target",
        BoxShape(np.full(3, 0.3)),
        T_wo,
        motion=motion,
        anchors={"head": np.array([0.1, -0.2, 0.5])},
    )
    return World({"target": obj})


def _fd_gradient(cost, T_wc: np.ndarray, world: World, t: float) -> np.ndarray:
    g = np.zeros(6)
    for i in range(6):
        d = np.zeros(6)
        d[i] = EPS
        hp = cost.evaluate(StepContext(t, T_wc @ se3.exp(d), world, CAMERA)).value
        hm = cost.evaluate(StepContext(t, T_wc @ se3.exp(-d), world, CAMERA)).value
        g[i] = (hp - hm) / (2.0 * EPS)
    return g


def _check(cost, T_wc, world, t=0.0):
    ev = cost.evaluate(StepContext(t, T_wc, world, CAMERA))
    assert ev.gradient.shape == (6,)
    fd = _fd_gradient(cost, T_wc, world, t)
    np.testing.assert_allclose(ev.gradient, fd, rtol=1e-6, atol=1e-8)
    return ev


def test_move_toward_value_and_gradient(rng, make_random_pose):
    world = _world(rng)
    for _ in range(30):
        T_wc = make_random_pose(rng, scale=2.0)
        goal = rng.normal(scale=2.0, size=3)
        ev = _check(MoveToward(goal), T_wc, world)
        d = T_wc[:3, 3] - goal
        assert ev.value == pytest.approx(0.5 * d @ d, rel=1e-15)
        np.testing.assert_array_equal(ev.gradient[3:], np.zeros(3))  # rotation: no effect


def test_move_toward_gradient_is_camera_frame(rng):
    # camera looking along world +y: camera x = world x, camera z = world y
    from shotkit.geometry.rotations import look_at

    T_wc = look_at([0.0, 0.0, 1.0], [0.0, 5.0, 1.0])
    ev = MoveToward(np.array([0.0, 3.0, 1.0])).evaluate(StepContext(0.0, T_wc, World({}), CAMERA))
    # h = 1/2 * 9; moving forward (camera +z) by eps lowers h at rate 3
    np.testing.assert_allclose(ev.gradient, [0.0, 0.0, -3.0, 0.0, 0.0, 0.0], atol=1e-15)
    assert ev.value == pytest.approx(4.5)


@pytest.mark.parametrize("anchor", [None, "head"])
def test_keep_distance_value_and_gradient(rng, make_random_pose, anchor):
    world = _world(rng)
    cost = KeepDistance("target", 1.5, anchor=anchor)
    for _ in range(30):
        T_wc = make_random_pose(rng, scale=2.0)
        ev = _check(cost, T_wc, world)
        p = (
            world.pose("target", 0.0)[:3, 3]
            if anchor is None
            else se3.transform_points(world.pose("target", 0.0), np.array([0.1, -0.2, 0.5]))
        )
        r = float(np.linalg.norm(T_wc[:3, 3] - p))
        assert ev.value == pytest.approx(0.5 * (r - 1.5) ** 2, rel=1e-12)


def test_keep_distance_follows_moving_target(rng, make_random_pose):
    world = _world(rng, moving=True)
    cost = KeepDistance("target", 0.8, anchor="head")
    for t in (0.0, 0.5, 2.0):
        T_wc = make_random_pose(rng, scale=2.0)
        ev = _check(cost, T_wc, world, t=t)
        p = world.anchor("target", "head", t)
        r = float(np.linalg.norm(T_wc[:3, 3] - p))
        assert ev.value == pytest.approx(0.5 * (r - 0.8) ** 2, rel=1e-12)


def test_keep_distance_zero_at_the_distance(rng):
    world = _world(rng)
    p = world.pose("target", 0.0)[:3, 3]
    u = rng.normal(size=3)
    T_wc = np.eye(4)
    T_wc[:3, 3] = p + 2.0 * u / np.linalg.norm(u)
    ev = KeepDistance("target", 2.0).evaluate(StepContext(0.0, T_wc, world, CAMERA))
    assert ev.value == pytest.approx(0.0, abs=1e-25)
    np.testing.assert_allclose(ev.gradient, 0.0, atol=1e-14)


def test_keep_distance_at_the_point_itself(rng):
    world = _world(rng)
    T_wc = np.eye(4)
    T_wc[:3, 3] = world.pose("target", 0.0)[:3, 3]
    ev = KeepDistance("target", 2.0).evaluate(StepContext(0.0, T_wc, world, CAMERA))
    assert ev.value == pytest.approx(2.0)
    np.testing.assert_array_equal(ev.gradient, np.zeros(6))
    assert math.isfinite(ev.value)


def test_weighted_cost_default_weight():
    wc = WeightedCost(MoveToward(np.zeros(3)))
    assert wc.weight == 1.0
    assert wc.cost.name == "move_toward"
    assert KeepDistance("x", 1.0).name == "keep_distance"


def test_step_context_memo_is_per_context_and_per_pose():
    """``memoized`` computes once per context and key; a new context (``replace``
    included) starts empty, and a pose changed in place is not served a stale value."""
    from dataclasses import replace

    cam = PinholeCamera.from_fov(60.0, 64, 48)
    ctx = StepContext(0.0, np.eye(4), World({}), cam)
    calls = []

    def compute():
        calls.append(1)
        return len(calls)

    assert ctx.memoized("k", compute) == 1
    assert ctx.memoized("k", compute) == 1
    assert ctx.memoized("other", compute) == 2
    assert replace(ctx, t=1.0).memoized("k", compute) == 3
    assert ctx.memoized("k", compute) == 1
    ctx.T_wc[0, 3] = 1.0
    assert ctx.memoized("k", compute) == 4
    assert "memo" not in repr(ctx)


def test_with_state_is_replace_with_an_empty_memo():
    """``ctx.with_state(s)`` is ``replace(ctx, state=s)``: a new context, the same fields,
    the memo empty (a subclass goes through ``replace`` itself)."""
    from dataclasses import dataclass, fields, replace

    cam = PinholeCamera.from_fov(60.0, 64, 48)
    ctx = StepContext(0.5, np.eye(4), World({}), cam, "sensor", np.arange(6.0), "old")
    ctx.memoized("k", lambda: 1)
    new = ctx.with_state(("t", 3))
    ref = replace(ctx, state=("t", 3))
    assert new is not ctx and type(new) is StepContext
    for f in fields(StepContext):
        a, b = getattr(new, f.name), getattr(ref, f.name)
        assert a is b or a == b, f.name
    assert new.memo == {} and ctx.memo

    @dataclass(frozen=True)
    class Sub(StepContext):
        extra: int = 7

    sub = Sub(0.0, np.eye(4), World({}), cam, extra=9).with_state(1)
    assert type(sub) is Sub and sub.extra == 9 and sub.state == 1
