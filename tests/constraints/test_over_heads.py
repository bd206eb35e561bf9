"""Over the heads (``constraints.over_heads``): the height that clears a body against the
capsules' own geometry, a need continuous in time, the rows' bounds, which plans get
them, and a scattering group nobody tuned kept in sight."""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.check.expectations import counted_frames
from shotkit.check.expectations import visibility_targets as gate_targets
from shotkit.constraints import over_heads as oh
from shotkit.constraints.over_heads import OverHeads
from shotkit.measure import MeasureOptions, measure
from shotkit.tasks.braking import Braking
from shotkit.tasks.secondary import StepContext
from tests.conftest import capsule_person, group_shot

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_zoo  # noqa: E402
import zoo  # noqa: E402

RADIUS, HEIGHT, HEAD = 0.22, 1.75, 0.72  # capsule_person's body and head anchor (m)


def _group(
    people: list[dict[str, Any]], control: dict[str, Any] | None = None, **extra: Any
) -> dict[str, Any]:
    """A group of ``people`` framed by their heads, the camera at the origin looking +y."""
    data = {**group_shot("over", people, size=0.4), **extra}
    if control is not None:
        data["control"] = control
    return data


def _rows(plan: Any) -> list[OverHeads]:
    return [r for r in plan.rows if isinstance(r, OverHeads)]


def _ctx(plan: Any, t: float, z: float, v_prev: np.ndarray | None = None) -> StepContext:
    T_wc = plan.T_wc0.copy()
    T_wc[2, 3] = z
    brake = None if v_prev is None else Braking(accel=3.0, jerk=20.0, dt=plan.dt)
    return StepContext(
        t=t, T_wc=T_wc, world=plan.world, camera=plan.camera, sensor=None, v_prev=v_prev,
        state=None, brake=brake,
    )  # fmt: skip


def _segment_capsule_gap(a: np.ndarray, b: np.ndarray, p: np.ndarray, q: np.ndarray) -> float:
    """Least distance (m) between segment ``a``-``b`` and the capsule axis ``p``-``q``,
    sampled densely along the sight line (the capsule is hit when under its radius)."""
    s = np.linspace(0.0, 1.0, 20001)[:, None]
    pts = a + s * (b - a)
    axis = q - p
    u = np.clip(((pts - p) @ axis) / (axis @ axis), 0.0, 1.0)[:, None]
    return float(np.linalg.norm(pts - (p + u * axis), axis=1).min())


@pytest.mark.parametrize(("front", "behind"), [(4.0, 6.0), (3.0, 6.5), (5.0, 6.0)])
def test_the_needed_height_clears_the_capsule_in_front(front: float, behind: float) -> None:
    # ben stands in front of ann on the camera's line: the height the rows ask for lets
    # the sight line to the bottom of ann's head sphere pass over ben's capsule (its real
    # rounded top, found by bisection, not the formula's box), and by no more than the
    # margin: MARGIN at the body is MARGIN * d_i / (d_i - d_j) at the camera
    people = [capsule_person("ann", 0.0, behind), capsule_person("ben", 0.0, front)]
    plan = compile_shot(load_shot_data(_group(people)))
    (rows,) = _rows(plan)
    _, H, W, _ = rows._needed(_ctx(plan, 0.0, 1.8))
    # ann's head behind ben's body is the one pair in front (ben's head is nearer)
    np.testing.assert_array_equal(W[:, 0], [1.0, 0.0])
    h = float(H[0, 0])
    bottom = np.array([0.0, behind, 0.875 + HEAD - 0.15])
    p, q = np.array([0.0, front, RADIUS]), np.array([0.0, front, HEIGHT - RADIUS])

    def clear(z: float) -> bool:
        return _segment_capsule_gap(np.array([0.0, 0.0, z]), bottom, p, q) > RADIUS

    lo, hi = 1.8, 20.0
    assert not clear(lo) and clear(hi)
    for _ in range(40):  # the lowest camera that sees the sphere's bottom: hi
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if clear(mid) else (mid, hi)
    assert clear(h)
    assert h - hi <= oh.MARGIN * behind / (behind - front) + 1e-6


