"""The rows a cinematic plan implies for a group: its members are obstacles to the camera
(``compile.compiler.SUBJECT_CLEARANCE``), and row sources see the braking curve even when
the shot has no secondary cost."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.errors import SolveError
from shotkit.sim.motion import motion_metrics
from shotkit.trajectory import Trajectory
from tests.conftest import capsule_person, group_shot


def _walked_into(profile: str | None = None) -> dict[str, Any]:
    """Three people framed as a group; cal walks straight at the camera (1.2 m/s)."""
    people = [
        capsule_person("ann", -0.7, 3.0),
        capsule_person("ben", 0.7, 3.0),
        capsule_person("cal", 0.0, 2.4, (0.0, -1.2)),
    ]
    data = group_shot(
        "walked_into", people, eye=(1.7, 3.0), duration=3.0, radius=0.12, name="three",
        margin=0.02,
    )  # fmt: skip
    if profile is not None:
        data["control"] = {"profile": profile}
    return data


def test_a_cinematic_group_keeps_the_camera_off_its_members() -> None:
    from shotkit.compile.compiler import SUBJECT_CLEARANCE
    from shotkit.constraints.member_sight import MemberSight
    from shotkit.constraints.obstacles import ObstacleAvoidance
    from shotkit.constraints.over_heads import OverHeads

    plan = compile_shot(load_shot_data(_walked_into()))
    (rows,) = [r for r in plan.rows if getattr(r, "name", "") == "subjects"]
    assert isinstance(rows, ObstacleAvoidance) and rows.obstacles == ("ann", "ben", "cal")
    assert rows.safety == SUBJECT_CLEARANCE
    paper = compile_shot(load_shot_data(_walked_into("paper")))
    assert not any(getattr(r, "name", "") == "subjects" for r in paper.rows)

    # cal walks into the camera: it backs away and keeps her at arm's length
    def least_gap(traj: Trajectory) -> float:
        """The least distance (m) of the camera centre to cal's surface (her capsule:
        the segment 0.655 m either side of its centre, radius 0.22)."""
        out = np.inf
        for k, t in enumerate(traj.t):
            p = plan.world.pose("cal", t)[:3, 3]
            c = traj.T_wc[k, :3, 3]
            z = np.clip(c[2], p[2] - 0.655, p[2] + 0.655)
            out = min(out, float(np.linalg.norm(c - np.array([p[0], p[1], z]))) - 0.22)
        return out

    traj = simulate(plan)
    assert least_gap(traj) >= SUBJECT_CLEARANCE - 1e-3
    assert np.nanmax(motion_metrics(traj)["acc_linear"]) <= 3.0 + 1e-6
    # without the rows nothing keeps her off: the framing holds the camera where she
    # walks at it (0.10 m off her), or she walks past it and the group ends behind the
    # camera (which of the two is a matter of the last digits: under the floors the first,
    # under the newest dependencies the second). The members' line-of-sight rows go too:
    # as she nears, her body would cover the others' heads, and they back the camera off
    # as well (0.22 m off her with them alone), and so does the rise over the heads
    bare = dataclasses.replace(
        plan,
        rows=tuple(
            r for r in plan.rows if r is not rows and not isinstance(r, (MemberSight, OverHeads))
        ),
    )
    try:
        assert least_gap(simulate(bare)) < SUBJECT_CLEARANCE - 0.3
    except SolveError as exc:
        assert "the group is behind the camera" in str(exc)
    # without the feed-forward and the group's preview as well, the run dies so in any
    # case
    lazy = dataclasses.replace(bare, control=dataclasses.replace(bare.control, feedforward=0.0))
    (task,) = lazy.tasks
    blind = dataclasses.replace(
        lazy,
        tasks=(dataclasses.replace(task, limits=dataclasses.replace(task.limits, preview=0.0)),),
    )
    with pytest.raises(SolveError, match="the group is behind the camera"):
        simulate(blind)


def test_row_sources_see_the_braking_curve_without_a_secondary_cost() -> None:
    # the horizon, ground and subject rows are row sources; a shot with no secondary
    # cost gave them a step context without the braking curve, so their dampers
    # braked at the static 1 m reach (the subject rows forced 24 m/s^2 here)
    from shotkit.tasks.qp import NO_ROWS

    seen: list[object] = []

    class Recorder:
        name = "recorder"

        def inequalities(self, ctx: Any) -> Any:
            seen.append(ctx.brake)
            return NO_ROWS

    data = _walked_into()
    data["timing"] = {"duration": 0.1, "dt": 0.02}
    plan = compile_shot(load_shot_data(data))
    assert not plan.secondary
    simulate(dataclasses.replace(plan, rows=(*plan.rows, Recorder())))
    assert seen and all(b is not None for b in seen)
