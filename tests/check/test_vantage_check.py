"""``expect: vantage``: the largest angle off the vantage, on hand-placed cameras."""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data
from shotkit.check.checks.vantage import evaluate
from shotkit.compile.plan import Plan
from shotkit.shotfile.expect import VantageExpect

HEAD = np.array([0.0, 0.0, 1.45])


def _plan(secondary: list[dict[str, Any]]) -> Plan:
    data = {
        "name": "v",
        "scene": {
            "objects": [
                {"name": "fig", "shape": {"kind": "capsule", "radius": 0.25, "height": 1.7},
                 "pose": {"position": [0.0, 0.0, 0.85]}, "anchors": {"head": [0.0, 0.0, 0.6]}},
            ]
        },
        "camera": {"fov": 50, "position": [3.0, 0.0, 1.45], "look_at": [0.0, 0.0, 1.45]},
        "timing": {"duration": 1.0, "dt": 0.05},
        "task": [{"kind": "point", "point": "fig.head", "desired": {"fraction": [[0.5, 0.5]]}}],
        "secondary": secondary,
    }  # fmt: skip
    return compile_shot(load_shot_data(data))


def _run(azimuths_deg: list[float]) -> Any:
    """Cameras 3 m from the head, level, at these azimuths (the figure faces +x), one
    per 0.5 s."""
    T = np.tile(np.eye(4), (len(azimuths_deg), 1, 1))
    for k, a in enumerate(azimuths_deg):
        r = math.radians(a)
        T[k, :3, 3] = HEAD + 3.0 * np.array([math.cos(r), math.sin(r), 0.0])
    return SimpleNamespace(t=0.5 * np.arange(len(azimuths_deg)), T_wc=T, n=len(azimuths_deg))


VANTAGE = {"kind": "vantage", "subject": "fig.head", "vantage": "profile_left"}


def test_the_largest_angle_off_the_vantage_and_its_time():
    plan = _plan([VANTAGE])
    traj = _run([90.0, 70.0, 95.0])  # 20 deg off at t = 0.5 s
    (res,) = evaluate(VantageExpect(within_deg=25.0), plan, traj, {}, ("expect", "vantage"))
    assert res.passed and res.figure == pytest.approx(20.0)
    assert res.worst_time == 0.5 and res.loc == ("expect", "vantage")
    (res,) = evaluate(VantageExpect(within_deg=10.0), plan, traj, {}, ())
    assert not res.passed and "20 > 10" in res.message
    (res,) = evaluate(VantageExpect(within_deg=10.0, after=0.6), plan, traj, {}, ())
    assert res.passed and res.figure == pytest.approx(5.0)


def test_no_vantage_to_check_is_a_failure_that_says_so():
    plan = _plan([])
    (res,) = evaluate(VantageExpect(), plan, _run([0.0]), {}, ())
    assert not res.passed and res.figure is None and "no vantage entry" in res.message
    two = _plan([VANTAGE, {**VANTAGE, "name": "other"}])
    (res,) = evaluate(VantageExpect(), two, _run([90.0]), {}, ())
    assert not res.passed and "several" in res.message
    (res,) = evaluate(VantageExpect(entry="other"), two, _run([90.0]), {}, ())
    assert res.passed
    (res,) = evaluate(VantageExpect(entry="nope"), two, _run([90.0]), {}, ())
    assert not res.passed and "named nope" in res.message
