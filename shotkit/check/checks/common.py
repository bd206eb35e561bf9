"""What every check returns (:class:`CheckResult`) and the helpers that make one."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol

from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array
from shotkit.shotfile.common import Loc
from shotkit.trajectory import Trajectory

__all__ = ["CheckResult", "Evaluator", "at_least", "at_most", "fmt", "scene_point", "when"]


@dataclass(frozen=True)
class CheckResult:
    """One check of one shot.

    Attributes
    ----------
    name : str
        What is checked, e.g. ``visibility.visitor.min``.
    figure : float or None
        What was measured (None when it could not be).
    threshold : str
        The condition, e.g. ``>= 0.95``.
    passed : bool
    message : str
        One line: the figure against the threshold, or why it could not be measured.
    loc : tuple
        Where the condition is written in the shot file (``()``: a default).
    worst_time : float or None
        Time (s) of the worst step of a per-step check (for the worst frame).
    """

    name: str
    figure: float | None
    threshold: str
    passed: bool
    message: str
    loc: Loc = ()
    worst_time: float | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "figure": self.figure,
            "threshold": self.threshold,
            "passed": self.passed,
            "message": self.message,
            "worst_time": self.worst_time,
        }


class Evaluator(Protocol):
    """What a check's ``evaluate`` is: ``evaluate(spec, plan, traj, summary, loc)``, the
    function a :class:`~shotkit.shotfile.registry.Check` names (every module of
    ``check/checks/`` has one; a plug-in check's evaluator is one too).

    Parameters
    ----------
    spec : object
        The key's value in ``expect:``: its :class:`~shotkit.shotfile.registry.CheckEntry`
        model, a list of them (a key with ``many``), or the scalar of a scalar key.
    plan : Plan
        The compiled shot: its world places scene points at any time, its camera gives
        the frame size, its control settings the targets of some checks.
    traj : Trajectory
        The measured run: the simulation's columns and the measure phase's metrics
        (``clearance``, ``visibility:<target>``: NaN between output frames).
    summary : dict
        The run's ``summary.json`` (``final_error``, ``motion``...).
    loc : tuple
        The key's location in the shot file, ``("expect", key)``; a result's own
        location may go deeper (``(*loc, i, "min")``).

    Returns
    -------
    list of CheckResult
        The key's results, in the order they are listed; a figure that could not be
        measured is None (a failed result saying why), never NaN.
    """

    def __call__(
        self, spec: Any, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
    ) -> list[CheckResult]: ...


def fmt(x: float) -> str:
    """``x`` in a check's message and threshold (6 significant digits)."""
    return f"{x:.6g}"


def when(worst_time: float | None) -> str:
    """`` at 1.24 s``: when a failed per-step check is at its worst (empty: no time)."""
    return "" if worst_time is None else f" at {fmt(worst_time)} s"


def at_most(
    name: str,
    figure: float | None,
    limit: float,
    loc: Loc,
    what: str,
    rtol: float = 0.0,
    **kw: Any,
) -> CheckResult:
    """``figure <= limit`` (with the relative slack ``rtol``), as a located result.

    Parameters
    ----------
    name : str
        The check's name (``motion.speed``).
    figure : float or None
        What was measured, in the units of ``limit`` (None or not finite: not measured,
        a failure). A failure's message ends with its ``worst_time`` (`` at 1.24 s``).
    limit : float
        The largest figure that passes.
    loc : tuple
        Where the condition is written (``()``: a default).
    what : str
        The figure in words, with its units, for the message.
    rtol : float
        Relative slack on ``limit``.
    **kw
        Further :class:`CheckResult` fields (``worst_time``).
    """
    if figure is None or not math.isfinite(figure):
        return CheckResult(name, None, f"<= {fmt(limit)}", False, f"{what}: not measured", loc)
    ok = figure <= limit + rtol * abs(limit)
    rel = "<=" if ok else ">"
    return CheckResult(
        name,
        figure,
        f"<= {fmt(limit)}",
        ok,
        f"{what} {fmt(figure)} {rel} {fmt(limit)}{'' if ok else when(kw.get('worst_time'))}",
        loc,
        **kw,
    )


def at_least(
    name: str, figure: float | None, limit: float, loc: Loc, what: str, **kw: Any
) -> CheckResult:
    """``figure >= limit`` as a located result (parameters as :func:`at_most`'s)."""
    if figure is None or not math.isfinite(figure):
        return CheckResult(name, None, f">= {fmt(limit)}", False, f"{what}: not measured", loc)
    ok = figure >= limit
    rel = ">=" if ok else "<"
    return CheckResult(
        name,
        figure,
        f">= {fmt(limit)}",
        ok,
        f"{what} {fmt(figure)} {rel} {fmt(limit)}{'' if ok else when(kw.get('worst_time'))}",
        loc,
        **kw,
    )


def scene_point(plan: Plan, ref: Any, t: float) -> Array:
    """The world position (3,) (m) at time ``t`` (s) of a scene reference ``ref``
    (``AnchorRef``: an object's origin, or one of its anchors)."""
    if ref.anchor is None:
        return plan.world.pose(ref.object, t)[:3, 3]
    return plan.world.anchor(ref.object, ref.anchor, t)
