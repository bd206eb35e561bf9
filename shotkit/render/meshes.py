"""Triangle meshes of the scene's shapes, in the object's frame (no OpenGL here).

Each shape kind builds its own mesh (:meth:`~shotkit.scene.shapes.BoxShape.mesh` and its
siblings in :mod:`shotkit.scene.shapes`); this module is the renderer's entry point. Each
mesh comes with the shading it should get: ``smooth`` meshes carry their own vertex
normals (sphere, cylinder side), the others are shaded flat (one normal per face).
"""

from __future__ import annotations

from shotkit.scene.shapes import CYLINDER_SECTIONS, SPHERE_SUBDIVISIONS, Shape, TriMesh

__all__ = ["CYLINDER_SECTIONS", "SPHERE_SUBDIVISIONS", "TriMesh", "shape_mesh"]


def shape_mesh(shape: Shape) -> TriMesh:
    """The mesh of one shape, object frame (planes get both faces, see ``PlaneShape.mesh``)."""
    return shape.mesh()
