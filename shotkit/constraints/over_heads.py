"""Over the heads: in a framed group, the camera cranes up before a member hides another.

Members of a group at eye level hide each other whenever one walks between the camera
and another, and no sideways move undoes that between people at nearly one distance
(metres of travel per degree of parallax). Seen from higher, a nearer body drops below
the farther heads. These rows (solver ``qp``, the ``cinematic`` profile, one set per
group) ask for the height at which every target sphere clears the bodies in front of
it, now and over the next :data:`PREVIEW` seconds of the members' scripted walks, and,
with a start height, keep the camera near it when no head needs more. Derivation and
measurements: ``docs/over_heads.md``.

For target ``i`` (centre height ``z_i``, radius ``r``, horizontal distance ``d_i``) and
member ``j``'s body (top ``z_j``, horizontal radius ``rho_j``) at ``d_j < d_i`` on
nearly the same bearing, the sight line from a camera at height ``h`` to the sphere's
bottom passes over the body when::

    h >= ((z_j + MARGIN) d_i - (z_i - r) d_j) / (d_i - d_j)

The need ``h(tau)`` of a preview time is the largest over the pairs, faded out with the
bearing gap and past :data:`MAX_ELEVATION` (continuous in time). Rows on the height rate
``z_dot = R_wc[2] . v_lin``::

    z_dot >= min(max_tau (h(tau) - z) / (tau - t + LEAD), RISE_SPEED)
    z_dot >= (ref - HOLD - z) / HOLD_TIME
    z_dot <= max((cap - z) / HOLD_TIME, -CRANE_SPEED),   cap = max(ref + HOLD, h + MARGIN)

with ``ref`` the start's height plus the group's change of height. They are framing rows
(category ``SIGHT``): the motion limits and safety come first, and the run says when
they gave way.

Metric ``over_heads``: the height (m) still missing now, ``max(h(t) - z, 0)`` over the
pairs of weight 1 (a body in front of a head, where a rise helps).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from shotkit.constraints.common import GroupRows, TargetSphere
from shotkit.geometry.types import Array
from shotkit.scene.world import World
from shotkit.tasks.qp import SIGHT, Inequalities
from shotkit.tasks.secondary import StepContext

#: How far ahead (s) the members' walks are looked at, and the step of the preview.
PREVIEW = 2.0
PREVIEW_STEP = 0.25
#: Time (s) a rise may arrive after it is needed (the rate's denominator at ``tau = t``).
LEAD = 0.5
#: Clearance (m) kept between a body's top and a sight line, and around a sphere.
MARGIN = 0.05
#: Half height (m) of the band the camera keeps about its start's height (following
#: the group's height) when no head needs it higher, and the time (s) it comes back in.
HOLD = 0.25
HOLD_TIME = 1.0
#: Fastest rise asked for (m/s) and fastest descent asked for back to the band (m/s).
RISE_SPEED = 2.0
CRANE_SPEED = 1.0
#: Share of the acceleration bound a step's descent may change the height rate by (a
#: rise may use all of it: it is late otherwise).
DESCENT_SHARE = 0.5
#: Bearing gap (in widths of the overlap) at which a pair's weight has faded to 0.
FADE = 2.0
#: Steepest look down on a target (deg) a rise may ask for.
MAX_ELEVATION = 35.0


def _body(world: World, name: str) -> tuple[Array, float, float]:
    """``(offset (3,), top, rho)``: the body's bound centre minus its origin (world
    axes), its top above the origin and its horizontal radius (m), from the shape's
    bound at t = 0 (motions translate)."""
    b = world.obj(name).shape.bounds()
    R = world.pose(name, 0.0)[:3, :3]
    half = np.full(3, b.half[0]) if b.sphere else np.abs(R) @ np.asarray(b.half)
    off = R @ np.asarray(b.centre, dtype=np.float64)
    return off, float(off[2] + half[2]), float(max(half[0], half[1]))


class OverHeads(GroupRows):
    """Height rows that keep a group's target spheres over the other members' bodies.

    Parameters
    ----------
    world : World
    targets, name
        As :class:`~shotkit.constraints.common.GroupRows`'s.
    start : float or None
        The camera's start height (world z, m): the band it keeps when no head needs it
        higher (following the group's height). None: no band, only the rise.
    """

    def __init__(
        self,
        world: World,
        targets: Sequence[TargetSphere],
        name: str = "over_heads",
        start: float | None = None,
    ) -> None:
        super().__init__(targets, name)
        self.start = start
        self.bodies = {m: _body(world, m) for m in self.members if world.obj(m).visible}
        self._tan = math.tan(math.radians(MAX_ELEVATION))
        # motions translate: each target point's offset from its object's origin is fixed
        self._offsets = [world.pose(o, 0.0)[:3, :3] @ p for o, p, _ in self.targets]
        # a target on a turning object: its point carried by the object's poses instead
        self._turning = [world.turns(o) for o, _, _ in self.targets]
        self._objects = tuple(dict.fromkeys([*self.bodies, *self.members]))
        self._centre_z0 = float(
            np.mean(
                [
                    world.pose(o, 0.0)[2, 3] + d[2]
                    for (o, _, _), d in zip(self.targets, self._offsets, strict=True)
                ]
            )
        )

    def _needed(self, ctx: StepContext) -> tuple[Array, Array, Array, float]:
        """Preview times (k,) s; per pair of a target and a body and per time, the height
        (p, k) m that clears the body and the pair's weight (p, k) in [0, 1] (0: the body
        is not in front of the sphere, or no rise within the steepest look down helps);
        the target spheres' mean centre height now (m)."""
        taus = ctx.t + PREVIEW_STEP * np.arange(round(PREVIEW / PREVIEW_STEP) + 1)
        C = ctx.T_wc[:3, 3]
        paths = {o: ctx.world.path(o, taus) for o in self._objects}
        heights, weights = [], []
        centre = 0.0
        for (obj, p, r), offset, turns in zip(
            self.targets, self._offsets, self._turning, strict=True
        ):
            if turns:
                T = ctx.world.poses(obj, taus)
                P = T[:, :3, :3] @ p + T[:, :3, 3]
            else:
                P = paths[obj] + offset  # (k, 3)
            centre += float(P[0, 2]) / len(self.targets)
            dp = P[:, :2] - C[:2]
            d_i = np.hypot(dp[:, 0], dp[:, 1])
            b_i = np.arctan2(dp[:, 1], dp[:, 0])
            for m, (off, top, rho) in self.bodies.items():
                if m == obj:
                    continue
                Q = paths[m] + off
                dq = Q[:, :2] - C[:2]
                d_j = np.hypot(dq[:, 0], dq[:, 1])
                sep = np.abs(np.angle(np.exp(1j * (b_i - np.arctan2(dq[:, 1], dq[:, 0])))))
                wide = (r + MARGIN) / np.maximum(d_i, 1e-6) + rho / np.maximum(d_j, 1e-6)
                # 1 while the body is in front of the sphere, 0 from FADE x that width
                w = np.clip((FADE - sep / wide) / (FADE - 1.0), 0.0, 1.0)
                z_low = P[:, 2] - r
                h = ((paths[m][:, 2] + top + MARGIN) * d_i - z_low * d_j) / np.maximum(
                    d_i - d_j, 1e-9
                )
                # past the steepest look down no rise helps: the weight fades over the
                # next half of that height
                h_max = P[:, 2] + self._tan * d_i
                w = w * np.clip(1.0 - (h - h_max) / (0.5 * (h_max - z_low)), 0.0, 1.0)
                w = np.where((d_j < d_i - MARGIN) & (d_j > rho), w, 0.0)
                heights.append(np.minimum(h, h_max))
                weights.append(w)
        k = taus.size
        H = np.array(heights).reshape(-1, k)
        W = np.array(weights).reshape(-1, k)
        return taus, H, W, centre

    def _row(self, ctx: StepContext) -> tuple[float | None, float | None, float]:
        """``(least z_dot, largest z_dot m/s, height missing now m)``; None: no bound.

        Each pair enters by its weight ``w``: its rise rate ``w * need + (1 - w) * base``
        (``base`` the band's own lower rate, else ``-RISE_SPEED``) and its ceiling
        ``ref + HOLD + w * (h + MARGIN - ref - HOLD)``: the bounds are continuous in time.
        """
        taus, H, W, centre = self._needed(ctx)
        z = float(ctx.T_wc[2, 3])
        on = W > 0.0
        lows: list[float] = []
        high = None
        base = -RISE_SPEED
        if self.start is not None:
            ref = self.start + centre - self._centre_z0
            base = (ref - HOLD - z) / HOLD_TIME
            lows.append(base)
            roof = ref + HOLD
            cap = roof + float((W * np.maximum(H + MARGIN - roof, 0.0)).max(initial=0.0))
            high = max((cap - z) / HOLD_TIME, -CRANE_SPEED)
        if on.any():
            rate = (H - z) / (taus - ctx.t + LEAD)[None, :]
            lows.append(float((W * rate + (1.0 - W) * base)[on].max()))
        low = min(max(lows), RISE_SPEED) if lows else None
        b = ctx.brake
        if b is not None and b.dt is not None and math.isfinite(b.accel):
            # ask no more change of the height rate in a step than the acceleration bound
            # allows (the first step starts at rest): the rows then rarely give way
            v = np.zeros(3) if ctx.v_prev is None else np.asarray(ctx.v_prev, dtype=np.float64)
            zdot = float(ctx.T_wc[2, :3] @ v[:3])
            if high is not None:
                high = max(high, zdot - DESCENT_SHARE * b.accel * b.dt)
            if low is not None:
                low = min(low, zdot + b.accel * b.dt)
        if low is not None and high is not None:
            low = min(low, high)
        full = W[:, 0] >= 1.0  # a body in front of a head now, where a rise helps
        missing = float(np.maximum(H[full, 0] - z, 0.0).max(initial=0.0))
        return low, high, missing

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """Rows on the world height rate ``R_wc[2] v_lin``: at least ``low``, at most
        ``high`` (each when set)."""
        low, high, _ = ctx.memoized((id(self), "row"), lambda: self._row(ctx))
        G, upper = [], []
        if low is not None:
            G.append(np.concatenate([-ctx.T_wc[2, :3], np.zeros(3)]))
            upper.append(-low)
        if high is not None:
            G.append(np.concatenate([ctx.T_wc[2, :3], np.zeros(3)]))
            upper.append(high)
        if not G:
            return Inequalities(np.zeros((0, 6)), np.zeros(0), SIGHT)
        return Inequalities(np.array(G), np.array(upper), SIGHT)

    def metrics(self, ctx: StepContext) -> dict[str, float]:
        """``over_heads``: the height (m) still missing now."""
        return {"over_heads": ctx.memoized((id(self), "row"), lambda: self._row(ctx))[2]}
