"""Closest points on shapes to a query point, and signed distances to their surfaces.

Everything is in metres. A shape is placed by its rotation ``R`` (3, 3) (object frame to
world) and centre ``c`` (3,) (its object origin in the world): shotkit shapes are centred
on their origin (a cylinder's axis and a plane's normal along the object's z). The
functions take stacked arrays of ``n`` shapes of one kind and a query point ``q`` (3,),
and return a :class:`Closest` with, per shape,

- ``point`` (n, 3): the closest point of the shape's *surface* to ``q`` (world);
- ``distance`` (n,): signed distance from ``q`` to the surface, positive outside,
  0 on the surface, negative inside a solid (box, sphere, closed cylinder, closed mesh);
  a plane rectangle (no inside) and an open mesh give unsigned distances;
- ``normal`` (n, 3): the unit gradient of the signed distance at ``q`` (world), i.e. the
  direction in which ``q`` moves away from the surface fastest: ``(q - point) / d``
  outside, the outward normal of the nearest face inside or on the surface.

Solid inside means "closest point of the boundary"; the closest point of the solid itself
would be ``q``, which is useless for pushing a camera out.

Meshes: :class:`MeshGeometry` precomputes per-triangle data once; its query culls the
triangles whose bounding sphere is farther than the best upper bound, then runs the exact
point-triangle test (Ericson, *Real-Time Collision Detection*, 5.1.5) on the few left.
Inside/outside of a closed (watertight) mesh is decided by ray parity (three rays, majority),
only when ``q`` is inside the mesh's bounding box.

:class:`ShapeSet` groups named scene objects by shape kind with their static arrays ready;
moving objects get their position refreshed at each query (motions translate only, so
their rotation never changes).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from shotkit.constraints.common import MotionBatch
from shotkit.geometry.types import Array, Pose, Vec3
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    MeshShape,
    PlaneShape,
    SceneObject,
    Shape,
    SphereShape,
    World,
)

_TINY = 1e-12


class Closest(NamedTuple):
    """Closest surface points ``point`` (n, 3), signed ``distance`` (n,), ``normal`` (n, 3).

    All world frame, metres.
    """

    point: Array
    distance: Array
    normal: Array


def _to_local(q: Vec3, R: Array, c: Array) -> Array:
    """Query point in each object frame: ``R_i^T (q - c_i)`` (n, 3)."""
    return np.einsum("nji,nj->ni", R, q - c)


def _to_world(P: Array, R: Array, c: Array) -> Array:
    return np.einsum("nij,nj->ni", R, P) + c


def _rotate(D: Array, R: Array) -> Array:
    return np.einsum("nij,nj->ni", R, D)


def _safe_unit(v: Array, fallback: Array) -> tuple[Array, Array]:
    """Rows of ``v`` (n, 3) normalized, ``fallback`` (n, 3) where a row is ~0; and norms."""
    n = np.sqrt(np.einsum("ni,ni->n", v, v))
    ok = n > _TINY
    out = np.where(ok[:, None], v / np.where(ok, n, 1.0)[:, None], fallback)
    return out, n


# ----------------------------------------------------------------------------- primitives


def closest_on_spheres(q: Vec3, centres: Array, radii: Array) -> Closest:
    """Spheres of ``centres`` (n, 3) and ``radii`` (n,) (world)."""
    q = np.asarray(q, dtype=np.float64)
    v = q - centres
    up = np.broadcast_to(np.array([0.0, 0.0, 1.0]), v.shape)
    u, r = _safe_unit(v, up)
    return Closest(centres + radii[:, None] * u, r - radii, u)


def closest_on_boxes(q: Vec3, R: Array, centres: Array, half: Array) -> Closest:
    """Oriented boxes: rotations ``R`` (n, 3, 3), ``centres`` (n, 3), half sides ``half`` (n, 3)."""
    q = np.asarray(q, dtype=np.float64)
    ql = _to_local(q, R, centres)
    clamped = np.minimum(np.maximum(ql, -half), half)
    off = ql - clamped
    d_out = np.sqrt(np.einsum("ni,ni->n", off, off))
    outside = d_out > 0.0
    # inside (or on the surface): leave through the nearest face
    gap = half - np.abs(ql)
    k = np.argmin(gap, axis=1)
    rows = np.arange(ql.shape[0])
    sgn = np.where(ql[rows, k] < 0.0, -1.0, 1.0)
    p_in = ql.copy()
    p_in[rows, k] = sgn * half[rows, k]
    n_in = np.zeros_like(ql)
    n_in[rows, k] = sgn
    point = np.where(outside[:, None], clamped, p_in)
    normal = np.where(outside[:, None], off / np.where(outside, d_out, 1.0)[:, None], n_in)
    dist = np.where(outside, d_out, -gap[rows, k])
    return Closest(_to_world(point, R, centres), dist, _rotate(normal, R))


def closest_on_cylinders(
    q: Vec3, R: Array, centres: Array, radii: Array, half_heights: Array
) -> Closest:
    """Closed (capped) cylinders along each object's z: ``radii`` (n,), ``half_heights`` (n,)."""
    q = np.asarray(q, dtype=np.float64)
    ql = _to_local(q, R, centres)
    n = ql.shape[0]
    xy = ql[:, :2]
    rho = np.sqrt(np.einsum("ni,ni->n", xy, xy))
    radial = np.where(
        (rho > _TINY)[:, None], xy / np.where(rho > _TINY, rho, 1.0)[:, None], [1.0, 0.0]
    )
    z = ql[:, 2]
    outside = (rho > radii) | (np.abs(z) > half_heights)
    # outside: clamp radius and height
    p_out = np.empty((n, 3))
    p_out[:, :2] = radial * np.minimum(rho, radii)[:, None]
    p_out[:, 2] = np.minimum(np.maximum(z, -half_heights), half_heights)
    off = ql - p_out
    d_out = np.sqrt(np.einsum("ni,ni->n", off, off))
    # inside: the side or a cap, whichever is nearer
    side_gap = radii - rho
    cap_gap = half_heights - np.abs(z)
    to_side = side_gap < cap_gap
    zs = np.where(z < 0.0, -1.0, 1.0)
    p_in = ql.copy()
    p_in[:, :2] = np.where(to_side[:, None], radial * radii[:, None], xy)
    p_in[:, 2] = np.where(to_side, z, zs * half_heights)
    n_in = np.zeros((n, 3))
    n_in[:, :2] = np.where(to_side[:, None], radial, 0.0)
    n_in[:, 2] = np.where(to_side, 0.0, zs)
    ok = outside & (d_out > 0.0)
    point = np.where(outside[:, None], p_out, p_in)
    normal = np.where(ok[:, None], off / np.where(ok, d_out, 1.0)[:, None], n_in)
    dist = np.where(outside, d_out, -np.minimum(side_gap, cap_gap))
    return Closest(_to_world(point, R, centres), dist, _rotate(normal, R))


