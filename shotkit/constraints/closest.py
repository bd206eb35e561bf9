"""Closest points of many named scene objects at once: :class:`ShapeSet`.

The geometry lives with the shapes: each kind's ``closest_point`` and ``rounded_box``
(:mod:`shotkit.scene.shapes`) and the two kernels, rounded boxes and triangle meshes
(:mod:`shotkit.scene.distance`, whose docstring states the conventions: metres, signed
distances positive outside, unit normals). :class:`ShapeSet` groups the objects by kernel
with their static arrays ready; moving objects get their position refreshed at each query
(their rotation stays the one of t = 0: exact for objects without a turn, and for an
upright capsule or cylinder turning about its axis; see ``docs/guide/turning.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from shotkit.constraints.common import Index, MotionBatch
from shotkit.geometry.broadphase import SphereIndex
from shotkit.geometry.types import Array, Pose, Vec3
from shotkit.scene.distance import (
    Closest,
    MeshGeometry,
    RoundedBox,
    closest_on_mesh,
    closest_on_triangles,
    outside_normals,
    rounded_box_local,
    rounded_box_outside,
)
from shotkit.scene.world import SceneObject, Shape, World

__all__ = [
    "Closest",
    "MeshGeometry",
    "RoundedBox",
    "ShapeQuery",
    "ShapeSet",
    "closest_on_mesh",
    "closest_on_triangles",
    "closest_point",
    "rounded_box_local",
]


#: From this many static primitives on, a k-d tree over their bounding spheres picks the
#: rows a culled :class:`ShapeQuery` computes. Measured (benchmarks/bench_scale.py, a
#: layout at 17 boxes per 100 m^2): one vectorized pass is cheaper up to a few thousand.
INDEX_FROM = 5000


def closest_point(shape: Shape, T_wo: Pose, q: Vec3) -> Closest:
    """Closest point of one shape placed at ``T_wo`` (4, 4) to ``q`` (3,): rows of length 1.

    ``shape.closest_point(T_wo, q)``; for one-off queries (a mesh is preprocessed on every
    call: use :class:`ShapeSet` or :class:`MeshGeometry` in a loop).
    """
    return shape.closest_point(T_wo, q)


class ShapeSet:
    """Named scene objects ready for vectorized closest-point queries.

    Parameters
    ----------
    world : World
        The scene; shapes, static poses and motions are read once here.
    names : sequence of str
        The objects, in the order results are returned.
    index_from : int, optional
        Number of static primitives from which a :class:`SphereIndex` (k-d tree) over
        their bounding spheres serves culled queries (:meth:`candidate_rows`).

    Notes
    -----
    Boxes, spheres, cylinders and plane rectangles (the shapes whose ``distance_kernel()``
    is a :class:`~shotkit.scene.distance.RoundedBox`) go through one vectorized
    :func:`rounded_box_local` pass together; each mesh that can matter gets one culled
    triangle pass. Moving objects (own motion or a moving parent) have their position
    refreshed at each query (motions translate only: rotations stay those at t = 0).
    """

    def __init__(self, world: World, names: Sequence[str], index_from: int | None = None) -> None:
        self.world = world
        self.names = tuple(names)
        boxes: list[tuple[int, SceneObject, RoundedBox]] = []
        self._meshes: list[tuple[int, SceneObject, MeshGeometry, Array, float]] = []
        for i, n in enumerate(self.names):
            o = world.obj(n)
            kernel = o.shape.distance_kernel()
            if isinstance(kernel, MeshGeometry):
                bc, br = kernel.bounding_sphere()
                self._meshes.append((i, o, kernel, bc, br))
            else:
                boxes.append((i, o, kernel))
        boxes.sort(key=lambda b: b[2].radial)  # cylinders last
        m = len(boxes)
        self._index = np.array([i for i, _, _ in boxes], dtype=np.int64)
        self._objs = [o for _, o, _ in boxes]
        T0 = [world.pose(o.name, 0.0) for o in self._objs]
        self.R = np.array([T[:3, :3] for T in T0], dtype=np.float64).reshape(m, 3, 3)
        self.c = np.array([T[:3, 3] for T in T0], dtype=np.float64).reshape(m, 3)
        self._RT = self.R.transpose(0, 2, 1).reshape(3 * m, 3).copy()
        self._b = np.einsum("nji,nj->ni", self.R, self.c)
        self.half = np.array([b.half for _, _, b in boxes], dtype=np.float64).reshape(m, 3)
        self.radius = np.array([b.radius for _, _, b in boxes], dtype=np.float64).reshape(m)
        n_cyl = sum(b.radial for _, _, b in boxes)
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
        # position of each object among the primitives (-1: a mesh) and among the meshes
        self.row_of = np.full(len(self.names), -1, dtype=np.int64)
        self.row_of[self._index] = np.arange(m)
        self.mesh_of = {i: j for j, (i, *_) in enumerate(self._meshes)}
        # broad phase: bounding spheres of the static primitives (a cylinder row's half
        # sides are (R, unused, H/2))
        static = np.setdiff1d(np.arange(m), self._moving).astype(np.int64)
        self._static = static
        self._broad: SphereIndex | None = None
        if static.size >= (INDEX_FROM if index_from is None else index_from):
            h = self.half.copy()
            if self._radial is not None:
                h[self._radial, 1] = 0.0
            bound = np.sqrt((h * h).sum(1)) + self.radius
            self._broad = SphereIndex(self.c[static], bound[static])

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
        c[mov], b[mov] = self._moving_centres(t, world)
        return c, b

    def _moving_centres(self, t: float, world: World | None) -> tuple[Array, Array]:
        """Centres (k, 3) and ``R^T c`` (k, 3) of the moving primitives at ``t``."""
        mov = self._moving
        if world is not None and world is not self.world:
            pos = np.array([world.pose(self._objs[k].name, t)[:3, 3] for k in mov])
        else:
            pos = self._motions.positions(t)
        return pos, pos if self._mov_identity else np.einsum("nji,nj->ni", self.R[mov], pos)

    def candidate_rows(self, q: Vec3, reach: float) -> Index | None:
        """Static primitive rows (sorted) the tree returns within ``R`` of ``q``, with
        every moving row; None without a tree (then: all rows).

        ``R = reach``: every primitive nearer than ``reach`` is among them (a shape
        farther than its bounding sphere's reach is farther than ``reach``).
        :class:`ShapeQuery` widens the query to ``u``, the distance to the nearest static
        centre, when none of them is nearer than ``reach``: a centre lies in its shape,
        so the nearest shape is no farther than ``u`` and is then among them too.
        """
        index = self._broad
        if index is None or not math.isfinite(reach):
            return None
        rows = self._static[index.near_point(q, reach)]
        if self._moving.size:
            rows = np.concatenate([rows, self._moving])
        return np.sort(rows)

    def nearest_rows(self, q: Vec3, reach: float) -> Index:
        """:meth:`candidate_rows` widened to the nearest static centre's distance."""
        index = self._broad
        assert index is not None
        return self.candidate_rows(q, max(reach, index.nearest_distance(q)))  # type: ignore[return-value]

    def _local_rows(
        self, rows: Index, q: Vec3, t: float, world: World | None
    ) -> tuple[Array, Array]:
        """:meth:`local_queries` for the primitive ``rows`` (sorted, every moving row
        among them): the query point in their frames (k, 3) and their centres (k, 3)."""
        c, b = self.c[rows], self._b[rows]
        if self._moving.size:
            at = np.searchsorted(rows, self._moving)
            c[at], b[at] = self._moving_centres(t, world)
        k = rows.size
        RT = self._RT.reshape(-1, 3, 3)[rows].reshape(3 * k, 3)
        return (RT @ np.asarray(q, dtype=np.float64)).reshape(k, 3) - b, c

    def radial_of(self, rows: Index) -> slice | None:
        """The cylinder rows among sorted primitive ``rows``, as a slice of them."""
        if self._radial is None:
            return None
        n_cyl = int(np.count_nonzero(rows >= self._radial.start))
        return slice(rows.size - n_cyl, rows.size) if n_cyl else None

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
        ql, c = self.local_queries(q, t, world)
        dist, nrm, base = rounded_box_local(ql, self.half, self.radius, self._radial, want_base)
        return dist, nrm, base, c

    def local_queries(self, q: Vec3, t: float, world: World | None = None) -> tuple[Array, Array]:
        """The query point in each primitive's frame (m, 3) and their world centres (m, 3)."""
        c, b = self._centres(t, world)
        m = self.n_primitives
        return (self._RT @ np.asarray(q, dtype=np.float64)).reshape(m, 3) - b, c

    def surface_points(self, ql: Array, c: Array, rows: Index, at: Index | None = None) -> Array:
        """Closest surface points (k, 3) (world) of the primitives ``rows`` (k,).

        ``ql`` and ``c`` are :meth:`local_queries` (all rows), or those of some rows, the
        positions of ``rows`` in them being ``at``; row by row the same figures as
        :meth:`closest`, for these rows only (the kernel works row by row).
        """
        order = np.argsort(rows, kind="stable")
        r = rows[order]  # sorted: the cylinders (the last rows) come last
        lr = r if at is None else at[order]
        _, nrm, base = rounded_box_local(ql[lr], self.half[r], self.radius[r], self.radial_of(r))
        assert base is not None
        R = self.R[r]
        nw = np.einsum("nij,nj->ni", R, nrm)
        P = np.einsum("nij,nj->ni", R, base) + c[lr] + self.radius[r][:, None] * nw
        out = np.empty_like(P)
        out[order] = P
        return out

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


class ShapeQuery:
    """The closest points of a :class:`ShapeSet` to one point at one time, computed once.

    Every figure is computed the way :meth:`ShapeSet.closest` and
    :meth:`ShapeSet.primitive_distances` compute it (the same operations on the same
    arrays, so the same bits), but only once and only when asked: the primitives' local
    distances and normals at construction (one :func:`rounded_box_local` pass), the
    meshes' bounding-sphere lower bounds at construction and their exact closest points
    on first use, the primitives' surface points on first use. The obstacle cost reads
    one query for its value and gradient and again for its velocity dampers.

    Parameters
    ----------
    shapes : ShapeSet
    q : (3,)
        Query point (world).
    t : float
        Time (s).
    world : World, optional
        Where to read moving objects' poses (default: the set's own world).
    reach : float, optional
        Only the primitives that can be nearer than this matter, and the nearest one:
        with a tree (:meth:`ShapeSet.candidate_rows`) only those rows are computed.

    Attributes
    ----------
    rows : (k,) int or None
        The primitive rows computed (sorted); None: all of them, in order.
    dist : (k,)
        Signed distances of those primitives (primitive row ``r``: object
        ``shapes._index[r]``).
    normal_local : (k, 3)
        Their unit distance gradients, object frames.
    mesh_lb : list of float
        Per mesh (order of ``shapes._meshes``), the lower bound of its distance (its
        bounding sphere's).
    """

    def __init__(
        self,
        shapes: ShapeSet,
        q: Vec3,
        t: float,
        world: World | None = None,
        reach: float | None = None,
    ) -> None:
        self.shapes = shapes
        self.q = np.asarray(q, dtype=np.float64)
        self.rows: Index | None = None
        if shapes.n_primitives and reach is not None:
            self.rows = shapes.candidate_rows(self.q, reach)
        self._normals: Array | None = None  # computed on first use when _outside is set
        self._outside: tuple[Array, Array] | None = None  # (ex, d_out) of every row
        if self.rows is not None:
            assert reach is not None
            self._ql, self._c, self.dist, self._normals = self._of_rows(self.rows, t, world)
            if not (self.dist.size and float(self.dist.min()) < reach):
                # nothing within reach: the nearest primitive too, for the clearance
                self.rows = shapes.nearest_rows(self.q, reach)
                self._ql, self._c, self.dist, self._normals = self._of_rows(self.rows, t, world)
        elif shapes.n_primitives:
            self._ql, self._c = shapes.local_queries(self.q, t, world)
            fast = (
                rounded_box_outside(self._ql, shapes.half, shapes.radius)
                if shapes._radial is None
                else None
            )
            if fast is None:
                self.dist, self._normals, _ = rounded_box_local(
                    self._ql, shapes.half, shapes.radius, shapes._radial, want_base=False
                )
            else:  # every query outside: the normals of the rows asked for only
                self.dist, ex, d_out = fast
                self._outside = (ex, d_out)
        else:
            self.dist = np.zeros(0)
            self._normals = np.zeros((0, 3))
            self._ql = self._c = np.zeros((0, 3))
        self.mesh_poses = shapes.mesh_poses(t, world) if shapes._meshes else []
        self.mesh_lb = [
            float(np.linalg.norm(T[:3, :3] @ bc + T[:3, 3] - self.q)) - br
            for (_, _, _, bc, br), T in zip(shapes._meshes, self.mesh_poses, strict=True)
        ]
        self._mesh: dict[int, Closest] = {}

    @property
    def normal_local(self) -> Array:
        """Unit distance gradients (k, 3) of the rows computed, object frames."""
        if self._normals is None:
            assert self._outside is not None
            ex, d_out = self._outside
            self._normals = outside_normals(self._ql, ex, d_out)
        return self._normals

    def normals(self, at: Index) -> Array:
        """``normal_local[at]`` (k, 3), computed for those rows only when not yet for all."""
        if self._normals is not None or self._outside is None:
            return self.normal_local.take(at, 0)
        ex, d_out = self._outside
        return outside_normals(self._ql.take(at, 0), ex.take(at, 0), d_out.take(at))

    def _of_rows(
        self, rows: Index, t: float, world: World | None
    ) -> tuple[Array, Array, Array, Array]:
        """Local queries, centres, distances and normals of the primitives ``rows``."""
        shapes = self.shapes
        ql, c = shapes._local_rows(rows, self.q, t, world)
        dist, nrm, _ = rounded_box_local(
            ql, shapes.half[rows], shapes.radius[rows], shapes.radial_of(rows), want_base=False
        )
        return ql, c, dist, nrm

    def mesh(self, j: int) -> Closest:
        """Exact closest point of mesh ``j`` (rows of length 1), computed on first use."""
        res = self._mesh.get(j)
        if res is None:
            _, _, mg, _, _ = self.shapes._meshes[j]
            T = self.mesh_poses[j]
            res = self._mesh[j] = closest_on_mesh(self.q, T[:3, :3], T[:3, 3], mg)
        return res

    def points(self, objs: Index) -> Array:
        """Closest surface points (k, 3) (world) of the objects ``objs`` (k,) (positions in
        the set's ``names``)."""
        ss = self.shapes
        rows = ss.row_of[objs]
        out = np.empty((objs.size, 3))
        prim = rows >= 0
        if prim.any():
            at = None if self.rows is None else np.searchsorted(self.rows, rows[prim])
            out[prim] = ss.surface_points(self._ql, self._c, rows[prim], at)
        for a in (~prim).nonzero()[0]:
            out[a] = self.mesh(ss.mesh_of[int(objs[a])]).point[0]
        return out
