"""Shot-file models of the camera-move costs, and their builders.

Three secondary-cost entries, each discriminated by ``kind`` like the other entries of
a shot's ``secondary`` list (their ``name`` and ``weight`` fields are the same):

``follow_curve``
    :class:`FollowCurveSpec`: stay on a curve (``curve``: ``polyline``, ``spline`` or
    ``circle``, itself discriminated by ``kind``), optionally attached to an object.
``level_horizon``
    :class:`LevelHorizonSpec`: no roll about the optical axis.
``keep_side``
    :class:`KeepSideSpec`: the 180-degree rule, stay on one side of a line of interest.

Angles in the file are in degrees unless ``degrees: false``; lengths in metres, times
in seconds. :func:`build` turns a validated entry into a cost; :func:`refs` lists the
object references an entry makes, for the loader's check against the scene.
"""

from __future__ import annotations

import math
from itertools import pairwise
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from shotkit.moves._common import ScenePoint
from shotkit.moves.curves import (
    CircleCurve,
    Curve,
    PlacedCurve,
    PolylineCurve,
    SplineCurve,
    arc_length_times,
)
from shotkit.moves.follow import TrajectoryFollowing
from shotkit.moves.horizon import LevelHorizon
from shotkit.moves.side import KeepSide
from shotkit.scene.world import World
from shotkit.shotfile.common import (
    MIN_TIME_STEP,
    Angle,
    Coord,
    Length,
    Name,
    NonNegative,
    Positive,
    Ref,
    Strict,
    Unit,
    Vec3,
)
from shotkit.tasks.secondary import SecondaryCost

Loc = tuple[str | int, ...]
FeedForward = Unit

# ----------------------------------------------------------------------------- curves


class _CurveBase(Strict):
    relative_to: Name | None = Field(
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

    def knots(self) -> tuple[np.ndarray, np.ndarray]:
        """``(times (m,), points (m, 3))``: the given times, or constant-speed ones."""
        pts = np.asarray(self.points, dtype=np.float64)
        if self.times is not None:
            return np.asarray(self.times, dtype=np.float64), pts
        assert self.duration is not None
        return arc_length_times(pts, self.duration, self.start or 0.0), pts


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


def build_curve(spec: PolylineCurveSpec | SplineCurveSpec | CircleCurveSpec) -> PlacedCurve:
    """The world-placed curve of a curve entry."""
    curve: Curve
    if isinstance(spec, CircleCurveSpec):
        k = math.pi / 180.0 if spec.degrees else 1.0
        if spec.angular_speed is not None:
            speed = spec.angular_speed * k
        else:
            assert spec.sweep is not None and spec.duration is not None
            speed = spec.sweep * k / spec.duration
        curve = CircleCurve(
            np.asarray(spec.centre, dtype=np.float64),
            spec.radius,
            speed,
            spec.start_angle * k,
            spec.height,
            spec.start,
            spec.duration,
        )
    elif isinstance(spec, SplineCurveSpec):
        curve = SplineCurve(*spec.knots(), spec.ends)
    else:
        curve = PolylineCurve(*spec.knots())
    return PlacedCurve(curve, spec.relative_to, spec.axes)


# ----------------------------------------------------------------------------- costs


class _MoveBase(Strict):
    name: Name | None = None
    weight: Positive = Field(1.0, description="gain of the secondary motion (1/s)")


class FollowCurveSpec(_MoveBase):
    """Trajectory following: keep the camera centre on a curve ``V(t)``."""

    kind: Literal["follow_curve"]
    curve: CurveSpec
    feedforward: FeedForward = Field(
        1.0, description="weight of the curve-motion feed-forward (de2/dt of eq. 7)"
    )


class LevelHorizonSpec(_MoveBase):
    """Keep the image horizon level (no roll about the optical axis)."""

    kind: Literal["level_horizon"]


class KeepSideSpec(_MoveBase):
    """The 180-degree rule: stay on one side of the vertical plane through a line.

    ``side`` is seen from above, walking along the line from its first point to its
    second: ``left`` is the side of ``z x (B - A)``.
    """

    kind: Literal["keep_side"]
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


MOVE_SPECS = (FollowCurveSpec, LevelHorizonSpec, KeepSideSpec)
MoveSpec = Annotated[FollowCurveSpec | LevelHorizonSpec | KeepSideSpec, Field(discriminator="kind")]


def build(
    spec: FollowCurveSpec | LevelHorizonSpec | KeepSideSpec,
    world: World,
    name: str | None = None,
) -> SecondaryCost:
    """The cost of a validated entry (its ``weight`` is the caller's to apply).

    Parameters
    ----------
    spec : FollowCurveSpec, LevelHorizonSpec or KeepSideSpec
    world : World
        The scene; object references are assumed checked (see :func:`refs`).
    name : str, optional
        Column label (default: ``spec.name`` or ``spec.kind``).

    Raises
    ------
    ValueError
        ``keep_side`` whose two points are vertically aligned at t = 0 (no plane).
    """
    label = name or spec.name or spec.kind
    if isinstance(spec, FollowCurveSpec):
        return TrajectoryFollowing(build_curve(spec.curve), label, spec.feedforward)
    if isinstance(spec, LevelHorizonSpec):
        return LevelHorizon(label)
    a, b = ScenePoint.parse(spec.line[0]), ScenePoint.parse(spec.line[1])
    ab = b.position(world, 0.0) - a.position(world, 0.0)
    if math.hypot(float(ab[0]), float(ab[1])) < 1e-9:
        raise ValueError(
            f"keep_side: {spec.line[0]} and {spec.line[1]} are on one vertical:"
            " the line of interest defines no side"
        )
    return KeepSide(a, b, spec.side, spec.margin, label, spec.feedforward)


def refs(spec: FollowCurveSpec | LevelHorizonSpec | KeepSideSpec) -> list[tuple[Loc, str]]:
    """Object references of an entry: ``(location inside the entry, 'object[.anchor]')``.

    E.g. ``[(("line", 0), "actor.head"), (("line", 1), "prop")]``; the loader prefixes
    ``("secondary", i)`` and checks each against the scene.
    """
    if isinstance(spec, FollowCurveSpec):
        rel = spec.curve.relative_to
        return [] if rel is None else [(("curve", "relative_to"), rel)]
    if isinstance(spec, KeepSideSpec):
        return [(("line", 0), spec.line[0]), (("line", 1), spec.line[1])]
    return []
