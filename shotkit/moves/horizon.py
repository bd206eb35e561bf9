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

:class:`HorizonBand` is the hard counterpart (``control.horizon``, solver ``qp``): rows
that hold the roll within half a degree of a target, level or a Dutch angle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.tasks.qp import HORIZON, NO_ROWS, Inequalities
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


#: Optical axis closer to vertical than this (``1 - R22^2 < sin^2 5 deg``): the roll is
#: ill-defined and the horizon band gives no rows.
NEAR_VERTICAL = math.sin(math.radians(5.0)) ** 2
#: Half-width (rad) of the horizon band around its target roll.
HORIZON_BAND = math.radians(0.5)
#: Gain (1/s) of the horizon band's velocity damper.
HORIZON_GAIN = 1.0


def wrap_angle(a: float) -> float:
    """``a`` (rad) wrapped into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def roll_rate_row(T_wc: np.ndarray) -> np.ndarray | None:
    """``G`` (6,) with ``d psi/dt = G . v`` for ``psi = horizon_roll(T_wc)``.

    Under ``T_wc <- T_wc exp(v dt)`` (twist ``v = (v_lin, w)``, camera frame), with
    ``u = R_wc^T z_w = (R20, R21, R22)``::

        G = (0, 0, 0, -R22 R20 / (1 - R22^2), -R22 R21 / (1 - R22^2), 1)

    (looking horizontally, ``R22 = 0``, the roll rate is exactly ``wz``; translations
    never enter it). None when the optical axis is within 5 degrees of vertical
    (:data:`NEAR_VERTICAL`), where the roll is ill-defined.
    """
    r20, r21, r22 = (float(x) for x in T_wc[2, :3])
    s2 = 1.0 - r22 * r22
    if s2 < NEAR_VERTICAL:
        return None
    return np.array([0.0, 0.0, 0.0, -r22 * r20 / s2, -r22 * r21 / s2, 1.0])


@dataclass(frozen=True)
class HorizonBand:
    """Hard rows holding the camera's roll within a band around a target (solver ``qp``).

    A velocity damper on the roll ``psi`` (:func:`horizon_roll`) with ``e = wrap(psi -
    target)``::

        G v <= k (b - e),   -G v <= k (b + e)

    (``G``: :func:`roll_rate_row`), category ``HORIZON``. A start outside the band is
    brought back at the rate ``k (|e| - b)`` at least. Not a secondary cost: it adds no
    gradient (a cost of weight 0 would still add a least-squares level to the ``qp``
    hierarchy and change its solutions), only rows and a metric. A plan carries it in
    ``Plan.rows``; ``control.horizon`` makes it.

    Attributes
    ----------
    target : float
        Roll held (rad): 0 level, else a Dutch angle (positive: the horizon turns
        counter-clockwise in the image).
    band : float
        Half-width ``b`` of the band (rad).
    gain : float
        ``k`` (1/s).
    free_axes : tuple of 6 bool
        The control's free axes: a row whose free part vanishes (``||G_free|| < 1e-9``,
        e.g. ``wz`` locked while looking horizontally) is kept only when its bound is
        >= 0 (it then always holds); one it could never hold is dropped.
    name : str
        Label of its metric.

    Metrics
    -------
    roll_deg
        The roll ``psi`` (degrees), 0 when the optical axis is within 5 degrees of
        vertical.
    """

    target: float = 0.0
    band: float = HORIZON_BAND
    gain: float = HORIZON_GAIN
    free_axes: tuple[bool, ...] = (True,) * 6
    name: str = "horizon"

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The band's rows (m, 6) over the camera twist (rad/s), m in {0, 1, 2}."""
        G = roll_rate_row(ctx.T_wc)
        if G is None:
            return NO_ROWS
        e = wrap_angle(horizon_roll(ctx.T_wc) - self.target)
        Gs = np.vstack([G, -G])
        upper = np.array([self.gain * (self.band - e), self.gain * (self.band + e)])
        free = np.asarray(self.free_axes, dtype=bool)
        if not free.all() and float(np.linalg.norm(G[free])) < 1e-9:
            keep = upper >= 0.0
            if not keep.any():
                return NO_ROWS
            Gs, upper = Gs[keep], upper[keep]
        return Inequalities(Gs, upper, HORIZON)

    def metrics(self, ctx: StepContext) -> dict[str, float]:
        """``roll_deg``: the roll (degrees), 0 near vertical."""
        if roll_rate_row(ctx.T_wc) is None:
            return {"roll_deg": 0.0}
        return {"roll_deg": math.degrees(horizon_roll(ctx.T_wc))}
