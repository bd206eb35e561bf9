"""Members' line of sight: in a framed group, no member's body covers another's target.

A group framed by its image box draws the camera along any direction that meets its
size, and a member walking towards the camera then hides the one behind: the box
shrinks, the camera closes in, and the near member hides more (the zoo's
``group_spread``). These rows (solver ``qp``, the ``cinematic`` profile, one set per
group) keep each target sphere's image off the other members' images.

For target ``i`` (centre ``P``, radius ``r``, camera frame) and member ``j`` in front
of it (the depth gate of :mod:`~shotkit.constraints.silhouette`), ``delta`` is the
signed image distance from ``P``'s image to ``j``'s silhouette (normalized units,
negative when covered) and ``e = delta - r / Z_P - SAFETY`` the gap left between the
target's disc and ``j``'s image. Within ``REACH`` of it the camera's own part of the
gap's rate (the scene still) is bounded, a velocity damper::

    J v >= -SPEED * e / REACH     (0 < e < REACH)
    J v >= 0                      (e <= 0: the camera never hides it more)

with ``J v = q^T (L_P - L_O) v - d rho/dt``, ``q = (P - O) / delta`` (the line-of-sight
rows of :mod:`~shotkit.constraints.occlusion`) and ``rho = r / Z_P``. The members' own
motion is left out: ``v = 0`` always meets the rows, so they never ask what the camera
cannot do. Asking it to take back what the walkers' parallax hides (between members at
nearly one depth, metres of travel) left the rows infeasible for a second, giving way
and holding in turn: the camera nodded at 1.3 Hz (``group_spread_0``). Nor is a covered
target pushed out: from a huddle the way out is overhead (``group_spread_3`` flew over
it, the horizon undefined). They are framing rows (category ``SIGHT``): they give way
before clearance and the horizon, and the run reports it ("the sight rows gave way").

Metric ``member_sight``: the least ``e`` over the pairs in front (normalized units,
``REACH`` when none is near).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from shotkit.constraints.common import GroupRows, TargetSphere
from shotkit.constraints.silhouette import OccluderImages, depth_rows, point_rows
from shotkit.geometry.types import Array
from shotkit.scene.world import World
from shotkit.tasks.qp import SIGHT, Inequalities
from shotkit.tasks.secondary import StepContext

#: Image gap (normalized units) from where a damper row starts.
REACH = 0.12
#: Fastest closing rate (normalized units/s) at ``REACH``.
SPEED = 0.25
#: Image gap (normalized units) kept between a target's disc and another member.
SAFETY = 0.005


class MemberSight(GroupRows):
    """Hard rows keeping every group target's image off the other members' images: the
    ``targets`` and ``name`` of :class:`~shotkit.constraints.common.GroupRows` in the
    scene ``world``."""

    def __init__(
        self,
        world: World,
        targets: Sequence[TargetSphere],
        name: str = "member_sight",
    ) -> None:
        super().__init__(targets, name)
        self._images: list[OccluderImages | None] = []
        for obj, _, _ in self.targets:
            others = [m for m in self.members if m != obj and world.obj(m).visible]
            self._images.append(
                OccluderImages(world, others, d_c=2.0 * REACH + 0.5, behind=False, margin=0.05)
                if others
                else None
            )

    def _pairs(self, ctx: StepContext) -> list[tuple[Array, float]]:
        """``(J (6,), e)`` per target and member in front within ``REACH``: the gap and
        its rate ``J v`` under a camera twist (the scene still)."""
        T_wc, t = ctx.T_wc, ctx.t
        R_cw = T_wc[:3, :3].T
        out: list[tuple[Array, float]] = []
        for (obj, p_o, radius), images in zip(self.targets, self._images, strict=True):
            if images is None:
                continue
            T_wo = ctx.world.pose(obj, t)
            P_w = T_wo[:3, :3] @ p_o + T_wo[:3, 3]
            P_c = R_cw @ (P_w - T_wc[:3, 3])
            ZP = float(P_c[2])
            if ZP <= radius + 1e-3:
                continue
            c = images.contacts(T_wc, t, P_c, ctx.world)
            if c is None:
                continue
            x, y = float(P_c[0]) / ZP, float(P_c[1]) / ZP
            L_P = point_rows(np.array([x]), np.array([y]), np.array([ZP]))[0]
            rho = radius / ZP
            # e = delta - rho: rho = r / Z grows as the camera nears (d rho = -rho / Z dZ)
            J_rho = -rho / ZP * depth_rows(P_c[None, :])[0]
            for j in range(c.occluder.size):
                d = float(c.dist[j])
                e = d - rho - SAFETY
                if c.gate[j] <= 0.0 or e >= REACH or abs(d) < 1e-9:
                    continue
                ox, oy, Zo = float(c.O[j, 0]), float(c.O[j, 1]), float(c.Z_O[j])
                q = np.array([x - ox, y - oy]) / d
                L_O = point_rows(np.array([ox]), np.array([oy]), np.array([Zo]))[0]
                out.append((q @ (L_P - L_O) - J_rho, e))
        return out

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """Rows ``G v <= upper`` (m, 6): ``-J v <= SPEED max(e, 0) / REACH``."""
        pairs = ctx.memoized((id(self), "pairs"), lambda: self._pairs(ctx))
        if not pairs:
            return Inequalities(np.zeros((0, 6)), np.zeros(0), SIGHT)
        G = np.array([-J for J, _ in pairs])
        upper = np.array([SPEED * max(e, 0.0) / REACH for _, e in pairs])
        return Inequalities(G, upper, SIGHT)

    def metrics(self, ctx: StepContext) -> dict[str, float]:
        """``member_sight``: the least gap ``e`` (normalized units) over the pairs near."""
        pairs = ctx.memoized((id(self), "pairs"), lambda: self._pairs(ctx))
        return {"member_sight": min((e for _, e in pairs), default=REACH)}
