"""Command shaping under a jerk bound: the twist a smooth follower of the desired one reaches.

A greedy one-step law under jerk rows tracks its target bang-bang: the acceleration ramps
at the jerk bound, cannot come back to zero in time, overshoots and rings (2-5 Hz). The
follower here is a critically damped second-order filter of the desired twist, the jerk
and acceleration clamped below their bounds, whose bandwidth is twice the bounds' own ramp
rate ``J / A``: it turns a step in the desired twist into an S-curve, and the hard rows
of the QP that projects its output then rarely bind. See docs/shaping.md.
"""

from __future__ import annotations

import math

import numpy as np

from shotkit.geometry.types import Array
from shotkit.tasks.control import ControlSettings

#: Share of each bound the follower uses: the rows the QP projects onto sit at the bound
#: (the jerk rows' polytope at ``POLY_SCALE`` of it), so the follower keeps inside them.
SHARE = 0.85
#: The follower's bandwidth in units of the bounds' ramp rate ``J / A`` (1/s): at 1 the
#: rotation lagged the framing so far that a reveal's subject drifted 8 px off its mark
#: when the camera braked at the end of its path (the zoo's reveals missed their
#: convergence); at 2 they hold it, and the rings of the greedy law stay gone.
RESPONSE = 2.0


def _clamp(x: Array, cap: float) -> Array:
    n = float(np.linalg.norm(x))
    return x * (cap / n) if n > cap else x


def _block(
    v_des: Array,
    v1: Array,
    v2: Array,
    dt: float,
    accel: float,
    jerk: float,
    d_prev: Array | None,
    d_prev2: Array | None = None,
) -> Array:
    """One block (linear or angular, (k,)) of :func:`shaped`."""
    a1 = (v1 - v2) / dt
    amax = SHARE * accel
    jmax = SHARE * jerk
    # the desired twist's own rate and its change, fed forward (so that a ramp or an
    # S-curve is followed without lag), within the bounds the follower may use: a jump
    # (a row that starts or stops binding) is followed at the bounds, as fast as allowed
    a_ref = np.zeros_like(a1) if d_prev is None else _clamp((v_des - d_prev) / dt, amax)
    j_ref = np.zeros_like(a1)
    if d_prev is not None and d_prev2 is not None:
        j_ref = _clamp((a_ref - _clamp((d_prev - d_prev2) / dt, amax)) / dt, jmax)
    # the ramp time of the bounds sets the follower's bandwidth
    omega = RESPONSE * jmax / amax
    omega = min(omega, 0.5 / dt)  # the discrete filter stays critically damped
    # against where the camera gets this step if it keeps its acceleration (against v1,
    # a ramp would be followed one step ahead)
    ahead = v1 + dt * a1
    j = _clamp(omega * omega * (v_des - ahead) + 2.0 * omega * (a_ref - a1) + j_ref, jmax)
    a = _clamp(a1 + dt * j, amax)
    return v1 + dt * a


def shaped_blocks(settings: ControlSettings) -> tuple[bool, bool]:
    """Whether the translation and the rotation are shaped: under ``settings.shaping``,
    a block whose jerk *and* acceleration bounds are both set (finite). Under a jerk bound
    alone there is no ramp time to set the follower's bandwidth by, and a jerk-limited
    filter with no acceleration cap winds up and overshoots: such a block keeps the
    greedy law under its jerk rows."""
    if not settings.shaping:
        return False, False

    def on(accel: float | None, jerk: float | None) -> bool:
        return accel is not None and jerk is not None and math.isfinite(accel * jerk)

    return (
        on(settings.max_linear_accel, settings.max_linear_jerk),
        on(settings.max_angular_accel, settings.max_angular_jerk),
    )


def shaped(
    v_des: Array,
    v_prev: Array | None,
    v_prev2: Array | None,
    settings: ControlSettings,
    dt: float,
    desired_prev: Array | None = None,
    desired_prev2: Array | None = None,
) -> Array:
    """The twist (nfree,) a jerk-limited follower of ``v_des`` reaches this step.

    Parameters
    ----------
    v_des : (nfree,)
        The desired twist over the free axes (camera frame): the task hierarchy's answer
        under the speed and constraint rows alone.
    v_prev, v_prev2 : (nfree,) or None
        The twists of the two previous steps over the same axes (None: at rest).
    settings : ControlSettings
        Its free axes and bounds: a block (the linear axes, the angular ones) is shaped
        only under its jerk and acceleration bounds (:func:`shaped_blocks`), else it is
        ``v_des`` as it is; the zoom rate never.
    dt : float
        Control step (s).
    desired_prev : (nfree,) or None
        The previous step's ``v_des`` (None: no feed-forward).

    Returns
    -------
    (nfree,)
        ``v_prev + dt a`` with ``a = a_prev + dt j`` and ``j = w^2 (v_des - v_prev - dt a_prev)
        + 2 w (a_ref - a_prev) + j_ref`` (``w = RESPONSE J / A``), ``||j|| <= SHARE J`` and
        ``||a|| <= SHARE A``; ``a_prev = (v_prev - v_prev2) / dt`` and ``a_ref =
        (v_des - desired_prev) / dt`` and ``j_ref``, its change, fed forward, each
        within ``SHARE A`` and ``SHARE J``.
    """
    out = np.array(v_des, dtype=np.float64)
    n = out.size
    v1 = np.zeros(n) if v_prev is None else np.asarray(v_prev, dtype=np.float64)
    v2 = np.zeros(n) if v_prev2 is None else np.asarray(v_prev2, dtype=np.float64)
    dp = None if desired_prev is None else np.asarray(desired_prev, dtype=np.float64)
    dp2 = None if desired_prev2 is None else np.asarray(desired_prev2, dtype=np.float64)
    free = settings.free_axes
    nlin = int(sum(free[:3]))
    nang = int(sum(free[3:6]))
    blocks = (
        (slice(0, nlin), settings.max_linear_accel, settings.max_linear_jerk),
        (slice(nlin, nlin + nang), settings.max_angular_accel, settings.max_angular_jerk),
    )
    lin, ang = shaped_blocks(settings)
    for (sl, accel, jerk), on in zip(blocks, (lin, ang), strict=True):
        if not on or sl.stop == sl.start:
            continue
        assert accel is not None and jerk is not None  # shaped_blocks
        out[sl] = _block(
            out[sl],
            v1[sl],
            v2[sl],
            dt,
            accel,
            jerk,
            None if dp is None else dp[sl],
            None if dp2 is None else dp2[sl],
        )
    return out
