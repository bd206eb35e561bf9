"""``secondary`` entries of the reactive constraints: obstacles, occlusions, predicted occlusions.

Builders are in ``shotkit.constraints`` (paper eq. 10-13 and section 3.2); ``targets``
are points (``object`` or ``object.anchor``), ``obstacles``/``occluders`` whole objects.
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    Coord,
    Float,
    Int,
    Length,
    NonNegative,
    ObjectRef,
    Positive,
    Ref,
    Strict,
    Unit,
    Vec3,
)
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


class ImageDamperSpec(Strict):
    """A velocity damper in the image (solver ``qp``): an image distance ``delta``
    (normalized image units: the image plane at 1 m) may shrink at most exponentially
    from ``reach`` and never below ``safety``::

        d(delta)/dt >= -speed (delta - safety) / (reach - safety)     when delta < reach
    """

    safety: NonNegative = Field(
        0.02, description="least image distance kept (normalized image units)"
    )
    reach: Positive = Field(
        0.15, description="image distance (normalized units) under which the row applies"
    )
    speed: Positive = Field(
        1.0, description="largest closing speed allowed at the reach (normalized units/s)"
    )

    @model_validator(mode="after")
    def _order(self) -> ImageDamperSpec:
        if self.safety >= self.reach:
            raise ValueError("safety must be smaller than reach")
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
    cutoff: Float = Field(
        1e-3, gt=0, lt=1, description="relative level under which the bell is cut off (C1)"
    )
    behind: bool = Field(False, description="also react to occluders behind the target")
    margin: Length = Field(0.05, description="width (m) of the depth gate")
    line_of_sight: ImageDamperSpec | None = Field(
        None,
        description="solver qp: hard rows keeping each occluder in front of a target at"
        " least 'safety' from the target's image (a velocity damper); none by default",
    )
    builder: ClassVar[str] = "shotkit.constraints.occlusion:build"


class PredictOcclusionsSpec(AvoidOcclusionsSpec):
    """Occlusion avoidance driven by the predicted time to occlusion (paper 3.2).

    The fields of ``avoid_occlusions``, plus the prediction's.
    """

    kind: Literal["predict_occlusions"]  # type: ignore[assignment]
    alpha: Positive = Field(1.0, description="amplitude when an occlusion is imminent")
    horizon: Positive = Field(2.0, description="prediction horizon (s)")
    samples: Int = Field(40, ge=1, le=10000, description="sample intervals over the horizon")
    camera_radius: NonNegative = Field(
        0.1, description="camera body radius (m) for the predicted collisions (reported only)"
    )
    release: Annotated[Float, Field(ge=0, le=60)] = Field(
        0.5,
        description="time (s) over which an object's amplitude may fall from alpha to 0 once"
        " its predicted occlusion clears (0: at once, the paper's law)",
    )
    builder: ClassVar[str] = "shotkit.constraints.risk:build"


class KeepInFrameSpec(SecondaryEntry):
    """Keep scene points inside a rectangle of the frame.

    Under ``solver: qp`` each edge is a hard row (a velocity damper in the image): a point
    never leaves the rectangle while that is feasible. Under both solvers a barrier starts
    ``margin`` inside each edge and pushes the point back in.
    """

    kind: Literal["keep_in_frame"]
    targets: list[Ref] = Field(min_length=1, description="points: object or object.anchor")
    inside: tuple[Unit, Unit, Unit, Unit] = Field(
        (0.05, 0.05, 0.95, 0.95),
        description="[left, top, right, bottom] in fractions of the frame, (0, 0) top-left",
    )
    margin: Annotated[Float, Field(gt=0, le=0.5)] = Field(
        0.1, description="fraction of the frame inside an edge where the push starts"
    )
    speed: Positive = Field(
        0.5, description="solver qp: fastest approach to an edge at 'margin' (frames/s)"
    )
    builder: ClassVar[str] = "shotkit.constraints.frame:build"

    @model_validator(mode="after")
    def _rectangle(self) -> KeepInFrameSpec:
        left, top, right, bottom = self.inside
        if right <= left or bottom <= top:
            raise ValueError(
                "inside is an empty rectangle: give [left, top, right, bottom] with"
                " left < right and top < bottom"
            )
        return self


class ConfineSpec(SecondaryEntry):
    """Keep the camera centre inside a region of the world: a box, or a convex polygon
    on the ground (x, y) between two heights.

    Under ``solver: qp`` every face is a hard row (a velocity damper): the camera never
    leaves the region. Under both solvers a barrier starts ``margin`` inside each face.
    """

    kind: Literal["confine"]
    box: tuple[Vec3, Vec3] | None = Field(
        None, description="[[xmin, ymin, zmin], [xmax, ymax, zmax]] (m, world)"
    )
    polygon: list[tuple[Coord, Coord]] | None = Field(
        None, min_length=3, description="convex polygon [[x, y], ...] (m, world), in order"
    )
    low: Coord | None = Field(None, description="with polygon: lowest camera height (m)")
    high: Coord | None = Field(None, description="with polygon: highest camera height (m)")
    margin: NonNegative = Field(0.2, description="distance inside a face where the push starts")
    reach: Positive = Field(
        0.5, description="solver qp: distance from a face under which its row applies (m)"
    )
    speed: Positive = Field(
        0.5, description="solver qp: fastest approach to a face allowed at 'reach' (m/s)"
    )
    builder: ClassVar[str] = "shotkit.constraints.confine:build"

    @model_validator(mode="after")
    def _region(self) -> ConfineSpec:
        if (self.box is None) == (self.polygon is None):
            raise ValueError("give box or polygon")
        if self.box is not None:
            if self.low is not None or self.high is not None:
                raise ValueError("low and high go with polygon (a box has its own heights)")
            lo, hi = self.box
            bad = [a for a, l, h in zip("xyz", lo, hi, strict=True) if h <= l]
            if bad:
                raise ValueError(f"the box is empty along {', '.join(bad)}: max must exceed min")
        if self.low is not None and self.high is not None and self.high <= self.low:
            raise ValueError("high must be above low")
        return self
