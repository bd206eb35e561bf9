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
    characters) and ``level_horizon`` secondary costs.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import PoseSpec, Positive, Ref, Strict, Unit, Vec2

Loc = tuple[str | int, ...]
THIRDS: tuple[Vec2, Vec2] = ((1.0 / 3.0, 0.45), (2.0 / 3.0, 0.45))


class PanMove(Strict):
    """Tripod pan/tilt holding one or two subjects at frame fractions, or a line."""

    kind: Literal["pan"]
    subjects: list[Ref] = Field(default_factory=list, max_length=2)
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


class TrackMove(Strict):
    """Rigid link to a moving subject: its points held as seen from a reference camera."""

    kind: Literal["track"]
    points: list[Ref] = Field(min_length=4, description="four or more points: full rank")
    view: PoseSpec = Field(description="where the camera would see the subject as wanted (t=0)")
    feedforward: Unit = 1.0


class ApexMove(Strict):
    """Two subjects framed together, each at its own screen position."""

    kind: Literal["apex"]
    subjects: tuple[Ref, Ref]
    at: tuple[Vec2, Vec2] = Field(THIRDS, description="frame fractions of the two subjects")
    level: bool = Field(True, description="also keep the horizon level")


class ViewMove(Strict):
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
    side_weight: Positive = 2.0


MoveEntry = Annotated[PanMove | TrackMove | ApexMove | ViewMove, Field(discriminator="kind")]


def move_refs(move: MoveEntry) -> list[tuple[Loc, str]]:
    """Object references of a move: ``(location inside the move, 'object[.anchor]')``."""
    if isinstance(move, PanMove):
        if move.line is not None:
            return [(("line", i), r) for i, r in enumerate(move.line)]
        return [(("subjects", i), r) for i, r in enumerate(move.subjects)]
    if isinstance(move, TrackMove):
        return [(("points", i), r) for i, r in enumerate(move.points)]
    if isinstance(move, ApexMove):
        return [(("subjects", i), r) for i, r in enumerate(move.subjects)]
    return [(("subject",), move.subject), (("other",), move.other)]


def expand(move: MoveEntry) -> tuple[list[dict], dict, list[dict]]:
    """What a move becomes: (task entries, control settings, secondary entries).

    Entries are plain dictionaries of the shot-file format, validated by the caller
    with the shot models, so a move can produce nothing a shot file could not say.
    """
    if isinstance(move, PanMove):
        if move.line is not None:
            task = {
                "kind": "line",
                "name": "pan",
                "through": list(move.line),
                "desired": {"values": list(move.line_at)},
            }
        else:
            at = move.at or ([(0.5, 0.5)] if len(move.subjects) == 1 else list(THIRDS))
            task = {
                "kind": "points",
                "name": "pan",
                "points": list(move.subjects),
                "desired": {"fraction": [list(p) for p in at]},
            }
        level = [{"kind": "level_horizon", "name": "level", "weight": 2.0}]
        return [task], {"rig": "tripod"}, level
    if isinstance(move, TrackMove):
        task = {
            "kind": "points",
            "name": "track",
            "points": list(move.points),
            "desired": {"from_camera": move.view.model_dump(exclude_defaults=True)},
        }
        return [task], {"feedforward": move.feedforward}, []
    if isinstance(move, ApexMove):
        task = {
            "kind": "points",
            "name": "apex",
            "points": list(move.subjects),
            "desired": {"fraction": [list(p) for p in move.at]},
        }
        secondary = (
            [{"kind": "level_horizon", "name": "level", "weight": 2.0}] if move.level else []
        )
        return [task], {}, secondary
    external = move.kind == "external_view"
    if external:
        task = {
            "kind": "points",
            "name": "external",
            "points": [move.subject, move.other],
            "desired": {"fraction": [list(move.at), list(move.other_at)]},
        }
    else:
        task = {
            "kind": "point",
            "name": "internal",
            "point": move.subject,
            "desired": {"fraction": [list(move.at)]},
        }
    secondary = [
        {
            "kind": "keep_side",
            "name": "line_of_interest",
            "line": [move.subject, move.other],
            "side": move.side,
            "margin": move.margin,
            "weight": move.side_weight,
        },
        {"kind": "level_horizon", "name": "level", "weight": 2.0},
    ]
    return [task], {}, secondary
