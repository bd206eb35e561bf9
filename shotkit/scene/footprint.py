"""Bird's-eye footprints of shapes: the convex outline (m, 2) of a shape's world xy."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from shotkit.geometry.se3 import transform_points
from shotkit.geometry.types import Array, Pose
from shotkit.scene.world import BoxShape, CylinderShape, MeshShape, PlaneShape, Shape, SphereShape


def shape_points(shape: Shape, n_circle: int = 32) -> Array:
    """Points (n, 3) in the object frame whose convex hull bounds the shape."""
    a = np.linspace(0.0, 2.0 * np.pi, n_circle, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], 1)
    if isinstance(shape, BoxShape):
        e = np.asarray(shape.extents) / 2.0
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * e
    if isinstance(shape, SphereShape):
        r = shape.radius
        return np.vstack([ring * r, (ring[:, [0, 2, 1]]) * r, (ring[:, [2, 0, 1]]) * r])
    if isinstance(shape, CylinderShape):
        h = shape.height / 2.0
        top, bottom = ring * shape.radius, ring * shape.radius
        top[:, 2], bottom[:, 2] = h, -h
        return np.vstack([top, bottom])
    if isinstance(shape, PlaneShape):
        sx, sy = np.asarray(shape.size) / 2.0
        return np.array([[-sx, -sy, 0.0], [sx, -sy, 0.0], [sx, sy, 0.0], [-sx, sy, 0.0]])
    if isinstance(shape, MeshShape):
        return np.asarray(shape.vertices, dtype=np.float64)
    raise TypeError(f"unknown shape {shape!r}")


def _circle(centre: Array, r: float, n: int = 32) -> Array:
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return centre[:2] + r * np.stack([np.cos(a), np.sin(a)], 1)


def footprint(shape: Shape, T_wo: Pose) -> Array:
    """Convex outline (m, 2) of the shape seen from above (world x, y), counter-clockwise.

    Upright boxes and cylinders and all spheres have their outline in closed form; other
    shapes and poses take the convex hull of points bounding the shape.
    """
    upright = abs(float(T_wo[2, 2])) > 1.0 - 1e-12
    if isinstance(shape, SphereShape):
        return _circle(T_wo[:3, 3], shape.radius)
    if isinstance(shape, CylinderShape) and upright:
        return _circle(T_wo[:3, 3], shape.radius)
    if isinstance(shape, BoxShape) and upright:
        ex, ey = float(shape.extents[0]) / 2.0, float(shape.extents[1]) / 2.0
        corners = np.array([[-ex, -ey, 0.0], [ex, -ey, 0.0], [ex, ey, 0.0], [-ex, ey, 0.0]])
        xy = transform_points(T_wo, corners)[:, :2]
        if T_wo[2, 2] < 0.0:  # upside down: the same corners, seen mirrored
            xy = xy[::-1]
        return xy
    xy = transform_points(T_wo, shape_points(shape))[:, :2]
    try:
        hull = ConvexHull(xy)
    except Exception:  # degenerate (a plane seen edge-on): keep the extreme points
        lo, hi = xy.min(0), xy.max(0)
        return np.array([[lo[0], lo[1]], [hi[0], hi[1]]])
    return xy[hull.vertices]
