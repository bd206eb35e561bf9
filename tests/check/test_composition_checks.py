"""The composition checks of ``expect:`` (``check/checks/headroom.py`` ... ``balance.py``)
on constructed per-step figures: each passes and fails, names its worst step's time,
skips the steps where its figure does not exist, and fails when nothing was measured."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.check.expectations import evaluate
from shotkit.shotfile.expect import expect_model
from shotkit.trajectory import Trajectory

NAN = np.nan


@pytest.fixture(scope="module")
def run():
    data = {
        "name": "figures",
        "scene": {"objects": [{"name": n, "shape": {"kind": "sphere", "radius": 0.2},
                               "pose": {"position": [x, 0, 1]}} for n, x in (("a", -1), ("b", 1))]},
        "camera": {"position": [0, -4, 1], "look_at": [0, 0, 1]},
        "timing": {"duration": 0.08, "dt": 0.02},  # 5 steps: t = 0 .. 0.08
        "task": [{"kind": "point", "point": "a", "desired": {"normalized": [[0, 0]]}}],
    }  # fmt: skip
    plan = compile_shot(load_shot_data(data))
    return plan, simulate(plan)


def _check(run: Any, metrics: dict[str, list[float]], **expect: Any) -> dict[str, Any]:
    plan, traj = run
    t: Trajectory = replace(traj, metrics={k: np.array(v) for k, v in metrics.items()})
    spec = expect_model().model_validate({"defaults": False, **expect})
    return {r.name: r for r in evaluate(spec, plan, t, {})}


def test_headroom_in_a_range_with_the_worst_step_named(run) -> None:
    hr = {"headroom:a": [0.3, 0.12, 0.15, 0.02, 0.1]}
    out = _check(run, hr, headroom={"subject": "a", "min": 0.05, "max": 0.2})
    lo, hi = out["headroom.a.min"], out["headroom.a.max"]
    assert not lo.passed and lo.figure == 0.02 and lo.worst_time == pytest.approx(0.06)
    assert "at 0.06 s" in lo.message and lo.loc == ("expect", "headroom", "min")
    assert not hi.passed and hi.figure == 0.3 and hi.worst_time == 0.0
    out = _check(run, hr, headroom={"subject": "a", "min": 0.05, "max": 0.2, "after": 0.07})
    assert out["headroom.a.min"].passed and out["headroom.a.max"].passed  # the last step only


def test_lead_room_skips_the_steps_along_the_line_of_sight(run) -> None:
    lead = {"lead_room:a": [0.7, NAN, 0.45, NAN, 0.66]}
    res = _check(run, lead, lead_room={"subject": "a", "min": 0.5})["lead_room.a.min"]
    assert not res.passed and res.figure == 0.45 and res.worst_time == pytest.approx(0.04)
    res = _check(run, {"lead_room:a": [NAN] * 5}, lead_room={"subject": "a", "min": 0.5})
    assert not res["lead_room.a.min"].passed and res["lead_room.a.min"].figure is None


def test_thirds_to_the_line_or_the_point(run) -> None:
    m = {"thirds:a": [0.01, 0.02, 0.0, 0.03, 0.01], "thirds_point:a": [0.2, 0.1, 0.1, 0.1, 0.1]}
    line = _check(run, m, thirds={"subject": "a", "within": 0.05})["thirds.a"]
    assert line.passed and line.figure == 0.03 and line.loc == ("expect", "thirds", "within")
    point = _check(run, m, thirds={"subject": "a", "within": 0.15, "to": "point"})["thirds.a"]
    assert not point.passed and point.figure == 0.2 and point.worst_time == 0.0


def test_shot_size_one_size_or_a_range(run) -> None:
    r = {"screen_height:a": [0.5, 0.8, 1.19, 1.3, NAN]}  # long, long, long, medium long
    out = _check(run, r, shot_size={"subject": "a", "is": "long"})["shot_size.a"]
    assert not out.passed and out.figure == 1.3 and out.worst_time == pytest.approx(0.06)
    assert "medium_long not long" in out.message and out.loc == ("expect", "shot_size", "is")
    ok = _check(run, r, shot_size={"subject": "a", "range": ["long", "medium_long"]})
    assert ok["shot_size.a"].passed
    late = _check(run, r, shot_size={"subject": "a", "is": "medium_long", "after": 0.05})
    assert late["shot_size.a"].passed  # the NaN step is not counted


def test_balance_within_either_side(run) -> None:
    m = {"balance:a+b": [0.0, -0.12, 0.05, 0.08, 0.0]}
    res = _check(run, m, balance={"subjects": ["a", "b"], "within": 0.1})["balance.a+b"]
    assert not res.passed and res.figure == pytest.approx(0.12)
    assert res.worst_time == pytest.approx(0.02)
    assert _check(run, m, balance={"subjects": ["a", "b"], "within": 0.15})["balance.a+b"].passed


def test_a_figure_not_measured_fails(run) -> None:
    out = _check(
        run, {}, headroom={"subject": "b", "max": 0.3}, shot_size={"subject": "b", "is": "long"}
    )
    assert not out["headroom.b.max"].passed and "not measured" in out["headroom.b.max"].message
    assert not out["shot_size.b"].passed and out["shot_size.b"].figure is None


@pytest.mark.parametrize(
    ("entry", "why"),
    [
        ({"headroom": {"subject": "a"}}, "give min, max or both"),
        ({"headroom": {"subject": "a", "min": 0.3, "max": 0.1}}, "max is below min"),
        ({"shot_size": {"subject": "a"}}, "give is or range"),
        ({"shot_size": {"subject": "a", "range": ["close_up", "long"]}}, "wider one"),
        ({"shot_size": {"subject": "a", "is": "wide"}}, "extreme_long"),
        ({"balance": {"subjects": ["a", "a"], "within": 0.1}}, "two different"),
        ({"thirds": {"subject": "a"}}, "within"),
    ],
)
def test_bad_entries_are_refused(entry: dict[str, Any], why: str) -> None:
    with pytest.raises(ValueError, match=why):
        expect_model().model_validate(entry)
