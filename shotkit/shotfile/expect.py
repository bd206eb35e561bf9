"""``expect:``: what a run must show, for ``shotkit check`` (CI regression shots).

Each key is a check (:data:`CHECKS`: its model here, its evaluator in
``shotkit/check/checks/<key>.py``), a threshold on a figure the run measures (the
summary's, or the trajectory's); a shot without ``expect:`` is held to :data:`DEFAULTS`
(with the default gates on, ``check.expectations.default_gates``: its profile's gates,
which an ``expect:`` key replaces one by one). ``golden`` sets the tolerances of the
comparison with the shot's golden. :func:`expect_model` is the model of the block, built
from the registry.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Annotated, Any, ClassVar, Literal, get_args

from pydantic import Field, create_model, model_validator

from shotkit.geometry.composition import ShotSizeName
from shotkit.shotfile.common import (
    Coord,
    Float,
    Name,
    NonNegative,
    ObjectRef,
    Positive,
    Ref,
    Strict,
    Unit,
)
from shotkit.shotfile.registry import Check, CheckEntry, Checks

#: What a shot without ``expect:`` must show (the guide's "CI regression shots").
DEFAULTS: dict[str, object] = {"converged": True, "clearance": 0.0}


class VisibilityExpect(CheckEntry):
    """The visible fraction of one target over the output frames: a whole object, or
    the part of it about one of its anchors (``object.anchor``: the anchor's pixel, or
    with ``radius`` the disc of that sphere)."""

    key: ClassVar[str] = "visibility"
    key_description: ClassVar[str] = "per target: least visible fraction, share of poor frames"
    evaluator: ClassVar[Any] = "shotkit.check.checks.visibility:evaluate"
    many: ClassVar[bool] = True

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


class FramingExpect(CheckEntry):
    """The image error of the task's image-position rows after a settle time."""

    key: ClassVar[str] = "framing"
    key_description: ClassVar[str] = "image error after a settle time"
    evaluator: ClassVar[Any] = "shotkit.check.checks.framing:evaluate"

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


class MotionExpect(CheckEntry):
    """Bounds on how the camera moves (the summary's ``motion``)."""

    key: ClassVar[str] = "motion"
    key_description: ClassVar[str] = "acceleration, jerk, chatter, speed"
    evaluator: ClassVar[Any] = "shotkit.check.checks.motion:evaluate"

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


class HorizonExpect(CheckEntry):
    """The camera's roll about its optical axis stays near the shot's horizon target."""

    key: ClassVar[str] = "horizon"
    key_description: ClassVar[str] = (
        "roll about the optical axis (degrees) against the horizon target"
    )
    evaluator: ClassVar[Any] = "shotkit.check.checks.horizon:evaluate"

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


class HoldExpect(CheckEntry):
    """No camera motion while a task's subject stays inside the task's dead zone."""

    key: ClassVar[str] = "hold"
    key_description: ClassVar[str] = (
        "no camera motion while a task's subject is inside its dead zone"
    )
    evaluator: ClassVar[Any] = "shotkit.check.checks.hold:evaluate"

    task: str = Field(description="the task (by name) whose zone.dead is watched")
    speed: NonNegative = Field(0.01, description="largest camera speed (m/s) while held")
    angular: NonNegative = Field(0.5, description="largest camera turn rate (deg/s) while held")
    after: NonNegative = Field(
        0.3,
        description="time (s) the subject must have been inside the dead zone before the"
        " camera must be still (a jerk-limited camera cannot stop at once)",
    )


class DistanceExpect(CheckEntry):
    """The camera's distance to a scene point stays in a range."""

    key: ClassVar[str] = "distance"
    key_description: ClassVar[str] = "distances to scene points in ranges"
    evaluator: ClassVar[Any] = "shotkit.check.checks.distance:evaluate"
    many: ClassVar[bool] = True

    target: Ref = Field(description="the point: object or object.anchor")
    range: tuple[NonNegative, NonNegative] = Field(description="[min, max] (m)")
    after: NonNegative = Field(0.0, description="settle time (s) before the check applies")

    @model_validator(mode="after")
    def _order(self) -> DistanceExpect:
        if self.range[1] < self.range[0]:
            raise ValueError("range: max is below min")
        return self


