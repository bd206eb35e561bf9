"""``expect: vantage``: the camera stays near the vantage its ``vantage`` entry asks for."""

from __future__ import annotations

from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, at_most, fmt
from shotkit.compile.plan import Plan
from shotkit.moves.vantage import Vantage
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import VantageExpect
from shotkit.trajectory import Trajectory


def _vantage(plan: Plan, entry: str | None) -> Vantage | str:
    """The plan's vantage cost the check is about, or why there is none to check."""
    found = [w.cost for w in plan.secondary if isinstance(w.cost, Vantage)]
    if entry is not None:
        found = [c for c in found if c.name == entry]
        return found[0] if found else f"vantage: the shot has no vantage entry named {entry}"
    if not found:
        return "vantage: the shot has no vantage entry"
    if len(found) > 1:
        names = ", ".join(c.name for c in found)
        return f"vantage: the shot has several vantage entries ({names}): say which in entry"
    return found[0]


def evaluate(
    spec: VantageExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``vantage``: the largest angle (degrees) at the subject between the camera's
    direction and the vantage's, from ``after`` on, each step's vantage placed by the
    plan's world (the cost's own ``vantage_error_deg``). One result, with the time of
    the worst step (an :class:`~shotkit.check.checks.common.Evaluator`)."""
    cond = f"<= {fmt(spec.within_deg)}"
    cost = _vantage(plan, spec.entry)
    if isinstance(cost, str):
        return [CheckResult("vantage", None, cond, False, cost, loc)]
    steps = np.flatnonzero(traj.t >= spec.after - 1e-9)
    if steps.size == 0:
        return [
            CheckResult("vantage", None, cond, False, "vantage: no step after the settle time", loc)
        ]
    err = np.array(
        [
            cost.measure(traj.T_wc[k, :3, 3], plan.world, float(traj.t[k]))["vantage_error_deg"]
            for k in steps
        ]
    )
    j = int(np.argmax(err))
    return [
        at_most(
            "vantage",
            float(err[j]),
            spec.within_deg,
            loc,
            f"largest angle off the vantage of {cost.name} (deg)",
            worst_time=float(traj.t[steps[j]]),
        )
    ]
