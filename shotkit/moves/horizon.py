"""Level horizon: keep the camera from rolling about its optical axis.

With ``x_c = R_wc[:, 0]`` the camera's x axis in the world and ``z_w = (0, 0, 1)`` the
world up, the image horizon is level when ``x_c`` is horizontal::

    h = 1/2 (x_c . z_w)^2

Let ``u = R_wc^T z_w`` (world up in the camera frame, the third row of ``R_wc``), so
``x_c . z_w = u_x``. A camera rotation ``w`` (camera frame) turns ``x_c`` at
``R_wc (w x e_x)``, hence ``d u_x/dt = (w x e_x) . u = w . (e_x x u)`` and::

    e2 = dh/dr = (0, 0, 0, u_x (e_x x u)) = (0, 0, 0, 0, -u_x u_z, u_x u_y)

Translations never change ``h``; nor does a tilt (``wx``: it leaves ``x_c`` in place).
The cost is the paper's complement to a focusing task on a sphere, whose null space
otherwise lets the camera roll freely.

Both the upright camera and the upside-down one (roll pi) are minima; a camera that
starts rolled by more than 90 degrees levels upside down. The metric ``horizon_roll``
shows which: the roll angle ``atan2(-u_x, -u_y)`` (rad, in (-pi, pi]) is the camera's
rotation about its optical axis (right-handed about +z forward) away from upright; the
horizon then appears rotated by the same angle counter-clockwise in the image. When the
optical axis is vertical (``u = (0, 0, +-1)``) ``h = 0``, the gradient vanishes and the
roll is reported as 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.tasks.secondary import CostEval, StepContext


def horizon_roll(T_wc: np.ndarray) -> float:
    """Roll (rad) of the camera ``T_wc`` (4, 4) about its optical axis; 0 when level."""
    ux, uy = float(T_wc[2, 0]), float(T_wc[2, 1])
    if ux * ux + uy * uy < 1e-24:
        return 0.0
    return math.atan2(-ux, -uy)


@dataclass(frozen=True)
class LevelHorizon:
    """Secondary cost ``h = 1/2 (x_c . z_w)^2`` (dimensionless); angular gradient only.

    Metrics
    -------
    horizon_roll
        Roll about the optical axis (rad), see :func:`horizon_roll`.
    """

    name: str = "level_horizon"

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value, gradient (6,) camera frame (1/rad for the angular rows), roll metric."""
        u = ctx.T_wc[2, :3]  # R_wc^T z_w
        ux = float(u[0])
        g = np.zeros(6)
        g[4] = -ux * float(u[2])
        g[5] = ux * float(u[1])
        return CostEval(0.5 * ux * ux, g, {"horizon_roll": horizon_roll(ctx.T_wc)})