class SideExpect(CheckEntry):
    """The camera stays on one side of the vertical plane through a line (180-degree rule)."""

    key: ClassVar[str] = "side"
    key_description: ClassVar[str] = "stay on one side of a line"
    evaluator: ClassVar[Any] = "shotkit.check.checks.side:evaluate"

    line: tuple[Ref, Ref] = Field(description="the line of interest: two scene points")
    side: Literal["left", "right"] = Field(description="seen from the first point to the second")


class VantageExpect(CheckEntry):
    """The camera stays near its vantage about a subject (a ``vantage`` secondary entry)."""

    key: ClassVar[str] = "vantage"
    key_description: ClassVar[str] = "the camera near the vantage its vantage entry asks for"
    evaluator: ClassVar[Any] = "shotkit.check.checks.vantage:evaluate"

    within_deg: NonNegative = Field(
        10.0,
        description="largest angle (degrees) at the subject between the camera's direction"
        " and the vantage's (vantage_error_deg)",
    )
    after: NonNegative = Field(0.0, description="settle time (s) before the check applies")
    entry: Name | None = Field(
        None,
        description="the vantage entry, by its name (default: its kind, vantage), when the"
        " shot has several",
    )


#: A frame fraction a composition bound takes (a negative headroom: the head is cut).
FrameFraction = Annotated[Float, Field(ge=-1, le=2)]


class _Composition(CheckEntry):
    """The fields every composition check has (``docs/guide/composition.md``)."""

    after: NonNegative = Field(0.0, description="settle time (s) before the check applies")


class HeadroomExpect(_Composition):
    """The space above a subject's head in the frame: the fraction of the frame height
    between the top of its image and the frame top (``headroom:<subject>``)."""

    key: ClassVar[str] = "headroom"
    key_description: ClassVar[str] = "space above a subject's image (frame heights) in a range"
    evaluator: ClassVar[Any] = "shotkit.check.checks.headroom:evaluate"

    subject: ObjectRef = Field(description="the object (with its attached parts) measured")
    min: FrameFraction | None = Field(None, description="least headroom (frame heights)")
    max: FrameFraction | None = Field(None, description="largest headroom (frame heights)")

    @model_validator(mode="after")
    def _bounds(self) -> HeadroomExpect:
        _check_bounds(self.min, self.max)
        return self


class LeadRoomExpect(_Composition):
    """The room ahead of a subject: of the frame width left free beside its image, the
    share in the direction it moves (or, standing, faces), ``lead_room:<subject>``; the
    steps where it faces along the line of sight are not counted."""

    key: ClassVar[str] = "lead_room"
    key_description: ClassVar[str] = "share of the free frame width ahead of a subject"
    evaluator: ClassVar[Any] = "shotkit.check.checks.lead_room:evaluate"

    subject: ObjectRef = Field(description="the object (with its attached parts) measured")
    min: FrameFraction | None = Field(
        None, description="least share ahead (0.5: centred; 2/3: on the third behind)"
    )
    max: FrameFraction | None = Field(None, description="largest share ahead")

    @model_validator(mode="after")
    def _bounds(self) -> LeadRoomExpect:
        _check_bounds(self.min, self.max)
        return self


class ThirdsExpect(_Composition):
    """A subject's eyes near the rule of thirds (its anchor ``eyes``, else the point at
    0.9 of its height): the distance to the nearest third line or intersection."""

    key: ClassVar[str] = "thirds"
    key_description: ClassVar[str] = "a subject's eyes near a third line or intersection"
    evaluator: ClassVar[Any] = "shotkit.check.checks.thirds:evaluate"

    subject: ObjectRef = Field(description="the object whose eyes are placed")
    within: Unit = Field(description="largest distance (frame fractions)")
    to: Literal["line", "point"] = Field(
        "line",
        description="the nearest third line ('thirds:<subject>') or intersection"
        " ('thirds_point:<subject>')",
    )


