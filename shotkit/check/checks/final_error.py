"""``expect: final_error``: the largest final error norm."""

from __future__ import annotations

import math
from typing import Any

from shotkit.check.checks.common import CheckResult, at_most
from shotkit.compile.plan import Plan
from shotkit.shotfile.common import Loc
from shotkit.trajectory import Trajectory


def evaluate(
    spec: float, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """The summary's ``final_error`` (the norm of the task error at the last step, in the
    task's units) at most ``spec``.

    Parameters
    ----------
    spec : float
        The largest final error norm.
    plan : Plan
    traj : Trajectory
    summary : dict
        The run's ``summary.json`` (its ``final_error``; absent: not measured).
    loc : tuple
        The key's location, ``("expect", "final_error")``.

    Returns
    -------
    list of CheckResult
        One: ``final_error``.
    """
    return [
        at_most(
            "final_error",
            float(summary.get("final_error", math.nan)),
            spec,
            loc,
            "final error",
        )
    ]
