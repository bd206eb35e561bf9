"""``secondary`` entries planned offline: ``follow_plan``.

The whole future of the scene is known before the camera moves (every motion is a
function of time). ``follow_plan`` uses it: at compile time a planning pre-pass finds a
guide path around the target that keeps it in sight and the camera clear of every
obstacle, and the camera follows that path as a secondary task while the image task
keeps the framing. Lengths in metres, times in seconds. The builder is
``shotkit.planning.build:follow_plan``.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal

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
    Unit,
)
from shotkit.shotfile.registry import SecondaryEntry

#: Time between the samples of a planned guide (s): ``shotkit.planning.guide``.
DENSE_STEP = 0.05
#: The rings' share of the set distance when neither ``tolerance`` nor
#: ``control.distance_band`` says.
DEFAULT_TOLERANCE = 0.25
#: The largest rings' share taken from ``control.distance_band`` (a band of 1, a floor
#: at 0, would put the inner ring on the target).
MAX_BAND_TOLERANCE = 0.9
#: Fewest plan layers: the guide is a smoothing spline through the start and the layer
#: points, which needs five of them.
MIN_LAYERS = 4


class FollowPlanSpec(SecondaryEntry):
    """Follow a target along a guide path planned offline (visibility and clearance).

    The pre-pass searches, every ``step`` seconds up to ``horizon``, the camera
    positions on rings around the target (``distance`` give or take ``tolerance``, at
    ``height``) for the cheapest sequence: a clear line of sight to the whole target,
    at least ``clearance`` from every obstacle, near the set distance, moving little.
    The sequence is smoothed to an acceleration of at most ``max_accel`` and followed
    with feed-forward. A camera that falls ``stall_lag`` behind the guide for
    ``stall_time`` is reported as stalled (``summary.json``, the CLI).
    """

    kind: Literal["follow_plan"]
    builder: ClassVar[str] = "shotkit.planning.build:follow_plan"
    target: Ref = Field(description="the point followed: 'object' or 'object.anchor'")
    distance: Length | None = Field(
        None, description="set camera-target distance (m, horizontal); none: the start's"
    )
    tolerance: Float | None = Field(
        None,
        ge=0.0,
        lt=1.0,
        description="the rings span distance x (1 +- tolerance); none: control.distance_band"
        " when set (the camera is then held in that band), else 0.25",
    )
    height: Coord | None = Field(None, description="camera height (m); none: the start's")
    clearance: Length = Field(0.5, description="planned distance to every obstacle (m)")
    sight_margin: NonNegative = Field(
        0.15, description="obstacles grown by this (m) for the line-of-sight test"
    )
    obstacles: list[ObjectRef] | None = Field(
        None,
        description="obstacles and occluders (default: every visible object but the"
        " target, what is attached to it, the task's objects and the ground)",
    )
    horizon: Positive | None = Field(
        None,
        description="planned time from t = 0 (s), at least 4 steps; none: until the target"
        " stops (at least 4 steps)",
    )
    step: Float = Field(0.25, ge=0.02, le=5.0, description="time between plan layers (s)")
    angles: Int = Field(72, ge=8, le=720, description="candidate directions per ring")
    rings: Int = Field(
        5,
        ge=1,
        le=21,
        description="candidate distances (m) around the target, within distance x (1 +- tolerance)",
    )
    max_speed: Positive = Field(2.0, description="camera speed bound of the search (m/s)")
    max_accel: Positive = Field(1.0, description="acceleration bound of the smoothed guide (m/s^2)")
    ease_in: NonNegative = Field(
        1.5, description="time (s) over which the guide leaves the resting start"
    )
    bearing: Literal["any", "behind", "ahead"] = Field(
        "any", description="preferred side of the target, along its walking direction"
    )
    feedforward: Unit = Field(1.0, description="weight of the guide-motion feed-forward")
    stall_lag: Length = Field(0.5, description="lag behind the guide (m) that counts as stalling")
    stall_time: Positive = Field(0.5, description="how long the lag must last (s)")

    @model_validator(mode="after")
    def _horizon(self) -> FollowPlanSpec:
        if self.horizon is not None and self.horizon < MIN_LAYERS * self.step:
            raise ValueError(
                f"horizon must be at least {MIN_LAYERS} steps ({MIN_LAYERS * self.step:g} s):"
                " the guide is smoothed through the start and the layer points"
            )
        return self

    def plan_size(self, horizon: float) -> tuple[int, int, int]:
        """``(layers, candidates, guide samples)`` of the search over ``horizon`` (s): what
        ``shotkit.planning.guide.plan_guide`` allocates, from the validated numbers."""
        layers = max(math.ceil(horizon / self.step - 1e-9), 1)
        samples = max(math.ceil(horizon / DENSE_STEP - 1e-9), 2) + 1
        return layers, self.angles * self.rings, samples
