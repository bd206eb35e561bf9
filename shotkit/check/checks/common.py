"""What every check returns (:class:`CheckResult`) and the helpers that make one."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Protocol

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array
from shotkit.shotfile.common import Loc
from shotkit.trajectory import Trajectory

__all__ = [
    "CheckResult",
    "Evaluator",
    "at_least",
    "at_most",
    "fmt",
    "in_bounds",
    "measured_after",
    "scene_point",
    "timed",
    "when",
]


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


def measured_after(traj: Trajectory, key: str, after: float) -> tuple[Array, Array] | None:
    """The finite values (n,) of the metric ``key`` at the steps from ``after`` (s) on,
    and their times (n,) (s); None when the run has no such metric (not measured)."""
    a = traj.metrics.get(key)
    if a is None:
        return None
    keep = (traj.t >= after) & np.isfinite(a)
    return np.asarray(a[keep], dtype=np.float64), np.asarray(traj.t[keep], dtype=np.float64)


def in_bounds(
    name: str,
    series: tuple[Array, Array] | None,
    bounds: tuple[float | None, float | None],
    loc: Loc,
    what: str,
) -> list[CheckResult]:
    """The ``min`` and ``max`` gates (each when given) of a per-step figure.

    Parameters
    ----------
    name : str
        The check's name (``headroom.walker``): the results are ``<name>.min`` and
        ``<name>.max``.
    series : (values (n,), times (n,)) or None
        :func:`measured_after`'s: the counted steps (None or empty: not measured).
    bounds : (min, max)
        Each None when not given.
    loc : tuple
        The entry's location; each result's is ``(*loc, "min")`` / ``(*loc, "max")``.
    what : str
        The figure in words, with its units.

    Returns
    -------
    list of CheckResult
        Each with the time of its worst step (the least value for ``min``, the largest
        for ``max``).
    """
    out: list[CheckResult] = []
    lo, hi = bounds
    values, times = series if series is not None else (np.zeros(0), np.zeros(0))
    for bound, gate, pick in ((lo, at_least, np.argmin), (hi, at_most, np.argmax)):
        if bound is None:
            continue
        key = "min" if gate is at_least else "max"
        if values.size == 0:
            out.append(gate(f"{name}.{key}", None, bound, (*loc, key), what))
            continue
        k = int(pick(values))
        res = gate(f"{name}.{key}", float(values[k]), bound, (*loc, key), what)
        out.append(timed(res, float(times[k])))
    return out


def timed(res: CheckResult, t: float) -> CheckResult:
    """``res`` with its worst step's time ``t`` (s), named in its message when it failed."""
    msg = res.message if res.passed else f"{res.message}{when(t)}"
    return replace(res, message=msg, worst_time=t)
