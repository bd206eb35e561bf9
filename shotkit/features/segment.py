"""Image segment of a PointSet of two 3-D points (the end points, in order).

Two representations, normalized image coordinates:

``endpoints``
    ``s = (x_0, y_0, x_1, y_1)``, the two image points stacked; ``L`` is the two point
    interaction matrices stacked (see ``point.py``), 4 rows.
``polar``
    ``s = (xc, yc, l, alpha)``: centre ``xc = (x_0 + x_1) / 2``, ``yc = (y_0 + y_1) / 2``,
    length ``l = hypot(dx, dy)`` and orientation ``alpha = atan2(dy, dx)`` in (-pi, pi]
    (radians, from point 0 to point 1), with ``dx = x_1 - x_0``, ``dy = y_1 - y_0``.
    ``L = J @ L_endpoints`` by the exact chain rule, ``c = cos(alpha)``, ``s = sin(alpha)``::

        J = [[ 1/2,    0,    1/2,    0  ],     # xc
             [  0,    1/2,    0,    1/2 ],     # yc
             [ -c,    -s,     c,     s  ],     # l
             [ s/l,  -c/l,  -s/l,   c/l ]]     # alpha

    ``alpha`` differences are wrapped to (-pi, pi] in ``error``.

``depth`` returns the depths ``Z`` (2,) of the two end points (metres, camera frame).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np

from shotkit.features.base import wrap_angle
from shotkit.features.point import camera_points, point_interaction
from shotkit.features.sources import FeatureBuild, points_source
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import SegmentFeatureSpec


_REPRESENTATIONS = ("endpoints", "polar")


def segment_jacobian(s: FeatureVec) -> Array:
    """``d(xc, yc, l, alpha) / d(x_0, y_0, x_1, y_1)`` (4, 4) at polar features ``s``."""
    l, alpha = float(s[2]), float(s[3])
    c, si = np.cos(alpha), np.sin(alpha)
    return np.array(
        [
            [0.5, 0.0, 0.5, 0.0],
            [0.0, 0.5, 0.0, 0.5],
            [-c, -si, c, si],
            [si / l, -c / l, -si / l, c / l],
        ]
    )


def polar_to_endpoints(s: FeatureVec) -> Array:
    """End points (2, 2) of polar segment features ``s = (xc, yc, l, alpha)``."""
    xc, yc, l, alpha = (float(v) for v in s)
    half = 0.5 * l * np.array([np.cos(alpha), np.sin(alpha)])
    centre = np.array([xc, yc])
    return np.stack([centre - half, centre + half])


@dataclass(frozen=True)
class SegmentFeature:
    """Segment between the two points of a PointSet.

    Attributes
    ----------
    representation : {"endpoints", "polar"}
        ``endpoints``: ``(x_0, y_0, x_1, y_1)``; ``polar``: ``(xc, yc, l, alpha)``.
    """

    kind: ClassVar[str] = "segment"
    representation: Literal["endpoints", "polar"] = "endpoints"

    def __post_init__(self) -> None:
        if self.representation not in _REPRESENTATIONS:
            raise ValueError(
                f"segment representation must be one of {_REPRESENTATIONS},"
                f" got {self.representation!r}"
            )

    @property
    def dim(self) -> int:
        return 4

    @property
    def labels(self) -> tuple[str, ...]:
        if self.representation == "endpoints":
            return ("x0", "y0", "x1", "y1")
        return ("xc", "yc", "l", "alpha")

    def _camera(self, T_cw: Pose, prim: PointSet) -> Array:
        Pc = camera_points(T_cw, prim)
        if Pc.shape != (2, 3):
            raise ValueError(f"a segment needs a PointSet of 2 points, got shape {Pc.shape}")
        return Pc

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        Positions and length scale, the angle does not.
        """
        return (1, 1, 1, 1) if self.representation == "endpoints" else (1, 1, 1, 0)

    def measure(self, T_cw: Pose, prim: PointSet) -> FeatureVec:
        """Features (4,) of the segment ``prim`` (world frame) seen from ``T_cw``."""
        Pc = self._camera(T_cw, prim)
        xy = Pc[:, :2] / Pc[:, 2:3]
        if self.representation == "endpoints":
            return xy.reshape(-1)
        dx, dy = xy[1] - xy[0]
        xc, yc = 0.5 * (xy[0] + xy[1])
        alpha = float(wrap_angle(np.arctan2(dy, dx)))
        return np.array([xc, yc, np.hypot(dx, dy), alpha])

    def depth(self, T_cw: Pose, prim: PointSet) -> Array:
        """Depths ``Z`` (2,) of the end points, metres, camera frame."""
        return self._camera(T_cw, prim)[:, 2].copy()

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (4, 6) at ``s``, ``depth`` the end-point depths (2,)."""
        if self.representation == "endpoints":
            return point_interaction(s[0::2], s[1::2], depth)
        xy = polar_to_endpoints(s)
        return segment_jacobian(s) @ point_interaction(xy[:, 0], xy[:, 1], depth)

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        e = s - s_star
        if self.representation == "polar":
            e[3] = wrap_angle(e[3])
        return e

    def in_front(self, T_cw: Pose, prim: PointSet) -> bool:
        """Both end points in front (Z > 1e-6 m); for ``polar``, a non-zero image length."""
        return self.why_not(T_cw, prim) is None

    def why_not(self, T_cw: Pose, prim: PointSet) -> str | None:
        """What makes ``in_front`` False, in words (None: the segment is measurable)."""
        Pc = self._camera(T_cw, prim)
        if not bool(np.all(Pc[:, 2] > 1e-6)):
            return "an end of the segment is behind the camera"
        if self.representation == "polar":
            xy = Pc[:, :2] / Pc[:, 2:3]
            if not np.hypot(*(xy[1] - xy[0])) > 1e-9:
                return "the segment is seen end-on (it has no length in the image)"
        return None

    def image_points(self, s: FeatureVec) -> Array:
        """The two end points (2, 2)."""
        if self.representation == "endpoints":
            return s.reshape(-1, 2)
        return polar_to_endpoints(s)


def build(entry: SegmentFeatureSpec, world: World) -> FeatureBuild:
    """A ``segment`` entry between its two end points."""
    feature = SegmentFeature(representation=entry.representation)
    return FeatureBuild(feature, points_source(world, entry.ends))
