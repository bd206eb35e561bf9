"""``expect: thirds``: a subject's eyes near a third line (or intersection)."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from shotkit.check.checks.common import CheckResult, in_bounds, measured_after
from shotkit.compile.plan import Plan
from shotkit.composition import THIRDS_METRIC, THIRDS_POINT_METRIC
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import ThirdsExpect
from shotkit.trajectory import Trajectory


def evaluate(
    spec: ThirdsExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``thirds``: the distance (frame fractions) of the subject's eyes to the nearest
    third line (``to: line``, ``thirds:<subject>``) or intersection (``to: point``,
    ``thirds_point:<subject>``) at the steps from ``after`` on, at most ``within``:
    ``thirds.<subject>`` with the time of the farthest step (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    name = spec.subject.object
    key = THIRDS_METRIC if spec.to == "line" else THIRDS_POINT_METRIC
    series = measured_after(traj, key.format(name), spec.after)
    what = f"distance of {name}'s eyes to the nearest third {spec.to} (frame fractions)"
    (res,) = in_bounds(f"thirds.{name}", series, (None, spec.within), loc, what)
    return [replace(res, name=f"thirds.{name}", loc=(*loc, "within"))]
