"""Members' line of sight (``constraints.member_sight``): the gap's rate against finite
differences, the rows' rule, and which plans get the rows."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.check.expectations import counted_frames
from shotkit.check.expectations import visibility_targets as gate_targets
from shotkit.constraints.member_sight import REACH, SPEED, MemberSight
from shotkit.geometry import se3
from shotkit.measure import MeasureOptions, measure
from shotkit.tasks.secondary import StepContext
from tests.conftest import capsule_person, group_shot

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_zoo  # noqa: E402
import zoo  # noqa: E402

H = 1e-6


def _group(profile: str | None = None, one_object: bool = False) -> dict[str, Any]:
    """ben walks across in front of ann (seen from the camera at the origin, looking +y)."""
    people = [
        capsule_person("ann", 0.0, 6.0),
        capsule_person("ben", -0.6, 4.0, (1.0, 4.2), until=4.0),
        capsule_person("cal", 1.2, 5.0),
    ]
    one = [{"at": "ann.head", "radius": 0.15}, {"at": "ann", "radius": 0.3}]
    data = group_shot("across", people, targets=one if one_object else None)
    if profile is not None:
        data["control"] = {"profile": profile}
    return data


def _rows(plan: Any) -> list[MemberSight]:
    return [r for r in plan.rows if isinstance(r, MemberSight)]


def _ctx(plan: Any, t: float, T_wc: np.ndarray) -> StepContext:
    return StepContext(
        t=t, T_wc=T_wc, world=plan.world, camera=plan.camera, sensor=None, v_prev=None,
        state=None, brake=None,
    )  # fmt: skip


def test_a_cinematic_group_gets_the_rows_on_every_member() -> None:
    plan = compile_shot(load_shot_data(_group()))
    (rows,) = _rows(plan)
    assert [o for o, _, _ in rows.targets] == ["ann", "ben", "cal"]
    np.testing.assert_array_equal(rows.targets[0][1], [0.0, 0.0, 0.72])
    assert rows.targets[0][2] == 0.15
    # the paper's law has no hard rows; a group on one object has no member to hide it
    assert not _rows(compile_shot(load_shot_data(_group("paper"))))
    assert not _rows(compile_shot(load_shot_data(_group(one_object=True))))


@pytest.mark.parametrize("t", [0.7, 1.6, 2.4])
def test_the_gap_rate_matches_finite_differences(t: float, rng: np.random.Generator) -> None:
    # the camera's part of the gap's rate: the scene held at t, the camera moving
    plan = compile_shot(load_shot_data(_group()))
    (rows,) = _rows(plan)
    T_wc = plan.T_wc0
    near = rows._pairs(_ctx(plan, t, T_wc))
    assert near, "ben's image passes near ann's head"
    for _ in range(4):
        v = rng.normal(size=6) * np.array([0.5, 0.5, 0.5, 0.2, 0.2, 0.2])
        plus = rows._pairs(_ctx(plan, t, T_wc @ se3.exp(v * H)))
        minus = rows._pairs(_ctx(plan, t, T_wc @ se3.exp(-v * H)))
        assert len(plus) == len(minus) == len(near)
        for (J, _), (_, e1), (_, e0) in zip(near, plus, minus, strict=True):
            assert J @ v == pytest.approx((e1 - e0) / (2 * H), abs=1e-6)


def test_a_covered_head_is_never_hidden_more_by_the_camera() -> None:
    plan = compile_shot(load_shot_data(_group()))
    (rows,) = _rows(plan)
    seen_cover = seen_near = False
    for t in np.arange(0.0, 4.0, 0.1):
        ctx = _ctx(plan, float(t), plan.T_wc0)
        pairs = rows._pairs(ctx)
        q = rows.inequalities(ctx)
        assert q.G.shape == (len(pairs), 6)
        # a camera at rest meets every row: they never ask what it cannot do
        assert np.all(q.upper >= 0.0)
        for (J, e), G, up in zip(pairs, q.G, q.upper, strict=True):
            np.testing.assert_array_equal(G, -J)
            assert e < REACH
            if e <= 0.0:  # J v >= 0
                seen_cover = True
                assert up == 0.0
            else:  # closing at most SPEED at REACH, linearly less nearer
                seen_near = True
                assert up == pytest.approx(SPEED * e / REACH, rel=1e-12)
        assert rows.metrics(ctx)["member_sight"] == min((e for _, e in pairs), default=REACH)
    assert seen_cover and seen_near


@pytest.mark.slow
@pytest.mark.render
def test_a_scattering_group_keeps_its_heads_in_sight() -> None:
    """The zoo's group_spread_3 (nobody tuned it), with every cinematic row: no head
    under 0.95 visible on more than 5 % of the counted frames (measured 0). Without
    these rows (the rise over the heads alone) the camera's own moves hide ann more:
    3.6 % (before the rise came in, 6.7 %, the gate failed)."""
    (g,) = [g for g in zoo.generate() if g.name == "group_spread_3"]
    row = bench_zoo.measure_shot(g.name, g.shot, visibility=True)
    assert row["gates_failed"] == [] and row["vis_share_below"] <= 0.05
    loaded = load_shot_data(g.shot, name="group_spread_3.yaml")
    plan = compile_shot(loaded)

    def worst_share(p: Any) -> float:
        got = measure(simulate(p), p, MeasureOptions(visibility=gate_targets(None, p)))
        worst = 0.0
        for f in got.visibility.values():
            f = np.asarray(f)
            keep = counted_frames(f, 0.95)
            worst = max(worst, 1.0 if keep is None else float(np.mean(f[keep] < 0.95)))
        return worst

    bare = dataclasses.replace(
        plan, rows=tuple(r for r in plan.rows if not isinstance(r, MemberSight))
    )
    with_rows, without = worst_share(plan), worst_share(bare)
    assert with_rows <= 0.01
    assert without > with_rows + 0.02
