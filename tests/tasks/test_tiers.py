"""The ``safety_first`` order of the qp solver's rows: safety over comfort over framing,
what gave way reported, the HELD fallback, and the braking-curve dampers."""

from __future__ import annotations

import importlib
import math
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.cli.render import gave_way_warnings
from shotkit.constraints.obstacles import ObstacleAvoidance
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.moves._common import ScenePoint
from shotkit.moves.side import KeepSide
from shotkit.scene.world import BoxShape, SceneObject, SphereShape, World
from shotkit.sim.simulate import braking_of
from shotkit.sim.writers import gave_way_summary
from shotkit.tasks.braking import Braking, brake_distance, brake_speed
from shotkit.tasks.control import ControlSettings, LawState
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.qp import (
    ACCELERATION,
    BRAKING_SHARE,
    DAMPER,
    FRAMING,
    HELD,
    JERK,
    POLY_SCALE,
    RIG,
    VELOCITY,
    Inequalities,
    _tier_of,
    bound_rows,
    qp_law,
    solve_daqp,
)
from shotkit.tasks.secondary import StepContext

ROOT = Path(__file__).resolve().parents[2]
CAMERA_DT = 0.02


def _settings(**kw):
    base = dict(
        gain=ConstantGain(1.0),
        solver="qp",
        max_linear=3.0,
        max_angular=2.0,
        max_linear_accel=3.0,
        max_angular_accel=3.0,
    )
    return ControlSettings(**(base | kw))


def _conflict(rng):
    """A camera at 2 m/s along +z toward an obstacle whose damper allows 0.5 m/s: the
    acceleration bound (3 m/s^2, dt 0.02) cannot brake that fast in one step."""
    v_prev = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    G = np.zeros((1, 6))
    G[0, 2] = 1.0
    L = rng.normal(size=(2, 6))
    e = rng.normal(size=2) * 0.3
    return [(L, e, None)], v_prev, Inequalities(G, np.array([0.5]), DAMPER)


def test_safety_first_keeps_the_damper_and_the_acceleration_gives_way(rng):
    levels, v_prev, damper = _conflict(rng)
    out = qp_law(
        levels,
        _settings(safety_first=True),
        CAMERA_DT,
        LawState(1.0, v_prev=v_prev),
        None,
        [damper],
    )
    assert np.all(np.isfinite(out.v))
    assert out.v[2] <= 0.5 + 1e-8  # the safety row holds
    assert out.gave_way == ACCELERATION
    assert out.slack_safety == 0.0 and out.slack_framing == 0.0
    # the slack the acceleration took: from the slowest it allows (what the older order
    # keeps) down to the damper's 0.5 m/s
    older = qp_law(levels, _settings(), CAMERA_DT, LawState(1.0, v_prev=v_prev), None, [damper])
    assert out.slack_comfort == pytest.approx(older.v[2] - 0.5, abs=1e-6)
    assert np.linalg.norm(out.v[:3]) <= 3.0 + 1e-9 and np.linalg.norm(out.v[3:]) <= 2.0 + 1e-9


def test_safety_first_off_keeps_the_older_order(rng):
    """Without the flag the damper takes the slack and the acceleration holds; nothing is
    reported as having given way."""
    levels, v_prev, damper = _conflict(rng)
    out = qp_law(levels, _settings(), CAMERA_DT, LawState(1.0, v_prev=v_prev), None, [damper])
    assert out.v[2] > 1.9  # as slow as the acceleration allows, the damper violated
    assert out.sacrificed == 0 and out.slack == pytest.approx(out.v[2] - 0.5, abs=1e-6)
    assert out.gave_way == 0 and out.slack_comfort == 0.0


def test_safety_first_changes_nothing_when_the_rows_agree(rng):
    """Feasible rows: the same twist, bit for bit, with and without the flag."""
    s = _settings()
    compared = bound = 0
    for _ in range(20):
        L, e = rng.normal(size=(4, 6)), rng.normal(size=4)
        v_prev = rng.normal(size=6) * 0.3
        G = rng.normal(size=(2, 6))
        rows = [Inequalities(G, np.abs(rng.normal(size=2)) + 0.5)]
        a = qp_law([(L, e, None)], s, CAMERA_DT, LawState(0.5, v_prev=v_prev), None, rows)
        sf = replace(s, safety_first=True)
        b = qp_law([(L, e, None)], sf, CAMERA_DT, LawState(0.5, v_prev=v_prev), None, rows)
        if a.sacrificed == 0:  # infeasible: the two orders differ by design
            continue
        assert a.v.tobytes() == b.v.tobytes() and b.gave_way == 0
        compared += 1
        bound += a.active != 0
    assert compared >= 15 and bound >= 5  # most cases, many with a row binding


