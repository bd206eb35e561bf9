"""``expect: headroom``: the space above a subject's image stays in a range."""

from __future__ import annotations

from typing import Any

from shotkit.check.checks.common import CheckResult, in_bounds, measured_after
from shotkit.compile.plan import Plan
from shotkit.composition import HEADROOM_METRIC
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import HeadroomExpect
from shotkit.trajectory import Trajectory


def evaluate(
    spec: HeadroomExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``headroom``: the ``headroom:<subject>`` metric (frame heights between the top of
    the subject's image and the frame top) at the steps from ``after`` on, at least
    ``min`` and at most ``max``: ``headroom.<subject>.min`` / ``.max``, each with the
    time of its worst step (an :class:`~shotkit.check.checks.common.Evaluator`)."""
    name = spec.subject.object
    series = measured_after(traj, HEADROOM_METRIC.format(name), spec.after)
    return in_bounds(
        f"headroom.{name}", series, (spec.min, spec.max), loc, f"headroom of {name} (frame heights)"
    )