class ShotSizeExpect(_Composition):
    """The shot size a subject's height in the frame names (``screen_height:<subject>``,
    the table of ``docs/guide/composition.md``): one size, or a range of them."""

    key: ClassVar[str] = "shot_size"
    key_description: ClassVar[str] = "the shot size of a subject's height in frame"
    evaluator: ClassVar[Any] = "shotkit.check.checks.shot_size:evaluate"

    subject: ObjectRef = Field(description="the object (with its attached parts) measured")
    is_: ShotSizeName | None = Field(None, alias="is", description="the one size")
    range: tuple[ShotSizeName, ShotSizeName] | None = Field(
        None, description="[widest, tightest]: the sizes allowed, both included"
    )

    @model_validator(mode="after")
    def _one(self) -> ShotSizeExpect:
        if (self.is_ is None) == (self.range is None):
            raise ValueError("give is or range")
        if self.range is not None:
            order = list(get_args(ShotSizeName))
            if order.index(self.range[1]) < order.index(self.range[0]):
                raise ValueError("range: the first size must be the wider one")
        return self

    @property
    def sizes(self) -> tuple[str, str]:
        """``(widest, tightest)`` allowed."""
        if self.is_ is not None:
            return (self.is_, self.is_)
        assert self.range is not None
        return self.range


class BalanceExpect(_Composition):
    """A two-shot's balance: the image-weighted centre of two subjects' images (each its
    area in frame) about the frame centre, in frame widths (``balance:<a>+<b>``)."""

    key: ClassVar[str] = "balance"
    key_description: ClassVar[str] = "two subjects' image weight about the frame centre"
    evaluator: ClassVar[Any] = "shotkit.check.checks.balance:evaluate"

    subjects: tuple[ObjectRef, ObjectRef] = Field(description="the two objects")
    within: Unit = Field(description="largest |balance| (frame widths; 0: balanced)")

    @model_validator(mode="after")
    def _two(self) -> BalanceExpect:
        if self.subjects[0] == self.subjects[1]:
            raise ValueError("subjects: give two different objects")
        return self


def _check_bounds(lo: float | None, hi: float | None) -> None:
    if lo is None and hi is None:
        raise ValueError("give min, max or both")
    if lo is not None and hi is not None and hi < lo:
        raise ValueError("max is below min")


#: The composition checks (their subjects are measured: ``composition_subjects``).
COMPOSITION_CHECKS = (HeadroomExpect, LeadRoomExpect, ThirdsExpect, ShotSizeExpect)


class GoldenTolerance(Strict):
    """How far a run may be from its golden and still match."""

    position: Positive = Field(1e-6, description="camera position (m)")
    angle: Positive = Field(1e-4, description="camera orientation (degrees)")
    fov: Positive = Field(1e-6, description="field of view (degrees)")
    metrics: Positive = Field(1e-6, description="summary figures, relative (of max(|golden|, 1))")


#: The built-in checks, in the order they are evaluated (and their fields' order).
BUILTIN_CHECKS: tuple[Check, ...] = (
    Check(
        "converged",
        bool,
        "the task converged (true) or must not",
        "shotkit.check.checks.converged:evaluate",
    ),
    Check(
        "final_error",
        Positive,
        "largest final error norm",
        "shotkit.check.checks.final_error:evaluate",
    ),
    Check.of(VisibilityExpect),
    Check(
        "clearance",
        Coord,
        "least clearance (m) of the camera to any obstacle surface",
        "shotkit.check.checks.clearance:evaluate",
    ),
    Check.of(FramingExpect),
    Check.of(MotionExpect),
    Check.of(DistanceExpect),
    Check.of(HorizonExpect),
    Check.of(HoldExpect),
    Check.of(SideExpect),
    Check.of(VantageExpect),
    Check.of(HeadroomExpect),
    Check.of(LeadRoomExpect),
    Check.of(ThirdsExpect),
    Check.of(ShotSizeExpect),
    Check.of(BalanceExpect),
)


