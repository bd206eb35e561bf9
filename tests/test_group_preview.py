"""A group that scatters from a huddle stays in frame: the group's preview rows make
room before the members spread, at the cinematic limits (issue 24, the zoo's
``group_spread``). Geometry only: each head's sphere against the frame, every step."""

from __future__ import annotations

import copy
import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.constraints.over_heads import OverHeads
from shotkit.features.group import extents
from shotkit.sim.motion import motion_summary

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))

import zoo

SHOTS = {g.name: g for g in zoo.generate() if g.kind == "group_spread"}


def _run(name: str, preview: float | None, rise: bool = True):
    shot = copy.deepcopy(SHOTS[name].shot)
    if preview is not None:
        shot["task"][0]["preview"] = preview
    plan = compile_shot(load_shot_data(shot, name=f"{name}.yaml"))
    if not rise:
        plan = dataclasses.replace(
            plan, rows=tuple(r for r in plan.rows if not isinstance(r, OverHeads))
        )
    return plan, simulate(plan), [t["at"] for t in shot["task"][0]["targets"]]


def _worst_margins(plan, traj, heads) -> np.ndarray:
    """Per step, the least distance (fractions of the frame) from a head's image (a
    sphere of 0.15 m, as the task frames it) to the frame's edges; < 0: cut or out."""
    cam = plan.camera
    out = np.empty(traj.n)
    for k in range(traj.n):
        T_cw = np.linalg.inv(traj.T_wc[k])
        worst = np.inf
        for ref in heads:
            obj, anchor = ref.split(".")
            P = T_cw[:3, :3] @ plan.world.anchor(obj, anchor, traj.t[k]) + T_cw[:3, 3]
            xl, xh, yl, yh = (float(a[0]) for a in extents(P[None], np.array([0.15])))
            u0, u1 = (cam.fx * xl + cam.cx) / cam.width, (cam.fx * xh + cam.cx) / cam.width
            v0, v1 = (cam.fy * yl + cam.cy) / cam.height, (cam.fy * yh + cam.cy) / cam.height
            worst = min(worst, u0, 1 - u1, v0, 1 - v1)
        out[k] = worst
    return out


@pytest.mark.slow
@pytest.mark.parametrize("name", ["group_spread_0", "group_spread_3"])
def test_a_scattering_group_stays_wholly_in_frame_by_default(name):
    """Measured: least margin 0.230 (_0) and 0.175 (_3) of the frame, the framing tier
    (edges, preview, the members' sight and the rise over their heads) giving way by
    0.049 and 0.053 at most; with neither the preview nor the rise the scatter cuts a
    head out on 129 and 90 steps (least -0.71, -0.50) and the framing rows give way by
    12.7 and 5.1 (with the rise alone the least margins are 0.096 and -0.011). The motion
    stays inside the cinematic limits."""
    plan, traj, heads = _run(name, None)
    assert _worst_margins(plan, traj, heads).min() >= 0.1
    m = motion_summary(traj)
    assert m["acc_linear"]["max"] <= 3.0 + 1e-6 and m["acc_angular"]["max"] <= 180.0 + 1e-6
    assert m["jerk_linear"]["max_after_start"] <= 20.0 + 1e-6
    assert m["jerk_angular"]["max_after_start"] <= 1500.0 + 1e-6
    assert m["chatter"]["per_s"] == 0.0
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0
    # the framing rows (edges, preview, the members' sight) barely give way
    assert np.nanmax(traj.metrics["qp_slack_framing"]) <= 0.2
    # the reactive camera alone (no preview, and no rise over the heads, whose higher
    # view keeps these two scatters in frame on its own) loses them: what the preview is
    # for
    plan0, traj0, _ = _run(name, 0.0, rise=False)
    assert (_worst_margins(plan0, traj0, heads) < 0).sum() > 50
    assert np.nanmax(traj0.metrics["qp_slack_framing"]) > 5.0
