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
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from shotkit.constraints.common import MotionBatch, smoothstep, smoothstep_slope
from shotkit.features.point import point_interaction
from shotkit.geometry.broadphase import SphereIndex
from shotkit.geometry.types import Array, Index, Pose
from shotkit.scene.world import World

#: Near plane (m): occluder parts closer to the camera plane than this are clipped.
Z_NEAR = 0.01
#: From this many static occluders on, a k-d tree over their bounding spheres picks the
#: candidates of the bounding-sphere cull (below it one pass over all is cheaper;
#: benchmarks/bench_scale.py). The same occluders pass the same test either way.
INDEX_FROM = 3000
#: The tree is used only for image reaches ``d_c`` below this (rad): the cone of the cull
#: must stay narrower than a half space.
_INDEX_MAX_DC = 1.4
#: Balls covering the cone of the cull, one per piece of its axis.
_CONE_PIECES = 8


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


class _Faces(NamedTuple):
    """The polytopes of selected occluders against the camera (:meth:`_faces_of`).

    ``nv`` (k,) vertices per occluder; ``le`` (edges,) each edge's owner (position in
    the selection); ``sv``, ``sf`` (k,) the start of each occluder's vertices and faces;
    ``Vo`` (vertices, 3) the vertices (object frames); ``FE`` (faces,) the face offsets;
    ``E``, ``EF`` (edges, 2) each edge's vertex rows and face rows; ``fc``, ``fd``
    (faces,) each face normal against the camera centre and the viewing ray (object
    frame); ``z`` (vertices,) each vertex's depth (camera frame, m).
    """

    nv: Index
    le: Index
    sv: Index
    sf: Index
    Vo: Array
    FE: Array
    E: Index
    EF: Index
    fc: Array
    fd: Array
    z: Array


def _silhouette_edges(
    fa: _Faces, front: NDArray[np.bool_], R: Array, tc: Array, k: int
) -> tuple[Array, Array, Array, Array, Index] | None:
    """The silhouette edges of ``k`` occluders (an edge between a face turned to the
    camera, ``front``, and one turned away; none of an occluder the camera is inside),
    clipped at the near plane: ``(A, B, za, zb, owner)``, their ends (camera frame, m),
    depths and owners; None when no edge is left."""
    # a camera inside an occluder has no face turned toward it: skip that occluder
    outside = np.logical_or.reduceat(front, fa.sf)
    sil = front[fa.EF[:, 0]] != front[fa.EF[:, 1]]
    if not outside.all():
        sil &= outside[fa.le]
    owner = fa.le[sil]
    if owner.size == 0:
        return None
    if k == 1:
        AB = fa.Vo[fa.E[sil]] @ R[0].T + tc[0]
    else:
        AB = np.matmul(fa.Vo[fa.E[sil]], R[owner].transpose(0, 2, 1)) + tc[owner][:, None]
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
    return A, B, za, zb, owner