def closest_on_rectangles(q: Vec3, R: Array, centres: Array, half_sizes: Array) -> Closest:
    """Plane rectangles in each object's xy plane: ``half_sizes`` (n, 2). Unsigned distance."""
    q = np.asarray(q, dtype=np.float64)
    ql = _to_local(q, R, centres)
    point = np.zeros_like(ql)
    point[:, :2] = np.minimum(np.maximum(ql[:, :2], -half_sizes), half_sizes)
    off = ql - point
    side = np.where(ql[:, 2] < 0.0, -1.0, 1.0)
    fallback = np.zeros_like(ql)
    fallback[:, 2] = side
    normal, d = _safe_unit(off, fallback)
    return Closest(_to_world(point, R, centres), d, _rotate(normal, R))


# ----------------------------------------------------------------------------- triangles


def closest_on_triangles(q: Vec3, A: Array, B: Array, C: Array) -> tuple[Array, Array]:
    """Closest points (m, 3) of triangles ``A, B, C`` (m, 3) to ``q`` (3,), and squared distances.

    Ericson's Voronoi-region test, vectorized over the triangles; degenerate triangles
    (zero area) fall to their edges or vertices.
    """
    q = np.asarray(q, dtype=np.float64)
    ab, ac = B - A, C - A
    ap, bp, cp = q - A, q - B, q - C
    d1 = np.einsum("ni,ni->n", ab, ap)
    d2 = np.einsum("ni,ni->n", ac, ap)
    d3 = np.einsum("ni,ni->n", ab, bp)
    d4 = np.einsum("ni,ni->n", ac, bp)
    d5 = np.einsum("ni,ni->n", ab, cp)
    d6 = np.einsum("ni,ni->n", ac, cp)
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    in_a = (d1 <= 0.0) & (d2 <= 0.0)
    in_b = (d3 >= 0.0) & (d4 <= d3)
    in_ab = (vc <= 0.0) & (d1 >= 0.0) & (d3 <= 0.0)
    in_c = (d6 >= 0.0) & (d5 <= d6)
    in_ac = (vb <= 0.0) & (d2 >= 0.0) & (d6 <= 0.0)
    in_bc = (va <= 0.0) & ((d4 - d3) >= 0.0) & ((d5 - d6) >= 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        den = va + vb + vc
        v_in = vb / den
        w_in = vc / den
    conds = [in_a, in_b, in_ab, in_c, in_ac, in_bc]
    v = np.select(conds, [0.0, 1.0, t_ab, 0.0, 0.0, 1.0 - t_bc], v_in)
    w = np.select(conds, [0.0, 0.0, 0.0, 1.0, t_ac, t_bc], w_in)
    v = np.nan_to_num(v)
    w = np.nan_to_num(w)
    P = A + v[:, None] * ab + w[:, None] * ac
    D = q - P
    return P, np.einsum("ni,ni->n", D, D)


@dataclass(frozen=True, eq=False)
class MeshGeometry:
    """Per-triangle data of a mesh in its object frame, ready for closest-point queries.

    Attributes
    ----------
    A, AB, AC : (m, 3)
        First vertex and edge vectors of each triangle.
    centroid : (m, 3), radius : (m,)
        Bounding sphere of each triangle (centroid, farthest vertex).
    face_normal : (m, 3)
        Unit normals from the winding (right hand); zero for degenerate triangles.
    lo, hi : (3,)
        Bounding box of the vertices.
    closed : bool
        Every edge is shared by exactly two triangles (watertight): distances are signed.
    """

    A: Array
    AB: Array
    AC: Array
    centroid: Array
    radius: Array
    face_normal: Array
    lo: Array
    hi: Array
    closed: bool

    @classmethod
    def from_arrays(cls, vertices: Array, faces: Array) -> MeshGeometry:
        V = np.asarray(vertices, dtype=np.float64)
        F = np.asarray(faces, dtype=np.int64)
        if F.ndim != 2 or F.shape[1] != 3 or F.shape[0] == 0:
            raise ValueError("a mesh needs at least one triangle (faces of shape (m, 3))")
        A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
        cen = (A + B + C) / 3.0
        rad = np.sqrt(
            np.max(
                np.stack([((X - cen) ** 2).sum(1) for X in (A, B, C)], 1),
                axis=1,
            )
        )
        n = np.cross(B - A, C - A)
        nn = np.linalg.norm(n, axis=1)
        n = np.where((nn > _TINY)[:, None], n / np.where(nn > _TINY, nn, 1.0)[:, None], 0.0)
        edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
        _, counts = np.unique(edges, axis=0, return_counts=True)
        used = V[np.unique(F)]
        return cls(
            A, B - A, C - A, cen, rad, n, used.min(0), used.max(0), bool(np.all(counts == 2))
        )

    @classmethod
    def from_shape(cls, shape: MeshShape) -> MeshGeometry:
        return cls.from_arrays(shape.vertices, shape.faces)

    @property
    def n_triangles(self) -> int:
        return int(self.A.shape[0])

    def bounding_sphere(self) -> tuple[Array, float]:
        """Centre (3,) (object frame) and radius of a sphere containing the mesh."""
        c = 0.5 * (self.lo + self.hi)
        pts = np.concatenate([self.A, self.A + self.AB, self.A + self.AC])
        return c, float(np.sqrt(((pts - c) ** 2).sum(1).max()))

    def _inside(self, q: Vec3) -> bool:
        """Ray parity for a closed mesh (three skew rays, majority vote)."""
        if np.any(q < self.lo) or np.any(q > self.hi):
            return False
        votes = 0
        for d in _RAYS:
            pv = np.cross(d, self.AC)
            det = np.einsum("ni,ni->n", self.AB, pv)
            ok = np.abs(det) > 1e-14
            inv = 1.0 / np.where(ok, det, 1.0)
            tv = q - self.A
            u = np.einsum("ni,ni->n", tv, pv) * inv
            qv = np.cross(tv, self.AB)
            v = (qv @ d) * inv
            t = np.einsum("ni,ni->n", self.AC, qv) * inv
            hit = ok & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t > 0.0)
            votes += int(np.count_nonzero(hit)) % 2
        return votes >= 2

    def closest_local(self, q: Vec3) -> tuple[Vec3, float, Vec3]:
        """Closest surface point (3,), signed distance and unit normal, object frame."""
        q = np.asarray(q, dtype=np.float64)
        dc = q - self.centroid
        dcen = np.sqrt(np.einsum("ni,ni->n", dc, dc))
        upper = float((dcen + self.radius).min())
        cand = np.flatnonzero(dcen - self.radius <= upper)
        A = self.A[cand]
        P, d2 = closest_on_triangles(q, A, A + self.AB[cand], A + self.AC[cand])
        k = int(np.argmin(d2))
        p = P[k]
        d = math.sqrt(float(d2[k]))
        inside = self.closed and self._inside(q)
        if d > _TINY:
            nrm = (q - p) / d
            if inside:
                nrm = -nrm
        else:
            nrm = self.face_normal[cand[k]].copy()
        return p, (-d if inside else d), nrm


