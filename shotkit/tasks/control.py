"""The control law of the paper (eq. 6-9) with the practical options of DESIGN.md sec. 3.

    v = -lambda L^+ e1  (+ lambda e1(0) exp(-mu t))  - r(t) alpha L^+ (ds/dt)_target
        - r(t) P sum_i w_i grad h_i,     P = I - L^+ L,   r(t) = 1 - exp(-mu t)

(r = 1 without a smooth start: the paper's law.)

Locked axes are removed as columns of L before inversion: the free-axis subspace is
where the pseudo-inverse, the projector and the secondary motion live; locked axes get
exactly zero velocity. Velocity saturation scales the whole twist uniformly.

With zoom on (``ControlSettings.zoom``) ``L`` has a seventh column, the focal length's
``zeta = d(ln f)/dt`` (:mod:`shotkit.tasks.zoom`), always free: the law is the same over
the 7-vector. Its rate limit joins the uniform saturation; its range is then kept by
clamping ``zeta`` alone (docs/zoom.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from shotkit.geometry.types import Array, Interaction, Twist
from shotkit.tasks.gain import ConstantGain, Gain
from shotkit.tasks.linalg import DEFAULT_RTOL, pinv
from shotkit.tasks.zoom import ZoomSettings, clamp_rate

InteractionMode = Literal["current", "desired", "mean"]
Solver = Literal["projection", "qp"]
_EYE6 = np.eye(6)
ALL_FREE: tuple[bool, ...] = (True,) * 6
TRIPOD: tuple[bool, ...] = (False, False, False, True, True, True)


@dataclass(frozen=True)
class ControlSettings:
    """Options of the control law.

    Attributes
    ----------
    gain : Gain
        lambda, constant or adaptive (1/s).
    interaction : {"current", "desired", "mean"}
        Which interaction matrix to invert: at the current features, the desired ones,
        or their mean.
    free_axes : tuple of 6 bool
        Camera axes (vx, vy, vz, wx, wy, wz) that may move; False locks an axis.
    max_linear, max_angular : float or None
        Limits on ``||(vx, vy, vz)||`` (m/s) and ``||(wx, wy, wz)||`` (rad/s).
    smooth_start : float or None
        mu (1/s) of the smooth start: ``+ lambda e1(0) exp(-mu t)`` on the primary task
        (eq. 9), and the feed-forward and secondary terms scaled by ``1 - exp(-mu t)``,
        so that the whole twist starts from zero; None disables it.
    feedforward : float
        alpha in [0, 1], weight of the moving-target feed-forward term.
    rtol : float
        Relative singular-value threshold of the pseudo-inverse.
    solver : {"projection", "qp"}
        ``projection``: this module's gradient-projection law (uniform saturation);
        ``qp``: the task-priority QP hierarchy of :mod:`shotkit.tasks.qp`, with the
        bounds as hard inequalities.
    max_linear_accel, max_angular_accel : float or None
        Limits on ``||v_lin(k) - v_lin(k-1)|| / dt`` (m/s^2) and on the same of the
        angular part (rad/s^2); None: unbounded. Only the ``qp`` solver enforces them.
    zoom : ZoomSettings or None
        The focal length as a seventh, free axis (its range and rate limit); None: the
        fixed focal length of the camera, and the 6-axis law.
    max_linear_jerk, max_angular_jerk : float or None
        Limits on the change of the linear (m/s^3) and angular (rad/s^3) acceleration
        from one step to the next; None: unbounded. Only the ``qp`` solver enforces them.
    horizon : float or None
        The roll (rad) about the optical axis the camera holds relative to world up, as
        hard rows (0: level, else a Dutch angle); None: free.
    distance_band : float or None
        Share (0..1) of a set camera-subject distance the camera keeps within, as hard
        rows; None: the distance is a cost only.
    safety_first : bool
        Order of the ``qp`` solver's hard rows when they conflict: True gives way in the
        order framing, jerk, acceleration, safety (the cinematic tiers); False keeps the
        older order (every constraint row soft at level 0, the motion bounds hard).
    plan_auto : bool
        Whether the compiler plans a guide path for a moving target among obstacles.
    shaping : bool
        Under a jerk bound, whether the ``qp`` solver follows the levels' answer through
        a jerk-limited second-order filter (:mod:`shotkit.tasks.shaping`) rather than
        greedily, which rings at the bound.
    """

    gain: Gain = field(default_factory=lambda: ConstantGain(1.0))
    interaction: InteractionMode = "current"
    free_axes: tuple[bool, ...] = ALL_FREE
    max_linear: float | None = None
    max_angular: float | None = None
    smooth_start: float | None = None
    feedforward: float = 0.0
    rtol: float = DEFAULT_RTOL
    solver: Solver = "projection"
    max_linear_accel: float | None = None
    max_angular_accel: float | None = None
    zoom: ZoomSettings | None = None
    max_linear_jerk: float | None = None
    max_angular_jerk: float | None = None
    horizon: float | None = None
    distance_band: float | None = None
    safety_first: bool = False
    plan_auto: bool = False
    shaping: bool = True

    @cached_property
    def free_index(self) -> NDArray[np.intp]:
        """Indices (nfree,) of the free axes (6, the zoom's, is free whenever zoom is on)."""
        axes = self.free_axes if self.zoom is None else (*self.free_axes, True)
        return np.flatnonzero(np.asarray(axes, dtype=bool))

    @property
    def n_axes(self) -> int:
        """Length of the control vector: 6 (the twist), or 7 with the zoom rate."""
        return 6 if self.zoom is None else 7

    @cached_property
    def all_free(self) -> bool:
        return all(self.free_axes)


class ControlOutput(NamedTuple):
    """One evaluation of the control law.

    Attributes
    ----------
    v : Twist (6,) or (7,)
        Camera twist (camera frame), after saturation; with zoom, then ``zeta`` (1/s).
    e1 : (nfree,)
        ``L^+ e``, the quantity the adaptive gain is evaluated on.
    lam : float
        Gain used.
    rank : int
        Rank of L restricted to the free axes.
    cond : float
        Condition number of that matrix.
    P : (nfree, nfree)
        Null-space projector of the primary task, in the free-axis subspace.
    """

    v: Twist
    e1: Array
    lam: float
    rank: int
    cond: float
    P: Array


def gain_of(gain: Gain, e1: Array) -> float:
    """lambda (1/s) for ``e1 = L^+ e``: a constant, or the adaptive law at ``||e1||_inf``."""
    if isinstance(gain, ConstantGain):
        return gain.value
    return gain(float(np.abs(e1).max()) if e1.size else 0.0)


def saturate(
    v: Twist, max_linear: float | None, max_angular: float | None, max_rate: float | None = None
) -> Twist:
    """Scale ``v`` uniformly so its linear and angular norms respect the limits.

    ``max_rate`` (1/s) bounds ``|v[6]|``, the zoom rate of a 7-vector, the same way.
    """
    scale = 1.0
    if max_linear is not None:
        n = math.sqrt(float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
        if n > max_linear:
            scale = min(scale, max_linear / n)
    if max_angular is not None:
        n = math.sqrt(float(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]))
        if n > max_angular:
            scale = min(scale, max_angular / n)
    if max_rate is not None and abs(float(v[6])) > max_rate:
        scale = min(scale, max_rate / abs(float(v[6])))
    return v * scale if scale < 1.0 else v


def null_space_projector(L: Interaction, rtol: float = DEFAULT_RTOL) -> Array:
    """``P = I - L^+ L`` (n, n) for ``L`` (k, n)."""
    Lp = pinv(L, rtol).pinv
    return np.eye(L.shape[1]) - Lp @ L


class LawState(NamedTuple):
    """What a control law reads of the loop at one step besides the task itself: the
    time and the first step's ``e1`` (the smooth start), this step's zoom-rate bounds,
    and the twists of the steps before (the qp law's acceleration and jerk bounds and its
    shaping). The default is the first step of a camera at rest. A NamedTuple: the loop
    makes one per step, and a frozen dataclass costs a microsecond more to build.

    Attributes
    ----------
    t : float
        Time since the start of the shot (s), for the smooth start.
    e1_initial : (nfree,) or None
        ``L^+ e`` at t = 0, for the smooth start (None: this is the first step, and its
        own ``L^+ e`` is used, so the twist starts at exactly zero).
    zoom_bounds : (lo, hi) or None
        Zoom on: the bounds on the zoom rate ``zeta`` (1/s) at this step
        (``tasks.zoom.rate_bounds``).
    v_prev : Twist (6,) or (7,), or None
        Twist of the previous step, camera frame then (None: at rest); qp law only.
    v_prev2 : Twist (6,) or (7,), or None
        Twist of the step before ``v_prev`` (None: at rest), for the jerk bounds; qp law
        only.
    desired_prev : (nfree,) or None
        The previous step's ``QPOutput.desired`` (None: the first step), whose change
        the shaped law feeds forward; qp law only.
    desired_prev2 : (nfree,) or None
        The one before it (None: fewer than two steps yet); qp law only.
    """

    t: float = 0.0
    e1_initial: Array | None = None
    zoom_bounds: tuple[float, float] | None = None
    v_prev: Twist | None = None
    v_prev2: Twist | None = None
    desired_prev: Array | None = None
    desired_prev2: Array | None = None


#: The first step of a camera at rest: t = 0, no e1 yet, no previous twist.
AT_START = LawState()


def control_law(
    L: Interaction,
    e: Array,
    settings: ControlSettings,
    state: LawState = AT_START,
    secondary: Twist | None = None,
    ds_target: Array | None = None,
    *,
    saturated: bool = True,
) -> ControlOutput:
    """Evaluate the control law once.

    Parameters
    ----------
    L : (k, 6) or (k, 7)
        Stacked interaction matrix of the primary task (already in the chosen mode);
        7 columns with zoom on, the last one the zoom's.
    e : (k,)
        Primary task error ``s - s*``.
    settings : ControlSettings
    state : LawState
        The step's time and the first step's ``L^+ e`` (the smooth start), and its zoom
        rate bounds: after the saturation, ``zeta`` is clamped to them (only when
        ``saturated``); the previous twists are not read.
    secondary : Twist (6,) or (7,), or None
        Weighted sum of secondary-cost gradients ``sum_i w_i dh_i/dr`` (camera frame),
        one entry per column of ``L``.
    ds_target : (k,) or None
        Image motion caused by the targets' own motion, for the feed-forward term.
    saturated : bool
        Scale the twist to the speed limits (False: the law before saturation, which the
        qp solver checks against its rows).

    Returns
    -------
    ControlOutput
    """
    all_free = settings.all_free
    free = settings.free_index
    Lf = L if all_free else L[:, free]
    Lp, rank, cond = pinv(Lf, settings.rtol)
    e1 = Lp @ e
    lam = gain_of(settings.gain, e1)
    vf = e1 * (-lam)
    # the smooth start: the primary term starts from zero (eq. 9), and so do the terms
    # added to it (feed-forward, secondary), ramped in by 1 - exp(-mu t)
    ramp = 1.0
    if settings.smooth_start is not None:
        e1_initial = state.e1_initial
        e1_0 = e1 if e1_initial is None else e1_initial  # the first step defines e1(0)
        fade = math.exp(-settings.smooth_start * state.t)
        vf = vf + lam * e1_0 * fade
        ramp = 1.0 - fade
    if ds_target is not None and settings.feedforward != 0.0:
        vf = vf - (ramp * settings.feedforward) * (Lp @ ds_target)
    P = (_EYE6 if all_free and L.shape[1] == 6 else np.eye(free.size)) - Lp @ Lf
    if secondary is not None:
        sec = P @ (secondary if all_free else secondary[free])
        vf = vf - (sec if ramp == 1.0 else ramp * sec)
    if all_free:
        v = vf
    else:
        v = np.zeros(L.shape[1])
        v[free] = vf
    if saturated:
        zoom = settings.zoom
        v = saturate(
            v, settings.max_linear, settings.max_angular, None if zoom is None else zoom.max_rate
        )
        zoom_bounds = state.zoom_bounds
        if zoom_bounds is not None:
            v = v.copy()
            v[6] = clamp_rate(float(v[6]), zoom_bounds)
    return ControlOutput(v, e1, lam, rank, cond, P)