def test_framing_gives_way_before_safety(rng):
    """A framing row and a damper that cannot both hold: the framing row gives way."""
    levels, _, damper = _conflict(rng)
    G = np.zeros((1, 6))
    G[0, 2] = -1.0  # framing asks for at least 1 m/s along +z
    framing = Inequalities(G, np.array([-1.0]), FRAMING)
    v_prev = np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.0])
    out = qp_law(levels, _settings(safety_first=True), CAMERA_DT, LawState(1.0, v_prev=v_prev),
                 None, [framing, damper])  # fmt: skip
    assert out.v[2] <= 0.5 + 1e-8
    assert out.gave_way == FRAMING
    assert out.slack_framing == pytest.approx(0.5, abs=1e-6) and out.slack_safety == 0.0


def test_rig_rows_are_never_relaxed(rng):
    """A rig row and a damper in conflict: the damper gives way (the rig is physical)."""
    levels, _, damper = _conflict(rng)
    G = np.zeros((1, 6))
    G[0, 2] = -1.0
    rig = Inequalities(G, np.array([-1.0]), RIG)  # the rail drives the camera at 1 m/s
    v_prev = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    out = qp_law(levels, _settings(safety_first=True), CAMERA_DT, LawState(1.0, v_prev=v_prev),
                 None, [rig, damper])  # fmt: skip
    assert out.v[2] >= 1.0 - 1e-8
    assert out.gave_way == DAMPER and out.slack_safety == pytest.approx(0.5, abs=1e-6)


def test_the_tiers_of_the_categories():
    # The horizon (32) has its own tier above the other framing rows (FRAMING, the
    # distance band 64): a level horizon gives way to comfort only, never to the framing.
    cats = np.array([VELOCITY, RIG, DAMPER, ACCELERATION, JERK, FRAMING, 32, 64])
    np.testing.assert_array_equal(_tier_of(cats), [0, 0, 1, 2, 3, 5, 4, 5])


def test_held_when_even_the_physical_rows_fail(rng):
    """A backend that fails every QP but the projection (identity Hessian): the previous
    twist, projected onto the speed bounds, bit HELD, never NaN."""

    def failing(H, f, G, lo, hi):
        return solve_daqp(H, f, G, lo, hi) if np.array_equal(H, np.eye(H.shape[0])) else None

    _, _, damper = _conflict(rng)
    levels = [(np.eye(6), np.array([-10.0, 0.0, 0.0, 0.0, 0.0, 0.0]), None)]  # 10 m/s
    s = _settings(safety_first=True)
    inside = np.array([0.0, 0.0, 2.0, 0.1, 0.0, 0.0])
    out = qp_law(
        levels, s, CAMERA_DT, LawState(1.0, v_prev=inside), None, [damper], backend=failing
    )
    assert out.gave_way & HELD
    assert out.v.tobytes() == inside.tobytes()  # within the speeds: kept as it was
    fast = np.array([0.0, 0.0, 5.0, 0.0, 0.0, 3.0])  # beyond both speed bounds
    out = qp_law(levels, s, CAMERA_DT, LawState(1.0, v_prev=fast), None, [damper], backend=failing)
    assert out.gave_way & HELD and np.all(np.isfinite(out.v))
    G, lo, hi, _, _ = bound_rows(replace(s, max_linear_accel=None, max_angular_accel=None),
                                 None, CAMERA_DT)  # fmt: skip
    g = G @ out.v
    assert np.all(g <= hi + 1e-7) and np.all(g >= lo - 1e-7)
    assert np.linalg.norm(out.v[:3]) <= 3.0 and out.v[2] > 2.5  # the nearest, not 0

    def nothing(H, f, G, lo, hi):
        return None

    out = qp_law(levels, s, CAMERA_DT, LawState(1.0, v_prev=fast), None, [damper], backend=nothing)
    assert out.gave_way & HELD and np.all(out.v == 0.0)  # the projection failed too


