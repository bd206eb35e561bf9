"""Image points: ``s = (x_0, y_0, ..., x_{n-1}, y_{n-1})``, normalized coordinates.

Vectorized over the n points of a PointSet: one point is n = 1, the classic
4-point positioning task is one PointSet of four points (rank 6).

Interaction (Chaumette), with depth ``Z`` of each point::

    Lx = [-1/Z,    0, x/Z,     x*y, -(1+x^2),  y]
    Ly = [   0, -1/Z, y/Z,  1+y^2,      -x*y, -x]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.features.sources import FeatureBuild, points_source
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import PointFeatureSpec, PointsFeatureSpec


def point_interaction(x: Array, y: Array, Z: Array) -> Interaction:
    """Stacked interaction rows (2n, 6) of points ``x, y`` (n,) at depths ``Z`` (n,)."""
    n = x.shape[0]
    if n <= 16:  # a handful of points: Python floats and one array build are faster
        rows = []
        for xi, yi, zi in zip(x.tolist(), y.tolist(), Z.tolist(), strict=True):
            iz = 1.0 / zi
            xy = xi * yi
            rows.append((-iz, 0.0, xi * iz, xy, -1.0 - xi * xi, yi))
            rows.append((0.0, -iz, yi * iz, 1.0 + yi * yi, -xy, -xi))
        return np.array(rows)
    iz = 1.0 / Z
    L = np.empty((n, 2, 6))
    L[:, 0, 0] = -iz
    L[:, 0, 1] = 0.0
    L[:, 0, 2] = x * iz
    L[:, 0, 3] = x * y
    L[:, 0, 4] = -(1.0 + x * x)
    L[:, 0, 5] = y
    L[:, 1, 0] = 0.0
    L[:, 1, 1] = -iz
    L[:, 1, 2] = y * iz
    L[:, 1, 3] = 1.0 + y * y
    L[:, 1, 4] = -x * y
    L[:, 1, 5] = -x
    return L.reshape(2 * n, 6)


def camera_points(T_cw: Pose, prim: PointSet) -> Array:
    """The points of ``prim`` (n, 3) in the camera frame."""
    return prim.P @ T_cw[:3, :3].T + T_cw[:3, 3]


@dataclass(frozen=True)
class PointFeature:
    """n image points of a PointSet (n given at construction)."""

    kind: ClassVar[str] = "point"
    n: int = 1

    @property
    def dim(self) -> int:
        return 2 * self.n

    @property
    def labels(self) -> tuple[str, ...]:
        if self.n == 1:
            return ("x", "y")
        return tuple(f"{c}{i}" for i in range(self.n) for c in "xy")

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        Image coordinates scale with the focal length.
        """
        return (1,) * self.dim

    def measure(self, T_cw: Pose, prim: PointSet) -> FeatureVec:
        Pc = camera_points(T_cw, prim)
        return (Pc[:, :2] / Pc[:, 2:3]).reshape(-1)

    def depth(self, T_cw: Pose, prim: PointSet) -> Array:
        return camera_points(T_cw, prim)[:, 2].copy()

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        return point_interaction(s[0::2], s[1::2], depth)

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return s - s_star

    def observe(self, T_cw: Pose, prim: PointSet) -> tuple[FeatureVec, Array, bool]:
        """``(measure, depth, in_front)`` from one pass over the points (control loop)."""
        Pc = camera_points(T_cw, prim)
        Z = Pc[:, 2]
        return (Pc[:, :2] / Z[:, None]).reshape(-1), Z.copy(), bool(Z.min() > 1e-6)

    def in_front(self, T_cw: Pose, prim: PointSet) -> bool:
        return bool(np.all(camera_points(T_cw, prim)[:, 2] > 1e-6))

    def image_points(self, s: FeatureVec) -> Array:
        return s.reshape(-1, 2)


def build_point(entry: PointFeatureSpec, world: World) -> FeatureBuild:
    """A ``point`` entry: one point's image position."""
    return FeatureBuild(PointFeature(n=1), points_source(world, [entry.point]))


def build_points(entry: PointsFeatureSpec, world: World) -> FeatureBuild:
    """A ``points`` entry: the image positions of several points, stacked."""
    return FeatureBuild(PointFeature(n=len(entry.points)), points_source(world, entry.points))