def test_no_body_beside_the_line_needs_a_rise() -> None:
    people = [capsule_person("ann", 0.0, 6.0), capsule_person("ben", 1.5, 4.0)]
    plan = compile_shot(load_shot_data(_group(people)))
    (rows,) = _rows(plan)
    _, _, W, _ = rows._needed(_ctx(plan, 0.0, 1.8))
    assert np.all(W == 0.0)
    low, high, missing = rows._row(_ctx(plan, 0.0, 1.8))
    assert missing == 0.0
    # only the band about the start: a camera in it may stay where it is
    assert low is not None and high is not None and low <= 0.0 <= high


def test_the_need_is_continuous_in_time(monkeypatch: pytest.MonkeyPatch) -> None:
    # ben walks across in front of ann: the height asked for changes by centimetres a
    # step, not by the metres of a pair that enters the line at once (no fade)
    people = [capsule_person("ann", 0.0, 6.0), capsule_person("ben", -2.0, 4.0, (2.0, 4.0))]
    plan = compile_shot(load_shot_data(_group(people)))
    (rows,) = _rows(plan)

    def worst_jump() -> float:
        low = [rows._row(_ctx(plan, float(t), 1.8))[0] for t in np.arange(0.0, 3.0, 0.02)]
        return float(np.max(np.abs(np.diff(np.asarray(low, dtype=float)))))

    smooth = worst_jump()
    assert smooth < 0.2  # m/s a step
    monkeypatch.setattr(oh, "FADE", 1.0 + 1e-9)
    assert worst_jump() > 3.0 * smooth  # the test can fail: without the fade it jumps


def test_the_rows_bound_the_height_rate() -> None:
    people = [capsule_person("ann", 0.0, 6.0), capsule_person("ben", 0.0, 4.0)]
    plan = compile_shot(load_shot_data(_group(people)))
    (rows,) = _rows(plan)
    assert rows.start == pytest.approx(1.8)
    up = plan.T_wc0[2, :3]
    # below the need: a rise, slowing as it nears the ceiling the need sets; the camera
    # at rest breaks the row
    _, H, _, _ = rows._needed(_ctx(plan, 0.0, 1.8))
    h = float(H[0, 0])
    q = rows.inequalities(_ctx(plan, 0.0, 1.8))
    low, high, missing = rows._row(_ctx(plan, 0.0, 1.8))
    assert missing == pytest.approx(h - 1.8) and missing > 0.5
    assert high == pytest.approx((h + oh.MARGIN - 1.8) / oh.HOLD_TIME)
    assert low == pytest.approx(min(high, oh.RISE_SPEED, (h - 1.8) / oh.LEAD))
    np.testing.assert_allclose(q.G, [[*-up, 0, 0, 0], [*up, 0, 0, 0]])
    np.testing.assert_allclose(q.upper, [-low, high])
    assert not np.all(q.upper >= 0.0)
    # far above the need and the band: down, at most CRANE_SPEED, never up
    low, high, _ = rows._row(_ctx(plan, 0.0, 12.0))
    assert high == -oh.CRANE_SPEED and low is not None and low <= high
    # a descent asks no more change of the rate than half the acceleration bound
    rising = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    rising[:3] = plan.T_wc0[:3, :3].T @ np.array([0.0, 0.0, 0.5])  # 0.5 m/s up
    _, high, _ = rows._row(_ctx(plan, 0.0, 12.0, rising))
    assert high == pytest.approx(0.5 - oh.DESCENT_SHARE * 3.0 * plan.dt)


