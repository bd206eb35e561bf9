"""How smooth a camera moves: acceleration, jerk, chatter and the first step of a run.

Everything is read off the Trajectory alone, in the world frame, by finite differences
of the camera path (the motion a viewer sees), not from the commanded twist:

- the velocity over step k is ``(p[k+1] - p[k]) / dt`` (m/s), and the angular velocity
  ``R[k] log(R[k]^T R[k+1]) / dt`` (rad/s, world frame);
- the acceleration at step k (1 <= k <= n-2) is the change of those velocities over one
  step, divided by dt; the jerk at step k (2 <= k <= n-2) the change of acceleration.
  Steps where a difference is not defined are NaN (an empty CSV field). The first
  step's motion is reported as the *first-step speed* instead: the camera is at rest
  before the shot starts, so that speed is the jump a viewer sees at the cut;
- chatter counts the sign reversals, from one step to the next, of each component of
  the commanded twist (camera frame) while both steps move faster than ``threshold``
  (0.05 m/s or rad/s by default), per second of the shot. A camera that shakes from
  step to step has a chatter of about half its control rate; a smooth one has 0;
- zigzag counts the steps at which the acceleration (world frame, as above) reverses
  direction twice in a row (``a[k-1] . a[k] < 0`` and ``a[k] . a[k+1] < 0``, all three
  larger than 0.5 m/s^2, or 20 deg/s^2 for the angular one): a velocity sawtooth, which
  an acceleration bound alone allows and which chatter (sign reversals of the velocity)
  does not see while the velocity keeps its sign. One reversal (braking after a push)
  is not a zigzag;
- the jerk *after the start* leaves out the first :data:`JERK_SETTLE` s: its largest value
  over the steps whose finite difference reads only poses at ``t >= JERK_SETTLE`` (the
  start's ramp, however smooth, is a change of acceleration a viewer does not see as a
  bump); the same rule as ``motion_figures.py``'s ``jerk_max``;
- the *roll* is the camera's rotation about its optical axis relative to world up,
  ``psi = atan2(-R20, -R21)`` of ``R_wc`` (``moves.horizon.horizon_roll``; 0 when the
  camera's x axis is horizontal and its y axis points down), in degrees; against a target
  ``psi*`` (0: level, or a Dutch angle) the figure is ``|wrap(psi - psi*)|``. While the
  optical axis is within :data:`ROLL_VERTICAL` degrees of vertical the roll is not
  defined and counts as on target (0).

Linear figures are in m/s^2 and m/s^3; angular ones in deg/s^2 and deg/s^3, the units
in which camera operators state turn limits.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shotkit.geometry.so3 import so3_log
from shotkit.geometry.types import Array, Index
from shotkit.trajectory import Trajectory

__all__ = [
    "CHATTER_THRESHOLD",
    "JERK_SETTLE",
    "MOTION_METRICS",
    "ROLL_VERTICAL",
    "ZIGZAG_THRESHOLDS",
    "jerk_after",
    "motion_metrics",
    "motion_summary",
    "reversal_steps",
    "roll_error",
    "roll_metrics",
    "zigzag",
    "zigzag_steps",
]

#: Speed (m/s or rad/s) above which a sign reversal of a twist component counts.
CHATTER_THRESHOLD = 0.05
#: Accelerations (m/s^2, deg/s^2) above which a reversal counts towards the zigzag.
ZIGZAG_THRESHOLDS = {"linear": 0.5, "angular": 20.0}
#: The per-step metrics of :func:`motion_metrics`, with their units.
MOTION_METRICS = {
    "acc_linear": "m/s^2",
    "acc_angular": "deg/s^2",
    "jerk_linear": "m/s^3",
    "jerk_angular": "deg/s^3",
}
#: Time (s) at the start of a shot whose jerk the "after start" figures leave out.
JERK_SETTLE = 0.2
#: Angle (deg) of the optical axis to the vertical under which the roll is not defined.
ROLL_VERTICAL = 5.0
_AXES = ("vx", "vy", "vz", "wx", "wy", "wz")


def world_velocities(traj: Trajectory) -> tuple[Array, Array]:
    """Linear (n-1, 3) m/s and angular (n-1, 3) rad/s world-frame velocity over each step."""
    T = traj.T_wc
    dt = traj.dt
    lin = np.diff(T[:, :3, 3], axis=0) / dt
    R = T[:, :3, :3]
    ang = np.empty_like(lin)
    for k in range(R.shape[0] - 1):
        ang[k] = R[k] @ so3_log(R[k].T @ R[k + 1]) / dt
    return lin, ang


def _per_step(d: Array, n: int, first: int) -> Array:
    """Norms of the rows of ``d`` placed at steps ``first ..``, NaN elsewhere (n,)."""
    out = np.full(n, np.nan)
    if d.shape[0]:
        out[first : first + d.shape[0]] = np.sqrt((d * d).sum(1))
    return out


def motion_metrics(traj: Trajectory) -> dict[str, Array]:
    """Per-step acceleration and jerk of the camera, linear and angular.

    Returns
    -------
    dict[str, ndarray (n,)]
        ``acc_linear`` (m/s^2), ``acc_angular`` (deg/s^2), ``jerk_linear`` (m/s^3) and
        ``jerk_angular`` (deg/s^3); NaN where the finite difference is not defined.
    """
    n, dt = traj.n, traj.dt
    lin, ang = world_velocities(traj)
    acc_l, acc_a = np.diff(lin, axis=0) / dt, np.diff(ang, axis=0) / dt
    jerk_l, jerk_a = np.diff(acc_l, axis=0) / dt, np.diff(acc_a, axis=0) / dt
    deg = 180.0 / math.pi
    return {
        "acc_linear": _per_step(acc_l, n, 1),
        "acc_angular": _per_step(acc_a, n, 1) * deg,
        "jerk_linear": _per_step(jerk_l, n, 2),
        "jerk_angular": _per_step(jerk_a, n, 2) * deg,
    }


def jerk_after(jerk: Array, t: Array, after: float = JERK_SETTLE) -> float | None:
    """Largest finite jerk (units of ``jerk``) whose finite difference reads only poses at
    ``t >= after`` (the jerk of step k reads the poses k-2 .. k+1); None when there is none.

    Parameters
    ----------
    jerk : (n,)
        Per-step jerk (:func:`motion_metrics`), NaN where not defined.
    t : (n,)
        Step times (s).
    after : float
        Settle time (s).
    """
    n = jerk.shape[0]
    if n < 3:
        return None
    first = int(np.searchsorted(t, after - 1e-9)) + 2
    tail = jerk[first:]
    good = tail[np.isfinite(tail)]
    return float(good.max()) if good.size else None


def roll_metrics(traj: Trajectory) -> Array:
    """Roll ``psi`` (n,) of the camera about its optical axis (deg, in (-180, 180]; module
    doc), 0 where the optical axis is within :data:`ROLL_VERTICAL` deg of vertical."""
    R = traj.T_wc[:, :3, :3]
    ux, uy = R[:, 2, 0], R[:, 2, 1]
    defined = ux * ux + uy * uy >= math.sin(math.radians(ROLL_VERTICAL)) ** 2
    psi = np.degrees(np.arctan2(-ux, -uy))
    return np.where(defined, psi, 0.0)


def roll_error(roll: Array, target: float | None) -> Array:
    """``|wrap(psi - psi*)|`` (n,) deg of the per-step roll ``roll`` (deg) against the
    target ``target`` (deg); ``|psi|`` with no target."""
    if target is None:
        return np.abs(roll)
    d = np.mod(roll - target + 180.0, 360.0) - 180.0
    return np.abs(d)


def reversals(v: Array, threshold: float = CHATTER_THRESHOLD) -> Array:
    """Sign reversals (6,) of each twist component between consecutive steps, counted
    when both steps are faster than ``threshold`` (m/s or rad/s)."""
    v = np.asarray(v, dtype=np.float64)
    if v.shape[0] < 2:
        return np.zeros(v.shape[1] if v.ndim == 2 else 6, dtype=np.int64)
    fast = np.abs(v) > threshold
    flip = (np.sign(v[1:]) != np.sign(v[:-1])) & fast[1:] & fast[:-1]
    return flip.sum(axis=0).astype(np.int64)


def reversal_steps(v: Array, threshold: float = CHATTER_THRESHOLD) -> Index:
    """Steps (int, increasing) at which some twist component reverses its sign from the
    step before, both faster than ``threshold`` (:func:`reversals`' count, by step)."""
    v = np.asarray(v, dtype=np.float64)
    if v.ndim != 2 or v.shape[0] < 2:
        return np.zeros(0, dtype=np.int64)
    fast = np.abs(v) > threshold
    flip = (np.sign(v[1:]) != np.sign(v[:-1])) & fast[1:] & fast[:-1]
    return np.flatnonzero(flip.any(axis=1)) + 1


def chatter_rate(traj: Trajectory, threshold: float = CHATTER_THRESHOLD) -> float:
    """Twist sign reversals per second of the shot (all components, :func:`reversals`)."""
    duration = float(traj.t[-1] - traj.t[0]) if traj.n > 1 else 0.0
    return float(reversals(traj.v, threshold).sum() / duration) if duration > 0 else 0.0


def _zigzag_steps(acc: Array, threshold: float) -> int:
    """Steps (int) where the accelerations (m, 3) reverse twice in a row (module doc)."""
    if acc.shape[0] < 3:
        return 0
    big = np.sqrt((acc * acc).sum(1)) > threshold
    flip = ((acc[1:] * acc[:-1]).sum(1) < 0.0) & big[1:] & big[:-1]
    return int((flip[1:] & flip[:-1]).sum())


def _zigzag_at(acc: Array, threshold: float) -> Index:
    """Steps of the trajectory (the acceleration of row j is step j + 1) where ``acc``
    (m, 3) zigzags (:func:`_zigzag_steps`' count, by step)."""
    if acc.shape[0] < 3:
        return np.zeros(0, dtype=np.int64)
    big = np.sqrt((acc * acc).sum(1)) > threshold
    flip = ((acc[1:] * acc[:-1]).sum(1) < 0.0) & big[1:] & big[:-1]
    return np.flatnonzero(flip[1:] & flip[:-1]) + 2


def zigzag_steps(traj: Trajectory) -> Index:
    """Steps (int, increasing) at which the linear or angular acceleration zigzags
    (:func:`zigzag`'s count, by step)."""
    lin, ang = world_velocities(traj)
    acc_l, acc_a = np.diff(lin, axis=0) / traj.dt, np.diff(ang, axis=0) / traj.dt
    lin_at = _zigzag_at(acc_l, ZIGZAG_THRESHOLDS["linear"])
    ang_at = _zigzag_at(acc_a, math.radians(ZIGZAG_THRESHOLDS["angular"]))
    return np.union1d(lin_at, ang_at).astype(np.int64)


def zigzag(traj: Trajectory) -> dict[str, int]:
    """Steps of the shot at which the linear / angular acceleration zigzags (module doc).

    Returns
    -------
    dict
        ``linear`` and ``angular``: counts of steps (thresholds :data:`ZIGZAG_THRESHOLDS`).
    """
    lin, ang = world_velocities(traj)
    acc_l, acc_a = np.diff(lin, axis=0) / traj.dt, np.diff(ang, axis=0) / traj.dt
    return {
        "linear": _zigzag_steps(acc_l, ZIGZAG_THRESHOLDS["linear"]),
        "angular": _zigzag_steps(acc_a, math.radians(ZIGZAG_THRESHOLDS["angular"])),
    }


def _peak(values: Array) -> dict[str, float | None]:
    good = values[np.isfinite(values)]
    if good.size == 0:
        return {"max": None, "p99": None}
    return {"max": float(good.max()), "p99": float(np.percentile(good, 99))}


def motion_summary(
    traj: Trajectory,
    metrics: dict[str, Array] | None = None,
    threshold: float = CHATTER_THRESHOLD,
    horizon: float | None = None,
) -> dict[str, Any]:
    """The ``motion`` entry of ``summary.json``.

    Parameters
    ----------
    traj : Trajectory
    metrics : dict, optional
        :func:`motion_metrics` of ``traj`` if already computed.
    threshold : float
        Chatter speed threshold (m/s or rad/s).
    horizon : float or None
        The roll target (deg) the shot holds (``control.horizon``); None: free.

    Returns
    -------
    dict
        Per metric its ``max`` and ``p99`` (units in ``units``), the jerk ones also
        ``max_after_start`` (:func:`jerk_after` after :data:`JERK_SETTLE`); ``roll``: the
        largest roll error ``max`` (deg, :func:`roll_error`, against ``target``: the
        horizon's target in degrees, or null and the raw roll when free); ``first_step_speed``
        (``linear`` m/s and ``angular`` deg/s over the first step); ``chatter``: the
        reversals per twist component, their total per second (``per_s``) and the
        threshold; ``zigzag``: the steps where the acceleration zigzags (:func:`zigzag`)
        and their thresholds.
    """
    m = motion_metrics(traj) if metrics is None else metrics
    lin, ang = world_velocities(traj)
    flips = reversals(traj.v, threshold)
    first = {
        "linear": float(np.linalg.norm(lin[0])) if lin.shape[0] else 0.0,
        "angular": math.degrees(float(np.linalg.norm(ang[0]))) if ang.shape[0] else 0.0,
    }
    peaks = {k: _peak(m[k]) for k in MOTION_METRICS}
    for k in ("jerk_linear", "jerk_angular"):
        peaks[k]["max_after_start"] = jerk_after(m[k], traj.t)
    roll = roll_error(roll_metrics(traj), horizon)
    return {
        **peaks,
        "units": dict(MOTION_METRICS),
        "roll": {"max": float(roll.max()), "target": horizon, "units": "deg"},
        "first_step_speed": first,
        "chatter": {
            "per_s": chatter_rate(traj, threshold),
            "reversals": {a: int(c) for a, c in zip(_AXES, flips, strict=True)},
            "threshold": threshold,
        },
        "zigzag": {**zigzag(traj), "thresholds": dict(ZIGZAG_THRESHOLDS)},
    }
