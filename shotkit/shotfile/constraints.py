"""``secondary`` entries of the reactive constraints: obstacles, occlusions, predicted occlusions.

Builders are in ``shotkit.constraints`` (paper eq. 10-13 and section 3.2); ``targets``
are points (``object`` or ``object.anchor``), ``obstacles``/``occluders`` whole objects.
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import Float, Int, Length, NonNegative, ObjectRef, Positive, Ref
from shotkit.shotfile.registry import SecondaryEntry


class AvoidObstaclesSpec(SecondaryEntry):
    """Keep the camera away from obstacles (paper eq. 10-11)."""

    kind: Literal["avoid_obstacles"]
    obstacles: list[ObjectRef] | None = Field(
        None, description="object names (default: all but the targets and the ground)"
    )
    targets: list[Ref] = Field(
        default_factory=list, description="objects left out of the default obstacles"
    )
    influence: Length | None = Field(
        None, description="ignore obstacles farther than this (m); none: all count"
    )
    contact: Length = Field(0.01, description="distance (m) under which the barrier is linear")
    safety: Length = Field(
        0.1,
        description="solver qp: distance (m) the velocity damper keeps from every obstacle",
    )
    damper_speed: Positive = Field(
        1.0,
        description="solver qp: approach speed (m/s) the damper allows at the influence"
        " distance (1 m when influence is not given), falling linearly to 0 at 'safety'",
    )
    builder: ClassVar[str] = "shotkit.constraints.obstacles:build"

    @model_validator(mode="after")
    def _distances(self) -> AvoidObstaclesSpec:
        if self.influence is not None and self.influence <= self.contact:
            raise ValueError("influence must be larger than contact")
        reach = 1.0 if self.influence is None else self.influence
        if self.safety >= reach:
            raise ValueError("safety must be smaller than influence (1 m when not given)")
        return self


class AvoidOcclusionsSpec(SecondaryEntry):
    """Keep occluders off the target's image (paper eq. 12-13)."""

    kind: Literal["avoid_occlusions"]
    targets: list[Ref] = Field(min_length=1, description="target points: object or object.anchor")
    occluders: list[ObjectRef] | None = Field(
        None, description="object names (default: all but the targets and the ground)"
    )
    alpha: Positive = Field(1.0, description="amplitude of the cost")
    beta: Positive = Field(30.0, description="sharpness: 1/e over an image distance 1/sqrt(beta)")
    inner: NonNegative | None = Field(
        None, description="shift of the bell inside the occluder (default 1/sqrt(2 beta); 0: paper)"
    )
    cutoff: Float = Field(1e-3, gt=0, lt=1, description="relative level of the cut-off")
    behind: bool = Field(False, description="also react to occluders behind the target")
    margin: Length = Field(0.05, description="width (m) of the depth gate")
    builder: ClassVar[str] = "shotkit.constraints.occlusion:build"


class PredictOcclusionsSpec(AvoidOcclusionsSpec):
    """Occlusion avoidance driven by the predicted time to occlusion (paper 3.2).

    The fields of ``avoid_occlusions``, plus the prediction's.
    """

    kind: Literal["predict_occlusions"]  # type: ignore[assignment]
    alpha: Positive = Field(1.0, description="amplitude when an occlusion is imminent")
    horizon: Positive = Field(2.0, description="prediction horizon (s)")
    samples: Int = Field(40, ge=1, le=10000, description="sample intervals over the horizon")
    camera_radius: NonNegative = Field(0.1, description="camera body radius (m), collisions")
    release: Annotated[Float, Field(ge=0, le=60)] = Field(
        0.5,
        description="time (s) over which an object's amplitude may fall from alpha to 0 once"
        " its predicted occlusion clears (0: at once, the paper's law)",
    )
    builder: ClassVar[str] = "shotkit.constraints.risk:build"
