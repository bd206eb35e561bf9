"""Depth of one point: ``s = (log(Z / Z*),)``, so that the desired value is ``s* = 0``.

``Z`` is the depth (metres, camera frame) of the single point of a PointSet and ``Z*``
(``z_star``) a field of the feature. With ``dP/dt = -v - w x P`` (static point, camera
twist ``(v, w)``), ``dZ/dt = -vz - wx Y + wy X`` and ``d log Z / dt = dZ/dt / Z``::

    L = [0, 0, -1/Z, -y, x, 0]        (x = X / Z, y = Y / Z)

``depth`` returns the point ``(X, Y, Z)`` (3,) in the camera frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.errors import EntryProblem
from shotkit.features.point import camera_points
from shotkit.features.sources import FeatureBuild, points_source
from shotkit.geometry import se3
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose
from shotkit.shotfile.common import MIN_LENGTH

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import DepthFeatureSpec


@dataclass(frozen=True)
class DepthFeature:
    """``log(Z / z_star)`` of the one point of a PointSet.

    Attributes
    ----------
    z_star : float
        Desired depth ``Z*`` in metres (> 0); the desired feature is then 0.
    """

    kind: ClassVar[str] = "depth"
    z_star: float = 1.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.z_star) and self.z_star > 0.0):
            raise ValueError(f"depth feature: z_star must be a positive depth, got {self.z_star}")

    @property
    def dim(self) -> int:
        return 1

    @property
    def labels(self) -> tuple[str, ...]:
        return ("log_z",)

    def _point(self, T_cw: Pose, prim: PointSet) -> Array:
        Pc = camera_points(T_cw, prim)
        if Pc.shape != (1, 3):
            raise ValueError(f"a depth feature needs a PointSet of 1 point, got shape {Pc.shape}")
        return Pc[0]

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        A depth is 3-D, the focal length leaves it.
        """
        return (0,)

    def measure(self, T_cw: Pose, prim: PointSet) -> FeatureVec:
        """``(log(Z / z_star),)`` (1,) of the point ``prim`` (world frame) from ``T_cw``."""
        return np.array([np.log(self._point(T_cw, prim)[2] / self.z_star)])

    def depth(self, T_cw: Pose, prim: PointSet) -> Array:
        """The point ``(X, Y, Z)`` (3,) in the camera frame, metres."""
        return self._point(T_cw, prim).copy()

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (1, 6); only ``depth`` (the camera-frame point) is used."""
        X, Y, Z = (float(v) for v in depth)
        return np.array([[0.0, 0.0, -1.0 / Z, -Y / Z, X / Z, 0.0]])

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return s - s_star

    def in_front(self, T_cw: Pose, prim: PointSet) -> bool:
        return bool(self._point(T_cw, prim)[2] > 1e-6)

    def image_points(self, s: FeatureVec) -> Array:
        """No image point: shape (0, 2)."""
        return np.zeros((0, 2))


def build(entry: DepthFeatureSpec, world: World) -> FeatureBuild:
    """A ``depth`` entry: made from its desired depth, ``values: [Z*]`` or ``from_camera``."""
    d = entry.desired

    def desired(prim: PointSet) -> tuple[DepthFeature, Array, Array | None]:
        if d.from_camera is not None:
            T_cw = se3.inv(d.from_camera.matrix())
            z_star = float(se3.transform_points(T_cw, prim.P)[0, 2])
        elif d.values is not None and len(d.values) == 1:
            z_star = float(d.values[0])
        else:
            raise EntryProblem(
                ("desired",), "a depth feature takes desired 'values: [Z*]' (m) or 'from_camera'"
            )
        if not z_star >= MIN_LENGTH:  # its log and 1/Z: a denormal depth overflows
            why = f"the desired depth must be at least {MIN_LENGTH:g} m (got {z_star:g})"
            raise EntryProblem(("desired",), why)
        feat = DepthFeature(z_star=z_star)
        depth_star = feat.depth(se3.inv(d.from_camera.matrix()), prim) if d.from_camera else None
        return feat, np.zeros(1), depth_star

    # the feature is replaced by desired()'s, made from the desired depth
    return FeatureBuild(DepthFeature(z_star=1.0), points_source(world, [entry.point]), desired)  # type: ignore[arg-type]
