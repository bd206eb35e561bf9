"""Reactive constraints: obstacle avoidance, occlusion avoidance, risk of occlusion.

Secondary costs (``evaluate(ctx) -> CostEval``, see :mod:`shotkit.tasks.secondary`) after
Marchand & Courty (GI 2000), eq. 10-13 and section 3.2, with their shot-file specs:

- :mod:`~shotkit.constraints.closest`: closest points of many objects at once;
- :mod:`~shotkit.constraints.obstacles`: :class:`ObstacleAvoidance` (``avoid_obstacles``);
- :mod:`~shotkit.constraints.silhouette`: occluders' images near a target's image;
- :mod:`~shotkit.constraints.occlusion`: :class:`OcclusionAvoidance` (``avoid_occlusions``);
- :mod:`~shotkit.constraints.sweep`: :class:`OcclusionRisk` (swept lines of sight);
- :mod:`~shotkit.constraints.risk`: :class:`PredictiveOcclusionAvoidance`
  (``predict_occlusions``).

Nothing is registered anywhere: each module has a pydantic spec and a ``build(spec, world)``.
"""

from shotkit.constraints.closest import Closest, MeshGeometry, ShapeSet, closest_point
from shotkit.constraints.common import is_ground, select_objects
from shotkit.constraints.obstacles import AvoidObstaclesSpec, ObstacleAvoidance
from shotkit.constraints.occlusion import AvoidOcclusionsSpec, OcclusionAvoidance
from shotkit.constraints.risk import (
    OcclusionRisk,
    PredictiveOcclusionAvoidance,
    PredictOcclusionsSpec,
    RiskReport,
)

__all__ = [
    "AvoidObstaclesSpec",
    "AvoidOcclusionsSpec",
    "Closest",
    "MeshGeometry",
    "ObstacleAvoidance",
    "OcclusionAvoidance",
    "OcclusionRisk",
    "PredictOcclusionsSpec",
    "PredictiveOcclusionAvoidance",
    "RiskReport",
    "ShapeSet",
    "closest_point",
    "is_ground",
    "select_objects",
]
