"""Closest surface points and signed distances of shapes to a query point.

Everything is in metres. A shape is placed by its rotation ``R`` (3, 3) (object frame to
world) and centre ``c`` (3,) (its object origin in the world): shotkit shapes are centred
on their origin (a cylinder's axis and a plane's normal along the object's z). Results
come as a :class:`Closest` with, per shape,

- ``point`` (n, 3): the closest point of the shape's *surface* to ``q`` (world);
- ``distance`` (n,): signed distance from ``q`` to the surface, positive outside,
  0 on the surface, negative inside a solid (box, sphere, closed cylinder, closed mesh);
  a plane rectangle (no inside) and an open mesh give unsigned distances;
- ``normal`` (n, 3): the unit gradient of the signed distance at ``q`` (world), i.e. the
  direction in which ``q`` moves away from the surface fastest: ``(q - point) / d``
  outside, the outward normal of the nearest face inside or on the surface.

Solid inside means "closest point of the boundary"; the closest point of the solid itself
would be ``q``, which is useless for pushing a camera out.

Two kernels:

- :func:`rounded_box_local`: boxes, spheres, cylinders and plane rectangles, all seen as
  rounded boxes (:class:`RoundedBox`), many at once;
- :class:`MeshGeometry`: per-triangle data of a mesh, precomputed once; its query culls
  the triangles whose bounding sphere is farther than the best upper bound, then runs the
  exact point-triangle test (Ericson, *Real-Time Collision Detection*, 5.1.5) on the few
  left. Inside/outside of a closed (watertight) mesh is decided by ray parity (three
  rays, majority), only when ``q`` is inside the mesh's bounding box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from shotkit.geometry.types import Array, Pose, Vec3

if TYPE_CHECKING:
    from shotkit.scene.shapes import MeshShape

_TINY = 1e-12


class Closest(NamedTuple):
    """Closest surface points ``point`` (n, 3), signed ``distance`` (n,), ``normal`` (n, 3).

    All world frame, metres.
    """

    point: Array
    distance: Array
    normal: Array


class RoundedBox(NamedTuple):
    """A shape as the points within ``radius`` (m) of a box of half sides ``half`` (3,).

    ``radial``: the box lives in the coordinates ``(rho, z)`` of a cylinder (distance to
    the object's z axis, height); ``half[1]`` is then unused (``UNBOUNDED``).
    """

    half: Array
    radius: float
    radial: bool = False


#: Half extent standing for "unbounded" along the unused axis of a cylinder row.
UNBOUNDED = 1e30


_AXES3 = np.arange(3)


def rounded_box_outside(ql: Array, half: Array, radius: Array) -> tuple[Array, Array, Array] | None:
    """:func:`rounded_box_local`'s usual case with the normals left for later: every
    query outside its box (no cylinder rows).

    Returns ``(dist, ex, d_out)``: distances (n,), the queries' excess over their boxes
    per axis (n, 3) and their distances to the un-rounded boxes (n,); None when a query
    is inside (then :func:`rounded_box_local`). The normals of rows ``r`` are
    ``outside_normals(ql[r], ex[r], d_out[r])``: the bits of ``rounded_box_local``'s.
    """
    _, ex, d_out = _excess(ql, half)
    if not (d_out > 0.0).all():
        return None
    return d_out - radius, ex, d_out


def _excess(q: Array, half: Array) -> tuple[Array, Array, Array]:
    """``(gap, ex, d_out)``: per axis the room left inside the box ``half - |q|`` and the
    excess over it ``max(-gap, 0)`` (n, 3), and the distance (n,) to the un-rounded box."""
    gap = half - np.abs(q)
    ex = np.maximum(-gap, 0.0)
    return gap, ex, np.sqrt(np.einsum("ij,ij->i", ex, ex))


def outside_normals(ql: Array, ex: Array, d_out: Array) -> Array:
    """Unit distance gradients (k, 3), object frames, of queries ``ql`` (k, 3) outside
    their boxes by ``ex`` (k, 3), at distances ``d_out`` (k,) from the un-rounded boxes."""
    return ex * (1.0 / d_out)[:, None] * np.copysign(1.0, ql)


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
    gap, ex, d_out = _excess(q2, half)
    outside = d_out > 0.0
    if radial is None and not want_base and outside.all():  # the usual case: all outside
        return d_out - radius, outside_normals(q2, ex, d_out), None
    sgn = np.copysign(1.0, q2)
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


def closest_on_rounded_box(box: RoundedBox, T_wo: Pose, q: Vec3) -> Closest:
    """Closest point of one rounded box placed at ``T_wo`` (4, 4) to ``q`` (3,): rows of 1.

    The kernel of :class:`~shotkit.constraints.closest.ShapeSet`, on a single shape.
    """
    R, c = T_wo[:3, :3], T_wo[:3, 3]
    ql = (R.T @ (np.asarray(q, dtype=np.float64) - c))[None]
    radial = slice(0, 1) if box.radial else None
    dist, n_loc, base = rounded_box_local(
        ql, np.asarray(box.half, dtype=np.float64)[None], np.array([box.radius]), radial
    )
    assert base is not None
    normal = n_loc @ R.T
    return Closest(base @ R.T + c + box.radius * normal, dist, normal)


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
