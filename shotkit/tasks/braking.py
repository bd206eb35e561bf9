"""Braking curves: the largest approach speed that can still stop within a distance.

A body that brakes with a deceleration ramped up at most at jerk ``J`` to at most ``A``,
held, then ramped down to 0 (a symmetric trapezoid, so that it stops with no
acceleration left) covers, from speed ``v``::

    s_brake(v) = v^2 / (2 A) + v A / (2 J)

(the speed falls linearly in the mean: ``s = v T / 2`` over the braking time
``T = v / A + A / J``). Its inverse is the braking curve::

    v_brake(x) = -A^2 / (2 J) + sqrt(A^4 / (4 J^2) + 2 A x)

the largest speed that stops within ``x``. ``J = inf`` gives ``sqrt(2 A x)``. A velocity
damper ``d_dot >= -v_brake(d - d_s)`` is then *viable* under the acceleration and jerk
bounds: the camera can always brake as the row asks (issue 24, plan section 2). Past
the safety distance (``x < 0``) the curve is continued oddly, ``-v_brake(-x)``: the row
pushes the camera back out.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from shotkit.geometry.types import Array


class Braking(NamedTuple):
    """The braking a ``safety_first`` run's velocity dampers assume.

    Attributes
    ----------
    accel : float
        Largest deceleration ``A`` (m/s^2), > 0.
    jerk : float
        Largest jerk ``J`` (m/s^3), > 0 (``inf``: the acceleration changes at once).
    max_speed : float or None
        The speed bound (m/s): a damper reaches at least ``d_s + s_brake(max_speed)``;
        None leaves the reach as it is.
    """

    accel: float
    jerk: float
    max_speed: float | None = None


def brake_distance(v: float, accel: float, jerk: float) -> float:
    """``s_brake(v)`` (m): the distance to stop from speed ``v`` (m/s, >= 0) braking at
    most at ``accel`` (m/s^2) with jerk at most ``jerk`` (m/s^3, may be inf)."""
    return v * v / (2.0 * accel) + (0.0 if math.isinf(jerk) else v * accel / (2.0 * jerk))


def brake_speed(x: Array, accel: float, jerk: float) -> Array:
    """``v_brake(x)`` (m/s) of distances ``x`` (n,) (m), oddly continued below 0.

    Parameters
    ----------
    x : (n,)
        Distance left before the stop (m); negative: past it.
    accel : float
        ``A`` (m/s^2), > 0.
    jerk : float
        ``J`` (m/s^3), > 0 or inf.

    Returns
    -------
    (n,)
        ``sign(x) v_brake(|x|)``.
    """
    ax = np.abs(x)
    if math.isinf(jerk):
        v = np.sqrt(2.0 * accel * ax)
    else:
        c = accel * accel / (2.0 * jerk)
        v = np.sqrt(c * c + 2.0 * accel * ax) - c
    return np.where(x < 0.0, -v, v)
