"""Centroid of the images of n points: ``s = (xg, yg) = mean_i (x_i, y_i)``.

Normalized image coordinates. ``L`` (2, 6) is the mean of the n point interaction
matrices (see ``point.py``), which needs every point, not only the centroid: ``depth``
returns the points ``P`` (n, 3) in the camera frame (metres), and ``interaction`` uses
them alone (``s`` is not needed)::

    L = 1/n sum_i [[-1/Z_i,      0, x_i/Z_i,    x_i y_i, -(1+x_i^2),  y_i],
                   [     0, -1/Z_i, y_i/Z_i, 1+y_i^2,       -x_i y_i, -x_i]]

When only depths are known (a desired centroid given as an image position and a depth),
``interaction`` also accepts depths ``Z`` (m,) (1-D): every point is then taken at the
centroid ``s`` at those depths. That approximation ignores the spread of the points (the
``x_i y_i``, ``x_i^2`` terms); it is exact for the translation columns when all depths are
equal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.features.point import camera_points, point_interaction
from shotkit.features.sources import FeatureBuild, points_source
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import CentroidFeatureSpec


@dataclass(frozen=True)
class CentroidFeature:
    """Centroid ``(xg, yg)`` of the image projections of the points of a PointSet.

    Attributes
    ----------
    n : int or None
        Number of points expected in the PointSet (checked by ``measure`` and ``depth``);
        None accepts any number.
    """

    kind: ClassVar[str] = "centroid"
    n: int | None = None

    def __post_init__(self) -> None:
        if self.n is not None and self.n < 1:
            raise ValueError(f"a centroid needs at least one point, got n={self.n}")

    def _camera(self, T_cw: Pose, prim: PointSet) -> Array:
        Pc = camera_points(T_cw, prim).reshape(-1, 3)
        if self.n is not None and Pc.shape[0] != self.n:
            raise ValueError(f"centroid of {self.n} points given {Pc.shape[0]} points")
        return Pc

    @property
    def dim(self) -> int:
        return 2

    @property
    def labels(self) -> tuple[str, ...]:
        return ("xg", "yg")

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        The centroid scales with the image.
        """
        return (1, 1)

    def measure(self, T_cw: Pose, prim: PointSet) -> FeatureVec:
        """Centroid (2,) of the image points of ``prim`` (world frame) seen from ``T_cw``."""
        Pc = self._camera(T_cw, prim)
        return np.mean(Pc[:, :2] / Pc[:, 2:3], axis=0)

    def depth(self, T_cw: Pose, prim: PointSet) -> Array:
        """The points (n, 3) in the camera frame, metres."""
        return self._camera(T_cw, prim).copy()

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (2, 6), the mean of the point rows.

        Parameters
        ----------
        s : (2,)
            The centroid; used only when ``depth`` is 1-D.
        depth : (n, 3) or (m,)
            The points in the camera frame (metres), exact; or depths only (metres),
            the points then taken at the centroid (see the module docstring).
        """
        D = np.asarray(depth, dtype=np.float64)
        if D.ndim == 1:
            Z = D
            x, y = np.full(Z.shape, float(s[0])), np.full(Z.shape, float(s[1]))
        else:
            Z = D[:, 2]
            x, y = D[:, 0] / Z, D[:, 1] / Z
        return point_interaction(x, y, Z).reshape(-1, 2, 6).mean(axis=0)

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return s - s_star

    def in_front(self, T_cw: Pose, prim: PointSet) -> bool:
        """Every point in front of the camera (Z > 1e-6 m)."""
        return bool(np.all(self._camera(T_cw, prim)[:, 2] > 1e-6))

    def image_points(self, s: FeatureVec) -> Array:
        """The centroid (1, 2)."""
        return np.asarray(s, dtype=np.float64).reshape(1, 2)


def build(entry: CentroidFeatureSpec, world: World) -> FeatureBuild:
    """A ``centroid`` entry: the image centroid of its points."""
    return FeatureBuild(CentroidFeature(n=len(entry.points)), points_source(world, entry.points))
