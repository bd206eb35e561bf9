"""``expect: lead_room``: the room ahead of a subject in the direction it moves or faces."""

from __future__ import annotations

from typing import Any

from shotkit.check.checks.common import CheckResult, in_bounds, measured_after
from shotkit.compile.plan import Plan
from shotkit.composition import LEAD_ROOM_METRIC
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import LeadRoomExpect
from shotkit.trajectory import Trajectory


def evaluate(
    spec: LeadRoomExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``lead_room``: the ``lead_room:<subject>`` metric (the share of the free frame
    width ahead of the subject) at the steps from ``after`` on where it is defined (not
    facing along the line of sight), at least ``min`` and at most ``max``:
    ``lead_room.<subject>.min`` / ``.max`` (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    name = spec.subject.object
    series = measured_after(traj, LEAD_ROOM_METRIC.format(name), spec.after)
    return in_bounds(
        f"lead_room.{name}", series, (spec.min, spec.max), loc, f"lead room of {name} (share ahead)"
    )
