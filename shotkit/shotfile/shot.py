"""Shot files: scene, camera, timing, the primary task, control, secondary tasks, stop.

Units: metres, seconds, degrees in the file (field of view, Euler angles, theta-u
unless ``degrees: false``); normalized image coordinates, pixels or frame fractions for
desired positions.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from shotkit.constraints.obstacles import AvoidObstaclesSpec
from shotkit.constraints.occlusion import AvoidOcclusionsSpec
from shotkit.constraints.risk import PredictOcclusionsSpec
from shotkit.lighting.spec import MaximizeContrastSpec, MaximizeIntensitySpec
from shotkit.limits import MAX_FRAME_SIDE
from shotkit.moves.spec import FollowCurveSpec, KeepSideSpec, LevelHorizonSpec
from shotkit.shotfile.camera_moves import MoveEntry
from shotkit.shotfile.common import (
    Bounded,
    Coord,
    Direction,
    Float,
    Int,
    Length,
    Name,
    PoseSpec,
    Positive,
    Ref,
    Strict,
    Unit,
    Vec2,
    Vec3,
)
from shotkit.shotfile.scene import SceneSpec

# ----------------------------------------------------------------------------- camera

FrameSide = Annotated[Int, Field(gt=0, le=MAX_FRAME_SIDE, description="pixels")]


FocalPixels = Annotated[Float, Field(ge=0.01, le=1e7, description="pixels")]


class IntrinsicsSpec(Strict):
    fx: FocalPixels
    fy: FocalPixels
    cx: Bounded
    cy: Bounded


class CameraSpec(PoseSpec):
    """Intrinsics (``fov`` or ``intrinsics``), resolution, and the initial pose."""

    fov: Annotated[Float, Field(ge=0.01, lt=180)] | None = Field(
        None, description="vertical field of view (degrees)"
    )
    intrinsics: IntrinsicsSpec | None = Field(None, description="pixels, at 'resolution'")
    resolution: tuple[FrameSide, FrameSide] = (640, 480)

    @model_validator(mode="after")
    def _one_intrinsics(self) -> CameraSpec:
        if self.fov is not None and self.intrinsics is not None:
            raise ValueError("give fov or intrinsics, not both")
        return self


class TimingSpec(Strict):
    duration: Positive = Field(description="longest simulated time (s)")
    dt: Positive = Field(0.01, description="control step (s)")
    fps: Positive = Field(25.0, description="output frame rate")

    @model_validator(mode="after")
    def _steps(self) -> TimingSpec:
        if self.dt > self.duration:
            raise ValueError("dt is longer than the duration")
        return self


# ----------------------------------------------------------------------------- desired values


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

    normalized: list[Vec2] | None = None
    pixels: list[Vec2] | None = None
    fraction: list[Vec2] | None = None
    from_camera: PoseSpec | None = None
    values: list[Bounded] | None = None
    size: Annotated[Float, Field(gt=0, lt=1)] | None = Field(
        None, description="sphere: apparent size R/distance, in (0, 1)"
    )
    depth: Positive | None = None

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


# ----------------------------------------------------------------------------- features


class _FeatureBase(Strict):
    name: Name | None = Field(None, description="label in outputs (default: kind and index)")
    desired: DesiredSpec
    rows: list[Annotated[Int, Field(ge=0, le=1000)]] | None = Field(
        None, min_length=1, description="keep only these rows (each once)"
    )

    @model_validator(mode="after")
    def _unique_rows(self) -> _FeatureBase:
        if self.rows is not None and len(set(self.rows)) != len(self.rows):
            raise ValueError("rows lists a row twice")
        return self


class PointFeatureSpec(_FeatureBase):
    kind: Literal["point"]
    point: Ref


class PointsFeatureSpec(_FeatureBase):
    kind: Literal["points"]
    points: list[Ref] = Field(min_length=1)


class CentroidFeatureSpec(_FeatureBase):
    kind: Literal["centroid"]
    points: list[Ref] = Field(min_length=1)


class SegmentFeatureSpec(_FeatureBase):
    kind: Literal["segment"]
    ends: tuple[Ref, Ref] = Field(description="the two end points")
    representation: Literal["endpoints", "polar"] = "endpoints"


class LineFeatureSpec(_FeatureBase):
    kind: Literal["line"]
    through: tuple[Ref, Ref] = Field(description="two points of the straight line")


class SphereFeatureSpec(_FeatureBase):
    kind: Literal["sphere"]
    object: Name = Field(description="an object whose shape is a sphere")


class CircleFeatureSpec(_FeatureBase):
    kind: Literal["circle"]
    centre: Ref
    normal: Direction = Field(description="normal of the circle's plane, in the object's frame")
    radius: Length


class CylinderFeatureSpec(_FeatureBase):
    kind: Literal["cylinder"]
    object: Name = Field(description="an object whose shape is a cylinder")


class DepthFeatureSpec(_FeatureBase):
    kind: Literal["depth"]
    point: Ref


FeatureSpec = Annotated[
    PointFeatureSpec
    | PointsFeatureSpec
    | CentroidFeatureSpec
    | SegmentFeatureSpec
    | LineFeatureSpec
    | SphereFeatureSpec
    | CircleFeatureSpec
    | CylinderFeatureSpec
    | DepthFeatureSpec,
    Field(discriminator="kind"),
]

# ----------------------------------------------------------------------------- control


class AdaptiveGainSpec(Strict):
    """``lambda(x) = (l0 - linf) exp(-(slope / (l0 - linf)) x) + linf``, x = ||L^+ e||_inf."""

    l0: Positive = Field(description="gain at x = 0")
    linf: Positive = Field(description="gain as x grows")
    slope: Positive = Field(description="-dlambda/dx at 0")

    @model_validator(mode="after")
    def _order(self) -> AdaptiveGainSpec:
        if self.l0 <= self.linf:
            raise ValueError("l0 must be larger than linf")
        return self


Axis = Literal["vx", "vy", "vz", "wx", "wy", "wz"]


class ControlSpec(Strict):
    gain: Positive | AdaptiveGainSpec = Field(1.0, description="lambda (1/s), or adaptive")
    interaction: Literal["current", "desired", "mean"] = "current"
    rig: Literal["free", "tripod"] = Field("free", description="tripod: pan and tilt only")
    lock: list[Axis] = Field(default_factory=list, description="further camera axes to lock")
    max_linear: Positive | None = Field(None, description="m/s")
    max_angular: Positive | None = Field(None, description="degrees/s")
    smooth_start: Positive | None = Field(None, description="mu (1/s) of the smooth start")
    feedforward: Unit = Field(0.0, description="alpha of the moving-target feed-forward")


# ----------------------------------------------------------------------------- secondary


class _SecondaryBase(Strict):
    name: Name | None = None
    weight: Positive = Field(1.0, description="gain of the secondary motion (1/s)")


class MoveTowardSpec(_SecondaryBase):
    kind: Literal["move_toward"]
    position: Vec3


class KeepDistanceSpec(_SecondaryBase):
    kind: Literal["keep_distance"]
    target: Ref
    distance: Length


SecondarySpec = Annotated[
    MoveTowardSpec
    | KeepDistanceSpec
    | FollowCurveSpec
    | LevelHorizonSpec
    | KeepSideSpec
    | AvoidObstaclesSpec
    | AvoidOcclusionsSpec
    | PredictOcclusionsSpec
    | MaximizeIntensitySpec
    | MaximizeContrastSpec,
    Field(discriminator="kind"),
]

# ----------------------------------------------------------------------------- shot


class StopSpec(Strict):
    error_below: Positive | None = Field(None, description="stop once ||e|| is under this")
    converged_below: Positive = Field(1e-3, description="||e|| that counts as converged")


class OutputSpec(Strict):
    size: tuple[FrameSide, FrameSide] | None = Field(
        None, description="frame size (default: the camera resolution)"
    )
    frames: bool = True
    plots: bool = True
    visibility: list[Name] | None = Field(
        None,
        description="objects whose visible fraction is measured per frame (default: the"
        " targets of occlusion tasks)",
    )
    visibility_threshold: Unit = Field(
        0.95, description="summary counts the frames where a target is less visible"
    )
    clearance_threshold: Coord = Field(
        0.0, description="summary counts the steps closer than this to an obstacle (m)"
    )


def _scene_form(value: object) -> str:
    return "file" if isinstance(value, str) else "inline"


# A path or an inline scene, told apart by the value's type, so an error inside an
# inline scene is reported once (not also as "not a valid string").
SceneRef = Annotated[
    Annotated[str, Tag("file")] | Annotated[SceneSpec, Tag("inline")],
    Discriminator(_scene_form),
]


class ShotSpec(Strict):
    """A shot file."""

    name: Name | None = Field(None, description="default: the file name without extension")
    scene: SceneRef = Field(
        description="path of a scene file (relative to this file), or the scene inline"
    )
    camera: CameraSpec
    timing: TimingSpec
    move: MoveEntry | None = Field(
        None, description="a named camera move; it adds its features, control and costs"
    )
    task: list[FeatureSpec] = Field(
        default_factory=list, description="the primary task, stacked in order (after a move's)"
    )
    control: ControlSpec = ControlSpec()
    secondary: list[SecondarySpec] = Field(default_factory=list)
    stop: StopSpec = StopSpec()
    output: OutputSpec = OutputSpec()

    @model_validator(mode="after")
    def _some_task(self) -> ShotSpec:
        if not self.task and self.move is None:
            raise ValueError("the shot needs a primary task: give 'task' or a 'move'")
        return self
