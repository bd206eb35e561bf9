"""``expect: horizon``: the camera's roll about its optical axis stays near its target."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, at_most, fmt, when
from shotkit.compile.plan import Plan
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import HorizonExpect
from shotkit.sim.motion import roll_error, roll_metrics
from shotkit.trajectory import Trajectory


def horizon_check(h: HorizonExpect, plan: Plan, traj: Trajectory, loc: Loc) -> CheckResult:
    """``|wrap(roll - target)| <= max`` (deg) from ``after`` on, once the roll first came
    within ``max`` (the target: ``control.horizon``, 0 when free)."""
    target = 0.0 if plan.control.horizon is None else math.degrees(plan.control.horizon)
    err = roll_error(roll_metrics(traj), target)
    cond = f"<= {fmt(h.max)}"
    after = np.flatnonzero(traj.t >= h.after - 1e-9)
    if after.size == 0:
        return CheckResult(
            "horizon", None, cond, False, "horizon: no step after the settle time", loc
        )
    inside = after[err[after] <= h.max]
    if inside.size == 0:
        k = int(after[np.argmin(err[after])])
        return CheckResult(
            "horizon",
            float(err[k]),
            cond,
            False,
            f"the roll never came within {fmt(h.max)} deg of {fmt(target)} deg"
            f" (closest {fmt(float(err[k]))} deg{when(float(traj.t[k]))})",
            loc,
            float(traj.t[k]),
        )
    steps = np.arange(int(inside[0]), traj.n)
    k = int(steps[np.argmax(err[steps])])
    return at_most(
        "horizon",
        float(err[k]),
        h.max,
        loc,
        f"largest roll off {fmt(target)} deg once level (deg)",
        worst_time=float(traj.t[k]),
    )


def evaluate(
    spec: HorizonExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``horizon``: the largest roll off the horizon target (deg; the plan's
    ``control.horizon``, None: 0) once level (:func:`horizon_check`). One result (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    return [horizon_check(spec, plan, traj, loc)]
