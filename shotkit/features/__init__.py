"""Visual features, one module each: its run-time class (``base.Feature``) and its
builder. The kinds a shot file may name are those of the file models' registry
(``FEATURES``, ``shotkit/shotfile/features.py``); each model names its builder here.
"""

from shotkit.features.base import Feature
from shotkit.features.centroid import CentroidFeature
from shotkit.features.circle import CircleFeature
from shotkit.features.cylinder import CylinderFeature
from shotkit.features.depth import DepthFeature
from shotkit.features.group import GroupFeature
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
    "GroupFeature",
    "LineFeature",
    "PointFeature",
    "SegmentFeature",
    "SphereFeature",
]