# ----------------------------------------------------------------------------- braking


def _brake_from(v0: float, accel: float, jerk: float, dt: float = 1e-5) -> float:
    """Distance (m) a body at ``v0`` covers braking at most at ``accel`` with jerk at
    most ``jerk``: the deceleration ramps up, holds, and ramps down to 0 as it stops
    (a symmetric trapezoid), integrated with small steps."""
    t_ramp = accel / jerk if math.isfinite(jerk) else 0.0
    if v0 <= accel * t_ramp:  # a triangle: the peak deceleration stays under accel
        t_ramp = math.sqrt(v0 / jerk)
        a_peak, t_hold = jerk * t_ramp, 0.0
    else:
        a_peak, t_hold = accel, v0 / accel - t_ramp
    t_end = 2 * t_ramp + t_hold
    n = math.ceil(t_end / dt)
    t = (np.arange(n) + 0.5) * (t_end / n)  # midpoints
    if t_ramp > 0:
        a = np.minimum(a_peak, np.minimum(jerk * t, jerk * (t_end - t)))
    else:
        a = np.full(n, a_peak)
    v = v0 - np.cumsum(a) * (t_end / n)
    assert abs(v[-1]) < 1e-6 * max(1.0, v0)  # it does stop
    return float(np.sum(v + 0.5 * a * (t_end / n)) * (t_end / n))


@pytest.mark.parametrize(("accel", "jerk"), [(3.0, 20.0), (3.0, 75.0), (1.5, 4.0), (3.0, math.inf)])
def test_a_body_braking_from_v_brake_stops_within_the_distance(accel, jerk):
    for x in (0.05, 0.3, 1.0, 2.5):
        v = float(brake_speed(np.array([x]), accel, jerk)[0])
        s = _brake_from(v, accel, jerk)
        assert s <= x * (1 + 1e-6) + 1e-9
        if v >= accel * accel / jerk:  # the trapezoid reaches accel: the curve is tight
            assert s == pytest.approx(x, rel=1e-4)
        assert brake_distance(v, accel, jerk) == pytest.approx(x, rel=1e-12)


def test_v_brake_is_odd_and_increasing():
    x = np.linspace(-2.0, 2.0, 401)
    v = brake_speed(x, 3.0, 20.0)
    np.testing.assert_allclose(v, -brake_speed(-x, 3.0, 20.0), atol=0)
    assert np.all(np.diff(v) > 0)
    # slope at the stop, 2 J / A
    h = 1e-7
    assert float(brake_speed(np.array([h]), 3.0, 20.0)[0]) / h == pytest.approx(40 / 3, rel=1e-5)


def test_braking_only_under_safety_first_with_an_acceleration_bound():
    s = _settings()
    assert braking_of(s, CAMERA_DT) is None
    assert braking_of(replace(s, safety_first=True, max_linear_accel=None), CAMERA_DT) is None
    a = POLY_SCALE * 3.0  # what the acceleration polytope allows in every direction
    assert braking_of(replace(s, safety_first=True), CAMERA_DT) == Braking(a, a / 0.04, 3.0)
    jerk = replace(s, safety_first=True, max_linear_jerk=20.0)
    # under a jerk bound: BRAKING_SHARE of both bounds, and the step (acceleration-aware)
    assert braking_of(jerk, CAMERA_DT) == Braking(
        BRAKING_SHARE * 3.0, BRAKING_SHARE * 20.0, 3.0, CAMERA_DT
    )


def _wall_world():
    wall = SceneObject(
        "wall", BoxShape(np.array([0.2, 4.0, 4.0])), pose_from(np.eye(3), [2, 0, 1.5])
    )
    return World({"wall": wall})


