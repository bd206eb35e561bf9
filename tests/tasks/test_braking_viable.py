"""Braking dampers under a jerk bound count on the approach acceleration (issue 24):
``viable_speed`` is a row a jerk-bounded camera can always follow, where ``v_brake`` (the
curve of a camera that starts braking with no acceleration) is not."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry.rotations import look_at, pose_from
from shotkit.moves._common import ScenePoint
from shotkit.moves.side import KeepSide
from shotkit.scene.world import SceneObject, SphereShape, World
from shotkit.tasks.braking import (
    Braking,
    brake_distance,
    brake_speed,
    damper_upper,
    stop_distance,
    viable_speed,
)
from shotkit.tasks.secondary import StepContext

A, J, DT = 2.25, 15.0, 0.02  # BRAKING_SHARE of 3 m/s^2 and 20 m/s^3, the control step


def test_stop_distance_without_acceleration_is_the_braking_distance():
    """The trapezoid's ``s_brake`` where the deceleration reaches ``A`` (``u >= A^2/J``);
    below, the triangle's exact ``u^1.5 / sqrt(J)``, under ``s_brake`` (which is the
    trapezoid's formula carried on there, on the safe side)."""
    u = np.linspace(0.0, 4.0, 41)
    want = np.array([brake_distance(float(v), A, J) for v in u])
    got = stop_distance(u, np.zeros_like(u), A, J)
    trap = u >= A * A / J
    np.testing.assert_allclose(got[trap], want[trap], rtol=1e-12)
    np.testing.assert_allclose(got[~trap], u[~trap] ** 1.5 / np.sqrt(J), rtol=1e-12)
    assert np.all(got[~trap] <= want[~trap] + 1e-15)


def test_stop_distance_grows_with_the_speed_and_the_acceleration_toward():
    u = np.linspace(-1.0, 3.0, 81)
    for a in (-A, -1.0, 0.0, 1.0, A):
        s = stop_distance(u, np.full_like(u, a), A, J)
        assert np.all(np.diff(s) >= -1e-12) and np.all(s >= 0.0) and np.all(np.isfinite(s))
    s = stop_distance(np.full(9, 1.5), np.linspace(-A, A, 9), A, J)
    assert np.all(np.diff(s) > 0.0)
    # moving away, not accelerating toward: it never comes closer
    assert stop_distance(np.array([-0.5]), np.array([0.0]), A, J)[0] == 0.0


def _push(curve, x0: float, u0: float, a0: float, n: int = 200):
    """A 1-D camera that a task pushes toward the stop as hard as the acceleration and
    jerk bounds let it, capped by the damper ``curve(x, u_prev)``; when the cap is below
    every speed the bounds reach this step, it brakes as hard as they let it.

    Returns the largest conflict (m/s: how far the cap fell below the reachable speeds),
    the least distance (m) and the largest |acceleration| (m/s^2) and |jerk| (m/s^3)."""
    x, u, a = x0, u0, a0
    conflict, x_min, acc, jerk = 0.0, x0, 0.0, 0.0
    for _ in range(n):
        lo = u + DT * max(-A, a - J * DT)
        hi = u + DT * min(A, a + J * DT)
        cap = float(curve(np.array([x]), np.array([u]))[0])
        conflict = max(conflict, lo - cap)
        un = max(min(hi, cap), lo)
        an = (un - u) / DT
        acc, jerk = max(acc, abs(an)), max(jerk, abs(an - a) / DT)
        x -= un * DT
        u, a = un, an
        x_min = min(x_min, x)
    return conflict, x_min, acc, jerk


@pytest.mark.parametrize("u0", [0.5, 1.0, 2.0, 2.5])
@pytest.mark.parametrize("a0", [0.0, 1.0, A])
def test_a_camera_accelerating_toward_the_stop_can_always_follow_the_row(u0, a0):
    conflict, x_min, acc, jerk = _push(lambda x, u: viable_speed(x, u, A, J, DT), 3.0, u0, a0)
    assert conflict <= 1e-9  # the row never asks for more than the bounds allow
    assert x_min >= 0.0  # and it stops before the plane
    assert acc <= A + 1e-9 and jerk <= J + 1e-6


def test_the_zero_acceleration_curve_cannot_be_followed_under_the_jerk_bound():
    """The old row: a camera that meets ``v_brake`` still accelerating cannot brake along
    it, and crosses (what made the jerk give way on walking_dialogue_0 at 6.6 s)."""
    conflict, x_min, _, _ = _push(lambda x, u: brake_speed(x, A, J), 3.0, 2.0, A)
    assert conflict > 1.0 and x_min < -0.3


