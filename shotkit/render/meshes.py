"""Triangle meshes of the scene's shapes, in the object's frame (no OpenGL here).

Each shape kind builds its own mesh (:meth:`~shotkit.scene.shapes.BoxShape.mesh` and its
siblings in :mod:`shotkit.scene.shapes`); this module is the renderer's entry point. Each
mesh comes with the shading it should get: ``smooth`` meshes carry their own vertex
normals (sphere, cylinder side, and loaded meshes, see :func:`vertex_normals`), the others
are shaded flat (one normal per face: boxes, planes).
"""

from __future__ import annotations

import numpy as np

from shotkit.geometry.types import Array
from shotkit.scene.shapes import (
    CYLINDER_SECTIONS,
    SPHERE_SUBDIVISIONS,
    MeshShape,
    Shape,
    TriMesh,
)

__all__ = ["CYLINDER_SECTIONS", "SPHERE_SUBDIVISIONS", "TriMesh", "shape_mesh", "vertex_normals"]


def vertex_normals(vertices: Array, faces: np.ndarray) -> Array:
    """Unit vertex normals (n, 3): trimesh's face-area-weighted mean of the face normals.

    A vertex no face uses (or only degenerate ones) gets +z.
    """
    import trimesh  # start-up: trimesh costs ~0.7 s

    tm = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
    N = np.array(tm.vertex_normals, dtype=np.float64)
    norm = np.linalg.norm(N, axis=1)
    N[~(norm > 0.5)] = (0.0, 0.0, 1.0)
    return N


def shape_mesh(shape: Shape, smooth_meshes: bool = False) -> TriMesh:
    """The mesh of one shape, object frame (planes get both faces, see ``PlaneShape.mesh``).

    With ``smooth_meshes`` a loaded mesh (``MeshShape``) is shaded smooth, with
    :func:`vertex_normals` (the loader merges duplicate vertices, so normals are shared
    across the file's seams): the written frames. Images in the loop (the lighting
    sensor) keep the faceted shading of the paper's experiments, so the teapot shot's
    trajectory does not depend on how its frames look.
    """
    m = shape.mesh()
    if smooth_meshes and isinstance(shape, MeshShape) and m.normals is None:
        return TriMesh(m.vertices, m.faces, vertex_normals(m.vertices, m.faces))
    return m
