"""Default gates (issue 24): each gate passes and fails on constructed figures, the merge
with ``expect:``, ``defaults: false``, the ``horizon`` and ``hold`` expects, render's
warning line, and the golden figures they add; all behind ``DEFAULT_GATES``."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.check.expectations import (
    CheckResult,
    counted_frames,
    default_gates,
    evaluate,
    gate_label,
    gate_warning,
    gates,
    held_steps,
    visibility_targets,
)
from shotkit.check.golden import figures
from shotkit.compile.plan import Plan
from shotkit.geometry.rotations import pose_from
from shotkit.geometry.so3 import so3_exp
from shotkit.scene.regions import Region
from shotkit.shotfile.expect import ExpectSpec
from shotkit.sim.motion import motion_summary
from shotkit.trajectory import Trajectory

BOARD = {
    "name": "board",
    "shape": {"kind": "box", "size": [0.6, 0.02, 0.6]},
    "pose": {"position": [0.0, 0.0, 1.0]},
    "anchors": {
        "tl": [-0.2, -0.011, 0.2],
        "tr": [0.2, -0.011, 0.2],
        "br": [0.2, -0.011, -0.2],
        "bl": [-0.2, -0.011, -0.2],
    },
}
PILLAR = {
    "name": "pillar",
    "shape": {"kind": "box", "size": [0.2, 0.2, 2.0]},
    "pose": {"position": [1.5, -1.0, 1.0]},
}


def _shot(moving: bool = False, control: dict[str, Any] | None = None, obstacle: bool = True):
    board = dict(BOARD)
    if moving:
        board["motion"] = {"kind": "line", "direction": [1, 0, 0], "speed": 0.1}
    data: dict[str, Any] = {
        "name": "gates",
        "scene": {"objects": [board, *([PILLAR] if obstacle else [])]},
        "camera": {
            "fov": 60,
            "resolution": [64, 48],
            "position": [0.3, -1.6, 1.2],
            "look_at": [0.0, 0.0, 1.0],
        },
        "timing": {"duration": 0.6, "dt": 0.02, "fps": 10},
        "task": [
            {
                "kind": "points",
                "name": "corners",
                "points": ["board.tl", "board.tr", "board.br", "board.bl"],
                "desired": {"from_camera": {"position": [0.0, -1.2, 1.0], "look_at": [0, 0, 1]}},
            }
        ],
        "control": {"gain": 2.0, **(control or {})},
    }
    if obstacle:
        data["secondary"] = [
            {"kind": "avoid_obstacles", "obstacles": ["pillar"], "safety": 0.15, "weight": 0.1}
        ]
    return load_shot_data(data)


@pytest.fixture(scope="module")
def plan() -> Plan:
    """A cinematic plan with motion limits, a level horizon and a distance band."""
    control = {
        "max_linear_accel": 3.0,
        "max_angular_accel": 180,
        "max_linear_jerk": 20,
        "max_angular_jerk": 1500,
        "horizon": "level",
        "distance_band": 0.1,
    }
    return compile_shot(_shot(control=control))


@pytest.fixture(scope="module")
def traj(plan: Plan) -> Trajectory:
    return simulate(dataclasses.replace(plan, control=compile_shot(_shot()).control))


def _still(traj: Trajectory, roll_deg: np.ndarray | None = None) -> Trajectory:
    """``traj`` with the camera at rest, looking level along +y (rolled by ``roll_deg``)."""
    n = traj.n
    level = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    psi = np.zeros(n) if roll_deg is None else roll_deg
    T = np.array(
        [
            pose_from(
                level @ so3_exp(np.array([0.0, 0.0, math.radians(p)])), np.array([0, -2.0, 1])
            )
            for p in psi
        ]
    )
    return dataclasses.replace(traj, T_wc=T, v=np.zeros((n, 6)), converged=True)


def _summary(traj: Trajectory, **motion: Any) -> dict[str, Any]:
    """A summary of ``traj`` with its motion figures, some of them replaced."""
    mo = motion_summary(traj)
    for key, value in motion.items():
        if key in ("acc_linear", "acc_angular"):
            mo[key] = {"max": value, "p99": value}
        elif key == "chatter":
            mo["chatter"]["per_s"] = value
        elif key == "zigzag":
            mo["zigzag"]["linear"] = value
        elif key == "first_step":
            mo["first_step_speed"]["linear"] = value
    return {"converged": traj.converged, "final_error": 0.0, "motion": mo, "profile": "cinematic"}


def _by_name(checks: list[CheckResult]) -> dict[str, CheckResult]:
    return {c.name: c for c in checks}


def test_a_paper_shot_keeps_the_old_defaults_and_its_golden_figures(
    plan: Plan, traj: Trajectory
) -> None:
    """A paper shot without expect: converged and clearance >= 0; no roll or jerk-after
    figure joins its golden (its goldens were blessed without them)."""
    paper = compile_shot(_shot(control={"profile": "paper"}))
    names = [c.name for c in evaluate(None, paper, traj, _summary(traj))]
    assert names[0] == "converged" and set(names) <= {"converged", "clearance"}
    summary = {"steps": 3, "converged": True, "initial_error": 1, "final_error": 0}
    assert "motion.roll.max" not in figures({**summary, **_summary(traj), "profile": "paper"})
    assert "motion.roll.max" in figures({**summary, **_summary(traj)})


def test_default_gates_come_from_the_resolved_settings(plan: Plan) -> None:
    g = default_gates(plan)
    mo = g.expect.motion
    assert mo is not None
    assert mo.acc_linear == pytest.approx(3.0)
    assert mo.acc_angular == pytest.approx(180.0)
    assert mo.jerk_linear == pytest.approx(20.0)
    assert mo.jerk_angular == pytest.approx(1500.0)
    assert (mo.chatter, mo.zigzag, mo.first_step, mo.jerk_after) == (0.0, 0.0, 0.05, 0.2)
    assert g.expect.horizon is not None and g.expect.horizon.max == 1.0
    assert [v.target.object for v in g.expect.visibility or []] == ["board"]
    assert g.expect.clearance == 0.15  # the obstacle cost's safety
    assert g.expect.converged is True  # the board does not move
    assert g.band == 0.1
    # the cinematic profile's own values; a moving target is not held to converge; no
    # obstacle cost: clearance >= 0; limits turned off: no gate for them
    bare = default_gates(compile_shot(_shot(moving=True, obstacle=False)))
    assert bare.expect.motion is not None
    assert bare.expect.motion.acc_linear == pytest.approx(3.0)
    assert bare.expect.motion.jerk_angular == pytest.approx(1500.0)
    assert bare.expect.horizon is not None and bare.band == 0.1
    assert bare.expect.converged is None and bare.expect.clearance == 0.0
    off = {"max_linear_jerk": None, "max_angular_jerk": None, "horizon": "free"}
    loose = default_gates(compile_shot(_shot(control=off)))
    assert loose.expect.motion is not None and loose.expect.motion.jerk_linear is None
    assert loose.expect.horizon is None
    paper = default_gates(compile_shot(_shot(control={"profile": "paper"})))
    assert paper.expect.converged is True and paper.expect.clearance == 0.0
    assert paper.expect.motion is None and paper.expect.visibility is None


def test_each_motion_gate_passes_and_fails(plan: Plan, traj: Trajectory) -> None:
    still = _still(traj)
    ok = _by_name(evaluate(None, plan, still, _summary(still, acc_linear=2.9, acc_angular=100)))
    for name in (
        "motion.acc_linear",
        "motion.acc_angular",
        "motion.jerk_linear",
        "motion.jerk_angular",
        "motion.chatter",
        "motion.zigzag",
        "motion.first_step",
        "horizon",
        "converged",
    ):
        assert ok[name].passed, ok[name].message
        assert ok[name].loc == ()  # a default: not in the file
    bad = _summary(still, acc_linear=3.2, acc_angular=200, chatter=0.5, zigzag=2, first_step=0.2)
    res = _by_name(evaluate(None, plan, still, bad))
    for name in ("acc_linear", "acc_angular", "chatter", "zigzag", "first_step"):
        assert not res[f"motion.{name}"].passed
    # a camera held at its bound passes (the solver's rows hold to a feasibility
    # tolerance: 180.0000034 deg/s^2 was measured); a hair more than that fails
    at = _by_name(
        evaluate(None, plan, still, _summary(still, acc_linear=3.0 + 3e-6, acc_angular=180.0000034))
    )
    assert at["motion.acc_linear"].passed and at["motion.acc_angular"].passed
    over = _by_name(
        evaluate(None, plan, still, _summary(still, acc_linear=3.00001, acc_angular=180.001))
    )
    assert not over["motion.acc_linear"].passed and not over["motion.acc_angular"].passed
    # the jerk gate reads the per-step jerk after 0.2 s: a jolt at 0.1 s passes, one at
    # 0.4 s fails
    n = traj.n
    for t_jolt, passes in ((0.1, True), (0.4, False)):
        x = np.where(traj.t >= t_jolt, 0.5 * 2.0 * (traj.t - t_jolt) ** 2, 0.0)
        T = still.T_wc.copy()
        T[:, 0, 3] += x
        moved = dataclasses.replace(still, T_wc=T)
        got = _by_name(evaluate(None, plan, moved, _summary(moved)))["motion.jerk_linear"]
        assert got.passed is passes, got.message
        # the sampled parabola's acceleration steps 0 -> 1 -> 2 m/s^2: jerk 1 / dt twice
        assert got.figure == pytest.approx(0.0 if passes else 1.0 / traj.dt, abs=1e-6)
    assert n > 20


def test_horizon_gate_after_the_roll_first_comes_level(plan: Plan, traj: Trajectory) -> None:
    """A start rolled 8 degrees brought level is not a failure; a roll of 3 degrees later
    is; a Dutch target is the reference; a free horizon has no gate."""
    n = traj.n
    back = np.maximum(8.0 - 40.0 * traj.t, 0.0)  # within 1 degree from 0.18 s, level at 0.2
    got = _by_name(evaluate(None, plan, _still(traj, back), _summary(traj)))["horizon"]
    assert got.passed and got.figure == pytest.approx(0.8)
    assert got.worst_time == pytest.approx(0.18)
    later = back + np.where(traj.t > 0.4, 3.0, 0.0)
    got = _by_name(evaluate(None, plan, _still(traj, later), _summary(traj)))["horizon"]
    assert not got.passed and got.figure == pytest.approx(3.0)
    assert got.worst_time is not None and got.worst_time > 0.4
    never = _by_name(evaluate(None, plan, _still(traj, np.full(n, 5.0)), _summary(traj)))
    assert not never["horizon"].passed and "never came within" in never["horizon"].message
    dutch = dataclasses.replace(plan, control=dataclasses.replace(plan.control, horizon=0.2))
    rolled = _still(traj, np.full(n, math.degrees(0.2) + 0.5))
    assert _by_name(evaluate(None, dutch, rolled, _summary(traj)))["horizon"].passed
    free = dataclasses.replace(plan, control=dataclasses.replace(plan.control, horizon=None))
    assert "horizon" not in _by_name(evaluate(None, free, rolled, _summary(traj)))


def test_visibility_clearance_band_and_converged_gates(plan: Plan, traj: Trajectory) -> None:
    still = _still(traj)
    n = traj.n
    # not measured: the visibility gate is left out, not failed
    assert not any(c.name.startswith("visibility") for c in evaluate(None, plan, still, {}))
    assert [r.name for r in visibility_targets(None, plan)] == ["board"]
    vis = np.ones(n)
    vis[n // 2 : n // 2 + n // 10] = 0.5  # 10 % of the steps poorly visible, once in sight
    metrics = {
        "visibility:board": vis,
        "clearance": np.full(n, 0.1),
        "distance_error": np.full(n, 0.05),
    }
    res = _by_name(evaluate(None, plan, dataclasses.replace(still, metrics=metrics), {}))
    assert not res["visibility.board.share_below"].passed
    assert not res["clearance"].passed  # 0.1 < safety 0.15
    assert res["distance_band.distance_error"].passed
    metrics = {
        "visibility:board": np.r_[np.ones(n - 1), 0.9],  # 1 step of n poor: under 5 %
        "clearance": np.full(n, 0.2),
        "guide.distance_error": np.r_[np.zeros(n - 1), -0.12],
    }
    res = _by_name(
        evaluate(None, plan, dataclasses.replace(still, metrics=metrics, converged=False), {})
    )
    assert res["visibility.board.share_below"].passed and res["clearance"].passed
    assert not res["distance_band.guide.distance_error"].passed
    assert not res["converged"].passed
    moving = compile_shot(_shot(moving=True))
    assert "converged" not in _by_name(
        evaluate(None, moving, dataclasses.replace(still, converged=False), {})
    )


def test_the_band_gate_reads_each_source_s_band(plan: Plan, traj: Trajectory) -> None:
    """A one-sided band (``near_only``, the over-the-shoulder floor) allows any distance
    beyond it and fails under it; a named source's own band wins over the control's."""
    from shotkit.tasks.secondary import KeepDistance

    floor = KeepDistance(target="board", distance=2.0, band=0.2, near_only=True, name="other")
    banded = dataclasses.replace(plan, rows=(floor,))
    n = traj.n
    far = dataclasses.replace(_still(traj), metrics={"distance_error": np.full(n, 0.5)})
    res = _by_name(evaluate(None, banded, far, {}))
    assert res["distance_band.distance_error"].passed
    near = dataclasses.replace(_still(traj), metrics={"distance_error": np.full(n, -0.25)})
    got = _by_name(evaluate(None, banded, near, {}))["distance_band.distance_error"]
    assert not got.passed and got.figure == pytest.approx(0.25)
    two = KeepDistance(target="board", distance=2.0, band=0.3, name="subject")
    both = dataclasses.replace(plan, rows=(floor, two))
    m = {"subject.distance_error": np.full(n, -0.25), "other.distance_error": np.full(n, 0.9)}
    res = _by_name(evaluate(None, both, dataclasses.replace(_still(traj), metrics=m), {}))
    assert res["distance_band.subject.distance_error"].passed  # 0.25 <= its 0.3
    assert res["distance_band.other.distance_error"].passed
    # no band anywhere: no gate
    free = dataclasses.replace(plan, control=dataclasses.replace(plan.control, distance_band=None))
    assert not any(c.name.startswith("distance_band") for c in evaluate(None, free, near, {}))


def test_an_expect_key_replaces_the_default_of_its_name(plan: Plan, traj: Trajectory) -> None:
    still = _still(traj)
    exp = ExpectSpec.model_validate(
        {
            "motion": {"acc_linear": 10.0},
            "converged": False,
            "visibility": [{"target": "board", "min": 0.2}],
        }
    )
    spec, default, band = gates(exp, plan)
    assert spec is not None and spec.motion is not None
    assert spec.motion.acc_linear == 10.0 and spec.motion.chatter == 0.0
    assert "motion.acc_linear" not in default and "motion.chatter" in default
    assert "converged" not in default and "visibility.board" not in default and band == 0.1
    res = _by_name(evaluate(exp, plan, still, _summary(still, acc_linear=5.0, chatter=1.0)))
    assert res["motion.acc_linear"].passed and res["motion.acc_linear"].loc == (
        "expect",
        "motion",
        "acc_linear",
    )
    assert not res["motion.chatter"].passed and res["motion.chatter"].loc == ()
    assert not res["converged"].passed  # the file says: must not converge
    assert "visibility.board.share_below" not in res  # the file's entry replaced it
    # distance: replaces the band gate
    with_distance = ExpectSpec.model_validate({"distance": [{"target": "board", "range": [0, 9]}]})
    assert gates(with_distance, plan)[2] is None


def test_a_key_written_null_drops_its_gate(plan: Plan, traj: Trajectory) -> None:
    exp = ExpectSpec.model_validate(
        {"motion": {"first_step": None}, "horizon": None, "visibility": None, "clearance": None}
    )
    spec, default, _ = gates(exp, plan)
    assert spec is not None and spec.motion is not None
    assert spec.motion.first_step is None and spec.motion.chatter == 0.0
    assert spec.horizon is None and spec.visibility is None and spec.clearance is None
    assert not {"horizon", "clearance", "visibility.board", "motion.first_step"} & default


def test_defaults_false_keeps_only_the_file_s_keys(plan: Plan, traj: Trajectory) -> None:
    exp = ExpectSpec.model_validate({"defaults": False, "final_error": 1.0})
    still = _still(traj, np.full(traj.n, 5.0))
    names = [c.name for c in evaluate(exp, plan, still, _summary(still, chatter=3.0))]
    assert names == ["final_error"]
    assert gates(exp, plan)[1] == frozenset()


def test_the_paper_profile_keeps_today_s_defaults(traj: Trajectory) -> None:
    paper = compile_shot(_shot(control={"profile": "paper"}))
    assert paper.profile == "paper"
    still = _still(traj, np.full(traj.n, 5.0))
    names = {c.name for c in evaluate(None, paper, still, _summary(still, chatter=3.0))}
    assert names <= {"converged", "clearance"} and "converged" in names


def test_the_horizon_expect_checks_the_roll_without_the_gates(plan: Plan, traj: Trajectory) -> None:
    exp = ExpectSpec.model_validate({"horizon": {"max": 2.0, "after": 0.3}})
    roll = np.where(traj.t < 0.3, 10.0, 1.5)
    got = _by_name(evaluate(exp, plan, _still(traj, roll), {}))["horizon"]
    assert got.passed and got.figure == pytest.approx(1.5) and got.loc == ("expect", "horizon")
    got = _by_name(evaluate(exp, plan, _still(traj, roll + 1.0), {}))["horizon"]
    assert not got.passed


def test_held_steps_count_the_time_inside() -> None:
    inside = np.array([0, 1, 1, 1, 1, 0, 1, 1, 1, 1, 1], dtype=float)
    held = held_steps(inside, 0.1, 0.2)  # two steps in before, then held
    assert held.tolist() == [False, False, False, True, True, False, False, False, True, True, True]
    assert held_steps(inside, 0.1, 0.0).tolist() == (inside > 0).tolist()


def test_the_hold_expect(plan: Plan, traj: Trajectory) -> None:
    """Still while inside passes; moving 0.05 m/s while held fails, at the held steps
    only; moving before the subject has been inside for 'after' s passes; a task with no
    dead zone is a located failure."""
    n, dt = traj.n, traj.dt
    exp = ExpectSpec.model_validate({"hold": {"task": "corners", "after": 0.1}})
    missing = _by_name(evaluate(exp, plan, _still(traj), {}))
    assert not missing["hold.speed"].passed and "no dead zone" in missing["hold.speed"].message
    assert missing["hold.speed"].loc == ("expect", "hold", "task")
    inside = (traj.t >= 0.3).astype(float)
    still = _still(traj)
    still = dataclasses.replace(still, metrics={"zone_inside:corners": inside})
    res = _by_name(evaluate(exp, plan, still, {}))
    assert res["hold.speed"].passed and res["hold.angular"].passed
    T = still.T_wc.copy()
    T[:, 0, 3] += 0.05 * traj.t  # 0.05 m/s throughout
    res = _by_name(evaluate(exp, plan, dataclasses.replace(still, T_wc=T), {}))
    assert not res["hold.speed"].passed and res["hold.speed"].figure == pytest.approx(0.05)
    assert res["hold.speed"].worst_time is not None and res["hold.speed"].worst_time >= 0.4 - 1e-9
    # moving only until 0.38 s (inside from 0.3 s, held from 0.4 s on): passes
    T = still.T_wc.copy()
    T[:, 0, 3] += 0.05 * np.minimum(traj.t, 0.38)
    res = _by_name(evaluate(exp, plan, dataclasses.replace(still, T_wc=T), {}))
    assert res["hold.speed"].passed, res["hold.speed"].message
    # turning while held: the angular figure (deg/s)
    spin = _still(traj, np.degrees(0.1) * traj.t)  # 0.1 rad/s about the optical axis
    spin = dataclasses.replace(spin, metrics={"zone_inside:corners": inside})
    res = _by_name(evaluate(exp, plan, spin, {}))
    assert not res["hold.angular"].passed
    assert res["hold.angular"].figure == pytest.approx(math.degrees(0.1), rel=1e-6)
    assert n * dt > 0.5


def test_render_s_warning_line_names_each_failed_gate(plan: Plan, traj: Trajectory) -> None:
    still = _still(traj, np.full(traj.n, 3.1))
    line = gate_warning(None, plan, still, _summary(still, acc_linear=4.0, chatter=0.0))
    assert line == "fails gates acc_linear (4 > 3 m/s^2 at 0.02 s), horizon (3.1 > 1 deg at 0 s)"
    # no visibility measured (render --no-frames): not named
    assert "visibility" not in line
    assert gate_warning(None, plan, _still(traj), _summary(_still(traj))) is None
    c = CheckResult("clearance", 0.05, ">= 0.15", False, "", ())
    assert gate_label(c) == "clearance (0.05 < 0.15 m)"
    c = CheckResult("distance.walker", 5.0, "in [2.5, 4]", False, "", ())
    assert gate_label(c) == "distance.walker (5, not in [2.5, 4])"
    assert gate_label(CheckResult("converged", 0.0, "true", False, "", ())) == "converged (no)"


def test_golden_figures_of_a_cinematic_run_gain_jerk_and_roll(traj: Trajectory) -> None:
    base = {"steps": 3, "converged": True, "initial_error": 1.0, "final_error": 0.0}
    cine = figures({**base, **_summary(traj)})
    for key in (
        "motion.jerk_linear.max_after_start",
        "motion.jerk_angular.max_after_start",
        "motion.roll.max",
    ):
        assert key in cine
    paper = figures({**base, **_summary(traj), "profile": "paper"})
    assert "motion.roll.max" not in paper
    old = figures({**base, **{k: v for k, v in _summary(traj).items() if k != "profile"}})
    assert "motion.roll.max" not in old


def test_counted_frames_leave_a_reveal_out() -> None:
    # hidden, then revealed: only the frames from the first in sight count
    f = np.r_[0.0, 0.0, 0.3, 0.7, 0.96, 1.0, 0.5]
    assert counted_frames(f, 0.95).tolist() == [4, 5, 6]
    # getting more hidden first (0.9 -> 0.6), then revealed: the loss counts
    f = np.r_[0.9, 0.8, 0.6, 0.8, 0.97, 1.0]
    assert counted_frames(f, 0.95).tolist() == [0, 1, 4, 5]
    assert counted_frames(np.r_[0.96, 0.5, 0.99], 0.95).tolist() == [0, 1, 2]
    assert counted_frames(np.r_[0.2, 0.94], 0.95) is None


def test_the_visibility_gate_starts_at_the_reveal(plan: Plan, traj: Trajectory) -> None:
    still = _still(traj)
    n = traj.n
    (v,) = default_gates(plan).expect.visibility or []
    assert v.since == "seen"

    def share(vis: np.ndarray) -> CheckResult:
        mt = dataclasses.replace(still, metrics={"visibility:board": vis})
        return _by_name(evaluate(None, plan, mt, {}))["visibility.board.share_below"]

    k = n // 2  # hidden for half the shot, then in sight: a reveal, not a loss
    revealed = np.r_[np.zeros(k), np.linspace(0.0, 1.0, 5), np.ones(n - k - 5)]
    res = share(revealed)
    assert res.passed and res.figure == 0.0
    lost = np.r_[np.full(k, 0.9), np.ones(n - k)]  # 0.9 is not lost, but getting worse is
    lost[: k // 2] = np.linspace(0.9, 0.2, k // 2)
    res = share(lost)
    assert not res.passed and res.figure is not None and res.figure > 0.05
    res = share(np.full(n, 0.94))  # never 0.95 visible: fails, with its best frame
    assert not res.passed and res.figure == pytest.approx(0.94) and "never" in res.message
    # the file's own entry counts every frame unless it says since: seen
    own = ExpectSpec.model_validate({"visibility": [{"target": "board", "share_below": 0.05}]})
    mt = dataclasses.replace(still, metrics={"visibility:board": revealed})
    assert not _by_name(evaluate(own, plan, mt, {}))["visibility.board.share_below"].passed


def _person(name: str, x: float, y: float) -> dict[str, Any]:
    """A person standing at ``(x, y)``: a capsule with head and chest anchors."""
    return {
        "name": name,
        "shape": {"kind": "capsule", "radius": 0.22, "height": 1.75},
        "pose": {"position": [x, y, 0.875]},
        "anchors": {"head": [0, 0, 0.72], "chest": [0, 0, 0.4]},
    }


def _dialogue(subject: str, other: str) -> Plan:
    data: dict[str, Any] = {
        "name": "dialogue",
        "scene": {"objects": [_person("alice", -0.4, 2.0), _person("bob", 0.9, 2.0)]},
        "camera": {
            "fov": 50,
            "resolution": [64, 36],
            "position": [-0.9, -0.5, 1.7],
            "look_at": [0.4, 2.0, 1.5],
        },
        "timing": {"duration": 0.2, "dt": 0.02, "fps": 10},
        "move": {"kind": "external_view", "subject": subject, "other": other, "side": "left"},
    }
    return compile_shot(load_shot_data(data))


def test_the_over_the_shoulder_character_is_not_gated() -> None:
    plan = _dialogue("bob.head", "alice.chest")
    assert plan.profile == "cinematic" and plan.foreground == ("alice",)
    assert {o for t in plan.tasks for o in t.source.objects} == {"alice", "bob"}
    # the task frames bob's head: the gate measures the head's pixel, not his body
    assert [v.name for v in default_gates(plan).expect.visibility or []] == ["bob.head"]
    assert visibility_targets(None, plan) == [Region("bob", "head")]
    # an expect: entry of the foreground's own still holds it
    own = ExpectSpec.model_validate({"visibility": [{"target": "alice", "min": 0.5}]})
    assert [r.name for r in visibility_targets(own, plan)] == ["alice", "bob.head"]


def test_a_file_s_gate_on_the_object_replaces_the_default_on_its_anchor() -> None:
    plan = _dialogue("bob.head", "alice.chest")
    # on the same anchor: replaced; on the whole object: replaced too (it is the file's)
    for target in ("bob.head", "bob"):
        own = ExpectSpec.model_validate({"visibility": [{"target": target, "min": 0.5}]})
        spec, default, _ = gates(own, plan)
        assert [v.name for v in spec.visibility or []] == [target]
        assert not any(d.startswith("visibility") for d in default)
    # a file's gate on another anchor of the same object leaves the default in place
    own = ExpectSpec.model_validate({"visibility": [{"target": "bob.chest", "min": 0.5}]})
    spec, default, _ = gates(own, plan)
    assert [v.name for v in spec.visibility or []] == ["bob.chest", "bob.head"]
    assert "visibility.bob.head" in default


def test_an_anchor_s_gate_reads_its_own_metric_and_names_it(plan: Plan, traj: Trajectory) -> None:
    dialogue = _dialogue("bob.head", "alice.chest")
    n = traj.n
    poor = np.r_[np.ones(n - n // 5), np.zeros(n // 5)]  # the head hidden in 20 % of steps
    mt = dataclasses.replace(
        _still(traj), metrics={"visibility:bob.head": poor, "visibility:bob": np.ones(n)}
    )
    res = _by_name(evaluate(None, dialogue, mt, {}))
    check = res["visibility.bob.head.share_below"]
    assert not check.passed and check.figure == pytest.approx((n // 5) / n)
    assert "visibility.bob.share_below" not in res  # the body is not what the task frames
    line = gate_warning(None, dialogue, mt, {})
    assert line is not None and "visibility.bob.head" in line


def test_a_group_gates_each_member_s_sphere() -> None:
    data: dict[str, Any] = {
        "name": "group",
        "scene": {
            "objects": [
                _person("ann", -0.5, 3.0),
                _person("ben", 0.5, 3.0),
                _person("cal", 0.0, 3.0),
            ]
        },
        "camera": {
            "fov": 50,
            "resolution": [64, 36],
            "position": [0, -2, 1.7],
            "look_at": [0, 3, 1.5],
        },
        "timing": {"duration": 0.2, "dt": 0.02, "fps": 10},
        "task": [
            {
                "kind": "group",
                "name": "three",
                "targets": [
                    {"at": "ann.head", "radius": 0.15},
                    {"at": "ben.head", "radius": 0.2},
                    {"at": "cal"},
                ],
                "desired": {"fraction": [[0.5, 0.45]], "size": 0.5},
            }
        ],
    }
    plan = compile_shot(load_shot_data(data))
    regions = visibility_targets(None, plan)
    assert [(r.name, r.radius) for r in regions[:2]] == [("ann.head", 0.15), ("ben.head", 0.2)]
    assert regions[2].name == "cal" and regions[2].anchor is None  # a whole member: whole


def test_a_radius_needs_an_anchor() -> None:
    with pytest.raises(ValueError, match=r"radius needs an 'object\.anchor' target"):
        ExpectSpec.model_validate({"visibility": [{"target": "bob", "radius": 0.1, "min": 1}]})
    v = ExpectSpec.model_validate(
        {"visibility": [{"target": "bob.head", "radius": 0.1, "min": 1}]}
    ).visibility
    assert v is not None and v[0].name == "bob.head" and v[0].radius == 0.1