def test_the_obstacle_damper_follows_the_braking_curve_within_the_raised_reach():
    world = _wall_world()
    cost = ObstacleAvoidance(world, influence=1.0, safety=0.3)
    brake = Braking(3.0, 20.0, 2.0)
    reach = 0.3 + brake_distance(2.0, 3.0, 20.0)  # 1.117 m
    for x_cam, inside in ((0.0, False), (0.85, True), (1.2, True)):  # d = 1.9, 1.05, 0.7 m
        T = look_at([x_cam, 0.0, 1.5], [5.0, 0.0, 1.5])
        plain = cost.inequalities(StepContext(0.0, T, world, None))
        braked = cost.inequalities(StepContext(0.0, T, world, None, brake=brake))
        d = 1.9 - x_cam
        assert cost.damper_reach(StepContext(0.0, T, world, None, brake=brake)) == reach
        assert braked.G.shape[0] == (1 if d < reach else 0)
        assert plain.G.shape[0] == (1 if d < 1.0 else 0)
        assert (d < reach) == inside
        if braked.G.shape[0]:
            assert braked.category == DAMPER
            want = brake_speed(np.array([d - 0.3]), 3.0, 20.0)
            np.testing.assert_allclose(braked.upper, want, rtol=1e-12)
            np.testing.assert_allclose(-braked.G[0, :3] @ [0, 0, 1], -1.0, atol=1e-12)
        if plain.G.shape[0]:
            np.testing.assert_allclose(plain.upper, (d - 0.3) / 0.7, rtol=1e-12)


def test_keep_side_is_a_damper_and_follows_the_braking_curve():
    world = World(
        {
            "a": SceneObject("a", SphereShape(0.1), pose_from(np.eye(3), [0, 0, 1])),
            "b": SceneObject("b", SphereShape(0.1), pose_from(np.eye(3), [4, 0, 1])),
        }
    )
    cost = KeepSide(ScenePoint("a"), ScenePoint("b"), "right", margin=0.2)
    for y in (-0.5, 0.5):
        T = look_at([2.0, y, 1.5], [2.0, 0.0, 1.0])
        q = cost.inequalities(StepContext(0.0, T, world, None))
        if not q.G.shape[0]:
            continue
        assert q.category == DAMPER
        qb = cost.inequalities(StepContext(0.0, T, world, None, brake=Braking(3.0, 20.0, 2.0)))
        d = cost.side_rate(StepContext(0.0, T, world, None))[0]  # type: ignore[index]
        np.testing.assert_allclose(qb.upper, brake_speed(np.array([d]), 3.0, 20.0), rtol=1e-12)
        return
    pytest.fail("no side row")


# ----------------------------------------------------------------------------- closed loop


def _oncoming_wall(speed: float = 2.0, duration: float = 0.7, start: float = 0.0, **control):
    """A camera pulled forward (move_toward) while a wall, standing until ``start``,
    drives at it at 2 m/s for 0.7 s. The dampers' reach counts a moving obstacle's speed
    (``ObstacleAvoidance.damper_reach``) from when it moves: a wall that sets off near
    the approaching camera asks for more braking than 3 m/s^2 gives."""
    data = {
        "name": "oncoming",
        "scene": {
            "objects": [
                {"name": "target", "shape": {"kind": "sphere", "radius": 0.2},
                 "pose": {"position": [8.0, 0.0, 1.5]}},
                {"name": "wall", "shape": {"kind": "box", "size": [0.2, 4.0, 4.0]},
                 "pose": {"position": [3.0, 0.0, 1.5]},
                 "motion": {"kind": "line", "direction": [-1, 0, 0], "speed": speed,
                            "start": start, "duration": duration}},
            ]
        },
        "camera": {"fov": 60, "position": [0.0, 0.0, 1.5], "look_at": [8.0, 0.0, 1.5]},
        "timing": {"duration": 2.5, "dt": 0.02},
        "task": [{"kind": "point", "point": "target", "desired": {"fraction": [[0.5, 0.5]]}}],
        # The paper profile: the test compares the older order (safety_first off, no jerk
        # rows) with safety_first on the same rows; the cinematic profile has it on already.
        "control": {"profile": "paper", "gain": 2.0, "max_linear": 2.0, "solver": "qp",
                    "max_linear_accel": 3.0, **control},
        "secondary": [
            {"kind": "move_toward", "position": [5.0, 0.0, 1.5], "weight": 2.0},
            {"kind": "avoid_obstacles", "weight": 1e-6, "influence": 1.0, "safety": 0.3,
             "targets": ["target"]},
        ],
    }  # fmt: skip
    plan = compile_shot(load_shot_data(data, base=ROOT / "shots"))
    return plan


