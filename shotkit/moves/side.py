"""Keep side: the 180-degree rule of external and internal views (paper, section 4.1).

A line of interest runs through two scene points ``A(t)``, ``B(t)`` (world, m). The
camera must stay on one side of the *vertical* plane that contains the line. Seen from
above (world z up), walking from ``A`` to ``B``:

- ``side = "left"``: ``n = z_w x (B - A)``, normalized (horizontal, pointing left);
- ``side = "right"``: ``n = -z_w x (B - A)``, normalized.

With ``C`` the camera centre, the signed distance to the plane is ``d = n . (C - A)``
(positive on the requested side). The cost is a one-sided quadratic barrier::

    h = 1/2 (margin - d)^2   if d < margin,   else 0

It is C1 (value and gradient vanish continuously at ``d = margin``), finite everywhere
(a camera that starts on the wrong side is pulled across, which a log barrier could not
do), and soft: the weight sets how hard it pushes back, it does not guarantee the side.
The gradient is translation-only::

    e2 = (-(margin - d) R_wc^T n, 0, 0, 0)        (d < margin; zero otherwise)

When ``B - A`` is vertical the plane is undefined: ``h = 0``, ``e2 = 0`` and the metric
``side_distance`` is NaN.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from shotkit.geometry.types import Array, Twist, Vec3
from shotkit.moves._common import ScenePoint, cost_eval
from shotkit.tasks.braking import brake_distance, damper_upper, stop_distance
from shotkit.tasks.qp import DAMPER, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext, band_reach

Side = Literal["left", "right"]
_Z = np.array([0.0, 0.0, 1.0])
_MIN_HORIZONTAL = 1e-9  # m, horizontal length of B - A below which the plane is undefined


#: Distance (m) beyond ``margin`` at which the side's velocity damper starts (solver qp).
DAMPER_REACH = 1.0
#: Approach speed (m/s) toward the plane the damper allows at its reach (solver qp).
DAMPER_SPEED = 1.0


def side_normal(a: Vec3, b: Vec3, side: Side) -> Vec3 | None:
    """Unit horizontal normal (3,) of the vertical plane through ``a``, ``b`` toward ``side``.

    None when ``b - a`` has no horizontal extent.
    """
    ab = b - a
    nh = np.array([-ab[1], ab[0], 0.0])  # z x (b - a)
    r = float(np.hypot(nh[0], nh[1]))
    if r < _MIN_HORIZONTAL:
        return None
    return nh / r if side == "left" else nh / -r


@dataclass(frozen=True)
class KeepSide:
    """Secondary cost: stay at least ``margin`` on one side of the line of interest.

    Attributes
    ----------
    a, b : ScenePoint
        The two points of the line of interest.
    side : {"left", "right"}
        Side of the line seen from above, walking from ``a`` to ``b``.
    margin : float
        Distance (m) from the plane under which the barrier starts; 0 penalizes only
        the wrong side.
    name : str
    feedforward : float
        Factor of the explicit time derivative returned by :meth:`rate`.

    Metrics
    -------
    side_distance
        ``d = n . (C - A)`` (m), positive on the requested side.
    """

    a: ScenePoint
    b: ScenePoint
    side: Side = "left"
    margin: float = 0.5
    name: str = "keep_side"
    feedforward: float = 1.0

    def __post_init__(self) -> None:
        if self.side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {self.side!r}")
        if not self.margin >= 0.0:
            raise ValueError("margin must be non-negative")

    def _terms(self, ctx: StepContext, with_rate: bool) -> tuple[float, Twist, float, Twist | None]:
        A, dA = self.a.motion(ctx.world, ctx.t)
        B, dB = self.b.motion(ctx.world, ctx.t)
        n = side_normal(A, B, self.side)
        if n is None:
            return 0.0, np.zeros(6), float("nan"), np.zeros(6) if with_rate else None
        R = ctx.T_wc[:3, :3]
        CA = ctx.T_wc[:3, 3] - A
        d = float(n @ CA)
        gap = self.margin - d
        g = np.zeros(6)
        if gap <= 0.0:
            return 0.0, g, d, np.zeros(6) if with_rate else None
        g[:3] = -gap * (R.T @ n)
        rate = None
        if with_rate:
            rate = np.zeros(6)
            if self.feedforward != 0.0:
                # n = s nh / |nh|, nh = z x (B - A): dn/dt = (I - n n^T) (s z x dAB) / |nh|
                ab = B - A
                r = float(np.hypot(ab[0], ab[1]))
                dnh = np.cross(_Z, dB - dA) * (1.0 if self.side == "left" else -1.0)
                dn = (dnh - n * float(n @ dnh)) / r
                dgap = -(float(dn @ CA) - float(n @ dA))
                rate[:3] = (-self.feedforward) * (R.T @ (dgap * n + gap * dn))
        return 0.5 * gap * gap, g, d, rate

    def side_rate(self, ctx: StepContext) -> tuple[float, Array, float] | None:
        """``d`` (m), and ``d_dot = J @ v + c`` for a camera-frame twist ``v``: ``J`` (6,)
        (``(R_wc^T n, 0)``) and ``c`` (m/s, the line's own motion); None when the line
        is vertical (no plane)."""
        A, dA = self.a.motion(ctx.world, ctx.t)
        B, dB = self.b.motion(ctx.world, ctx.t)
        n = side_normal(A, B, self.side)
        if n is None:
            return None
        CA = ctx.T_wc[:3, 3] - A
        ab = B - A
        r = float(np.hypot(ab[0], ab[1]))
        dnh = np.cross(_Z, dB - dA) * (1.0 if self.side == "left" else -1.0)
        dn = (dnh - n * float(n @ dnh)) / r
        J = np.zeros(6)
        J[:3] = ctx.T_wc[:3, :3].T @ n
        return float(n @ CA), J, float(dn @ CA) - float(n @ dA)

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The 180-degree rule as a hard row for the ``qp`` solver: a velocity damper
        ``d_dot >= -DAMPER_SPEED d / (margin + DAMPER_REACH)`` while ``d`` is within
        ``margin + DAMPER_REACH`` of the plane, so that the camera never crosses it
        (``d >= 0``) whatever the costs below ask. Rows ``G v <= upper`` (1, 6) or none.

        Under a braking curve (``ctx.brake``) the row is ``d_dot >= -v_brake(d)``
        (:mod:`shotkit.tasks.braking`), within a reach of at least ``s_brake(max_speed)``;
        under a jerk bound (``ctx.brake.dt``) the acceleration-aware row of
        :func:`~shotkit.tasks.braking.damper_upper`, within a reach where the camera, as
        fast as it approaches and accelerating toward the line, still stops; and a camera
        already across the line (``d < 0``) is brought back no faster than its jerk allows
        (:class:`~shotkit.tasks.secondary.BandReach`).
        """
        got = self.side_rate(ctx)
        reach = self.margin + DAMPER_REACH
        b = ctx.brake
        if b is not None and b.max_speed is not None:
            reach = max(reach, brake_distance(b.max_speed, b.accel, b.jerk))
        if got is not None and b is not None and b.dt is not None and ctx.v_prev is not None:
            # the row starts where a camera approaching as it does, and accelerating
            # toward the line as much as it may, still stops
            u = -float(got[1] @ np.asarray(ctx.v_prev, dtype=np.float64)[:6]) - got[2]
            s = stop_distance(np.array([max(u, 0.0) + b.accel * b.dt]), np.array([b.accel]),
                              b.accel, b.jerk)  # fmt: skip
            reach = max(reach, float(s[0]))
        if got is None or got[0] >= reach:
            return Inequalities(np.zeros((0, 6)), np.zeros(0))
        d, J, c = got
        if b is not None:
            G = -J[None, :]
            up = damper_upper(G, np.array([d]), c, b, ctx.v_prev)
            back = band_reach(ctx) if d < 0.0 else None
            if back is not None:
                # across the line already (a camera started on the wrong side): brought
                # back as its jerk allows, not asked for a jump (0.94 m/s at the first
                # step of an over-the-shoulder walk started on the other side)
                up = np.maximum(up, back.bound(G))
            return Inequalities(G, up, DAMPER)
        return Inequalities(-J[None, :], np.array([DAMPER_SPEED * d / reach + c]), DAMPER)

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value (m^2), gradient (6,) camera frame (m), metric ``side_distance``."""
        h, g, d, rate = self._terms(ctx, with_rate=True)
        return cost_eval(h, g, {"side_distance": d}, rate)

    def rate(self, ctx: StepContext) -> Twist:
        """Explicit time derivative (6,) of the gradient, from the line's own motion.

        ``-feedforward R_wc^T (d gap/dt n + gap dn/dt)`` with ``gap = margin - d`` (zero
        outside the barrier), the camera held still.
        """
        rate = self._terms(ctx, with_rate=True)[3]
        assert rate is not None
        return rate
