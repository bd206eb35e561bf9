"""Builders of the camera-move costs: ``follow_curve``, ``level_horizon``, ``keep_side``.

Each is named by its file model in ``shotkit.shotfile.moves`` and called by the compiler
as ``build(entry, world, name=..., task_objects=...)``; the entry's ``weight`` is the
caller's to apply.
"""

from __future__ import annotations

import math

import numpy as np

from shotkit.errors import EntryProblem
from shotkit.geometry.types import Pose
from shotkit.moves import curves as cv
from shotkit.moves._common import ScenePoint
from shotkit.moves.follow import TrajectoryFollowing
from shotkit.moves.height import HeightBand
from shotkit.moves.horizon import LevelHorizon
from shotkit.moves.side import KeepSide
from shotkit.scene.world import World
from shotkit.shotfile.moves import (
    CircleCurveSpec,
    FollowCurveSpec,
    HeightBandSpec,
    KeepSideSpec,
    LevelHorizonSpec,
    PolylineCurveSpec,
    SplineCurveSpec,
)

__all__ = ["build_curve", "follow_curve", "height_band", "keep_side", "level_horizon"]


def _knots(spec: PolylineCurveSpec | SplineCurveSpec) -> tuple[np.ndarray, np.ndarray]:
    """``(times (m,), points (m, 3))``: the given times, or constant-speed ones."""
    pts = np.asarray(spec.points, dtype=np.float64)
    if spec.times is not None:
        return np.asarray(spec.times, dtype=np.float64), pts
    assert spec.duration is not None
    return cv.arc_length_times(pts, spec.duration, spec.start or 0.0), pts


def build_curve(spec: PolylineCurveSpec | SplineCurveSpec | CircleCurveSpec) -> cv.PlacedCurve:
    """The world-placed curve of a curve entry."""
    curve: cv.Curve
    if isinstance(spec, CircleCurveSpec):
        k = math.pi / 180.0 if spec.degrees else 1.0
        if spec.angular_speed is not None:
            speed = spec.angular_speed * k
        else:
            assert spec.sweep is not None and spec.duration is not None
            speed = spec.sweep * k / spec.duration
        curve = cv.CircleCurve(
            np.asarray(spec.centre, dtype=np.float64),
            spec.radius,
            speed,
            spec.start_angle * k,
            spec.height,
            spec.start,
            spec.duration,
        )
    elif isinstance(spec, SplineCurveSpec):
        curve = cv.SplineCurve(*_knots(spec), spec.ends)
    else:
        curve = cv.PolylineCurve(*_knots(spec))
    rel = None if spec.relative_to is None else spec.relative_to.object
    return cv.PlacedCurve(curve, rel, spec.axes)


def follow_curve(
    entry: FollowCurveSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> TrajectoryFollowing:
    """Trajectory following of the entry's curve."""
    return TrajectoryFollowing(build_curve(entry.curve), name, entry.feedforward)


def level_horizon(
    entry: LevelHorizonSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> LevelHorizon:
    """No roll about the optical axis."""
    return LevelHorizon(name)


def keep_side(
    entry: KeepSideSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> KeepSide:
    """The 180-degree rule about the entry's line of interest.

    Raises
    ------
    EntryProblem
        The two points are vertically aligned at t = 0 (no plane).
    """
    a, b = (ScenePoint.parse(r) for r in entry.line)
    ab = b.position(world, 0.0) - a.position(world, 0.0)
    if math.hypot(float(ab[0]), float(ab[1])) < 1e-9:
        raise EntryProblem(
            ("line",),
            f"keep_side: {entry.line[0]} and {entry.line[1]} are on one vertical:"
            " the line of interest defines no side",
        )
    return KeepSide(a, b, entry.side, entry.margin, name, entry.feedforward)


def height_band(
    entry: HeightBandSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> HeightBand:
    """The height band (a barrier cost, and hard rows under the qp solver)."""
    return HeightBand(entry.low, entry.high, entry.margin, name)
