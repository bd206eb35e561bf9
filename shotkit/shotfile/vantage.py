"""``secondary`` entry ``vantage``: where the camera stands relative to where a subject faces.

A vantage is the toric-space position of the camera about a subject (Lino & Christie
2012, 2015): an azimuth around the subject's facing, an elevation, a distance.

- ``azimuth_deg``: 0 in front of the subject (the camera sees its face), 90 on its left
  side, 180 behind it, -90 (or 270) on its right; counter-clockwise seen from above.
- ``elevation_deg``: above the subject point's horizontal plane (negative: below).
- ``distance``: from the subject point (m).

The subject's facing is its object's local +x axis (``scene.world.facing_at``). A
vantage is fixed (``vantage`` or ``azimuth_deg``), changes once (``from``, ``to``,
``start``, ``duration``) or runs through ``keys``; between two values the azimuth,
the elevation and the distance are eased (quintic smoothstep: at rest at each key), so
the camera goes round the subject, never along a chord. The builder is
``shotkit.moves.vantage:build_vantage``.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    MIN_TIME_STEP,
    Length,
    NonNegative,
    Positive,
    Ref,
    Strict,
    StrictNumber,
    Unit,
)
from shotkit.shotfile.registry import SecondaryEntry

#: The named vantages: their azimuth (degrees) around the subject's facing.
PRESETS: dict[str, float] = {
    "front": 0.0,
    "three_quarter_front": 45.0,
    "three_quarter_front_left": 45.0,
    "profile_left": 90.0,
    "three_quarter_back": 135.0,
    "three_quarter_back_left": 135.0,
    "behind": 180.0,
    "three_quarter_back_right": -135.0,
    "profile_right": -90.0,
    "three_quarter_front_right": -45.0,
}

PresetName = Literal[
    "front",
    "three_quarter_front",
    "three_quarter_front_left",
    "profile_left",
    "three_quarter_back",
    "three_quarter_back_left",
    "behind",
    "three_quarter_back_right",
    "profile_right",
    "three_quarter_front_right",
]

#: Largest |elevation| (degrees): straight above the subject the azimuth is undefined.
MAX_ELEVATION = 80.0

Azimuth = Annotated[float, StrictNumber(), Field(ge=-720.0, le=720.0)]
Elevation = Annotated[float, StrictNumber(), Field(ge=-MAX_ELEVATION, le=MAX_ELEVATION)]


class VantageValue(Strict):
    """One vantage: a named one or an azimuth, and optionally an elevation and a distance."""

    vantage: PresetName | None = Field(
        None,
        description="a named azimuth: front 0, three_quarter_front(_left) 45, profile_left"
        " 90, three_quarter_back(_left) 135, behind 180, three_quarter_back_right -135,"
        " profile_right -90, three_quarter_front_right -45 (degrees)",
    )
    azimuth_deg: Azimuth | None = Field(
        None,
        description="degrees around the subject's facing: 0 in front (its face), 90 its"
        " left, 180 behind, -90 its right (counter-clockwise seen from above)",
    )
    elevation_deg: Elevation | None = Field(
        None,
        description="degrees above the subject point's horizontal plane (-80..80); none:"
        " the previous value's, at first the camera's at the start",
    )
    distance: Length | None = Field(
        None,
        description="from the subject point (m); none: the previous value's, at first the"
        " camera's at the start",
    )

    @model_validator(mode="after")
    def _one_azimuth(self) -> VantageValue:
        if (self.vantage is None) == (self.azimuth_deg is None):
            raise ValueError("give vantage (a name) or azimuth_deg, one of them")
        return self

    def azimuth(self) -> float:
        """The azimuth (degrees) this value names."""
        if self.vantage is not None:
            return PRESETS[self.vantage]
        assert self.azimuth_deg is not None
        return self.azimuth_deg


class VantageKey(VantageValue):
    """A vantage at a time (``keys``)."""

    at: NonNegative = Field(description="time (s) the camera is at this vantage")


Way = Literal["shortest", "increasing", "decreasing", "as_written"]


class VantageSpec(SecondaryEntry):
    """Hold the camera at a vantage about a subject: an azimuth around where it faces, an
    elevation, a distance; fixed, or changing over time round the subject.

    Give one of: ``vantage``/``azimuth_deg`` (fixed, with ``elevation_deg`` and
    ``distance``), ``from`` and ``to`` (with ``start`` and ``duration``), or ``keys``.
    """

    kind: Literal["vantage"]
    builder: ClassVar[str] = "shotkit.moves.vantage:build_vantage"
    subject: Ref = Field(
        description="the subject point: 'object' or 'object.anchor'; its facing is the"
        " local +x axis of the object (of the object it is attached to, at the top)"
    )
    vantage: PresetName | None = Field(
        None, description="a fixed named vantage (see from/to's values for the names)"
    )
    azimuth_deg: Azimuth | None = Field(None, description="a fixed azimuth (degrees)")
    elevation_deg: Elevation | None = Field(
        None, description="the fixed vantage's elevation (degrees); none: the start's"
    )
    distance: Length | None = Field(
        None, description="the fixed vantage's distance (m); none: the start's"
    )
    from_: VantageValue | None = Field(
        None, alias="from", description="the vantage before start (with to)"
    )
    to: VantageValue | None = Field(None, description="the vantage from start + duration on")
    start: NonNegative = Field(0.0, description="time (s) the change from -> to begins")
    duration: Positive | None = Field(None, description="how long (s) the change from -> to takes")
    keys: list[VantageKey] | None = Field(
        None,
        min_length=1,
        description="vantages at times, strictly increasing; held before the first and"
        " after the last, eased between",
    )
    way: Way = Field(
        "shortest",
        description="which way round from one azimuth to the next: shortest (exactly"
        " half a turn: increasing), increasing (counter-clockwise seen from above, toward"
        " the subject's left), decreasing, or as_written (the numbers as given: 0 to 720"
        " is two turns)",
    )
    feedforward: Unit = Field(
        1.0,
        description="weight of the feed-forward of the vantage's own motion (the schedule,"
        " the subject's travel and turning: de2/dt of eq. 7)",
    )
    across_line: Literal["refuse", "stop"] = Field(
        "refuse",
        description="a vantage that puts the camera across a keep_side line: refuse (an"
        " error at compile time) or stop (the line wins: under solver qp its hard row"
        " holds the camera at the line and vantage_error_deg shows by how much)",
    )

    @model_validator(mode="after")
    def _one_form(self) -> VantageSpec:
        fixed = self.vantage is not None or self.azimuth_deg is not None
        change = self.from_ is not None or self.to is not None
        keyed = self.keys is not None
        if fixed + change + keyed != 1:
            raise ValueError(
                "give one form: vantage or azimuth_deg (fixed), from and to (a change), or keys"
            )
        if fixed and self.vantage is not None and self.azimuth_deg is not None:
            raise ValueError("give vantage (a name) or azimuth_deg, not both")
        if not fixed and (self.elevation_deg is not None or self.distance is not None):
            raise ValueError(
                "elevation_deg and distance here are the fixed vantage's: give them in"
                " from/to or in each key"
            )
        if change:
            if self.from_ is None or self.to is None or self.duration is None:
                raise ValueError("a change needs from, to and duration")
        elif self.duration is not None or "start" in self.model_fields_set:
            raise ValueError("start and duration are the change's (from, to)")
        if self.keys is not None:
            ts = [k.at for k in self.keys]
            if any(b - a < MIN_TIME_STEP for a, b in pairwise(ts)):
                raise ValueError("keys: times (at) must be strictly increasing")
        return self

    def timed_values(self) -> list[tuple[float, VantageValue]]:
        """The entry's vantages at their times (s): one at 0 (fixed), two (a change), or
        the keys."""
        if self.keys is not None:
            return [(k.at, k) for k in self.keys]
        if self.from_ is not None and self.to is not None and self.duration is not None:
            return [(self.start, self.from_), (self.start + self.duration, self.to)]
        value = VantageValue(
            vantage=self.vantage,
            azimuth_deg=self.azimuth_deg,
            elevation_deg=self.elevation_deg,
            distance=self.distance,
        )
        return [(0.0, value)]
