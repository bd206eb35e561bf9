"""Triangle meshes of the scene's shapes, in the object's frame (no OpenGL here).

Conventions of ``shotkit.scene.world``: every shape is centred on its object's origin; a
cylinder's axis and a plane's normal are the object's z. Each mesh comes with the
shading it should get: ``smooth`` meshes carry their own vertex normals (sphere,
cylinder side), the others are shaded flat (one normal per face).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.geometry.types import Array
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    MeshShape,
    PlaneShape,
    Shape,
    SphereShape,
)

#: Subdivision level of sphere meshes (level 4: 2562 vertices, 5120 faces).
SPHERE_SUBDIVISIONS = 4
#: Number of sides of cylinder meshes.
CYLINDER_SECTIONS = 64


@dataclass(frozen=True)
class TriMesh:
    """A triangle mesh in its object's frame.

    Attributes
    ----------
    vertices : (n, 3) float64
    faces : (m, 3) int64
        Counter-clockwise seen from outside (front faces).
    normals : (n, 3) float64 or None
        Unit vertex normals for smooth shading; None for flat shading.
    """

    vertices: Array
    faces: np.ndarray
    normals: Array | None = None

    @property
    def smooth(self) -> bool:
        return self.normals is not None


def shape_mesh(shape: Shape) -> TriMesh:
    """The mesh of one shape (see the module docstring for the conventions).

    Planes get both faces (a back copy with reversed winding), so they are visible and
    correctly lit from both sides while back-face culling stays on.
    """
    if isinstance(shape, BoxShape):
        return _box(np.asarray(shape.extents, dtype=np.float64))
    if isinstance(shape, SphereShape):
        return _sphere(float(shape.radius))
    if isinstance(shape, CylinderShape):
        return _cylinder(float(shape.radius), float(shape.height))
    if isinstance(shape, PlaneShape):
        return _plane(np.asarray(shape.size, dtype=np.float64))
    if isinstance(shape, MeshShape):
        return TriMesh(
            np.asarray(shape.vertices, dtype=np.float64).reshape(-1, 3),
            np.asarray(shape.faces, dtype=np.int64).reshape(-1, 3),
        )
    raise TypeError(f"no mesh for shape {type(shape).__name__}")


def _box(extents: Array) -> TriMesh:
    h = 0.5 * extents
    corners = np.array(
        [[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=np.float64
    )
    # corner index = 4 * (x > 0) + 2 * (y > 0) + (z > 0); two CCW triangles per face
    quads = [
        (0, 1, 3, 2),  # -x
        (4, 6, 7, 5),  # +x
        (0, 4, 5, 1),  # -y
        (2, 3, 7, 6),  # +y
        (0, 2, 6, 4),  # -z
        (1, 5, 7, 3),  # +z
    ]
    faces = [(a, b, c) for a, b, c, d in quads] + [(a, c, d) for a, b, c, d in quads]
    return TriMesh(corners * h, np.array(faces, dtype=np.int64))


def _sphere(radius: float) -> TriMesh:
    import trimesh

    ico = trimesh.creation.icosphere(subdivisions=SPHERE_SUBDIVISIONS, radius=1.0)
    unit = np.asarray(ico.vertices, dtype=np.float64)
    unit /= np.linalg.norm(unit, axis=1, keepdims=True)
    return TriMesh(unit * radius, np.asarray(ico.faces, dtype=np.int64), unit.copy())


def _cylinder(radius: float, height: float) -> TriMesh:
    n = CYLINDER_SECTIONS
    a = 2.0 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(a), np.sin(a), np.zeros(n)], axis=1)
    h = 0.5 * height
    zlo, zhi = np.array([0.0, 0.0, -h]), np.array([0.0, 0.0, h])
    # side: bottom ring 0..n-1, top ring n..2n-1, radial normals
    side_v = np.vstack([ring * radius + zlo, ring * radius + zhi])
    side_n = np.vstack([ring, ring])
    i = np.arange(n)
    j = (i + 1) % n
    side_f = np.vstack([np.stack([i, j, j + n], 1), np.stack([i, j + n, i + n], 1)])
    # caps: own vertices (flat normals), centre + ring
    base = 2 * n
    bot_v = np.vstack([zlo, ring * radius + zlo])
    top_v = np.vstack([zhi, ring * radius + zhi])
    bot_f = np.stack([np.zeros(n, np.int64), j + 1, i + 1], 1) + base
    top_f = np.stack([np.zeros(n, np.int64), i + 1, j + 1], 1) + base + n + 1
    verts = np.vstack([side_v, bot_v, top_v])
    normals = np.vstack(
        [side_n, np.tile([0.0, 0.0, -1.0], (n + 1, 1)), np.tile([0.0, 0.0, 1.0], (n + 1, 1))]
    )
    faces = np.vstack([side_f, bot_f, top_f]).astype(np.int64)
    return TriMesh(verts, faces, normals)


def _plane(size: Array) -> TriMesh:
    hx, hy = 0.5 * size[0], 0.5 * size[1]
    quad = np.array([[-hx, -hy, 0.0], [hx, -hy, 0.0], [hx, hy, 0.0], [-hx, hy, 0.0]])
    verts = np.vstack([quad, quad])
    normals = np.vstack([np.tile([0.0, 0.0, 1.0], (4, 1)), np.tile([0.0, 0.0, -1.0], (4, 1))])
    faces = np.array([[0, 1, 2], [0, 2, 3], [4, 6, 5], [4, 7, 6]], dtype=np.int64)
    return TriMesh(verts, faces, normals)
