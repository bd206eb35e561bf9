"""``secondary`` entries of camera rigs: a dolly on a rail, a crane.

A rig is a hard constraint on the camera's motion (solver ``qp``): the image tasks then
use what motion it leaves. The builders are in ``shotkit.rigs``.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Annotated, ClassVar, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    Float,
    Length,
    NonNegative,
    Positive,
    Ref,
    Strict,
    Vec3,
)
from shotkit.shotfile.registry import SecondaryEntry


class DollyKeySpec(Strict):
    t: NonNegative = Field(description="time (s)")
    at: NonNegative = Field(description="position on the rail: metres, or a fraction (by)")


class DollySpec(SecondaryEntry):
    """The camera rides a rail: a smooth curve (or polyline) through points.

    Where on the rail: ``keys`` (positions at times, eased between them), ``auto`` (the
    point of the rail nearest a target, approached with ``weight``), or neither (the
    image tasks and the other costs move it along the rail). Pan, tilt and roll stay
    free.
    """

    kind: Literal["dolly"]
    rail: list[Vec3] = Field(min_length=2, description="points the rail passes through (m)")
    smooth: bool = Field(True, description="a cubic spline through the points (false: straight)")
    keys: list[DollyKeySpec] | None = Field(
        None, min_length=1, description="positions on the rail at times, in time order"
    )
    by: Literal["metres", "fraction"] = Field(
        "metres", description="keys' 'at': arc length (m) or fraction of the rail"
    )
    auto: Ref | None = Field(None, description="follow the point of the rail nearest this target")
    gain: Positive = Field(5.0, description="pull back onto the rail (1/s)")
    builder: ClassVar[str] = "shotkit.rigs.dolly:build"
    needs_qp: ClassVar[bool] = True

    @model_validator(mode="after")
    def _one_way(self) -> DollySpec:
        if self.keys is not None and self.auto is not None:
            raise ValueError("give keys or auto, not both")
        if self.keys is not None:
            for a, b in pairwise(self.keys):
                if b.t <= a.t:
                    raise ValueError("keys must be in increasing time")
            if self.by == "fraction" and any(k.at > 1.0 for k in self.keys):
                raise ValueError("with by: fraction, keys' 'at' is in [0, 1]")
        return self


class CraneSpec(SecondaryEntry):
    """The camera at the end of a crane arm: a pivot, an arm length (fixed or a
    telescoping range), and optional ranges of the arm's yaw and pitch."""

    kind: Literal["crane"]
    base: Vec3 = Field(description="pivot of the arm (m, world)")
    arm: Length | tuple[Length, Length] = Field(
        description="arm length (m), or [shortest, longest] for a telescoping arm"
    )
    yaw: (
        tuple[Annotated[Float, Field(ge=-360, le=360)], Annotated[Float, Field(ge=-360, le=360)]]
        | None
    ) = Field(None, description="[min, max] yaw of the arm (degrees about world z, from +x)")
    pitch: (
        tuple[Annotated[Float, Field(ge=-90, le=90)], Annotated[Float, Field(ge=-90, le=90)]] | None
    ) = Field(None, description="[min, max] pitch of the arm above the horizontal (degrees)")
    gain: Positive = Field(5.0, description="pull back onto the arm length (1/s)")
    speed: Positive = Field(
        0.25, description="fastest approach to a yaw or pitch limit at 10 degrees (rad/s)"
    )
    builder: ClassVar[str] = "shotkit.rigs.crane:build"
    needs_qp: ClassVar[bool] = True

    @model_validator(mode="after")
    def _ranges(self) -> CraneSpec:
        if isinstance(self.arm, tuple) and self.arm[1] <= self.arm[0]:
            raise ValueError("arm: the longest must exceed the shortest")
        for name, rng in (("yaw", self.yaw), ("pitch", self.pitch)):
            if rng is not None and rng[1] <= rng[0]:
                raise ValueError(f"{name}: max must exceed min")
        return self


__all__ = ["CraneSpec", "DollyKeySpec", "DollySpec"]
