"""Occlusion avoidance (Marchand & Courty 2000, eq. 12-13): keep occluders off the target.

In normalized image coordinates, with ``P`` the image of the target point and ``delta_i``
the signed image distance from ``P`` to occluder ``i``'s image (negative when covered;
:mod:`~shotkit.constraints.silhouette` finds it)::

    h = alpha/2 * sum_i s_i * phi(delta_i)

with ``phi`` the paper's bell ``exp(-beta delta^2)`` moved ``delta_0`` (``inner``) inside
the occluder, continued along its tangent inside and cut off C^1 far away, and ``s_i`` a
depth gate on the occluder's nearest vertex. The derivation of ``phi``, of the occluder
images and of the gradient is in ``docs/occlusion.md``.

Metrics: ``occluded`` (1 when a target point is covered by an occluder in front of it),
``occlusion_margin`` (the smallest signed image distance ``P - O_i`` over occluders in
front of the target, negative when covered, capped at ``d_c``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from shotkit.constraints.common import check_refs, ref_point, select_objects, split_ref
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
from shotkit.tasks.secondary import CostEval, StepContext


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
    alpha : float
        Amplitude (dimensionless; the weight of the cost scales it further).
    beta : float
        Sharpness (1 / normalized image units squared); the bell falls to 1/e over an
        image distance of ``1/sqrt(beta)``.
    inner : float, optional
        ``delta_0`` (normalized image units) the bell is moved inside the occluder;
        default ``1/sqrt(2 beta)``; 0 for the paper's profile.
    cutoff : float
        ``e_c`` in (0, 1): relative level under which the exponential is cut off.
    behind : bool
        True: occluders behind the target count as well (no depth gate).
    margin : float
        Width (m) of the depth gate.
    name : str
    """

    def __init__(
        self,
        world: World,
        targets: Sequence[str],
        occluders: Sequence[str] | None = None,
        *,
        exclude: Iterable[str] = (),
        alpha: float = 1.0,
        beta: float = 30.0,
        inner: float | None = None,
        cutoff: float = 1e-3,
        behind: bool = False,
        margin: float = 0.05,
        name: str = "avoid_occlusions",
    ) -> None:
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
        skip = [split_ref(r)[0] for r in self.targets]
        self.occluders = tuple(
            n for n in select_objects(world, occluders, (*skip, *exclude), name) if n not in skip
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
        placement = (None, self.images.origins(T_wc, ctx.t, ctx.world))
        R_cw = T_wc[:3, :3].T
        for ref in self.targets:
            P_c = R_cw @ (ref_point(ctx.world, ref, ctx.t) - T_wc[:3, 3])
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
                occluded = max(occluded, float(np.any(c.inside & front)))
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
        "alpha": spec.alpha,
        "beta": spec.beta,
        "inner": spec.inner,
        "cutoff": spec.cutoff,
        "behind": spec.behind,
        "margin": spec.margin,
        "name": name or spec.name or spec.kind,
    }


__all__ = [
    "Z_NEAR",
    "ImageContacts",
    "OccluderImages",
    "OcclusionAvoidance",
    "build",
    "depth_rows",
    "occlusion_options",
    "point_rows",
]