def test_an_oncoming_wall_keeps_the_clearance_and_reports_the_acceleration():
    plan = _oncoming_wall(1.5, 1.3, start=0.8)
    old = simulate(plan)
    safe = simulate(replace(plan, control=replace(plan.control, safety_first=True)))
    assert "qp_gave_way" not in old.metrics  # the columns of safety_first runs only
    for key in ("qp_gave_way", "qp_slack_safety", "qp_slack_comfort", "qp_slack_framing"):
        assert np.all(np.isfinite(safe.metrics[key]))
    assert np.all(np.isfinite(safe.v))
    assert safe.metrics["clearance"].min() >= 0.3 - 1e-6  # the safety distance holds
    assert old.metrics["clearance"].min() < 0.0  # the older order lets the wall through
    bits = safe.metrics["qp_gave_way"].astype(int)
    assert np.any(bits & ACCELERATION) and not np.any(bits & (DAMPER | HELD))
    assert np.all(safe.metrics["qp_slack_safety"] == 0.0)
    summary = gave_way_summary(safe)
    assert summary is not None and gave_way_summary(old) is None
    acc = summary["acceleration"]
    assert acc["steps"] == int(np.count_nonzero(bits & ACCELERATION))
    # when the wall sets off, 0.3-0.5 m from the camera that stopped before it
    assert acc["spans"] and all(0.8 - 1e-9 <= a <= b <= 0.9 for a, b in acc["spans"])
    assert acc["max_slack"] == pytest.approx(float(safe.metrics["qp_slack_comfort"].max()))
    (line,) = gave_way_warnings({"gave_way": summary})
    assert line.startswith(f"the acceleration rows gave way on {acc['steps']} steps at ")


def test_gave_way_summary_spans_and_names():
    t = np.arange(8) * 0.1
    bits = np.array([0, 2, 2, 0, 6, 4, 0, 512], dtype=float)
    zeros = np.zeros(8)
    traj = SimpleNamespace(
        t=t,
        metrics={
            "qp_gave_way": bits,
            "qp_slack_safety": np.array([0, 0, 0, 0, 0.2, 0.3, 0, 0.0]),
            "qp_slack_comfort": np.array([0, 0.1, 0.4, 0, 0.5, 0, 0, 0.0]),
            "qp_slack_framing": zeros,
        },
    )
    got = gave_way_summary(traj)  # type: ignore[arg-type]
    assert got == {
        "acceleration": {"steps": 3, "spans": [[t[1], t[2]], [t[4], t[4]]], "max_slack": 0.5},
        "safety": {"steps": 2, "spans": [[t[4], t[5]]], "max_slack": 0.3},
        "held": {"steps": 1, "spans": [[t[7], t[7]]], "max_slack": 0.0},
    }
    assert gave_way_warnings({}) == []


def test_zone_hard_limits_are_framing_rows(monkeypatch):
    """The hard limits of a screen-space zone reach the qp solver as FRAMING rows."""
    sim = importlib.import_module("shotkit.sim.simulate")
    seen: set[int] = set()
    real = sim.qp_law

    def spy(*args, **kw):
        seen.update(q.category for q in args[5])  # the inequalities
        return real(*args, **kw)

    monkeypatch.setattr(sim, "qp_law", spy)
    data = {
        "name": "zones",
        "scene": {"objects": [{"name": "walker", "shape": {"kind": "sphere", "radius": 0.1},
                               "pose": {"position": [0, 0, 1.0]},
                               "motion": {"kind": "line", "direction": [1, 0, 0], "speed": 1.5}}]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, -4, 1.0],
                   "look_at": [0, 0, 1.0]},
        "timing": {"duration": 3.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "walker", "desired": {"fraction": [[0.5, 0.5]]},
                  "zone": {"dead": [0.1, 0.1], "soft": [0.25, 0.25], "hard": [0.3, 0.3]}}],
        # Horizon free: the cinematic profile's level horizon would add its own rows (32);
        # no feed-forward: a lagging camera, so that the walker reaches the hard limits.
        "control": {"gain": 0.5, "solver": "qp", "max_linear": 2.0, "max_angular": 90,
                    "horizon": "free", "feedforward": 0.0},
    }  # fmt: skip
    simulate(compile_shot(load_shot_data(data)))
    assert seen == {FRAMING}
