"""Convex polytopes in an object frame: vertices, face planes and the edges between faces.

The occlusion cost replaces each occluder by a convex polytope that contains it (see
:meth:`~shotkit.scene.shapes.BoxShape.polytope` and its siblings) and reads its image off
the polytope's silhouette edges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.geometry.types import Array, Index

#: Half thickness (m) given to flat things (plane rectangles, flat meshes, point sets).
THIN = 5e-4


@dataclass(frozen=True)
class Polytope:
    """A convex polytope in an object frame, with what silhouette queries need.

    Attributes
    ----------
    vertices : (nv, 3)
    edges : (ne, 2) int
        Vertex indices of each edge (edges between coplanar faces are dropped).
    edge_faces : (ne, 2) int
        The two faces adjacent to each edge.
    normals : (nf, 3), offsets : (nf,)
        Face planes: the polytope is ``{x : normals @ x <= offsets}`` (outward normals).
    centre : (3,), radius : float
        A bounding sphere.
    """

    vertices: Array
    edges: Index
    edge_faces: Index
    normals: Array
    offsets: Array
    centre: Array
    radius: float


# The box [-1, 1]^3 as polytope_from_points gives it (qhull's order of vertices, faces
# and edges): box_polytope scales it, so that a box costs no hull.
_BOX_VERTICES = np.array(
    [[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)]
)
_BOX_EDGES = np.array(
    [
        [2, 6],
        [0, 2],
        [4, 6],
        [0, 4],
        [4, 5],
        [1, 5],
        [0, 1],
        [6, 7],
        [5, 7],
        [2, 3],
        [1, 3],
        [3, 7],
    ],
    dtype=np.int64,
)
_BOX_EDGE_FACES = np.array(
    [
        [0, 4],
        [0, 3],
        [0, 2],
        [0, 1],
        [1, 2],
        [1, 5],
        [1, 3],
        [2, 4],
        [2, 5],
        [3, 4],
        [3, 5],
        [4, 5],
    ],
    dtype=np.int64,
)
_BOX_NORMALS = np.array(
    [
        [-0.0, -0.0, -1.0],
        [0.0, -1.0, 0.0],
        [1.0, -0.0, -0.0],
        [-1.0, -0.0, -0.0],
        [0.0, 1.0, -0.0],
        [-0.0, -0.0, 1.0],
    ]
)
_BOX_AXIS = np.array([2, 1, 0, 0, 1, 2])


def box_polytope(half: Array) -> Polytope:
    """The box of half sides ``half`` (3,) (all > 0) as a :class:`Polytope`, without a hull.

    The arrays of :func:`polytope_from_points` on its 8 corners, in the same order
    (``tests/scene/test_polytope.py`` compares them); a flat box (a zero side) goes
    through the hull, which gives it its 1 mm thickness.
    """
    half = np.asarray(half, dtype=np.float64).reshape(3)
    if not (half > 0.0).all():
        return polytope_from_points(_BOX_VERTICES * half)
    V = _BOX_VERTICES * half
    centre = 0.5 * (V.min(0) + V.max(0))
    radius = float(np.sqrt(((V - centre) ** 2).sum(1).max()))
    return Polytope(
        V,
        _BOX_EDGES.copy(),
        _BOX_EDGE_FACES.copy(),
        _BOX_NORMALS.copy(),
        half[_BOX_AXIS],
        centre,
        radius,
    )


def fibonacci_sphere(n: int) -> Array:
    """Unit vectors (n, 3) spread evenly over the sphere (Fibonacci lattice)."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    r = np.sqrt(1.0 - z * z)
    a = math.pi * (1.0 + math.sqrt(5.0)) * k
    return np.column_stack([r * np.cos(a), r * np.sin(a), z])


def polytope_from_points(points: Array) -> Polytope:
    """Convex hull of ``points`` (n, 3) as a :class:`Polytope` (flat sets get 1 mm thick)."""
    P = np.asarray(points, dtype=np.float64)
    c0 = P.mean(0)
    _, sv, vt = np.linalg.svd(P - c0, full_matrices=False)
    if sv.size == 0 or sv[0] < 1e-12:  # one point: a cube of THIN around it
        cube = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        P = c0 + THIN * cube
        _, sv, vt = np.linalg.svd(P - c0, full_matrices=False)
    if sv.size < 3 or sv[2] < 1e-9 * max(sv[0], 1e-300):  # flat: extrude along the normal
        nrm = vt[2] if sv.size >= 3 else np.cross(vt[0], [0.3, 0.5, 0.8])
        nrm = nrm / np.linalg.norm(nrm)
        P = np.vstack([P + THIN * nrm, P - THIN * nrm])
        if sv.size < 2 or sv[1] < 1e-9 * max(sv[0], 1e-300):  # on a line: also across it
            side = np.cross(nrm, vt[0] if sv[0] > 0 else [1.0, 0.0, 0.0])
            side = side / np.linalg.norm(side)
            P = np.vstack([P + THIN * side, P - THIN * side])
    from scipy.spatial import ConvexHull  # imported on use: scipy.spatial costs ~0.2 s

    hull = ConvexHull(P)
    keep = hull.vertices
    remap = -np.ones(P.shape[0], dtype=np.int64)
    remap[keep] = np.arange(keep.size)
    V = P[keep]
    F = remap[hull.simplices]
    # qhull triangulates facets: merge the triangles of one plane into one face
    scale = float(np.abs(P - c0).max())
    planes: dict[tuple[float, ...], int] = {}
    tri_face = np.empty(F.shape[0], dtype=np.int64)
    for f, eq in enumerate(hull.equations):
        key = (*np.round(eq[:3], 7).tolist(), round(float(eq[3]) / scale, 7))
        tri_face[f] = planes.setdefault(key, len(planes))
    first = np.zeros(len(planes), dtype=np.int64)
    first[tri_face[::-1]] = np.arange(F.shape[0])[::-1]
    N = hull.equations[first, :3]
    e = -hull.equations[first, 3]
    # edges between two different faces, with those faces
    where: dict[tuple[int, int], list[int]] = {}
    for f, (a, b, c) in enumerate(F.tolist()):
        for i, j in ((a, b), (b, c), (c, a)):
            where.setdefault((min(i, j), max(i, j)), []).append(int(tri_face[f]))
    edges, faces = [], []
    for (i, j), fs in where.items():
        if len(fs) != 2 or fs[0] == fs[1]:  # inside a merged face
            continue
        edges.append((i, j))
        faces.append(fs)
    centre = 0.5 * (V.min(0) + V.max(0))
    radius = float(np.sqrt(((V - centre) ** 2).sum(1).max()))
    return Polytope(
        V,
        np.array(edges, dtype=np.int64).reshape(-1, 2),
        np.array(faces, dtype=np.int64).reshape(-1, 2),
        N,
        e,
        centre,
        radius,
    )
