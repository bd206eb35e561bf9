"""Occlusion avoidance (Marchand & Courty 2000, eq. 12-13): keep occluders off the target.

Cost
----
In normalized image coordinates, with ``P`` the image of the target point (an object's
origin or anchor) and ``O_i`` the point of occluder ``i``'s image closest to ``P``::

    h = alpha/2 * sum_i s_i * phi(delta_i)

where ``delta_i`` is the *signed* image distance: ``||P - O_i||`` when ``P`` is outside
the occluder's image, ``-||P - O_i||`` when covered (``O_i`` is then the nearest point of
the image's boundary). The paper's profile is ``phi = exp(-beta delta^2)``; its slope
vanishes at ``delta = 0``, so a target on the edge of an occluder feels no push and a
covered one (distance 0 to the occluder) none either. Here:

- outside (``delta >= 0``), ``phi = exp(-beta (delta + delta_0)^2)``: the paper's bell
  moved ``delta_0`` inside the occluder (``inner``, default ``1/sqrt(2 beta)``, the
  bell's inflection, where its slope is steepest), so the push is strongest at the edge
  instead of vanishing there. ``inner = 0`` gives the paper's formula outside.
- inside (``delta < 0``), ``phi`` continues along its tangent at the edge,
  ``phi(0) - phi'(0) |delta|``: growing with the depth of the occlusion, with the same
  slope at every depth, so the descent moves ``P`` toward the nearest edge — the
  shortest way out — and across it (with ``inner = 0`` the inside is flat, as in the
  paper: no push).
- far (``(delta + delta_0)^2 >= w_c``, ``w_c = -ln(cutoff)/beta``) the bell is cut off
  C^1: with ``w = (delta + delta_0)^2``, ``exp(-beta w)`` becomes
  ``exp(-beta w) - e_c + beta e_c (w - w_c)``, which vanishes with its slope at ``w_c``
  (``e_c = cutoff``, default 1e-3; the shift changes ``h`` by at most ``e_c``). Occluders
  whose image is farther than ``d_c = sqrt(w_c) - delta_0`` from ``P`` drop out without
  a jump, which is what makes the culling below exact.

``phi`` is C^1 in ``delta`` everywhere; ``delta`` itself is C^1 across the edge (its
gradient is the outward normal of the image on both sides).

Occluder images
---------------
Each occluder is replaced once by a convex polytope that contains it: a box is itself;
a cylinder a circumscribed prism (24 sides); a sphere the hull of 64 Fibonacci points
scaled to contain the sphere (<= 7 % larger); a plane rectangle a 1 mm slab; a mesh the
convex hull of its vertices. The image of a convex polytope seen from outside is the
convex polygon bounded by its projected *silhouette edges* (edges between a face turned
toward the camera and one turned away), so ``O_i`` is the closest point of those
projected segments to ``P``, and ``P`` is inside the image exactly when the viewing ray
through ``P`` pierces the polytope in front of the camera (a slab test over its faces).
Parts behind the plane ``Z = z_near`` (1 cm) are clipped off the silhouette edges; the
cut face itself is not added (it projects far outside the image). An occluder that
contains the camera is skipped (that is a collision, for the obstacle cost).

Gradient
--------
``O_i`` is the image of a 3-D point ``M_i`` of the silhouette edge ``A B`` (depth from
the perspective-correct interpolation ``1/Z_M = (1-u)/Z_A + u/Z_B``). Under camera
motion ``O_i`` moves as ``M_i`` does, plus a slide along the edge, which is orthogonal
to ``P - O_i`` and does not change ``||P - O_i||`` to first order (at a vertex ``M_i`` is
the vertex). So ``d||P - O_i||^2/dt = 2 (P - O_i)^T (L_P - L_Oi) v`` with the point
interaction matrices at their own depths (``Z_P`` and ``Z_M``) — the different depths
are what lets a translation uncover the target — hence
``d delta_i/dt = (P - O_i)^T (L_P - L_Oi) v / delta_i`` on both sides of the edge, and::

    g = alpha/2 * sum_i [ s_i phi'(delta_i)/delta_i (L_P - L_Oi)^T (P - O_i)
                          + phi(delta_i) s_i'(Delta_i) (J_Z(P) - J_Z(V_near,i)) / margin ]

with ``J_Z(X, Y, Z) = (0, 0, -1, -Y, X, 0)`` the rate of a fixed point's depth and
``V_near,i`` the occluder's nearest vertex. With ``inner = 0`` and no cut-off,
``phi'(delta)/delta = -2 beta exp(-beta delta^2)`` and the first term is the paper's
eq. 13, ``-alpha beta exp(-beta ||P - O||^2) (L_P - L_O)^T (P - O)``. The gradient is
exact for the polytope ``h`` (tested against finite differences); it is undefined only
where the closest point jumps between edges (a set of measure zero).

Moving occluders and targets are placed at ``ctx.t``; the gradient is with respect to the
camera motion only.

Metrics: ``occluded`` (1 when a target point is covered by an occluder in front of it),
``occlusion_margin`` (the smallest signed image distance ``P - O_i`` over occluders in
front of the target, negative when covered, capped at ``d_c``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import Field

from shotkit.constraints.common import (
    Index,
    MotionBatch,
    check_refs,
    ref_point,
    select_objects,
    smoothstep,
    smoothstep_slope,
    split_ref,
)
from shotkit.features.point import point_interaction
from shotkit.geometry.types import Array, Pose
from shotkit.scene.polytope import Polytope, polytope_from_points
from shotkit.scene.world import World
from shotkit.spec.common import Float, Length, Name, NonNegative, Positive, Ref, Strict
from shotkit.tasks.secondary import CostEval, StepContext

#: Near plane (m): occluder parts closer to the camera plane than this are clipped.
Z_NEAR = 0.01


# ----------------------------------------------------------------------------- helpers


def point_rows(x: Array, y: Array, Z: Array) -> Array:
    """Point interaction matrices (k, 2, 6) of image points ``x, y`` (k,) at depths ``Z``."""
    return point_interaction(x, y, Z).reshape(-1, 2, 6)


def depth_rows(P: Array) -> Array:
    """Rates ``dZ/dt = J @ v`` (k, 6) of the depths of fixed camera-frame points (k, 3)."""
    J = np.zeros((P.shape[0], 6))
    J[:, 2] = -1.0
    J[:, 3] = -P[:, 1]
    J[:, 4] = P[:, 0]
    return J


def _ranges(starts: Index, counts: Index) -> Index:
    """Concatenated ``arange(s, s + c)`` for each start and count (int arrays)."""
    total = int(counts.sum())
    offs = np.cumsum(counts) - counts
    return np.arange(total) - np.repeat(offs - starts, counts)


def _group_argmin(values: Array, groups: Index) -> tuple[Index, Index]:
    """For each group id present in ``groups`` (k,): the group id and the index of its minimum."""
    order = np.lexsort((values, groups))
    g = groups[order]
    first = np.ones(g.size, dtype=bool)
    first[1:] = g[1:] != g[:-1]
    return g[first], order[first]


@dataclass(frozen=True)
class ImageContacts:
    """Per processed occluder, for one target: where its image is closest to ``P``.

    Attributes
    ----------
    occluder : (k,) int
        Index into the cost's ``occluders``.
    O : (k, 2)
        Closest image point (normalized coordinates).
    Z_O : (k,)
        Depth (m) of the 3-D point of the occluder that projects to ``O``.
    inside : (k,) bool
        ``P`` is covered by the occluder's image.
    dist : (k,)
        Signed image distance ``||P - O||`` (negative when inside).
    gate : (k,), gate_slope : (k,)
        Depth gate ``s`` and ``ds/dDelta`` (1/m).
    near : (k, 3)
        Nearest vertex of the occluder (camera frame), for the gate derivative.
    """

    occluder: Index
    O: Array
    Z_O: Array
    inside: Index
    dist: Array
    gate: Array
    gate_slope: Array
    near: Array


# ----------------------------------------------------------------------------- the cost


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
        self._build()

    # -- precomputation

    def _build(self) -> None:
        objs = [self.world.obj(n) for n in self.occluders]
        polys = [o.shape.polytope() for o in objs]
        self.polytopes = tuple(polys)
        n = len(objs)
        T0 = [self.world.pose(o.name, 0.0) for o in objs]
        self._R = np.array([T[:3, :3] for T in T0], dtype=np.float64).reshape(n, 3, 3)
        self._c = np.array([T[:3, 3] for T in T0], dtype=np.float64).reshape(n, 3)
        self._bc = np.einsum(
            "nij,nj->ni", self._R, np.array([p.centre for p in polys]).reshape(n, 3)
        )
        self._br = np.array([p.radius for p in polys], dtype=np.float64)
        self._moving = np.array(
            [k for k, o in enumerate(objs) if self.world.is_moving(o.name)], dtype=np.int64
        )
        self._motions = MotionBatch(self.world, [objs[k].name for k in self._moving])
        nv = np.array([p.vertices.shape[0] for p in polys], dtype=np.int64)
        nf = np.array([p.normals.shape[0] for p in polys], dtype=np.int64)
        ne = np.array([p.edges.shape[0] for p in polys], dtype=np.int64)
        self._nv, self._nf, self._ne = nv, nf, ne
        self._v0 = np.concatenate([[0], np.cumsum(nv)[:-1]]).astype(np.int64)
        self._f0 = np.concatenate([[0], np.cumsum(nf)[:-1]]).astype(np.int64)
        self._e0 = np.concatenate([[0], np.cumsum(ne)[:-1]]).astype(np.int64)
        cat = np.concatenate
        self._V = cat([p.vertices for p in polys]) if n else np.zeros((0, 3))
        self._FN = cat([p.normals for p in polys]) if n else np.zeros((0, 3))
        self._FE = cat([p.offsets for p in polys]) if n else np.zeros(0)
        self._E = cat([p.edges for p in polys]) if n else np.zeros((0, 2), dtype=np.int64)
        self._EF = cat([p.edge_faces for p in polys]) if n else np.zeros((0, 2), dtype=np.int64)
        self._gather_key: bytes | None = None
        self._gathered: tuple = (None, None, ())

    # -- geometry at one step

    def _placement(self, T_wc: Pose, t: float, world: World | None) -> tuple[Array, Array]:
        """Occluder rotations ``R_co`` (n, 3, 3) and origins ``t_co`` (n, 3), camera frame."""
        R_cw = T_wc[:3, :3].T
        return np.matmul(R_cw, self._R), self._origins(T_wc, t, world)

    def _origins(self, T_wc: Pose, t: float, world: World | None) -> Array:
        """Occluder origins ``t_co`` (n, 3), camera frame."""
        c = self._c
        if self._moving.size:
            c = c.copy()
            if world is not None and world is not self.world:
                c[self._moving] = [world.pose(self.occluders[k], t)[:3, 3] for k in self._moving]
            else:
                c[self._moving] = self._motions.positions(t)
        R_cw = T_wc[:3, :3].T
        return (c - T_wc[:3, 3]) @ R_cw.T

    def contacts(
        self,
        T_wc: Pose,
        t: float,
        P_c: Array,
        world: World | None = None,
        active: Index | None = None,
        placement: tuple[Array | None, Array] | None = None,
    ) -> ImageContacts | None:
        """Closest image points of the occluders near the target point ``P_c`` (3,) (camera).

        Occluders are culled first by bounding spheres: behind the camera, behind the
        target (unless ``behind``), or farther than ``d_c`` from ``P`` in the image (the
        image distance is at least the angle between the viewing rays). ``active``
        (n,) bool restricts the occluders further. ``placement``: ``(R_co, t_co)`` from
        :meth:`_placement` (``R_co`` may be None: only the kept occluders' rotations are
        then computed). None when nothing is left.
        """
        n = len(self.occluders)
        Z_P = float(P_c[2])
        if n == 0 or Z_P <= Z_NEAR:
            return None
        if placement is None:
            R_co, t_co = None, self._origins(T_wc, t, world)
        else:
            R_co, t_co = placement
        R_cw = T_wc[:3, :3].T
        b = t_co + self._bc @ R_cw.T  # bounding-sphere centres, camera frame
        br = self._br
        keep = b[:, 2] + br > Z_NEAR
        if not self.behind:
            keep &= b[:, 2] - br < Z_P
        if active is not None:
            keep &= active
        nb = np.sqrt((b * b).sum(1))
        pn = P_c / math.sqrt(float(P_c @ P_c))
        cosang = (b @ pn) / np.maximum(nb, 1e-300)
        ang = np.arccos(np.minimum(np.maximum(cosang, -1.0), 1.0))
        ang_r = np.arcsin(np.minimum(br / np.maximum(nb, 1e-300), 1.0))
        keep &= (nb <= br) | (ang - ang_r < self.d_c)
        sel = np.flatnonzero(keep)
        if sel.size == 0:
            return None
        R_sel = np.matmul(R_cw, self._R[sel]) if R_co is None else R_co[sel]
        return self._contacts_of(sel, R_sel, t_co[sel], P_c)

    def _gather(self, sel: Index) -> tuple[Any, ...]:
        """Index structures of the occluders ``sel`` (k > 1), memoized for the last ``sel``.

        Returns ``(lv, le, sv, sf, Vo, FN, FE, E, EF)``: owner (position in ``sel``) of
        each vertex and edge, start of each occluder's vertices and faces, the vertices,
        face normals and offsets (object frames), edges (vertex rows) and edge faces
        (face rows). The selection changes rarely from one step to the next.
        """
        key = sel.tobytes()
        if self._gather_key == key:
            return self._gathered[2]
        k = sel.size
        nv, nf, ne = self._nv[sel], self._nf[sel], self._ne[sel]
        lv = np.arange(k).repeat(nv)
        lf = np.arange(k).repeat(nf)
        le = np.arange(k).repeat(ne)
        sv = np.cumsum(nv) - nv
        sf = np.cumsum(nf) - nf
        gf = _ranges(self._f0[sel], nf)
        ge = _ranges(self._e0[sel], ne)
        out = (
            lv,
            le,
            sv,
            sf,
            self._V[_ranges(self._v0[sel], nv)],
            self._FN[gf],
            self._FE[gf],
            self._E[ge] + sv[le][:, None],
            self._EF[ge] + sf[le][:, None],
        )
        self._gather_key = key
        self._gathered = (key, lf, out)
        return out

    def _contacts_of(self, sel: Index, R: Array, tc: Array, P_c: Array) -> ImageContacts | None:
        Z_P = float(P_c[2])
        p = P_c[:2] / Z_P
        k = sel.size
        nv, nf, ne = self._nv[sel], self._nf[sel], self._ne[sel]
        # camera centre and the viewing ray through P, in each occluder's frame
        Rt = R.transpose(0, 2, 1)
        c_o = -np.einsum("nij,nj->ni", Rt, tc)
        d_o = Rt[:, :, 0] * p[0] + Rt[:, :, 1] * p[1] + Rt[:, :, 2]
        if k == 1:
            i = int(sel[0])
            v0, f0, e0 = int(self._v0[i]), int(self._f0[i]), int(self._e0[i])
            Vo = self._V[v0 : v0 + int(nv[0])]
            FN = self._FN[f0 : f0 + int(nf[0])]
            FE = self._FE[f0 : f0 + int(nf[0])]
            fc = FN @ c_o[0]
            fd = FN @ d_o[0]
            E = self._E[e0 : e0 + int(ne[0])]
            EF = self._EF[e0 : e0 + int(ne[0])]
            le = np.zeros(E.shape[0], dtype=np.int64)
            sf = sv = np.zeros(1, dtype=np.int64)
            z = Vo @ R[0, 2] + tc[0, 2]
        else:
            lv, le, sv, sf, Vo, FN, FE, E, EF = self._gather(sel)
            lf = self._gathered[1]
            cols = FN @ np.vstack([c_o, d_o]).T  # (faces, 2k): every face against every frame
            fc = cols[np.arange(lf.size), lf]
            fd = cols[np.arange(lf.size), lf + k]
            z = (Vo @ R[:, 2].T)[np.arange(lv.size), lv] + tc[lv, 2]
        front = fc > FE  # the camera is on the outer side of the face plane
        # a camera inside an occluder has no face turned toward it: skip that occluder
        outside = np.logical_or.reduceat(front, sf)
        sil = front[EF[:, 0]] != front[EF[:, 1]]
        if not outside.all():
            sil &= outside[le]
        owner = le[sil]
        if owner.size == 0:
            return None
        if k == 1:
            AB = Vo[E[sil]] @ R[0].T + tc[0]
        else:
            AB = np.matmul(Vo[E[sil]], R[owner].transpose(0, 2, 1)) + tc[owner][:, None]
        A, B = AB[:, 0], AB[:, 1]
        za, zb = A[:, 2], B[:, 2]
        if owner.size == 0:
            return None
        if min(float(za.min()), float(zb.min())) <= Z_NEAR:  # clip at the near plane
            vis = (za > Z_NEAR) | (zb > Z_NEAR)
            A, B, za, zb, owner = A[vis], B[vis], za[vis], zb[vis], owner[vis]
            if owner.size == 0:
                return None
            ta = np.where(za < Z_NEAR, (Z_NEAR - za) / np.where(za < Z_NEAR, zb - za, 1.0), 0.0)
            tb = np.where(zb < Z_NEAR, (Z_NEAR - zb) / np.where(zb < Z_NEAR, za - zb, 1.0), 0.0)
            A, B = A + ta[:, None] * (B - A), B + tb[:, None] * (A - B)
            za, zb = A[:, 2], B[:, 2]
        pa = A[:, :2] / za[:, None]
        ab = B[:, :2] / zb[:, None] - pa
        w = p - pa
        l2 = (ab * ab).sum(1)
        u = (w * ab).sum(1) / np.maximum(l2, 1e-300)
        u = np.minimum(np.maximum(u, 0.0), 1.0)
        q = w - u[:, None] * ab  # P - O
        d2 = (q * q).sum(1)
        if k == 1:
            grp = np.zeros(1, dtype=np.int64)
            best = np.array([int(np.argmin(d2))])
        else:
            grp, best = _group_argmin(d2, owner)
        ub = u[best]
        O = p - q[best]
        Z_O = 1.0 / ((1.0 - ub) / za[best] + ub / zb[best])
        dist = np.sqrt(d2[best])
        # is P covered? the viewing ray t (x, y, 1) against every face plane of the polytope
        den = fd
        tt = (FE - fc) / np.where(den == 0.0, 1.0, den)
        enter = np.where(den < 0.0, tt, -np.inf)
        leave = np.where(den > 0.0, tt, np.where((den == 0.0) & front, -np.inf, np.inf))
        t_in = np.maximum.reduceat(enter, sf)[grp]
        t_out = np.minimum.reduceat(leave, sf)[grp]
        inside = (t_in <= t_out) & (t_out > Z_NEAR)
        dist = np.where(inside, -dist, dist)
        # depth gate on the nearest vertex
        zmin = np.minimum.reduceat(z, sv)[grp]
        near = np.zeros((grp.size, 3))
        near[:, 2] = zmin
        if self.behind:
            gate = np.ones(grp.size)
            slope = np.zeros(grp.size)
        else:
            x = (Z_P - zmin) / self.margin
            gate = smoothstep(x)
            slope = smoothstep_slope(x) / self.margin
            for j in np.flatnonzero(slope):  # rare: the nearest vertex's X, Y as well
                lo = int(sv[grp[j]])
                hi = lo + int(nv[grp[j]])
                near[j] = R[grp[j]] @ Vo[lo + int(np.argmin(z[lo:hi]))] + tc[grp[j]]
        return ImageContacts(sel[grp], O, Z_O, inside, dist, gate, slope, near)

    # -- cost

    def profile(self, delta: float) -> tuple[float, float]:
        """``phi(delta)`` and ``dphi/ddelta`` of a signed image distance (module docstring)."""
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
        placement = (None, self._origins(T_wc, ctx.t, ctx.world))
        R_cw = T_wc[:3, :3].T
        for ref in self.targets:
            P_c = R_cw @ (ref_point(ctx.world, ref, ctx.t) - T_wc[:3, 3])
            c = self.contacts(T_wc, ctx.t, P_c, ctx.world, active, placement)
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


class AvoidOcclusionsSpec(Strict):
    """Keep occluders off the target's image (paper eq. 12-13)."""

    kind: Literal["avoid_occlusions"]
    name: Name | None = None
    weight: Positive = Field(1.0, description="gain of the secondary motion (1/s)")
    targets: list[Ref] = Field(min_length=1, description="target points: object or object.anchor")
    occluders: list[Name] | None = Field(
        None, description="object names (default: all but the targets and the ground)"
    )
    alpha: Positive = Field(1.0, description="amplitude of the cost")
    beta: Positive = Field(30.0, description="sharpness: 1/e over an image distance 1/sqrt(beta)")
    inner: NonNegative | None = Field(
        None, description="shift of the bell inside the occluder (default 1/sqrt(2 beta); 0: paper)"
    )
    cutoff: Float = Field(1e-3, gt=0, lt=1, description="relative level of the cut-off")
    behind: bool = Field(False, description="also react to occluders behind the target")
    margin: Length = Field(0.05, description="width (m) of the depth gate")


def build(
    spec: AvoidOcclusionsSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
) -> OcclusionAvoidance:
    """The cost described by ``spec`` (its ``weight`` is left to the caller).

    ``task_objects`` (the primary task's objects) are left out of the default occluders.

    Raises
    ------
    ValueError
        A target or occluder is not in ``world``.
    """
    return OcclusionAvoidance(
        world, spec.targets, spec.occluders, **occlusion_options(spec, task_objects, name)
    )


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
    "AvoidOcclusionsSpec",
    "ImageContacts",
    "OcclusionAvoidance",
    "Polytope",
    "build",
    "depth_rows",
    "point_rows",
    "polytope_from_points",
]
