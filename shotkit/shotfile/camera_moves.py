"""Named camera moves of cinematography (paper sec. 4.1) and what they compile into.

A shot may say *what kind of shot it is* with ``move:`` instead of (or before) writing
the task stack by hand. Each move expands, at load time, into ordinary shot entries:
features prepended to ``task``, control settings, and secondary costs appended to
``secondary``; ``shotkit compile`` shows the result. Everything a move sets can still
be tuned in the shot's own ``control`` and ``secondary`` sections.

``pan``
    A tripod: the camera position is locked, it pans and tilts to hold one or two
    subjects where the shot puts them (``at``, frame fractions), or a straight line
    (``line`` through two points, at ``line_at`` = (rho, theta in degrees)). ->
    ``points`` (or ``line``) feature, ``control.rig: tripod``, a ``level_horizon``
    cost (one point leaves the roll free).
``track``
    A rigid camera-subject link: four (or more) points held as seen from a reference
    camera, with the moving-target feed-forward on. -> ``points`` feature
    (``desired.from_camera``), ``control.feedforward: 1``.
``apex``
    Two subjects framed together, each at its own screen position (default one third
    and two thirds of the width). -> ``points`` feature of the two subjects, a
    ``level_horizon`` secondary cost.
``external_view`` / ``internal_view``
    Over-the-shoulder and reverse shots around a line of interest between two
    characters: the camera stays on one side of it (the 180-degree rule). External:
    both subjects in frame (``subject`` and the ``other``'s shoulder); internal: only
    the subject. -> ``points``/``point`` feature, ``keep_side`` (line through the two
    characters), ``level_horizon`` and ``keep_distance`` (the subject, at the start's
    distance unless ``distance`` is given) secondary costs, and the moving-subject
    feed-forward. External: under ``control.distance_band`` also a floor on the
    distance to the ``other`` (``keep_distance`` with ``near_only`` and ``rows_only``),
    so that the camera never closes on the foreground shoulder.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import Length, PoseSpec, Positive, Ref, Unit, Vec2
from shotkit.shotfile.registry import Kinds, MoveEntryBase

Loc = tuple[str | int, ...]
Entries = tuple[list[dict[str, Any]], dict[str, Any], list[dict[str, Any]]]
_LEVEL = {"kind": "level_horizon", "name": "level", "weight": 2.0}
THIRDS: tuple[Vec2, Vec2] = ((1.0 / 3.0, 0.45), (2.0 / 3.0, 0.45))


class PanMove(MoveEntryBase):
    """Tripod pan/tilt holding one or two subjects at frame fractions, or a line."""

    kind: Literal["pan"]
    subjects: list[Ref] = Field(
        default_factory=list, max_length=2, description="one or two points held at 'at'"
    )
    at: list[Vec2] | None = Field(
        None, description="frame fractions per subject (default: centre, or the thirds)"
    )
    line: tuple[Ref, Ref] | None = Field(
        None, description="instead of subjects: a straight line through two points"
    )
    line_at: Vec2 = Field(
        (0.0, 0.0), description="the line's (rho, theta in degrees): default vertical, centred"
    )

    @model_validator(mode="after")
    def _sizes(self) -> PanMove:
        if bool(self.subjects) == (self.line is not None):
            raise ValueError("a pan holds 'subjects' (one or two points) or a 'line', not both")
        if self.at is not None and len(self.at) != len(self.subjects):
            raise ValueError(f"'at' needs {len(self.subjects)} position(s), one per subject")
        return self

    def expand(self) -> Entries:
        if self.line is not None:
            task = {
                "kind": "line",
                "name": "pan",
                "through": list(self.line),
                "desired": {"values": list(self.line_at)},
            }
        else:
            at = self.at or ([(0.5, 0.5)] if len(self.subjects) == 1 else list(THIRDS))
            task = {
                "kind": "points",
                "name": "pan",
                "points": list(self.subjects),
                "desired": {"fraction": [list(p) for p in at]},
            }
        return [task], {"rig": "tripod"}, [dict(_LEVEL)]


class TrackMove(MoveEntryBase):
    """Rigid link to a moving subject: its points held as seen from a reference camera."""

    kind: Literal["track"]
    points: list[Ref] = Field(min_length=4, description="four or more points: full rank")
    view: PoseSpec = Field(description="where the camera would see the subject as wanted (t=0)")
    feedforward: Unit = Field(1.0, description="control.feedforward: moving-target feed-forward")

    def expand(self) -> Entries:
        task = {
            "kind": "points",
            "name": "track",
            "points": list(self.points),
            "desired": {"from_camera": self.view.model_dump(exclude_defaults=True)},
        }
        return [task], {"feedforward": self.feedforward}, []


class ApexMove(MoveEntryBase):
    """Two subjects framed together, each at its own screen position."""

    kind: Literal["apex"]
    subjects: tuple[Ref, Ref] = Field(description="the two points framed")
    at: tuple[Vec2, Vec2] = Field(THIRDS, description="frame fractions of the two subjects")
    level: bool = Field(True, description="also keep the horizon level")

    def expand(self) -> Entries:
        task = {
            "kind": "points",
            "name": "apex",
            "points": list(self.subjects),
            "desired": {"fraction": [list(p) for p in self.at]},
        }
        return [task], {}, [dict(_LEVEL)] if self.level else []


class ViewMove(MoveEntryBase):
    """External (over the shoulder) or internal (reverse) view across a line of interest."""

    kind: Literal["external_view", "internal_view"]
    subject: Ref = Field(description="the character the shot is about (facing the camera)")
    other: Ref = Field(description="the other end of the line of interest")
    side: Literal["left", "right"] = Field(
        description="side of the line kept, seen from above walking from subject to other"
    )
    at: Vec2 = Field((2.0 / 3.0, 0.4), description="frame fraction of the subject")
    other_at: Vec2 = Field((0.25, 0.45), description="external view: frame fraction of the other")
    margin: Positive = Field(0.5, description="distance kept from the line's vertical plane (m)")
    side_weight: Positive = Field(2.0, description="gain of the 180-degree rule (1/s)")
    distance: Length | None = Field(
        None,
        description="camera-subject distance kept (m); none: the distance at the start",
    )
    distance_weight: Positive = Field(2.0, description="gain of the distance keeping (1/s)")
    keep_distance: bool = Field(True, description="false: leave the distance free")
    other_floor: bool = Field(
        True,
        description="external view, under a distance band: the camera never closes on the"
        " other (hard rows only: at least (1 - band) x its start distance)",
    )
    feedforward: Unit = Field(1.0, description="moving-subject feed-forward (control)")

    def expand(self) -> Entries:
        task: dict[str, Any]
        if self.kind == "external_view":
            task = {
                "kind": "points",
                "name": "external",
                "points": [self.subject, self.other],
                "desired": {"fraction": [list(self.at), list(self.other_at)]},
            }
        else:
            task = {
                "kind": "point",
                "name": "internal",
                "point": self.subject,
                "desired": {"fraction": [list(self.at)]},
            }
        side = {
            "kind": "keep_side",
            "name": "line_of_interest",
            "line": [self.subject, self.other],
            "side": self.side,
            "margin": self.margin,
            "weight": self.side_weight,
        }
        secondary = [side, dict(_LEVEL)]
        if self.keep_distance:
            keep: dict[str, Any] = {
                "kind": "keep_distance",
                "name": "distance",
                "target": self.subject,
                "weight": self.distance_weight,
            }
            if self.distance is not None:
                keep["distance"] = self.distance
            secondary.append(keep)
        if self.kind == "external_view" and self.other_floor:
            # the foreground shoulder: a floor on its distance, rows only (no cost, and
            # nothing at all without control.distance_band)
            secondary.append(
                {
                    "kind": "keep_distance",
                    "name": "other_floor",
                    "target": self.other,
                    "near_only": True,
                    "rows_only": True,
                }
            )
        return [task], {"feedforward": self.feedforward}, secondary


#: The named camera moves of ``move:``.
MOVES: Kinds[MoveEntryBase] = Kinds(
    "camera move", MoveEntryBase, (PanMove, TrackMove, ApexMove, ViewMove), "shotkit.moves"
)