#: Three skew ray directions for the parity test (generic: unlikely to graze an edge).
_RAYS = (
    np.array([0.5773, 0.5371, 0.6177]),
    np.array([-0.3123, 0.9370, 0.1562]),
    np.array([0.2673, -0.5345, -0.8018]),
)


def closest_on_mesh(q: Vec3, R: Array, c: Vec3, mesh: MeshGeometry) -> Closest:
    """One mesh placed by ``R`` (3, 3), ``c`` (3,): a Closest of one row (1, ...)."""
    ql = R.T @ (np.asarray(q, dtype=np.float64) - c)
    p, d, n = mesh.closest_local(ql)
    return Closest((R @ p + c)[None], np.array([d]), (R @ n)[None])


# ----------------------------------------------------------------------------- any shape


def closest_point(shape: Shape, T_wo: Pose, q: Vec3) -> Closest:
    """Closest point of one shape placed at ``T_wo`` (4, 4) to ``q`` (3,): rows of length 1.

    Convenience for tests and one-off queries (a mesh is preprocessed on every call; use
    :class:`ShapeSet` or :class:`MeshGeometry` in a loop).
    """
    R = T_wo[None, :3, :3]
    c = T_wo[None, :3, 3]
    if isinstance(shape, SphereShape):
        return closest_on_spheres(q, c, np.array([shape.radius], dtype=np.float64))
    if isinstance(shape, BoxShape):
        return closest_on_boxes(q, R, c, 0.5 * np.asarray(shape.extents, dtype=np.float64)[None])
    if isinstance(shape, CylinderShape):
        return closest_on_cylinders(
            q, R, c, np.array([shape.radius]), np.array([0.5 * shape.height])
        )
    if isinstance(shape, PlaneShape):
        return closest_on_rectangles(q, R, c, 0.5 * np.asarray(shape.size, dtype=np.float64)[None])
    if isinstance(shape, MeshShape):
        return closest_on_mesh(q, T_wo[:3, :3], T_wo[:3, 3], MeshGeometry.from_shape(shape))
    raise TypeError(f"unknown shape {shape!r}")


