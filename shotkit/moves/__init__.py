"""Camera moves of cinematography (paper, section 4.1) as secondary costs.

- :mod:`~shotkit.moves.curves`: curves ``V(t)`` (polyline, spline, circle), optionally
  attached to a moving object.
- :mod:`~shotkit.moves.follow`: :class:`TrajectoryFollowing`, ``h = 1/2 ||C - V(t)||^2``.
- :mod:`~shotkit.moves.horizon`: :class:`LevelHorizon`, no roll.
- :mod:`~shotkit.moves.side`: :class:`KeepSide`, the 180-degree rule.
- :mod:`~shotkit.moves.build`: the builders of the shot-file entries (models in
  :mod:`shotkit.shotfile.moves`).

Every cost follows ``shotkit.tasks.secondary.SecondaryCost``; the time-varying ones
(follow, side) also give ``rate(ctx)``, the explicit ``de2/dt`` of eq. 7.
"""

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
from shotkit.moves.horizon import LevelHorizon, horizon_roll
from shotkit.moves.side import KeepSide, side_normal

__all__ = [
    "CircleCurve",
    "Curve",
    "KeepSide",
    "LevelHorizon",
    "PlacedCurve",
    "PolylineCurve",
    "ScenePoint",
    "SplineCurve",
    "TrajectoryFollowing",
    "arc_length_times",
    "horizon_roll",
    "side_normal",
]
