"""Height band: keep the camera centre between a floor and a ceiling height (world z).

With ``z`` the camera centre's height (m) and a band ``[low, high]``, the cost is a
barrier that starts ``margin`` inside each bound::

    h = 1/2 (low + margin - z)^2     if z < low + margin
      + 1/2 (z - high + margin)^2    if z > high - margin

Its gradient is ``(R_wc^T dh/dz e_z, 0)``. Under the ``qp`` solver each bound is also a
hard row, a velocity damper: ``z_dot >= -DAMPER_SPEED (z - low) / DAMPER_REACH`` at
every step (and the mirror for ``high``; a far bound's row does not bind, and one that
appeared only near the bound would ask a fast camera to brake at once), so the camera
never goes below the floor or above the ceiling whatever the costs below ask
(``z_dot = e_z . R_wc v``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.tasks.braking import centre_rows, damper_upper
from shotkit.tasks.qp import DAMPER, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext

#: Distance (m) from a bound at which its velocity damper starts (solver qp).
DAMPER_REACH = 0.5
#: Approach speed (m/s) toward a bound the damper allows at its reach (solver qp).
DAMPER_SPEED = 0.5


@dataclass(frozen=True)
class HeightBand:
    """Secondary cost (and qp rows): the camera centre stays between ``low`` and ``high``.

    Attributes
    ----------
    low, high : float or None
        Heights (m, world z) of the floor and the ceiling of the band; None: unbounded.
    margin : float
        Distance (m) inside a bound where the barrier starts.
    name : str

    Metrics
    -------
    height
        The camera centre's height (m).
    """

    low: float | None = None
    high: float | None = None
    margin: float = 0.2
    name: str = "height_band"

    def __post_init__(self) -> None:
        if self.low is None and self.high is None:
            raise ValueError("a height band needs low, high or both")
        if self.low is not None and self.high is not None and self.high <= self.low:
            raise ValueError("high must be above low")
        if not self.margin >= 0.0:
            raise ValueError("margin must be non-negative")

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value (m^2), gradient (6,) camera frame (m), metric ``height``."""
        z = float(ctx.T_wc[2, 3])
        h, dh = 0.0, 0.0
        if self.low is not None and z < self.low + self.margin:
            gap = self.low + self.margin - z
            h, dh = h + 0.5 * gap * gap, dh - gap
        if self.high is not None and z > self.high - self.margin:
            gap = z - self.high + self.margin
            h, dh = h + 0.5 * gap * gap, dh + gap
        g = np.zeros(6)
        if dh != 0.0:
            g[:3] = ctx.T_wc[2, :3] * dh  # R_wc^T e_z dh/dz
        return CostEval(h, g, {"height": z})

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The velocity dampers of the bounds: rows ``G v <= upper`` (m, 6); under a
        braking curve (``ctx.brake``) ``v_brake`` of the gap (:mod:`shotkit.tasks.braking`)."""
        z = float(ctx.T_wc[2, 3])
        up = ctx.T_wc[2, :3]  # z_dot = up . v_lin
        rows, gaps = [], []
        if self.low is not None:
            rows.append(np.r_[-up, 0.0, 0.0, 0.0])
            gaps.append(z - self.low)
        if self.high is not None:
            rows.append(np.r_[up, 0.0, 0.0, 0.0])
            gaps.append(self.high - z)
        if not rows:
            return Inequalities(np.zeros((0, 6)), np.zeros(0))
        b = ctx.brake
        G = np.array(rows)
        if b is not None:
            G[:, :3], margin = centre_rows(G[:, :3], ctx.v_prev, b)
            upper = damper_upper(G, np.array(gaps), 0.0, b, ctx.v_prev) - margin
        else:
            upper = np.array([DAMPER_SPEED * g / DAMPER_REACH for g in gaps])
        return Inequalities(G, upper, DAMPER)