def test_viable_speed_is_v_brake_at_rest_on_it_less_the_step_and_odd_past_the_stop():
    x = np.array([0.2, 0.8, 1.5])
    vb = brake_speed(x, A, J)
    v = viable_speed(x, vb, A, J, DT)  # already at v_brake, no acceleration
    assert np.all(v < vb) and np.all(v > vb - A * DT - vb * DT * 2.0)
    past = np.array([-0.3])
    np.testing.assert_array_equal(
        viable_speed(past, np.zeros(1), A, J, DT), brake_speed(past, A, J)
    )


def test_keep_side_row_under_a_jerk_bound_is_the_acceleration_aware_one():
    world = World(
        {
            "a": SceneObject("a", SphereShape(0.1), pose_from(np.eye(3), [0, 0, 1])),
            "b": SceneObject("b", SphereShape(0.1), pose_from(np.eye(3), [4, 0, 1])),
        }
    )
    cost = KeepSide(ScenePoint("a"), ScenePoint("b"), "right", margin=0.2)
    T = look_at([2.0, -0.5, 1.5], [2.0, 0.0, 1.0])
    d, Jr, c = cost.side_rate(StepContext(0.0, T, world, None))  # type: ignore[misc]
    v_prev = np.zeros(6)
    v_prev[:3] = -1.2 * Jr[:3]  # approaching the line at 1.2 m/s
    brake = Braking(A, J, None, DT)
    q = cost.inequalities(StepContext(0.0, T, world, None, v_prev=v_prev, brake=brake))
    assert q.G.shape == (1, 6)
    u_prev = float(-Jr @ v_prev) - c
    np.testing.assert_allclose(u_prev, 1.2, rtol=1e-12)
    want = viable_speed(np.array([d]), np.array([u_prev]), A, J, DT) + c
    np.testing.assert_allclose(q.upper, want, rtol=1e-12)
    np.testing.assert_allclose(q.upper, damper_upper(q.G, np.array([d]), c, brake, v_prev))
    # without the step (no jerk bound) the row is v_brake, as before
    q0 = cost.inequalities(StepContext(0.0, T, world, None, v_prev=v_prev, brake=Braking(A, J)))
    np.testing.assert_allclose(q0.upper, brake_speed(np.array([d]), A, J) + c, rtol=1e-12)


def test_the_few_rows_path_is_the_array_path():
    """A few rows run on floats, more on arrays: the same speeds."""
    from shotkit.tasks import braking

    rng = np.random.default_rng(3)
    x, u = rng.uniform(-0.5, 3.0, 50), rng.uniform(-2.0, 3.0, 50)
    many = viable_speed(x, u, A, J, DT)
    few = np.concatenate(
        [viable_speed(x[i : i + 2], u[i : i + 2], A, J, DT) for i in range(0, 50, 2)]
    )
    assert x.size > braking._SCALAR_ROWS >= 2
    np.testing.assert_allclose(few, many, rtol=0, atol=1e-12)


def test_viable_speed_with_the_whole_acceleration_clipped_higher():
    """``clip``: a row braking at a share of the budget whose camera may accelerate at the
    whole of it. None is ``accel``; a higher clip counts a camera accelerating toward the
    stop at more than ``accel`` (it needs more room), so it allows no more speed, and
    strictly less where what it allows is more than ``accel dt`` above the last speed."""
    x = np.array([0.5, 0.2, 0.05, 0.5])
    u_prev = np.array([0.9, 0.6, 0.3, 0.0])
    base = viable_speed(x, u_prev, 1.3, 8.7, 0.02)
    np.testing.assert_array_equal(viable_speed(x, u_prev, 1.3, 8.7, 0.02, clip=1.3), base)
    high = viable_speed(x, u_prev, 1.3, 8.7, 0.02, clip=3.0)
    assert np.all(high <= base + 1e-12)
    assert high[3] < base[3] - 1e-3  # from rest: it would take 0.9 m/s at once
    # the stop counted on the whole acceleration still fits in the gap
    a = np.clip((high - u_prev) / 0.02, -3.0, 3.0)
    assert np.all(stop_distance(high, a, 1.3, 8.7) + high * 0.02 <= x + 1e-9)
