"""``expect: motion``: bounds on how the camera moves (the summary's ``motion``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, at_most, fmt
from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array, Index
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import MotionExpect
from shotkit.sim.motion import (
    jerk_after,
    motion_metrics,
    reversal_steps,
    world_velocities,
    zigzag_steps,
)
from shotkit.trajectory import Trajectory

#: Relative slack of the acceleration and jerk checks: the solver holds its rows to a
#: feasibility tolerance (``tasks.qp.PRIMAL_TOL``, 1e-9 m/s or rad/s a step), and a camera
#: held at its 180 deg/s^2 bound measured 180.0000034 ("180 > 180" failed the shot).
MOTION_RTOL = 1e-6


def _peak_time(values: Array | None, t: Array, first: int = 0) -> float | None:
    """Time (s) of the largest finite value of ``values`` (n,) from step ``first`` on."""
    if values is None:
        return None
    tail = np.where(np.isfinite(values[first:]), values[first:], -np.inf)
    if tail.size == 0 or not np.isfinite(tail).any():
        return None
    return float(t[first + int(np.argmax(tail))])


def _first_time(steps: Index, t: Array) -> float | None:
    """Time (s) of the first of ``steps`` (None: none)."""
    return float(t[int(steps[0])]) if steps.size else None


def _rate_checks(
    spec: MotionExpect, traj: Trajectory, mo: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """The acceleration and jerk bounds of ``spec`` (the summary's ``motion`` ``mo``;
    the jerk from ``jerk_after`` s on), each with the time of its largest step."""
    out: list[CheckResult] = []
    per_step: dict[str, Array] | None = None
    for key in ("acc_linear", "acc_angular", "jerk_linear", "jerk_angular"):
        limit = getattr(spec, key)
        if limit is None:
            continue
        units = mo.get("units", {}).get(key, "")
        what = f"largest {key.replace('_', ' ')}"
        values = traj.metrics.get(key)
        if values is None:
            per_step = motion_metrics(traj) if per_step is None else per_step
            values = per_step[key]
        if key.startswith("jerk"):
            fig = jerk_after(values, traj.t, spec.jerk_after)
            first = int(np.searchsorted(traj.t, spec.jerk_after - 1e-9)) + 2
            worst = _peak_time(values, traj.t, first) if traj.n >= 3 else None
            if spec.jerk_after > 0:
                what += f" after {fmt(spec.jerk_after)} s"
        else:
            fig = (mo.get(key) or {}).get("max")
            worst = _peak_time(values, traj.t)
        out.append(
            at_most(
                f"motion.{key}",
                fig,
                limit,
                (*loc, key),
                f"{what} ({units})",
                MOTION_RTOL,
                worst_time=worst,
            )
        )
    return out


def evaluate(
    spec: MotionExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``motion``: each bound ``spec`` sets, against the summary's figures (the jerk
    from ``jerk_after`` s on, the speed from the poses). One result per bound set,
    ``motion.<key>``: accelerations and jerks, chatter, zigzag, speed, first step, in
    this order (an :class:`~shotkit.check.checks.common.Evaluator`)."""
    mo = summary.get("motion") or {}
    out = _rate_checks(spec, traj, mo, loc)
    if spec.chatter is not None:
        fig = (mo.get("chatter") or {}).get("per_s")
        thr = (mo.get("chatter") or {}).get("threshold")
        flips = reversal_steps(traj.v, thr) if thr is not None else reversal_steps(traj.v)
        out.append(
            at_most(
                "motion.chatter",
                fig,
                spec.chatter,
                (*loc, "chatter"),
                "chatter (reversals/s)",
                worst_time=_first_time(flips, traj.t),
            )
        )
    if spec.zigzag is not None:
        z = mo.get("zigzag") or {}
        fig = float(z["linear"] + z["angular"]) if z else None
        out.append(
            at_most(
                "motion.zigzag",
                fig,
                spec.zigzag,
                (*loc, "zigzag"),
                "zigzag (steps)",
                worst_time=_first_time(zigzag_steps(traj), traj.t),
            )
        )
    if spec.speed is not None:
        lin, _ = world_velocities(traj)
        sp = np.linalg.norm(lin, axis=1) if lin.size else np.zeros(1)
        out.append(
            at_most(
                "motion.speed",
                float(sp.max()),
                spec.speed,
                (*loc, "speed"),
                "largest camera speed (m/s)",
                worst_time=float(traj.t[int(np.argmax(sp))]),
            )
        )
    if spec.first_step is not None:
        fig = (mo.get("first_step_speed") or {}).get("linear")
        out.append(
            at_most(
                "motion.first_step",
                fig,
                spec.first_step,
                (*loc, "first_step"),
                "first-step speed (m/s)",
                worst_time=float(traj.t[0]),
            )
        )
    return out
