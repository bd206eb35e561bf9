"""``secondary`` entries of camera moves: follow a curve, level the horizon, keep a side.

``follow_curve`` stays on a curve (``curve``: ``polyline``, ``spline`` or ``circle``,
itself discriminated by ``kind``), optionally attached to an object; ``level_horizon``
allows no roll about the optical axis; ``keep_side`` is the 180-degree rule. Angles in
the file are in degrees unless ``degrees: false``; lengths in metres, times in seconds.
The builders are in ``shotkit.moves.build``.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    MIN_TIME_STEP,
    Angle,
    Coord,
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

FeedForward = Unit

# ----------------------------------------------------------------------------- curves


class _CurveBase(Strict):
    relative_to: ObjectRef | None = Field(
        None, description="object whose frame the curve is given in (none: the world)"
    )
    axes: Literal["object", "world"] = Field(
        "object",
        description="with relative_to: 'object' turns the curve with the object,"
        " 'world' only follows its origin and keeps the world axes",
    )


class _PointsCurve(_CurveBase):
    points: list[Vec3] = Field(min_length=2, description="points the curve passes through (m)")
    times: list[NonNegative] | None = Field(
        None, description="time (s) of each point; or give duration"
    )
    duration: Positive | None = Field(
        None, description="untimed: run through the points at constant speed in this time (s)"
    )
    start: NonNegative | None = Field(
        None, description="untimed: time the move starts (s), default 0"
    )

    @model_validator(mode="after")
    def _timing(self) -> _PointsCurve:
        if (self.times is None) == (self.duration is None):
            raise ValueError("give either times (one per point) or duration")
        if self.times is not None:
            if self.start is not None:
                raise ValueError("start is for untimed points (with duration); times set it")
            if len(self.times) != len(self.points):
                raise ValueError(
                    f"{len(self.times)} times for {len(self.points)} points: give one per point"
                )
            if any(b <= a for a, b in pairwise(self.times)):
                raise ValueError("times must be strictly increasing")
            if any(b - a < MIN_TIME_STEP for a, b in pairwise(self.times)):
                raise ValueError(f"times must be at least {MIN_TIME_STEP:g} s apart")
        elif any(a == b for a, b in pairwise(self.points)):
            raise ValueError("consecutive points coincide: cannot move at constant speed")
        return self


class PolylineCurveSpec(_PointsCurve):
    """Straight segments through the points, at rest before the first and after the last."""

    kind: Literal["polyline"]


class SplineCurveSpec(_PointsCurve):
    """A smooth (C2 cubic) spline through the points."""

    kind: Literal["spline"]
    ends: Literal["natural", "clamped", "periodic"] = Field(
        "natural",
        description="natural; clamped: zero end velocity (ease in and out);"
        " periodic: last point = first, loops for ever",
    )

    @model_validator(mode="after")
    def _periodic(self) -> SplineCurveSpec:
        if self.ends == "periodic" and tuple(self.points[0]) != tuple(self.points[-1]):
            raise ValueError("a periodic spline must end at its first point")
        return self


class CircleCurveSpec(_CurveBase):
    """A circle or arc around the (local) z axis.

    Give ``angular_speed`` (for ever, or for ``duration``), or ``sweep`` and
    ``duration``. Positive angles turn counter-clockwise seen from above.
    """

    kind: Literal["circle"]
    centre: Vec3 = Field((0.0, 0.0, 0.0), description="centre (m)")
    radius: Length = Field(description="m")
    height: Coord = Field(0.0, description="offset of the circle's plane along z (m)")
    start_angle: Angle = Field(0.0, description="angle at the start, from +x toward +y")
    angular_speed: Angle | None = Field(None, description="per second, + counter-clockwise")
    sweep: Angle | None = Field(None, description="signed angle travelled in duration")
    duration: Positive | None = Field(None, description="how long it moves (s); none: for ever")
    start: NonNegative = Field(0.0, description="time the motion starts (s)")
    degrees: bool = Field(True, description="angles in degrees (false: radians)")

    @model_validator(mode="after")
    def _speed(self) -> CircleCurveSpec:
        if self.angular_speed is not None and self.sweep is not None:
            raise ValueError("give angular_speed or sweep (with duration), not both")
        if self.angular_speed is None and (self.sweep is None or self.duration is None):
            raise ValueError("give angular_speed, or sweep and duration")
        return self


CurveSpec = Annotated[
    PolylineCurveSpec | SplineCurveSpec | CircleCurveSpec, Field(discriminator="kind")
]


class FollowCurveSpec(SecondaryEntry):
    """Trajectory following: keep the camera centre on a curve ``V(t)``."""

    kind: Literal["follow_curve"]
    builder: ClassVar[str] = "shotkit.moves.build:follow_curve"
    curve: CurveSpec = Field(description="the path V(t): polyline, spline or circle")
    feedforward: FeedForward = Field(
        1.0, description="weight of the curve-motion feed-forward (de2/dt of eq. 7)"
    )


class LevelHorizonSpec(SecondaryEntry):
    """Keep the image horizon level (no roll about the optical axis)."""

    kind: Literal["level_horizon"]
    builder: ClassVar[str] = "shotkit.moves.build:level_horizon"


class KeepSideSpec(SecondaryEntry):
    """The 180-degree rule: stay on one side of the vertical plane through a line.

    ``side`` is seen from above, walking along the line from its first point to its
    second: ``left`` is the side of ``z x (B - A)``.
    """

    kind: Literal["keep_side"]
    builder: ClassVar[str] = "shotkit.moves.build:keep_side"
    line: tuple[Ref, Ref] = Field(description="line of interest: 'object' or 'object.anchor'")
    side: Literal["left", "right"] = Field(
        description="seen from above, walking from line[0] to line[1]"
    )
    margin: NonNegative = Field(0.5, description="distance from the plane kept free (m)")
    feedforward: FeedForward = Field(
        1.0, description="weight of the line-motion feed-forward (de2/dt of eq. 7)"
    )

    @model_validator(mode="after")
    def _two_points(self) -> KeepSideSpec:
        if self.line[0] == self.line[1]:
            raise ValueError("the line of interest needs two different points")
        return self


class HeightBandSpec(SecondaryEntry):
    """Keep the camera centre between a floor and a ceiling height (world z).

    Under ``solver: qp`` the bounds are hard (velocity dampers): the camera never
    leaves the band; under ``projection`` a barrier inside ``margin`` pushes it back.
    """

    kind: Literal["height_band"]
    low: Coord | None = Field(None, description="lowest camera height (m, world z)")
    high: Coord | None = Field(None, description="highest camera height (m, world z)")
    margin: NonNegative = Field(0.2, description="distance inside a bound where the push starts")
    builder: ClassVar[str] = "shotkit.moves.build:height_band"

    @model_validator(mode="after")
    def _band(self) -> HeightBandSpec:
        if self.low is None and self.high is None:
            raise ValueError("give low, high or both")
        if self.low is not None and self.high is not None and self.high <= self.low:
            raise ValueError("high must be above low")
        return self
