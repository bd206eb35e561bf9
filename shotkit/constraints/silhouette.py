"""Occluders' images near a target's image: silhouettes of convex polytopes, in the camera.

Each occluder is replaced once by a convex polytope that contains it (its shape's
``polytope()``). The image of a convex polytope seen from outside is the convex polygon
bounded by its projected *silhouette edges* (edges between a face turned toward the camera
and one turned away), so the point ``O`` of the occluder's image closest to the target's
image ``P`` is the closest point of those projected segments, and ``P`` is covered exactly
when the viewing ray through ``P`` pierces the polytope in front of the camera (a slab
test over its faces). Parts behind the plane ``Z = Z_NEAR`` are clipped off the silhouette
edges. An occluder that contains the camera is skipped (a collision, for the obstacle
cost). See ``docs/occlusion.md`` for the whole construction and the depth gate.

Used by :class:`~shotkit.constraints.occlusion.OcclusionAvoidance`, which turns the
contacts into a cost.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.constraints.common import MotionBatch, smoothstep, smoothstep_slope
from shotkit.features.point import point_interaction
from shotkit.geometry.types import Array, Index, Pose
from shotkit.scene.world import World

#: Near plane (m): occluder parts closer to the camera plane than this are clipped.
Z_NEAR = 0.01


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


class OccluderImages:
    """Occluders as polytopes, ready for image-contact queries against a target point.

    Parameters
    ----------
    world : World
        The scene (shapes, static poses and motions are read once here).
    occluders : sequence of str
        Object names.
    d_c : float
        Image distance (normalized units) beyond which an occluder is culled.
    behind : bool
        True: occluders behind the target count as well (no depth gate).
    margin : float
        Width (m) of the depth gate.
    """

    def __init__(
        self, world: World, occluders: Sequence[str], *, d_c: float, behind: bool, margin: float
    ) -> None:
        self.world = world
        self.occluders = tuple(occluders)
        self.d_c = float(d_c)
        self.behind = bool(behind)
        self.margin = float(margin)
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
        return np.matmul(R_cw, self._R), self.origins(T_wc, t, world)

    def origins(self, T_wc: Pose, t: float, world: World | None) -> Array:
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
            R_co, t_co = None, self.origins(T_wc, t, world)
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
        nb_safe = np.maximum(nb, 1e-300)
        pn = P_c / math.sqrt(float(P_c @ P_c))
        cosang = (b @ pn) / nb_safe
        ang = np.arccos(np.minimum(np.maximum(cosang, -1.0), 1.0))
        ang_r = np.arcsin(np.minimum(br / nb_safe, 1.0))
        keep &= (nb <= br) | (ang - ang_r < self.d_c)
        sel = keep.nonzero()[0]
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
            if float(x.min(initial=math.inf)) >= 1.0:  # all well in front: s = 1, ds = 0
                gate = np.ones(grp.size)
                slope = np.zeros(grp.size)
            else:
                gate = smoothstep(x)
                slope = smoothstep_slope(x) / self.margin
                for j in slope.nonzero()[0]:  # rare: the nearest vertex's X, Y as well
                    lo = int(sv[grp[j]])
                    hi = lo + int(nv[grp[j]])
                    near[j] = R[grp[j]] @ Vo[lo + int(np.argmin(z[lo:hi]))] + tc[grp[j]]
        return ImageContacts(sel[grp], O, Z_O, inside, dist, gate, slope, near)