class ExpectBase(Strict):
    """What every ``expect:`` model has beside its checks' keys (:func:`expect_model`)."""

    if TYPE_CHECKING:  # the static view of the fields :func:`expect_model` makes
        converged: bool | None
        final_error: float | None
        visibility: list[VisibilityExpect] | None
        clearance: float | None
        framing: FramingExpect | None
        motion: MotionExpect | None
        distance: list[DistanceExpect] | None
        horizon: HorizonExpect | None
        hold: HoldExpect | None
        side: SideExpect | None
        vantage: VantageExpect | None
        headroom: HeadroomExpect | None
        lead_room: LeadRoomExpect | None
        thirds: ThirdsExpect | None
        shot_size: ShotSizeExpect | None
        balance: BalanceExpect | None
        defaults: bool
        golden: GoldenTolerance

    def __reduce_ex__(self, protocol: Any) -> Any:
        # A model expect_model() built for further checks is no attribute of its module,
        # so it cannot be pickled by name (to a worker process): its instances go by
        # their state and are rebuilt on the model of the registry where they land.
        cls = type(self)
        if getattr(sys.modules.get(cls.__module__), cls.__qualname__, None) is cls:
            return super().__reduce_ex__(protocol)
        return (_rebuilt, (self.__getstate__(),))


#: The keys of ``expect:`` that are no check.
OWN_KEYS = ("defaults", "golden")

#: The checks of ``expect:``: the built-ins, then the plug-ins' (entry points of the
#: group ``shotkit.checks``, registered on first use). No check takes a key of the block's
#: own or a name of its model (``model_copy``).
CHECKS = Checks(BUILTIN_CHECKS, reserved=(*OWN_KEYS, *dir(ExpectBase)), group="shotkit.checks")


_EXPECT_DOC = (
    """What the run must show (``shotkit check``); see the guide's "CI regression shots"."""
)


def _own_fields() -> dict[str, Any]:
    return {
        "defaults": (
            bool,
            Field(
                True,
                description="false: no default gate applies, only the keys written here (with"
                " the default gates on, each key written here replaces the default of the same"
                " name)",
            ),
        ),
        "golden": (
            GoldenTolerance,
            Field(
                default_factory=GoldenTolerance,
                description="tolerances of the golden comparison",
            ),
        ),
    }


def _model_of(checks: tuple[Check, ...], base: type[ExpectBase]) -> type[ExpectBase]:
    """The ``expect:`` model with a field per check (then ``defaults`` and ``golden``,
    unless ``base`` has them)."""
    fields: dict[str, Any] = {c.key: c.field() for c in checks}
    if base is ExpectBase:
        fields.update(_own_fields())
    return create_model(  # type: ignore[no-any-return,call-overload,unused-ignore]
        "ExpectSpec", __base__=base, __module__=__name__, __doc__=_EXPECT_DOC, **fields
    )


if TYPE_CHECKING:
    ExpectSpec = ExpectBase
else:
    #: The ``expect:`` model of the built-in checks (:func:`expect_model`: with the
    #: registered ones).
    ExpectSpec = _model_of(BUILTIN_CHECKS, ExpectBase)

_BUILT: dict[int, type[ExpectBase]] = {}


def expect_model() -> type[ExpectBase]:
    """The ``expect:`` model with every registered check.

    :data:`ExpectSpec` while the registry holds the built-ins only; else a subclass of it
    with a field per further check (or, built-ins removed, a model of the registry's),
    rebuilt when the registry changes.
    """
    key = CHECKS.version
    model = _BUILT.get(key)
    if model is None:
        checks = tuple(CHECKS)
        n = len(BUILTIN_CHECKS)
        if checks == BUILTIN_CHECKS:
            model = ExpectSpec
        elif checks[:n] == BUILTIN_CHECKS:
            model = _model_of(checks[n:], ExpectSpec)
        else:
            model = _model_of(checks, ExpectBase)
        _BUILT.clear()
        _BUILT[key] = model
    return model


def _rebuilt(state: dict[Any, Any]) -> ExpectBase:
    """An ``expect:`` value of :func:`expect_model`'s model from its pickled state."""
    model = expect_model()
    value = model.__new__(model)
    value.__setstate__(state)
    return value
