"""Occlusion avoidance (Marchand & Courty 2000, eq. 12-13): keep occluders off the target.

In normalized image coordinates, with ``P`` the image of the target point and ``delta_i``
the signed image distance from ``P`` to occluder ``i``'s image (negative when covered;
:mod:`~shotkit.constraints.silhouette` finds it)::

    h = alpha/2 * sum_i s_i * phi(delta_i)

with ``phi`` the paper's bell ``exp(-beta delta^2)`` moved ``delta_0`` (``inner``) inside
the occluder, continued along its tangent inside and cut off C^1 far away, and ``s_i`` a
depth gate on the occluder's nearest vertex. The derivation of ``phi``, of the occluder
images and of the gradient is in ``docs/occlusion.md``.

Line-of-sight damper (solver ``qp``, ``line_of_sight``): for every occluder in front of
a target whose image is nearer than ``reach`` to the target's image but does not cover
it (``0 < delta < reach``), the hard row
``d(delta)/dt >= -xi (delta - delta_s) / (reach - delta_s)``, with
``d(delta)/dt = (P - O)^T (L_P - L_O) v / delta + (P - O)^T (dP/dt - dO/dt)_scene / delta``
(the second term: target and occluder moving with the camera still). A covered target
gets no row: the way out towards the nearest edge may be the way the occluder goes, and
the soft cost is better at letting it pass.

Metrics: ``occluded`` (1 when a target point is covered by an occluder in front of it),
``occlusion_margin`` (the smallest signed image distance ``P - O_i`` over occluders in
front of the target, negative when covered, capped at ``d_c``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.constraints.common import (
    check_refs,
    point_of,
    ref_point,
    ref_velocity,
    select_objects,
    split_ref,
)
from shotkit.constraints.silhouette import (
    Z_NEAR,
    ImageContacts,
    OccluderImages,
    depth_rows,
    point_rows,
)
from shotkit.geometry.types import Array, Pose
from shotkit.scene.world import World
from shotkit.shotfile.constraints import AvoidOcclusionsSpec
from shotkit.tasks.braking import stop_distance, viable_speed
from shotkit.tasks.qp import FRAMING, NO_ROWS, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext


@dataclass(frozen=True)
class Bell:
    """The profile of the occlusion cost's bell around each occluder's image.

    Attributes
    ----------
    alpha : float
        Amplitude (dimensionless; the weight of the cost scales it further).
    beta : float
        Sharpness (1 / normalized image units squared); the bell falls to 1/e over an
        image distance of ``1/sqrt(beta)``.
    inner : float or None
        ``delta_0`` (normalized image units) the bell is moved inside the occluder;
        None: ``1/sqrt(2 beta)``; 0 for the paper's profile.
    cutoff : float
        ``e_c`` in (0, 1): relative level under which the exponential is cut off.
    """

    alpha: float = 1.0
    beta: float = 30.0
    inner: float | None = None
    cutoff: float = 1e-3


@dataclass(frozen=True)
class DepthGate:
    """Which occluders count by depth.

    Attributes
    ----------
    behind : bool
        True: occluders behind the target count as well (no depth gate).
    margin : float
        Width (m) of the depth gate.
    """

    behind: bool = False
    margin: float = 0.05


#: The defaults of :class:`OcclusionAvoidance`'s bell and depth gate.
DEFAULT_BELL = Bell()
DEFAULT_GATE = DepthGate()


class OcclusionAvoidance:
    """Secondary cost that keeps occluders' images away from the target's image.

    Parameters
    ----------
    world : World
        The scene (shapes, static poses and motions are read once here).
    targets : sequence of str
        Target points: ``object`` (its origin) or ``object.anchor``; terms add up.
    occluders : sequence of str, optional
        Object names. Default: every visible object except the targets' objects,
        ``exclude`` and the ground (see :mod:`shotkit.constraints.common`).
    exclude : iterable of str
        Further objects left out of the default.
    bell : Bell
        The bell's amplitude, sharpness, inner offset and cut-off.
    gate : DepthGate
        Whether occluders behind the target count, else the depth gate's width.
    damper : (safety, reach, speed) or None
        Line-of-sight velocity damper of the ``qp`` solver (normalized image units and
        units/s, see the module docstring); ``reach`` must not exceed the cost's reach
        ``d_c`` (occluders farther in the image are culled). None: no rows.
    name : str
    """

    def __init__(
        self,
        world: World,
        targets: Sequence[str],
        occluders: Sequence[str] | None = None,
        *,
        exclude: Iterable[str] = (),
        bell: Bell = DEFAULT_BELL,
        gate: DepthGate = DEFAULT_GATE,
        damper: tuple[float, float, float] | None = None,
        name: str = "avoid_occlusions",
    ) -> None:
        alpha, beta, inner, cutoff = bell.alpha, bell.beta, bell.inner, bell.cutoff
        behind, margin = gate.behind, gate.margin
        if isinstance(targets, str):
            targets = (targets,)
        if not targets:
            raise ValueError("avoid_occlusions needs at least one target")
        check_refs(world, targets, name)
        if not 0.0 < cutoff < 1.0:
            raise ValueError("cutoff must be in (0, 1)")
        if beta <= 0.0 or margin <= 0.0:
            raise ValueError("beta and margin must be positive")
        self.world = world
        self.targets = tuple(targets)
        self._refs = tuple(split_ref(r) for r in self.targets)
        skip = [split_ref(r)[0] for r in self.targets]
        self.occluders = tuple(
            n
            for n in select_objects(world, occluders, (*skip, *exclude), name, role="occluder")
            if n not in skip
        )
        self.alpha = float(alpha)
        self.beta = float(beta)
        self.cutoff = float(cutoff)
        self.inner = 1.0 / math.sqrt(2.0 * beta) if inner is None else float(inner)
        self.w_c = -math.log(cutoff) / beta
        if self.inner < 0.0 or self.inner >= math.sqrt(self.w_c):
            raise ValueError("inner must be in [0, sqrt(-ln(cutoff)/beta))")
        self.d_c = math.sqrt(self.w_c) - self.inner
        w0 = self.inner**2
        e0 = math.exp(-beta * w0)
        self._at_edge = (
            e0 - cutoff + beta * cutoff * (w0 - self.w_c),
            -2.0 * beta * (e0 - cutoff) * self.inner,
        )
        self.behind = bool(behind)
        self.margin = float(margin)
        self.name = name
        self.images = OccluderImages(
            world, self.occluders, d_c=self.d_c, behind=self.behind, margin=self.margin
        )
        if damper is not None:
            safety, reach, _speed = damper
            if not 0.0 <= safety < reach:
                raise ValueError("line_of_sight: safety must be in [0, reach)")
            if reach > self.d_c:
                raise ValueError(
                    f"line_of_sight: reach {reach:g} is beyond the cost's image reach"
                    f" {self.d_c:.3g} (raise beta's reach: a smaller beta or cutoff)"
                )
        self.damper = damper
        self._moving = [k for k, o in enumerate(self.occluders) if world.is_moving(o)]

    # -- line-of-sight damper (solver qp)

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """Rows ``G v <= upper`` (m, 6) of the line-of-sight damper, one per target and
        occluder in front of it nearer than ``reach`` in the image (none without a
        ``damper``)."""
        if self.damper is None or not self.occluders:
            return NO_ROWS
        safety, reach, speed = self.damper
        ib = None if ctx.brake is None else ctx.brake.image
        v_prev = None
        if ib is not None:
            v_prev = np.zeros(6) if ctx.v_prev is None else np.asarray(ctx.v_prev, float)[:6]
            # the rows reach as far as the cost sees: where each applies is below
            reach_rows = self.d_c
        else:
            reach_rows = reach
        T_wc = ctx.T_wc
        R_cw = T_wc[:3, :3].T
        # every occluder placed once for all targets, unless a tree picks the candidates
        placement = (
            None if self.images.indexed else (None, self.images.origins(T_wc, ctx.t, ctx.world))
        )
        rows: list[Array] = []
        upper: list[float] = []
        for ref in self.targets:
            P_w = ref_point(ctx.world, ref, ctx.t)
            P_c = R_cw @ (P_w - T_wc[:3, 3])
            c = self.images.contacts(T_wc, ctx.t, P_c, ctx.world, None, placement)
            if c is None:
                continue
            ZP = float(P_c[2])
            x, y = float(P_c[0]) / ZP, float(P_c[1]) / ZP
            V_P = R_cw @ ref_velocity(ctx.world, ref, ctx.t)
            dP = np.array([(V_P[0] - x * V_P[2]) / ZP, (V_P[1] - y * V_P[2]) / ZP])
            L_P = point_rows(np.array([x]), np.array([y]), np.array([ZP]))[0]
            for j in range(c.occluder.size):
                d = float(c.dist[j])
                if c.gate[j] <= 0.0 or d >= reach_rows or d <= 0.0:
                    continue
                ox, oy, Zo = float(c.O[j, 0]), float(c.O[j, 1]), float(c.Z_O[j])
                q = np.array([x - ox, y - oy]) / d
                L_O = point_rows(np.array([ox]), np.array([oy]), np.array([Zo]))[0]
                J = q @ (L_P - L_O)  # d(delta)/dt per twist
                dO = np.zeros(2)
                k = int(c.occluder[j])
                if k in self._moving:
                    Q_w = T_wc[:3, :3] @ np.array([ox * Zo, oy * Zo, Zo]) + T_wc[:3, 3]
                    xi = ctx.world.twist(self.occluders[k], ctx.t)
                    V_O = R_cw @ (xi[:3] + np.cross(xi[3:], Q_w))
                    dO = np.array([(V_O[0] - ox * V_O[2]) / Zo, (V_O[1] - oy * V_O[2]) / Zo])
                drift = float(q @ (dP - dO))
                if ib is not None and v_prev is not None:
                    # an image-space braking curve: the closing rate u = -J v - drift at
                    # most the viable speed of d - safety, within a reach where the
                    # image, closing as it does and accelerating, still stops
                    acc, jerk = ib.along(-J[None, :])
                    if acc[0] <= 0.0 or jerk[0] <= 0.0:
                        continue
                    u = -float(J @ v_prev) - drift
                    s_stop = stop_distance(np.array([max(u, 0.0) + acc[0] * ib.dt]),
                                           acc, float(acc[0]), float(jerk[0]))  # fmt: skip
                    if d >= max(reach, safety + float(s_stop[0])):
                        continue
                    vs = viable_speed(np.array([d - safety]), np.array([u]), float(acc[0]),
                                      float(jerk[0]), ib.dt)  # fmt: skip
                    up = float(vs[0])
                    if up < u - float(acc[0]) * ib.dt:
                        # no braking the camera has reaches the curve this step (a crate
                        # too fast): the linear damper, as without a jerk bound; the row
                        # gives way either way, and chasing the curve runs the camera off
                        up = speed * (d - safety) / (reach - safety)
                    rows.append(-J)
                    upper.append(up + drift)
                    continue
                # -J v - drift <= speed (d - safety) / (reach - safety)
                rows.append(-J)
                upper.append(speed * (d - safety) / (reach - safety) + drift)
        if not rows:
            return Inequalities(np.zeros((0, 6)), np.zeros(0))
        return Inequalities(np.array(rows), np.array(upper), FRAMING)

    # -- cost

    def profile(self, delta: float) -> tuple[float, float]:
        """``phi(delta)`` and ``dphi/ddelta`` of a signed image distance (docs/occlusion.md)."""
        b, ec, wc, d0 = self.beta, self.cutoff, self.w_c, self.inner
        if delta < 0.0:
            f0, k0 = self._at_edge
            return f0 + k0 * delta, k0
        x = delta + d0
        w = x * x
        if w >= wc:
            return 0.0, 0.0
        ex = math.exp(-b * w)
        return ex - ec + b * ec * (w - wc), -2.0 * b * (ex - ec) * x

    def evaluate(self, ctx: StepContext) -> CostEval:
        return self.evaluate_with(ctx, None)

    def evaluate_with(self, ctx: StepContext, alphas: Array | None) -> CostEval:
        """Value and gradient with per-occluder amplitudes ``alphas`` (n,) (None: ``alpha``).

        Occluders with a zero amplitude are skipped.
        """
        T_wc = ctx.T_wc
        h = 0.0
        g = [0.0] * 6
        occluded = 0.0
        margin = self.d_c
        active = None if alphas is None else alphas > 0.0
        if not self.occluders or (active is not None and not active.any()):
            return CostEval(0.0, np.zeros(6), {"occluded": 0.0, "occlusion_margin": margin})
        # every occluder placed once for all targets, unless a tree picks the candidates
        placement = (
            None if self.images.indexed else (None, self.images.origins(T_wc, ctx.t, ctx.world))
        )
        R_cw = T_wc[:3, :3].T
        for obj, anchor in self._refs:
            P_c = R_cw @ (point_of(ctx.world, obj, anchor, ctx.t) - T_wc[:3, 3])
            c = self.images.contacts(T_wc, ctx.t, P_c, ctx.world, active, placement)
            if c is None:
                continue
            a = [self.alpha] * c.occluder.size if alphas is None else alphas[c.occluder].tolist()
            x, y = float(P_c[0] / P_c[2]), float(P_c[1] / P_c[2])
            ZP, XP, YP = float(P_c[2]), float(P_c[0]), float(P_c[1])
            for j, (ox, oy, Zo, dj, sj, sl, nx, ny) in enumerate(
                zip(
                    c.O[:, 0].tolist(),
                    c.O[:, 1].tolist(),
                    c.Z_O.tolist(),
                    c.dist.tolist(),
                    c.gate.tolist(),
                    c.gate_slope.tolist(),
                    c.near[:, 0].tolist(),
                    c.near[:, 1].tolist(),
                    strict=True,
                )
            ):
                phi, dphi = self.profile(dj)
                if phi == 0.0 and dphi == 0.0:
                    continue
                half_a = 0.5 * a[j]
                h += half_a * sj * phi
                if dj != 0.0 and dphi != 0.0:
                    qx, qy = x - ox, y - oy
                    # (L_P - L_O)^T (P - O) / delta
                    k = half_a * sj * dphi / dj
                    g[0] += k * (-qx / ZP + qx / Zo)
                    g[1] += k * (-qy / ZP + qy / Zo)
                    g[2] += k * ((x * qx + y * qy) / ZP - (ox * qx + oy * qy) / Zo)
                    g[3] += k * (x * y * qx + (1 + y * y) * qy - ox * oy * qx - (1 + oy * oy) * qy)
                    g[4] += k * (-(1 + x * x) * qx - x * y * qy + (1 + ox * ox) * qx + ox * oy * qy)
                    g[5] += k * (y * qx - x * qy - oy * qx + ox * qy)
                if sl != 0.0:
                    kz = half_a * phi * sl  # d gate: J_Z(P) - J_Z(nearest vertex)
                    g[3] += kz * (-(YP - ny))
                    g[4] += kz * (XP - nx)
            front = c.gate > 0.0
            if front.any():
                occluded = max(occluded, float((c.inside & front).any()))
                margin = min(margin, float(c.dist[front].min()))
        return CostEval(h, np.array(g), {"occluded": occluded, "occlusion_margin": margin})


# ----------------------------------------------------------------------------- shot file


def build(
    spec: AvoidOcclusionsSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> OcclusionAvoidance:
    """The cost described by ``spec`` (its ``weight`` is left to the caller).

    ``task_objects`` (the primary task's objects) are left out of the default occluders.

    Raises
    ------
    ValueError
        A target or occluder is not in ``world``.
    """
    targets, occluders = refs_of(spec)
    return OcclusionAvoidance(
        world, targets, occluders, **occlusion_options(spec, task_objects, name)
    )


def refs_of(spec: AvoidOcclusionsSpec) -> tuple[list[str], list[str] | None]:
    """The run-time target references and occluder names of an entry."""
    occluders = None if spec.occluders is None else [r.object for r in spec.occluders]
    return [str(r) for r in spec.targets], occluders


def occlusion_options(
    spec: AvoidOcclusionsSpec, task_objects: Iterable[str] = (), name: str | None = None
) -> dict[str, Any]:
    """Keyword arguments of the occlusion cost taken from a spec (shared by the predictive
    cost, whose spec extends this one)."""
    return {
        "exclude": task_objects,
        "bell": Bell(spec.alpha, spec.beta, spec.inner, spec.cutoff),
        "gate": DepthGate(spec.behind, spec.margin),
        "damper": None
        if spec.line_of_sight is None
        else (spec.line_of_sight.safety, spec.line_of_sight.reach, spec.line_of_sight.speed),
        "name": name or spec.name or spec.kind,
    }


__all__ = [
    "DEFAULT_BELL",
    "DEFAULT_GATE",
    "Z_NEAR",
    "Bell",
    "DepthGate",
    "ImageContacts",
    "OccluderImages",
    "OcclusionAvoidance",
    "build",
    "depth_rows",
    "occlusion_options",
    "point_rows",
]
