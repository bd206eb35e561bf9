"""Visual features, one module each, registered by ``kind`` (see ``base.Feature``).

Importing this package registers every feature: ``point``, ``segment``, ``line``,
``sphere``, ``circle``, ``cylinder``, ``depth``, ``centroid``, ``group``.
"""

from shotkit.features import (  # noqa: F401  (importing a module registers its feature)
    centroid,
    circle,
    cylinder,
    depth,
    group,
    line,
    point,
    segment,
    sphere,
)
from shotkit.features.base import Feature, feature_class, known_kinds
from shotkit.features.centroid import CentroidFeature
from shotkit.features.circle import CircleFeature
from shotkit.features.cylinder import CylinderFeature
from shotkit.features.depth import DepthFeature
from shotkit.features.line import LineFeature
from shotkit.features.point import PointFeature
from shotkit.features.segment import SegmentFeature
from shotkit.features.sphere import SphereFeature

__all__ = [
    "CentroidFeature",
    "CircleFeature",
    "CylinderFeature",
    "DepthFeature",
    "Feature",
    "LineFeature",
    "PointFeature",
    "SegmentFeature",
    "SphereFeature",
    "feature_class",
    "known_kinds",
]
