"""``expect:``: what a run must show, for ``shotkit check`` (CI regression shots).

Each key is a threshold on a figure the run measures (the summary's, or the
trajectory's); a shot without ``expect:`` is held to :data:`DEFAULTS` (with the default
gates on, ``check.expectations.default_gates``: its profile's gates, which an ``expect:``
key replaces one by one). ``golden`` sets the tolerances of the comparison with the
shot's golden.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    Coord,
    Float,
    NonNegative,
    Positive,
    Ref,
    Strict,
    Unit,
)

#: What a shot without ``expect:`` must show (README, "CI regression shots").
DEFAULTS: dict[str, object] = {"converged": True, "clearance": 0.0}


class VisibilityExpect(Strict):
    """The visible fraction of one target over the output frames: a whole object, or
    the part of it about one of its anchors (``object.anchor``: the anchor's pixel, or
    with ``radius`` the disc of that sphere)."""

    target: Ref = Field(
        description="the object whose visible fraction is measured, or 'object.anchor': its"
        " pixels about that anchor"
    )
    radius: NonNegative | None = Field(
        None,
        description="with an 'object.anchor' target: the radius (m) of the sphere about the"
        " anchor whose image is measured (none: the anchor's one pixel)",
    )
    min: Unit | None = Field(None, description="least visible fraction on any frame")
    below: Unit = Field(0.95, description="the fraction under which a frame counts as poor")
    share_below: Unit | None = Field(
        None, description="largest share of frames (0-1) more hidden than 'below'"
    )
    since: Literal["start", "seen"] = Field(
        "start",
        description="the frames counted: all ('start'), or all but a reveal's ('seen': those"
        " from the least visible frame before the first at least 'below' visible up to it;"
        " a target never that visible fails)",
    )

    @model_validator(mode="after")
    def _something(self) -> VisibilityExpect:
        if self.min is None and self.share_below is None:
            raise ValueError("give min, share_below or both")
        if self.radius is not None and self.target.anchor is None:
            raise ValueError("radius needs an 'object.anchor' target")
        return self

    @property
    def name(self) -> str:
        """The target as the file writes it: the metric is ``visibility:<name>``."""
        return str(self.target)


class FramingExpect(Strict):
    """The image error of the task's image-position rows after a settle time."""

    after: NonNegative = Field(0.0, description="settle time (s) before the check applies")
    px: Positive | None = Field(None, description="largest error of any image row (pixels)")
    fraction: Annotated[Float, Field(gt=0, le=1)] | None = Field(
        None, description="largest error of any image row (fractions of the frame width)"
    )

    @model_validator(mode="after")
    def _one(self) -> FramingExpect:
        if (self.px is None) == (self.fraction is None):
            raise ValueError("give px or fraction")
        return self


class MotionExpect(Strict):
    """Bounds on how the camera moves (the summary's ``motion``)."""

    acc_linear: NonNegative | None = Field(None, description="largest acceleration (m/s^2)")
    acc_angular: NonNegative | None = Field(
        None, description="largest angular acceleration (deg/s^2)"
    )
    jerk_linear: NonNegative | None = Field(None, description="largest jerk (m/s^3)")
    jerk_angular: NonNegative | None = Field(None, description="largest angular jerk (deg/s^3)")
    chatter: NonNegative | None = Field(None, description="most twist sign reversals per second")
    zigzag: NonNegative | None = Field(
        None, description="most steps at which the acceleration zigzags"
    )
    speed: NonNegative | None = Field(None, description="largest camera speed (m/s)")
    first_step: NonNegative | None = Field(None, description="largest first-step speed (m/s)")
    jerk_after: NonNegative = Field(
        0.2,
        description="the jerk is checked on the poses from this time (s) on: the start's"
        " ramp is left out",
    )


class HorizonExpect(Strict):
    """The camera's roll about its optical axis stays near the shot's horizon target."""

    max: NonNegative = Field(
        1.0,
        description="largest |roll - target| (degrees), the target being control.horizon"
        " (0 when level or free)",
    )
    after: NonNegative = Field(
        0.0,
        description="settle time (s); the check also starts only once the roll first comes"
        " within max (a rolled start is brought back, not failed)",
    )


class HoldExpect(Strict):
    """No camera motion while a task's subject stays inside the task's dead zone."""

    task: str = Field(description="the task (by name) whose zone.dead is watched")
    speed: NonNegative = Field(0.01, description="largest camera speed (m/s) while held")
    angular: NonNegative = Field(0.5, description="largest camera turn rate (deg/s) while held")
    after: NonNegative = Field(
        0.3,
        description="time (s) the subject must have been inside the dead zone before the"
        " camera must be still (a jerk-limited camera cannot stop at once)",
    )


class DistanceExpect(Strict):
    """The camera's distance to a scene point stays in a range."""

    target: Ref = Field(description="the point: object or object.anchor")
    range: tuple[NonNegative, NonNegative] = Field(description="[min, max] (m)")
    after: NonNegative = Field(0.0, description="settle time (s) before the check applies")

    @model_validator(mode="after")
    def _order(self) -> DistanceExpect:
        if self.range[1] < self.range[0]:
            raise ValueError("range: max is below min")
        return self


class SideExpect(Strict):
    """The camera stays on one side of the vertical plane through a line (180-degree rule)."""

    line: tuple[Ref, Ref] = Field(description="the line of interest: two scene points")
    side: Literal["left", "right"] = Field(description="seen from the first point to the second")


class GoldenTolerance(Strict):
    """How far a run may be from its golden and still match."""

    position: Positive = Field(1e-6, description="camera position (m)")
    angle: Positive = Field(1e-4, description="camera orientation (degrees)")
    fov: Positive = Field(1e-6, description="field of view (degrees)")
    metrics: Positive = Field(1e-6, description="summary figures, relative (of max(|golden|, 1))")


class ExpectSpec(Strict):
    """What the run must show (``shotkit check``); see README, "CI regression shots"."""

    converged: bool | None = Field(None, description="the task converged (true) or must not")
    final_error: Positive | None = Field(None, description="largest final error norm")
    visibility: list[VisibilityExpect] | None = Field(
        None, min_length=1, description="per target: least visible fraction, share of poor frames"
    )
    clearance: Coord | None = Field(
        None, description="least clearance (m) of the camera to any obstacle surface"
    )
    framing: FramingExpect | None = Field(None, description="image error after a settle time")
    motion: MotionExpect | None = Field(None, description="acceleration, jerk, chatter, speed")
    distance: list[DistanceExpect] | None = Field(
        None, min_length=1, description="distances to scene points in ranges"
    )
    side: SideExpect | None = Field(None, description="stay on one side of a line")
    horizon: HorizonExpect | None = Field(
        None, description="roll about the optical axis (degrees) against the horizon target"
    )
    hold: HoldExpect | None = Field(
        None, description="no camera motion while a task's subject is inside its dead zone"
    )
    defaults: bool = Field(
        True,
        description="false: no default gate applies, only the keys written here (with the"
        " default gates on, each key written here replaces the default of the same name)",
    )
    golden: GoldenTolerance = Field(
        default_factory=GoldenTolerance, description="tolerances of the golden comparison"
    )
