"""``secondary`` entries: the costs minimized in the null space of the primary task.

Every entry has ``name`` and ``weight`` (:class:`~shotkit.shotfile.registry.SecondaryEntry`)
and a ``kind``; :data:`SECONDARY` lists the kinds. The generic costs are here; camera
moves, reactive constraints and lighting costs are in the modules next to this one.
"""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from shotkit.shotfile.common import Length, Ref, Unit, Vec3
from shotkit.shotfile.constraints import (
    AvoidObstaclesSpec,
    AvoidOcclusionsSpec,
    ConfineSpec,
    KeepInFrameSpec,
    PredictOcclusionsSpec,
)
from shotkit.shotfile.lighting import MaximizeContrastSpec, MaximizeIntensitySpec
from shotkit.shotfile.moves import (
    FollowCurveSpec,
    HeightBandSpec,
    KeepSideSpec,
    LevelHorizonSpec,
)
from shotkit.shotfile.planning import FollowPlanSpec
from shotkit.shotfile.registry import Kinds, SecondaryEntry
from shotkit.shotfile.rigs import CraneSpec, DollySpec
from shotkit.shotfile.vantage import VantageSpec


class MoveTowardSpec(SecondaryEntry):
    """Pull the camera centre toward a fixed point of the world."""

    kind: Literal["move_toward"]
    position: Vec3 = Field(description="the goal (m, world frame)")
    builder: ClassVar[str] = "shotkit.tasks.secondary:build_move_toward"


class KeepDistanceSpec(SecondaryEntry):
    """Hold the camera at a distance from a point of the scene."""

    kind: Literal["keep_distance"]
    target: Ref
    distance: Length | None = Field(
        None, description="metres; none: the distance at the start of the shot"
    )
    band: Unit | None = Field(
        None,
        description="share: the distance is held within distance x (1 +- band) by hard rows"
        " (solver qp); none: control.distance_band (no rows when that is null too)",
    )
    near_only: bool = Field(
        False, description="the band is a floor only: the camera may go farther, not closer"
    )
    rows_only: bool = Field(
        False,
        description="no cost: only the band's hard rows (nothing at all without a band)",
    )
    builder: ClassVar[str] = "shotkit.tasks.secondary:build_keep_distance"


#: The kinds of ``secondary`` entries.
SECONDARY: Kinds[SecondaryEntry] = Kinds(
    "secondary cost",
    SecondaryEntry,
    (
        MoveTowardSpec,
        KeepDistanceSpec,
        FollowCurveSpec,
        LevelHorizonSpec,
        KeepSideSpec,
        HeightBandSpec,
        AvoidObstaclesSpec,
        AvoidOcclusionsSpec,
        PredictOcclusionsSpec,
        KeepInFrameSpec,
        ConfineSpec,
        DollySpec,
        CraneSpec,
        MaximizeIntensitySpec,
        MaximizeContrastSpec,
        FollowPlanSpec,
        VantageSpec,
    ),
    "shotkit.secondary",
)