def test_which_plans_get_the_rows() -> None:
    people = [capsule_person("ann", 0.0, 6.0), capsule_person("ben", 0.0, 4.0)]
    (rows,) = _rows(compile_shot(load_shot_data(_group(people))))
    assert [o for o, _, _ in rows.targets] == ["ann", "ben"] and rows.start is not None
    # the paper's law has none; a tripod cannot rise
    assert not _rows(compile_shot(load_shot_data(_group(people, {"profile": "paper"}))))
    assert not _rows(compile_shot(load_shot_data(_group(people, {"rig": "tripod"}))))
    # a secondary that drives the position keeps it: only the rise, no band
    dolly = [{"kind": "dolly", "rail": [[-1.0, 0.0, 1.8], [1.0, 0.0, 1.8]], "auto": "ann"}]
    plan = compile_shot(load_shot_data(_group(people, secondary=dolly)))
    (rows,) = _rows(plan)
    assert rows.start is None
    low, high, _ = rows._row(_ctx(plan, 0.0, 12.0))
    assert high is None and low is not None


@pytest.mark.slow
@pytest.mark.render
def test_a_group_scattering_towards_the_camera_stays_in_sight() -> None:
    """The zoo's group_spread_4 (nobody tuned it): cal walks towards the camera across
    ben and ann. With the rows the camera cranes up from 1.9 to 4.3 m (35 deg down on
    the group's centre at 2.2 s) and comes back down to 2.7 m; no head is under 0.95
    visible on more than 5 % of the counted frames (measured 0). Without them (the
    members' sight rows alone) the camera closes in at eye level and cal hides both
    others: 11.3 %."""
    (g,) = [g for g in zoo.generate() if g.name == "group_spread_4"]
    loaded = load_shot_data(g.shot, name="group_spread_4.yaml")
    plan = compile_shot(loaded)

    def worst_share(p: Any) -> tuple[float, np.ndarray]:
        traj = simulate(p)
        got = measure(traj, p, MeasureOptions(visibility=gate_targets(None, p)))
        worst = 0.0
        for f in got.visibility.values():
            f = np.asarray(f)
            keep = counted_frames(f, 0.95)
            worst = max(worst, 1.0 if keep is None else float(np.mean(f[keep] < 0.95)))
        return worst, traj.positions[:, 2]

    share, z = worst_share(plan)
    assert share <= 0.05
    z0 = float(plan.T_wc0[2, 3])
    assert z.max() - z0 < 3.0  # a crane, not a bird's eye view
    assert abs(float(z[-1]) - z0) < 1.5  # and back near its height
    bare = dataclasses.replace(
        plan, rows=tuple(r for r in plan.rows if not isinstance(r, OverHeads))
    )
    assert worst_share(bare)[0] > 0.05
    row = bench_zoo.measure_shot(g.name, g.shot, visibility=True)
    assert row["gates_failed"] == []
    assert math.isfinite(row["jerk_linear"]) and row["jerk_linear"] <= 20.0


def test_a_target_on_a_turning_body_is_carried_round_with_it() -> None:
    # ann's head sphere 0.6 m out on her +y (away from the camera), ann turning half
    # round by t = 1 s: from then on the rows see it where a still ann with the head at
    # -0.6 m (nearer the camera, a different height over ben) has it
    def ann(head_y: float, turn: bool) -> dict[str, Any]:
        person = capsule_person("ann", 0.0, 6.0)
        person["anchors"] = {"head": [0.0, head_y, 0.72]}
        if turn:
            person["turn"] = {"kind": "keys", "keys": [{"t": 0, "yaw": 0}, {"t": 1, "yaw": 180}]}
        return person

    def needed(head_x: float, turn: bool, t: float) -> tuple[np.ndarray, np.ndarray]:
        plan = compile_shot(
            load_shot_data(_group([ann(head_x, turn), capsule_person("ben", 0.0, 4.0)]))
        )
        (rows,) = _rows(plan)
        _, H, W, _ = rows._needed(_ctx(plan, t, 1.8))
        return H, W

    turned_H, turned_W = needed(0.6, True, 1.0)
    still_H, still_W = needed(-0.6, False, 1.0)
    np.testing.assert_allclose(turned_H, still_H, atol=1e-9)
    np.testing.assert_allclose(turned_W, still_W, atol=1e-12)
    assert turned_W[0].max() == 1.0  # ann's head behind ben: the pair that needs a rise
    before_H, _ = needed(0.6, True, 0.0)
    assert abs(before_H[0, 0] - turned_H[0, 0]) > 0.05
