"""Bird's-eye footprints: pieces of the shapes' ``footprint`` methods (world x, y, m).

A footprint is the convex outline (m, 2) of a shape seen from above, counter-clockwise.
Upright boxes and cylinders and all spheres have theirs in closed form; other shapes and
poses take the convex hull of points bounding the shape (:func:`hull_outline`).
"""

from __future__ import annotations

import numpy as np

from shotkit.geometry.se3 import transform_points
from shotkit.geometry.types import Array, Pose


def is_upright(T_wo: Pose) -> bool:
    """The object's z axis is vertical (up or down) to rounding."""
    return abs(float(T_wo[2, 2])) > 1.0 - 1e-12


def circle_outline(centre: Array, r: float, n: int = 32) -> Array:
    """``n`` points (n, 2) of the circle of radius ``r`` around ``centre[:2]``."""
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return centre[:2] + r * np.stack([np.cos(a), np.sin(a)], 1)


def hull_outline(points: Array, T_wo: Pose) -> Array:
    """Convex hull (m, 2) of object-frame ``points`` (n, 3) placed at ``T_wo``, seen from above.

    A degenerate set (a plane seen edge-on) keeps its two extreme corners.
    """
    xy = transform_points(T_wo, points)[:, :2]
    try:
        from scipy.spatial import ConvexHull  # imported on use: scipy.spatial costs ~0.2 s

        hull = ConvexHull(xy)
    except Exception:  # degenerate (a plane seen edge-on): keep the extreme points
        lo, hi = xy.min(0), xy.max(0)
        return np.array([[lo[0], lo[1]], [hi[0], hi[1]]])
    return xy[hull.vertices]