def _nearest_points(
    p: Array, edges: tuple[Array, Array, Array, Array, Index], k: int
) -> tuple[Index, Array, Array, Array]:
    """Per occluder the silhouette point nearest to the image point ``p`` (2,):
    ``(grp, O, Z_O, dist)``, the occluders' positions in the selection (g,), the points
    (g, 2) (normalized image coordinates), their depths (g,) (m) and distances to ``p``
    (g,)."""
    A, B, za, zb, owner = edges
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
    return grp, O, Z_O, dist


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
    index_from : int, optional
        Number of static occluders from which a :class:`SphereIndex` (k-d tree) picks the
        candidates of the cull (never with ``behind``: the cull then has no depth bound).
    """

    def __init__(
        self,
        world: World,
        occluders: Sequence[str],
        *,
        d_c: float,
        behind: bool,
        margin: float,
        index_from: int | None = None,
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
        self._bc_zero = not bool(self._bc.any())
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
        # broad phase over the static occluders' bounding spheres (world), see _cone_rows
        static = np.setdiff1d(np.arange(n), self._moving).astype(np.int64)
        self._static = static
        self._broad: SphereIndex | None = None
        if (
            static.size >= (INDEX_FROM if index_from is None else index_from)
            and not self.behind
            and self.d_c < _INDEX_MAX_DC
        ):
            self._broad = SphereIndex(
                self._c[static] + self._bc[static],
                self._br[static],
                1.0 / (1.0 - math.sin(self.d_c)),
            )

    @property
    def indexed(self) -> bool:
        """True when a k-d tree picks the cull's candidates (callers then need not place
        every occluder: :meth:`contacts` places the candidates itself)."""
        return self._broad is not None

    # -- geometry at one step

    def _placement(self, T_wc: Pose, t: float, world: World | None) -> tuple[Array, Array]:
        """Occluder rotations ``R_co`` (n, 3, 3) and origins ``t_co`` (n, 3), camera frame."""
        R_cw = T_wc[:3, :3].T
        return np.matmul(R_cw, self._R), self.origins(T_wc, t, world)

    def _cone_rows(self, T_wc: Pose, P_c: Array) -> Index | None:
        """Occluders (sorted) that may pass the cull of :meth:`contacts` for ``P_c``: the
        static ones the tree returns and every moving one; None when no bound holds.

        A sphere (centre ``b``, radius ``r``, camera frame) passes when it is in front of
        ``Z_P + r`` in depth and within ``d_c + asin(r / |b|)`` of the ray ``u`` to ``P``.
        Its distance ``p`` to the ray's line is then at most ``|b| sin d_c + r``, so
        ``p <= s tan d_c + r / (1 - sin d_c)`` with ``s`` its abscissa along ``u``
        (``0 <= s <= |b|``; nearer than ``r / cos d_c`` to the camera otherwise, which the
        same bound covers). A centre farther than ``K`` lies within ``theta_P + d_c +
        asin(r_max / K)`` of the optical axis (``r <= r_max``: the tree's spheres, larger
        ones are always returned), hence ``|b| < D`` (see the code). The cone ``s in [0,
        D]`` is covered by balls, one per piece of the axis. Derivation: docs/occlusion.md.
        """
        index = self._broad
        assert index is not None
        Z_P = float(P_c[2])
        norm_p = math.sqrt(float(P_c @ P_c))
        sin_dc = math.sin(self.d_c)
        r_max = index._r_max * (1.0 - sin_dc)  # the radii, without the factor
        base = math.acos(min(1.0, Z_P / norm_p)) + self.d_c
        if base >= 0.5 * math.pi:
            return None
        K = (Z_P + r_max) / math.cos(base)
        gamma = base + math.asin(min(1.0, r_max / K))
        if gamma >= 0.5 * math.pi:
            return None
        D = (Z_P + r_max) / math.cos(gamma)  # >= K: beyond D no centre passes
        pieces = _CONE_PIECES
        h = 0.5 * D / pieces
        s_mid: Array = (2.0 * np.arange(pieces, dtype=np.float64) + 1.0) * h
        radii: Array = h + (s_mid + h) * math.tan(self.d_c)
        u_w = T_wc[:3, :3] @ (P_c / norm_p)
        found = self._static[index.near_balls(T_wc[:3, 3] + s_mid[:, None] * u_w, radii)]
        if self._moving.size:
            found = np.concatenate([found, self._moving])
        return np.sort(found)

    def _origins_of(self, rows: Index, T_wc: Pose, t: float, world: World | None) -> Array:
        """Origins ``t_co`` (k, 3) (camera frame) of the occluders ``rows`` (sorted, every
        moving occluder among them)."""
        c = self._c[rows]
        if self._moving.size:
            at = np.searchsorted(rows, self._moving)
            if world is not None and world is not self.world:
                c[at] = [world.pose(self.occluders[k], t)[:3, 3] for k in self._moving]
            else:
                c[at] = self._motions.positions(t)
        R_cw = T_wc[:3, :3].T
        return (c - T_wc[:3, 3]) @ R_cw.T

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
        rows = None if self._broad is None else self._cone_rows(T_wc, P_c)
        R_cw = T_wc[:3, :3].T
        if rows is not None:  # the tree's candidates only
            R_co, t_co = None, self._origins_of(rows, T_wc, t, world)
            b = t_co + self._bc[rows] @ R_cw.T
            br = self._br[rows]
        else:
            if placement is None:
                R_co, t_co = None, self.origins(T_wc, t, world)
            else:
                R_co, t_co = placement
            # bounding-sphere centres, camera frame (the origins when every centre is:
            # adding zeros could only turn a -0 coordinate into +0, which no comparison,
            # norm or angle below tells apart)
            b = t_co if self._bc_zero else t_co + self._bc @ R_cw.T
            br = self._br
        keep = b[:, 2] + br > Z_NEAR
        if not self.behind:
            keep &= b[:, 2] - br < Z_P
        if active is not None:
            keep &= active if rows is None else active[rows]
        nb = np.sqrt((b * b).sum(1))
        nb_safe = np.maximum(nb, 1e-300)
        pn = P_c / math.sqrt(float(P_c @ P_c))
        cosang = (b @ pn) / nb_safe
        ang = np.arccos(np.minimum(np.maximum(cosang, -1.0), 1.0))
        ang_r = np.arcsin(np.minimum(br / nb_safe, 1.0))
        keep &= (nb <= br) | (ang - ang_r < self.d_c)
        at = keep.nonzero()[0]
        if at.size == 0:
            return None
        sel = at if rows is None else rows[at]
        R_sel = np.matmul(R_cw, self._R[sel]) if R_co is None else R_co[sel]
        return self._contacts_of(sel, R_sel, t_co[at], P_c)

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

    def _faces_of(self, sel: Index, R: Array, tc: Array, p: Array) -> _Faces:
        """The polytopes of the occluders ``sel`` (k,) posed by ``R`` (k, 3, 3), ``tc``
        (k, 3) (camera frame), against the camera centre and the viewing ray through the
        image point ``p`` (2,) (:class:`_Faces`)."""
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
        return _Faces(nv, le, sv, sf, Vo, FE, E, EF, fc, fd, z)

    def _contacts_of(self, sel: Index, R: Array, tc: Array, P_c: Array) -> ImageContacts | None:
        """The contacts of the occluders ``sel`` (k,) posed by ``R`` (k, 3, 3) and ``tc``
        (k, 3) (camera frame) with the target point ``P_c`` (3,) (camera frame, m): per
        occluder whose silhouette is in front of the near plane, the nearest silhouette
        point to P's image, whether P is covered, the depth gate (None: no silhouette)."""
        Z_P = float(P_c[2])
        p = P_c[:2] / Z_P
        k = sel.size
        fa = self._faces_of(sel, R, tc, p)
        front = fa.fc > fa.FE  # the camera is on the outer side of the face plane
        edges = _silhouette_edges(fa, front, R, tc, k)
        if edges is None:
            return None
        grp, O, Z_O, dist = _nearest_points(p, edges, k)
        # is P covered? the viewing ray t (x, y, 1) against every face plane of the polytope
        den = fa.fd
        tt = (fa.FE - fa.fc) / np.where(den == 0.0, 1.0, den)
        enter = np.where(den < 0.0, tt, -np.inf)
        leave = np.where(den > 0.0, tt, np.where((den == 0.0) & front, -np.inf, np.inf))
        t_in = np.maximum.reduceat(enter, fa.sf)[grp]
        t_out = np.minimum.reduceat(leave, fa.sf)[grp]
        inside = (t_in <= t_out) & (t_out > Z_NEAR)
        dist = np.where(inside, -dist, dist)
        gate, slope, near = self._depth_gate(fa, grp, Z_P, R, tc)
        return ImageContacts(sel[grp], O, Z_O, inside, dist, gate, slope, near)

    def _depth_gate(
        self, fa: _Faces, grp: Index, Z_P: float, R: Array, tc: Array
    ) -> tuple[Array, Array, Array]:
        """The depth gate of the occluders ``grp`` (positions in the selection) on their
        nearest vertex against the target's depth ``Z_P`` (m): ``(gate, slope, near)``,
        (g,), (g,) 1/m and (g, 3) the nearest vertex (camera frame; only its depth
        unless the gate's slope is not 0)."""
        z, sv, nv, Vo = fa.z, fa.sv, fa.nv, fa.Vo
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
        return gate, slope, near
