"""``expect: balance``: a two-shot's image weight stays about the frame centre."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, in_bounds, measured_after
from shotkit.compile.plan import Plan
from shotkit.composition import BALANCE_METRIC
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import BalanceExpect
from shotkit.trajectory import Trajectory


def evaluate(
    spec: BalanceExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``balance``: ``|balance:<a>+<b>|`` (frame widths of the image-weighted centre of
    the two subjects from the frame centre) at the steps from ``after`` on, at most
    ``within``: ``balance.<a>+<b>`` with the time of the worst step (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    a, b = (r.object for r in spec.subjects)
    series = measured_after(traj, BALANCE_METRIC.format(a, b), spec.after)
    if series is not None:
        series = (np.abs(series[0]), series[1])
    what = f"|balance| of {a} and {b} (frame widths)"
    (res,) = in_bounds(f"balance.{a}+{b}", series, (None, spec.within), loc, what)
    return [replace(res, name=f"balance.{a}+{b}", loc=(*loc, "within"))]