#: Half extent standing for "unbounded" along the unused axis of a cylinder row.
_UNBOUNDED = 1e30


_AXES3 = np.arange(3)


def rounded_box_local(
    ql: Array, half: Array, radius: Array, radial: slice | None = None, want_base: bool = True
) -> tuple[Array, Array, Array | None]:
    """Signed distance kernel shared by boxes, spheres, rectangles and cylinders.

    Every primitive is a *rounded box*: the points within ``radius`` of the box of half
    sides ``half``. A sphere is a box of zero size rounded by its radius, a rectangle a
    box of zero thickness, a box has radius 0. A cylinder is the same 2-D box in the
    coordinates ``(rho, z)`` (radial distance to the axis, height): its rows have
    ``half = (R, inf, H/2)`` and lie in the slice ``radial``.

    Parameters
    ----------
    ql : (n, 3)
        Query point in each object frame.
    half : (n, 3), radius : (n,)
    radial : slice or None
        The rows that are cylinders.
    want_base : bool
        Compute ``base`` (else None).

    Returns
    -------
    dist : (n,)
        Signed distance (positive outside).
    normal : (n, 3)
        Unit gradient of the signed distance, object frame.
    base : (n, 3) or None
        Closest point of the un-rounded box (object frame); the surface point is
        ``base + radius * normal``.
    """
    if radial is not None:
        xr, yr = ql[radial, 0], ql[radial, 1]
        rho = np.sqrt(xr * xr + yr * yr)
        ok = rho > _TINY
        inv = 1.0 / np.where(ok, rho, 1.0)
        ux = np.where(ok, xr * inv, 1.0)
        uy = yr * inv
        q2 = ql.copy()
        q2[radial, 0] = rho
        q2[radial, 1] = 0.0
    else:
        q2 = ql
    sgn = np.copysign(1.0, q2)
    gap = half - np.abs(q2)
    ex = np.maximum(-gap, 0.0)
    d_out = np.sqrt(np.einsum("ij,ij->i", ex, ex))
    outside = d_out > 0.0
    if radial is None and not want_base and outside.all():  # the usual case: all outside
        return d_out - radius, ex * (1.0 / d_out)[:, None] * sgn, None
    k = np.argmin(gap, axis=1)
    gmin = gap.min(axis=1)
    onehot = k[:, None] == _AXES3
    scale = 1.0 / np.where(outside, d_out, 1.0)
    n_loc = np.where(outside[:, None], ex * scale[:, None], onehot) * sgn
    dist = np.where(outside, d_out, -gmin) - radius
    base = None
    if want_base:
        base = np.where(outside[:, None] | ~onehot, q2 - sgn * ex, sgn * half)
    if radial is not None:
        nx = n_loc[radial, 0]
        n_loc[radial, 0], n_loc[radial, 1] = ux * nx, uy * nx
        if base is not None:
            bx = base[radial, 0]
            base[radial, 0], base[radial, 1] = ux * bx, uy * bx
    return dist, n_loc, base


