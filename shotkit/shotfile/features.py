"""``task`` entries: the visual features of the primary task, and where they must end up.

Each kind is a model registered in :data:`FEATURES` (``shotkit.shotfile.registry``); its
``builder`` names the function in ``shotkit.features`` that turns it into a feature and
the primitive it reads. Its scene references are found from its ``Ref`` fields; what only
the kind can check (a sphere feature on a sphere) is its ``check``.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, ClassVar, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    MIN_LENGTH,
    AnchorRef,
    Bounded,
    Direction,
    Float,
    Int,
    Length,
    Name,
    NonNegative,
    ObjectRef,
    PoseSpec,
    Positive,
    Ref,
    Strict,
    Unit,
    Vec2,
)
from shotkit.shotfile.registry import FeatureEntry, Kinds

Loc = tuple[str | int, ...]
ImageForm = Literal["points", "sphere"] | None


class DesiredSpec(Strict):
    """Where the feature must end up; give exactly one of the ways below.

    - ``normalized`` / ``pixels`` / ``fraction``: image positions, one ``[x, y]`` per
      point of a point-like feature (point, points, centroid, segment end points);
      fractions run from (0, 0) top-left to (1, 1) bottom-right (rule of thirds:
      ``[1/3, 1/3]``...).
    - ``from_camera``: what the camera would see from this reference pose.
    - ``values``: the raw feature vector (line: ``[rho, theta_deg]``; sphere:
      ``[x, y, size]`` normalized; segment polar ``[xc, yc, length, alpha_deg]``).
    - ``depth``: for point-like features, the depth (m) of the points at the desired
      position, needed by the ``desired``/``mean`` interaction modes.
    """

    normalized: list[Vec2] | None = Field(
        None, description="image positions [x, y] = [X/Z, Y/Z], one per point"
    )
    pixels: list[Vec2] | None = Field(
        None,
        description="image positions [u, v] in pixels at camera.resolution, from the"
        " top-left corner, one per point",
    )
    fraction: list[Vec2] | None = Field(
        None,
        description="image positions as frame fractions, (0, 0) top-left to (1, 1)"
        " bottom-right, one per point",
    )
    from_camera: PoseSpec | None = Field(
        None, description="a reference camera pose: the feature as seen from there"
    )
    values: list[Bounded] | None = Field(
        None,
        description="the raw feature vector, angles in degrees (line: [rho, theta_deg];"
        " polar segment: [xc, yc, l, alpha_deg]; depth: [Z*] in m)",
    )
    size: Annotated[Float, Field(gt=0, lt=1)] | None = Field(
        None, description="sphere: apparent size R/distance, in (0, 1)"
    )
    depth: Positive | None = Field(
        None,
        description="with image positions: the points' desired depth (m), needed by"
        " control.interaction desired and mean",
    )

    @model_validator(mode="after")
    def _exactly_one(self) -> DesiredSpec:
        given = [
            n
            for n in ("normalized", "pixels", "fraction", "from_camera", "values")
            if getattr(self, n) is not None
        ]
        if len(given) != 1:
            raise ValueError(
                "give exactly one of normalized, pixels, fraction, from_camera, values"
                + (f" (got {', '.join(given)})" if given else "")
            )
        return self


class ZoneSpec(Strict):
    """Screen-space zones around the desired position of each image point of the
    feature, per axis: half-widths ``[x, y]`` in fractions of the frame (x of its width,
    y of its height). Inside the dead zone nothing is corrected; across the soft zone
    the correction rises smoothly to full; the hard limits are never crossed (solver
    ``qp``: inequality rows)."""

    dead: tuple[Unit, Unit] = Field(
        (0.0, 0.0), description="half-widths [x, y] of the dead zone (no correction inside)"
    )
    soft: tuple[Unit, Unit] | None = Field(
        None,
        description="half-widths [x, y] where the correction becomes full, at least the"
        " dead zone's (default: the dead zone: full correction right outside it)",
    )
    hard: tuple[Unit, Unit] | None = Field(
        None,
        description="solver qp: half-widths [x, y] of the limits the point never crosses,"
        " at least the soft zone's",
    )
    reach: Annotated[Float, Field(ge=1e-6, le=1)] = Field(
        0.05,
        description="solver qp: distance inside a hard limit where its row starts (1e-6"
        " to 1: the row's bound is divided by it)",
    )
    speed: Positive = Field(
        0.5, description="solver qp: fastest approach to a hard limit at 'reach' (frames/s)"
    )

    @model_validator(mode="after")
    def _nested(self) -> ZoneSpec:
        soft = self.soft if self.soft is not None else self.dead
        for axis, dz, sz in zip("xy", self.dead, soft, strict=True):
            if dz > sz:
                raise ValueError(
                    f"the dead zone is larger than the soft zone on {axis}: {dz:g} > {sz:g}"
                )
        if self.hard is not None:
            for axis, sz, hz in zip("xy", soft, self.hard, strict=True):
                if sz > hz:
                    raise ValueError(
                        f"the soft zone is larger than the hard limits on {axis}: {sz:g} > {hz:g}"
                    )
        return self


# ----------------------------------------------------------------------------- features


class _FeatureBase(FeatureEntry):
    name: Name | None = Field(None, description="label in outputs (default: kind and index)")
    desired: DesiredSpec = Field(description="where the feature must end up (one way of giving it)")
    rows: list[Annotated[Int, Field(ge=0, le=1000)]] | None = Field(
        None, min_length=1, description="keep only these rows (each once)"
    )
    zone: ZoneSpec | None = Field(
        None, description="screen-space dead zone, soft zone and hard limits of its points"
    )
    priority: Annotated[Int, Field(ge=1, le=100)] = Field(
        1,
        description="solver qp: priority level, 1 the highest; the tasks of a level are"
        " solved together, a lower level only in the motion the levels above leave free",
    )

    @model_validator(mode="after")
    def _unique_rows(self) -> _FeatureBase:
        if self.rows is not None and len(set(self.rows)) != len(self.rows):
            raise ValueError("rows lists a row twice")
        return self

    def image_form(self) -> ImageForm:
        """How image positions in ``desired`` map to the feature: ``points`` (one per
        point), ``sphere`` (centre and ``size``), or None (``from_camera``/``values`` only)."""
        return None

    def angle_rows(self) -> tuple[int, ...]:
        """Rows of ``desired.values`` written in degrees in the file."""
        return ()

    def what(self) -> str:
        """What the entry is, in messages ("line feature")."""
        return f"{self.kind} feature"


_SAME_POINT = f"the two {{}} are the same point (closer than {MIN_LENGTH:g} m)"


def _same_point(objects: dict[str, Any], a: AnchorRef, b: AnchorRef) -> bool:
    """Whether two references name the same point of the same object."""
    if a.object != b.object or a.object not in objects:
        return False
    anchors = objects[a.object].anchors
    origin = (0.0, 0.0, 0.0)
    pa = anchors.get(a.anchor, origin) if a.anchor else origin
    pb = anchors.get(b.anchor, origin) if b.anchor else origin
    return math.dist(pa, pb) < MIN_LENGTH


def _shape_is(objects: dict[str, Any], ref: AnchorRef, want: str) -> list[tuple[Loc, str]]:
    got = objects[ref.object].shape.kind
    if got == want:
        return []
    return [(("object",), f"object '{ref.object}' is a {got}, not a {want}")]


class _PointLike(_FeatureBase):
    """Features of points: the desired value may be their image positions."""

    def image_form(self) -> ImageForm:
        return "points"


class PointFeatureSpec(_PointLike):
    kind: Literal["point"]
    point: Ref
    builder: ClassVar[str] = "shotkit.features.point:build_point"


class PointsFeatureSpec(_PointLike):
    kind: Literal["points"]
    points: list[Ref] = Field(min_length=1, description="scene points: 2 rows (x, y) each")
    builder: ClassVar[str] = "shotkit.features.point:build_points"


class CentroidFeatureSpec(_PointLike):
    kind: Literal["centroid"]
    points: list[Ref] = Field(
        min_length=1, description="scene points whose images' mean (x, y) is the feature"
    )
    builder: ClassVar[str] = "shotkit.features.centroid:build"


class SegmentFeatureSpec(_FeatureBase):
    kind: Literal["segment"]
    ends: tuple[Ref, Ref] = Field(description="the two end points")
    representation: Literal["endpoints", "polar"] = Field(
        "endpoints",
        description="endpoints: s = (x0, y0, x1, y1); polar: s = (xc, yc, length, alpha),"
        " the centre, length and angle (degrees in the file) of the image segment",
    )
    builder: ClassVar[str] = "shotkit.features.segment:build"

    def image_form(self) -> ImageForm:
        return "points" if self.representation == "endpoints" else None

    def angle_rows(self) -> tuple[int, ...]:
        return (3,) if self.representation == "polar" else ()

    def what(self) -> str:
        return "polar segment" if self.representation == "polar" else "segment feature"

    def check(self, objects: dict[str, Any]) -> list[tuple[Loc, str]]:
        if _same_point(objects, *self.ends):
            return [(("ends",), _SAME_POINT.format("ends"))]
        return []


class LineFeatureSpec(_FeatureBase):
    kind: Literal["line"]
    through: tuple[Ref, Ref] = Field(description="two points of the straight line")
    builder: ClassVar[str] = "shotkit.features.line:build"

    def angle_rows(self) -> tuple[int, ...]:
        return (1,)

    def check(self, objects: dict[str, Any]) -> list[tuple[Loc, str]]:
        a, b = self.through
        if a.object != b.object:
            return [(("through",), "both points of a line must be on the same object")]
        if _same_point(objects, a, b):
            return [(("through",), _SAME_POINT.format("points"))]
        return []


class SphereFeatureSpec(_FeatureBase):
    kind: Literal["sphere"]
    object: ObjectRef = Field(description="an object whose shape is a sphere")
    builder: ClassVar[str] = "shotkit.features.sphere:build"

    def image_form(self) -> ImageForm:
        return "sphere"

    def check(self, objects: dict[str, Any]) -> list[tuple[Loc, str]]:
        return _shape_is(objects, self.object, "sphere")


class CircleFeatureSpec(_FeatureBase):
    kind: Literal["circle"]
    centre: Ref
    normal: Direction = Field(description="normal of the circle's plane, in the object's frame")
    radius: Length = Field(description="radius of the 3-D circle (m)")
    builder: ClassVar[str] = "shotkit.features.circle:build"


class CylinderFeatureSpec(_FeatureBase):
    kind: Literal["cylinder"]
    object: ObjectRef = Field(description="an object whose shape is a cylinder")
    builder: ClassVar[str] = "shotkit.features.cylinder:build"

    def angle_rows(self) -> tuple[int, ...]:
        return (1, 3)

    def check(self, objects: dict[str, Any]) -> list[tuple[Loc, str]]:
        return _shape_is(objects, self.object, "cylinder")


class DepthFeatureSpec(_FeatureBase):
    kind: Literal["depth"]
    point: Ref
    builder: ClassVar[str] = "shotkit.features.depth:build"


#: The feature kinds of ``task`` entries.
class GroupTargetSpec(Strict):
    """A target of a group as a sphere: a scene point and a radius."""

    at: Ref = Field(description="centre: object or object.anchor")
    radius: NonNegative = Field(0.0, description="radius (m) of the sphere about it")


class GroupFeatureSpec(_FeatureBase):
    """Group framing: the bounding box of N targets' images (``s = (xc, yc, size)``).

    ``desired``: ``fraction: [[x, y]]`` (where the box's centre goes) and ``size`` (the
    fraction of the frame the box fills: the larger of its width and height). Under
    ``solver: qp`` every target's image stays inside the frame with ``margin``.
    """

    kind: Literal["group"]
    targets: list[Ref | GroupTargetSpec] = Field(
        min_length=1,
        description="an object (its bounding sphere), object.anchor (a point) or"
        " {at: ref, radius: m} (a sphere)",
    )
    margin: Annotated[Float, Field(ge=0, lt=0.5)] = Field(
        0.02, description="solver qp: fraction of the frame kept clear at every edge"
    )
    policy: Literal["dolly", "zoom", "dolly_then_zoom"] = Field(
        "dolly",
        description="how the framing size is met: moving the camera, the zoom, or moving"
        " within 'distance' and then zooming",
    )
    distance: tuple[Length, Length] | None = Field(
        None, description="solver qp: [min, max] distance (m) from the group's centroid"
    )
    preview: Annotated[Float, Field(ge=0, le=10)] = Field(
        2.0,
        description="solver qp: seconds (s) ahead whose target images are kept inside the"
        " frame too, so the camera makes room before the group spreads (0: only now)",
    )
    builder: ClassVar[str] = "shotkit.features.group:build"

    def image_form(self) -> ImageForm:
        return "sphere"

    def what(self) -> str:
        return "group feature"

    @model_validator(mode="after")
    def _range(self) -> GroupFeatureSpec:
        if self.distance is not None and self.distance[1] <= self.distance[0]:
            raise ValueError("distance: max must exceed min")
        return self


FEATURES: Kinds[FeatureEntry] = Kinds(
    "feature",
    FeatureEntry,
    (
        PointFeatureSpec,
        PointsFeatureSpec,
        CentroidFeatureSpec,
        SegmentFeatureSpec,
        LineFeatureSpec,
        SphereFeatureSpec,
        CircleFeatureSpec,
        CylinderFeatureSpec,
        DepthFeatureSpec,
        GroupFeatureSpec,
    ),
    "shotkit.features",
)
