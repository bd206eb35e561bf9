"""Reactive constraints: obstacle avoidance, occlusion avoidance, risk of occlusion.

Secondary costs (``evaluate(ctx) -> CostEval``, see :mod:`shotkit.tasks.secondary`) after
Marchand & Courty (GI 2000), eq. 10-13 and section 3.2 (file models in
:mod:`shotkit.shotfile.constraints`):

- :mod:`~shotkit.constraints.closest`: closest points of many objects at once;
- :mod:`~shotkit.constraints.obstacles`: :class:`ObstacleAvoidance` (``avoid_obstacles``);
- :mod:`~shotkit.constraints.silhouette`: occluders' images near a target's image;
- :mod:`~shotkit.constraints.occlusion`: :class:`OcclusionAvoidance` (``avoid_occlusions``);
- :mod:`~shotkit.constraints.sweep`: :class:`OcclusionRisk` (swept lines of sight);
- :mod:`~shotkit.constraints.risk`: :class:`PredictiveOcclusionAvoidance`
  (``predict_occlusions``).
- :mod:`~shotkit.constraints.member_sight`: :class:`MemberSight` (rows only: a group's
  members off each other's targets, from the ``cinematic`` profile, no file entry).

Each module has a ``build(entry, world, name=..., task_objects=...)``, named by its
file model's ``builder``.
"""

from shotkit.constraints.closest import Closest, MeshGeometry, ShapeSet, closest_point
from shotkit.constraints.common import is_ground, select_objects
from shotkit.constraints.obstacles import ObstacleAvoidance
from shotkit.constraints.occlusion import OcclusionAvoidance
from shotkit.constraints.risk import (
    OcclusionRisk,
    PredictiveOcclusionAvoidance,
    RiskReport,
)

__all__ = [
    "Closest",
    "MeshGeometry",
    "ObstacleAvoidance",
    "OcclusionAvoidance",
    "OcclusionRisk",
    "PredictiveOcclusionAvoidance",
    "RiskReport",
    "ShapeSet",
    "closest_point",
    "is_ground",
    "select_objects",
]