class ShapeSet:
    """Named scene objects ready for vectorized closest-point queries.

    Parameters
    ----------
    world : World
        The scene; shapes, static poses and motions are read once here.
    names : sequence of str
        The objects, in the order results are returned.

    Notes
    -----
    Boxes, spheres, cylinders and plane rectangles go through one vectorized
    :func:`rounded_box_local` pass together; each mesh that can matter gets one culled
    triangle pass. Moving objects (own motion or a moving parent) have their position
    refreshed at each query (motions translate only: rotations stay those at t = 0).
    """

    def __init__(self, world: World, names: Sequence[str]) -> None:
        self.world = world
        self.names = tuple(names)
        prim: list[tuple[int, SceneObject]] = []
        self._meshes: list[tuple[int, SceneObject, MeshGeometry, Array, float]] = []
        for i, n in enumerate(self.names):
            o = world.obj(n)
            if isinstance(o.shape, MeshShape):
                mg = MeshGeometry.from_shape(o.shape)
                bc, br = mg.bounding_sphere()
                self._meshes.append((i, o, mg, bc, br))
            else:
                prim.append((i, o))
        prim.sort(key=lambda io: isinstance(io[1].shape, CylinderShape))  # cylinders last
        m = len(prim)
        self._index = np.array([i for i, _ in prim], dtype=np.int64)
        self._objs = [o for _, o in prim]
        T0 = [world.pose(o.name, 0.0) for o in self._objs]
        self.R = np.array([T[:3, :3] for T in T0], dtype=np.float64).reshape(m, 3, 3)
        self.c = np.array([T[:3, 3] for T in T0], dtype=np.float64).reshape(m, 3)
        self._RT = self.R.transpose(0, 2, 1).reshape(3 * m, 3).copy()
        self._b = np.einsum("nji,nj->ni", self.R, self.c)
        self.half = np.zeros((m, 3))
        self.radius = np.zeros(m)
        n_cyl = 0
        for k, o in enumerate(self._objs):
            s = o.shape
            if isinstance(s, BoxShape):
                self.half[k] = 0.5 * np.asarray(s.extents, dtype=np.float64)
            elif isinstance(s, SphereShape):
                self.radius[k] = s.radius
            elif isinstance(s, CylinderShape):
                self.half[k] = (s.radius, _UNBOUNDED, 0.5 * s.height)
                n_cyl += 1
            elif isinstance(s, PlaneShape):
                self.half[k, :2] = 0.5 * np.asarray(s.size, dtype=np.float64)
            else:  # pragma: no cover - Shape is a closed union
                raise TypeError(f"unknown shape {s!r}")
        self._radial = slice(m - n_cyl, m) if n_cyl else None
        self._moving = np.array(
            [k for k, o in enumerate(self._objs) if world.is_moving(o.name)], dtype=np.int64
        )
        self._motions = MotionBatch(world, [self._objs[k].name for k in self._moving])
        # moving primitives whose rotation is the identity: R^T c is c itself
        self._mov_identity = bool(np.all(self.R[self._moving] == np.eye(3)))
        self._mesh_static = [
            None if world.is_moving(o.name) else world.pose(o.name, 0.0)
            for _, o, _, _, _ in self._meshes
        ]

    def __len__(self) -> int:
        return len(self.names)

    @property
    def n_primitives(self) -> int:
        return len(self._objs)

    def _centres(self, t: float, world: World | None) -> tuple[Array, Array]:
        """Centres (m, 3) and ``R^T c`` (m, 3) of the primitives at ``t``."""
        mov = self._moving
        if not mov.size:
            return self.c, self._b
        c, b = self.c.copy(), self._b.copy()
        if world is not None and world is not self.world:
            pos = np.array([world.pose(self._objs[k].name, t)[:3, 3] for k in mov])
        else:
            pos = self._motions.positions(t)
        c[mov] = pos
        b[mov] = pos if self._mov_identity else np.einsum("nji,nj->ni", self.R[mov], pos)
        return c, b

    def primitive_distances(
        self, q: Vec3, t: float, world: World | None = None, want_base: bool = True
    ) -> tuple[Array, Array, Array | None, Array]:
        """Local results for the non-mesh objects: the fast path of the obstacle cost.

        Returns
        -------
        dist : (m,)
            Signed distances.
        normal : (m, 3)
            Unit signed-distance gradients in each *object* frame (rotate by ``R``).
        base : (m, 3) or None
            Closest points of the un-rounded boxes, object frames (None unless
            ``want_base``).
        centres : (m, 3)
            World centres at ``t``.
        """
        c, b = self._centres(t, world)
        m = self.n_primitives
        ql = (self._RT @ np.asarray(q, dtype=np.float64)).reshape(m, 3) - b
        dist, nrm, base = rounded_box_local(ql, self.half, self.radius, self._radial, want_base)
        return dist, nrm, base, c

    def mesh_poses(self, t: float, world: World | None = None) -> list[Pose]:
        """Poses (4, 4) of the meshes at ``t`` (from ``world`` if given, else the own one)."""
        src = self.world if world is None else world
        return [
            src.pose(o.name, t) if T is None else T
            for (_, o, _, _, _), T in zip(self._meshes, self._mesh_static, strict=True)
        ]

    def closest(
        self, q: Vec3, t: float, world: World | None = None, cull: float = math.inf
    ) -> tuple[Closest, Array]:
        """Closest points of every object to ``q`` (3,) at time ``t``.

        Parameters
        ----------
        q : (3,)
            Query point (world).
        t : float
            Time (s): moving objects are placed at ``t``.
        world : World, optional
            Where to read moving objects' poses (default: the world given at construction).
        cull : float
            Meshes whose bounding sphere is farther than ``cull`` *and* farther than the
            nearest other object are not evaluated exactly.

        Returns
        -------
        Closest
            Rows in the order of ``names``; a culled mesh has the lower bound of its
            distance (bounding sphere) and NaN point and normal.
        exact : (n,) bool
            False for culled meshes.
        """
        q = np.asarray(q, dtype=np.float64)
        n = len(self.names)
        P = np.full((n, 3), np.nan)
        D = np.full(n, np.inf)
        N = np.full((n, 3), np.nan)
        exact = np.ones(n, dtype=bool)
        best = math.inf
        if self.n_primitives:
            dist, nrm, base, c = self.primitive_distances(q, t, world)
            nw = np.einsum("nij,nj->ni", self.R, nrm)
            assert base is not None
            P[self._index] = np.einsum("nij,nj->ni", self.R, base) + c + self.radius[:, None] * nw
            D[self._index] = dist
            N[self._index] = nw
            best = float(dist.min())
        if self._meshes:
            placed = []
            for (i, _, mg, bc, br), T in zip(self._meshes, self.mesh_poses(t, world), strict=True):
                lb = float(np.linalg.norm(T[:3, :3] @ bc + T[:3, 3] - q)) - br
                placed.append((lb, i, T, mg))
            placed.sort(key=lambda x: x[0])
            for lb, i, T, mg in placed:
                if lb > cull and lb > best:
                    D[i] = lb
                    exact[i] = False
                    continue
                res = closest_on_mesh(q, T[:3, :3], T[:3, 3], mg)
                P[i], D[i], N[i] = res.point[0], res.distance[0], res.normal[0]
                best = min(best, float(D[i]))
        return Closest(P, D, N), exact
