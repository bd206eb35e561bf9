"""Trajectory following (paper, section 4.1): keep the camera centre on a curve ``V(t)``.

Cost, with ``C`` the camera centre and ``V(t)`` the curve point, both in the world (m)::

    h = 1/2 ||C - V(t)||^2

The centre moves as ``dC/dt = R_wc v_lin`` under a camera twist ``v`` (camera frame),
so the gradient (6,) along camera motion is::

    e2 = dh/dr = (R_wc^T (C - V), 0, 0, 0)

Because ``V`` moves, ``e2`` also changes with time on its own; its explicit derivative
(the curve's motion, camera held still) is the ``de2/dt`` of eq. 7::

    de2/dt|explicit = (-R_wc^T dV/dt, 0, 0, 0)

With the control term ``-P (w e2 + de2/dt)`` and the curve's direction inside the null
space of the primary task, the offset ``C - V`` then obeys ``d/dt (C - V) = -w (C - V)``
instead of lagging the curve by ``|dV/dt| / w``. See :meth:`TrajectoryFollowing.rate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.geometry.types import Twist
from shotkit.moves._common import cost_eval
from shotkit.moves.curves import Curve, PlacedCurve
from shotkit.tasks.secondary import CostEval, StepContext


@dataclass(frozen=True)
class TrajectoryFollowing:
    """Secondary cost ``h = 1/2 ||C - V(t)||^2``.

    Attributes
    ----------
    curve : PlacedCurve or Curve
        The curve in the world (a bare curve is taken in the world frame).
    name : str
        Column label of the cost.
    feedforward : float
        Factor (normally 0 or 1) of the explicit time derivative returned by
        :meth:`rate` (1: full feed-forward of the curve's motion).

    Metrics
    -------
    curve_distance
        ``||C - V(t)||`` (m).
    """

    curve: PlacedCurve | Curve
    name: str = "follow_curve"
    feedforward: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.curve, PlacedCurve):
            object.__setattr__(self, "curve", PlacedCurve(self.curve))

    @property
    def placed(self) -> PlacedCurve:
        assert isinstance(self.curve, PlacedCurve)
        return self.curve

    def _terms(self, ctx: StepContext) -> tuple[float, Twist, float, Twist]:
        V, dV = self.placed.at(ctx.world, ctx.t)
        R = ctx.T_wc[:3, :3]
        d = ctx.T_wc[:3, 3] - V
        g = np.zeros(6)
        g[:3] = R.T @ d
        rate = np.zeros(6)
        if self.feedforward != 0.0:
            rate[:3] = (-self.feedforward) * (R.T @ dV)
        dd = float(d @ d)
        return 0.5 * dd, g, math.sqrt(dd), rate

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value, gradient (6,) camera frame, metric ``curve_distance``."""
        h, g, dist, rate = self._terms(ctx)
        return cost_eval(h, g, {"curve_distance": dist}, rate)

    def rate(self, ctx: StepContext) -> Twist:
        """Explicit time derivative of the gradient, ``feedforward * (-R_wc^T dV/dt, 0)`` (6,).

        The part of ``de2/dt`` due to the curve's own motion (camera held still), in the
        camera frame, 1/s units of the gradient (m/s for the linear rows).
        """
        return self._terms(ctx)[3]
