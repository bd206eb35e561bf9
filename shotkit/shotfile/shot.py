"""Shot files: scene, camera, timing, the primary task, control, secondary tasks, stop.

Units: metres, seconds, degrees in the file (field of view, Euler angles, theta-u
unless ``degrees: false``); normalized image coordinates, pixels or frame fractions for
desired positions.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag, create_model, field_validator, model_validator

from shotkit.geometry.lens import fov_deg, pixel_pitch
from shotkit.limits import MAX_FRAME_SIDE
from shotkit.shotfile.beats import BeatSpec
from shotkit.shotfile.camera import LensSpec, ShakeSpec
from shotkit.shotfile.camera_moves import MOVES
from shotkit.shotfile.camera_path import CameraPathSpec
from shotkit.shotfile.common import (
    RGB,
    Bounded,
    Coord,
    Float,
    Int,
    Length,
    Loc,
    Name,
    ObjectRef,
    PoseSpec,
    Positive,
    Strict,
    StrictNumber,
    Unit,
)
from shotkit.shotfile.expect import CHECKS, ExpectSpec, expect_model
from shotkit.shotfile.features import FEATURES
from shotkit.shotfile.registry import FeatureEntry, MoveEntryBase, Outputs, SecondaryEntry
from shotkit.shotfile.scene import SceneSpec
from shotkit.shotfile.secondary import SECONDARY

# ----------------------------------------------------------------------------- camera

FrameSide = Annotated[Int, Field(gt=0, le=MAX_FRAME_SIDE, description="pixels")]


#: Smallest and largest focal length in pixels (``intrinsics``, or what a lens gives).
FOCAL_PIXELS = (0.01, 1e7)
FocalPixels = Annotated[Float, Field(ge=FOCAL_PIXELS[0], le=FOCAL_PIXELS[1], description="pixels")]


class IntrinsicsSpec(Strict):
    fx: FocalPixels
    fy: FocalPixels
    cx: Bounded = Field(description="principal point x (pixels from the left edge)")
    cy: Bounded = Field(description="principal point y (pixels from the top edge)")


class CameraSpec(PoseSpec):
    """Intrinsics (``fov``, ``intrinsics`` or a lens's focal length), resolution, the
    initial pose, and the physical camera: its lens and the shake of the hands holding it."""

    fov: Annotated[Float, Field(ge=0.01, lt=180)] | None = Field(
        None,
        description="vertical field of view (degrees); without fov, intrinsics or a lens: 60",
    )
    intrinsics: IntrinsicsSpec | None = Field(None, description="pixels, at 'resolution'")
    resolution: tuple[FrameSide, FrameSide] = Field(
        (640, 480),
        description="[width, height] (pixels) of the simulated image; the frames' size"
        " unless output.size",
    )
    lens: LensSpec | None = Field(
        None,
        description="a physical lens: focal length (mm) on a sensor, f-stop, focus;"
        " recorded in the outputs for hand-off",
    )
    shake: ShakeSpec | None = Field(
        None,
        description="handheld shake of the rendered camera (frames and"
        " camera_rendered.csv); the simulated camera and its control never see it",
    )

    @model_validator(mode="after")
    def _one_intrinsics(self) -> CameraSpec:
        if self.fov is not None and self.intrinsics is not None:
            raise ValueError("give fov or intrinsics, not both")
        return self

    def lens_focal_pixels(self) -> float | None:
        """Focal length in pixels that ``lens.focal_length`` gives at ``resolution``."""
        if self.lens is None or self.lens.focal_length is None:
            return None
        pitch = pixel_pitch(self.lens.sensor_mm(), self.resolution, self.lens.fit)
        return self.lens.focal_length / pitch

    def problems(self, duration: float) -> list[tuple[Loc, str]]:
        """What the camera gets wrong with the rest of the shot: ``(location, message)``.

        A lens's focal length given with ``fov`` or ``intrinsics``, or one whose focal
        length in pixels is out of range; a focus pull or an impulse after ``duration``
        (s).
        """
        out: list[tuple[Loc, str]] = []
        lens = self.lens
        if lens is not None and lens.focal_length is not None:
            where: Loc = ("lens", "focal_length")
            f_px = self.lens_focal_pixels()
            assert f_px is not None
            w, h = self.resolution
            if self.fov is not None:
                pitch = pixel_pitch(lens.sensor_mm(), self.resolution, lens.fit)
                f_fov = 0.5 * h / math.tan(math.radians(self.fov) / 2.0) * pitch
                out.append(
                    (
                        where,
                        f"give the lens's focal_length or the camera's fov, not both (fov"
                        f" {self.fov:g} is a {f_fov:.4g} mm lens on this sensor, focal_length"
                        f" {lens.focal_length:g} a fov of {fov_deg(f_px, h):.4g} degrees)",
                    )
                )
            elif self.intrinsics is not None:
                out.append(
                    (where, "give the lens's focal_length or the camera's intrinsics, not both")
                )
            elif not FOCAL_PIXELS[0] <= f_px <= FOCAL_PIXELS[1]:
                out.append(
                    (
                        where,
                        f"a {lens.focal_length:g} mm lens on a {lens.sensor_mm()[0]:g}x"
                        f"{lens.sensor_mm()[1]:g} mm sensor is {f_px:.3g} pixels at"
                        f" {w}x{h}: focal lengths in pixels are {FOCAL_PIXELS[0]:g} to"
                        f" {FOCAL_PIXELS[1]:g}",
                    )
                )
        pull = None if lens is None or lens.focus is None else lens.focus.pull
        if pull is not None and pull.at > duration:
            out.append(
                (
                    ("lens", "focus", "pull", "at"),
                    f"the focus pull at t = {pull.at:g} s is after the end of the shot"
                    f" (timing.duration: {duration:g} s)",
                )
            )
        for i, imp in enumerate(self.shake.impulses if self.shake is not None else []):
            if imp.t > duration:
                out.append(
                    (
                        ("shake", "impulses", i, "t"),
                        f"the impulse at t = {imp.t:g} s is after the end of the shot"
                        f" (timing.duration: {duration:g} s)",
                    )
                )
        return out


class TimingSpec(Strict):
    duration: Positive = Field(description="longest simulated time (s)")
    dt: Positive = Field(0.01, description="control step (s)")
    fps: Positive = Field(25.0, description="output frame rate")

    @model_validator(mode="after")
    def _steps(self) -> TimingSpec:
        if self.dt > self.duration:
            raise ValueError("dt is longer than the duration")
        return self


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
FovDegrees = Annotated[Float, Field(gt=0.01, lt=179.0, description="degrees")]


class ZoomSpec(Strict):
    """The focal length as a controlled axis: the servo zooms as well as moves."""

    fov: tuple[FovDegrees, FovDegrees] = Field(
        description="range of the vertical field of view (degrees): [narrowest, widest];"
        " the camera's own fov (the start) must lie in it"
    )
    max_rate: Positive | None = Field(
        None,
        description="bound on |d ln f / dt| (1/s), the focal length's relative rate of"
        " change: 0.5 lets it change by at most 50% per second (to first order)",
    )

    @field_validator("fov")
    @classmethod
    def _order(cls, fov: tuple[float, float]) -> tuple[float, float]:
        if fov[0] >= fov[1]:
            raise ValueError(
                f"fov is [narrowest, widest] (degrees): {fov[0]:g} must be smaller than {fov[1]:g}"
            )
        return fov


#: A Dutch angle (degrees): the roll held about the optical axis.
DutchAngle = Annotated[float, StrictNumber(), Field(gt=-90, lt=90)]


class ControlSpec(Strict):
    gain: Positive | AdaptiveGainSpec = Field(1.0, description="lambda (1/s), or adaptive")
    interaction: Literal["current", "desired", "mean"] = Field(
        "current",
        description="where the interaction matrix L is evaluated: at the current"
        " features, the desired ones or the mean of both (these two need the desired depth)",
    )
    rig: Literal["free", "tripod"] = Field("free", description="tripod: pan and tilt only")
    lock: list[Axis] = Field(default_factory=list, description="further camera axes to lock")
    max_linear: Positive | None = Field(None, description="m/s")
    max_angular: Positive | None = Field(None, description="degrees/s")
    smooth_start: Positive | None = Field(None, description="mu (1/s) of the smooth start")
    feedforward: Unit = Field(0.0, description="alpha of the moving-target feed-forward")
    solver: Literal["projection", "qp"] = Field(
        "qp",
        description="projection: gradient-projection law with uniform saturation; qp:"
        " task-priority QPs with the speed and acceleration bounds and the obstacle"
        " dampers as hard inequalities",
    )
    max_linear_accel: Positive | None = Field(
        None, description="m/s^2, bound on the change of the linear speed (solver qp)"
    )
    max_angular_accel: Positive | None = Field(
        None, description="degrees/s^2, bound on the change of the angular speed (solver qp)"
    )
    zoom: ZoomSpec | None = Field(
        None,
        description="the focal length joins the control (range and rate: hard rows under"
        " solver qp, clamped under projection); absent: a fixed lens",
    )
    profile: Literal["cinematic", "paper"] = Field(
        "cinematic",
        description="the defaults of every other control key: cinematic (motion limits,"
        " level horizon, distance band, automatic guide) or paper (the GI 2000 law);"
        " an explicit key wins over its profile",
    )
    max_linear_jerk: Positive | None = Field(
        None, description="m/s^3, bound on the change of the linear acceleration (solver qp)"
    )
    max_angular_jerk: Positive | None = Field(
        None,
        description="degrees/s^3, bound on the change of the angular acceleration (solver qp)",
    )
    horizon: Literal["level", "free"] | DutchAngle = Field(
        "free",
        description="level: the camera's x axis stays horizontal (hard rows, solver qp);"
        " free: any roll; a number: a Dutch angle held, in degrees",
    )
    distance_band: Unit | None = Field(
        None,
        description="fraction: a distance a move or keep_distance sets is held within"
        " +- this share, as hard rows (solver qp); null: a cost only",
    )
    plan: Literal["auto", "off"] = Field(
        "off",
        description="auto: a follow of a moving target among obstacles or occluders plans"
        " a guide path offline (as follow_plan); off: the reactive camera only",
    )

    @model_validator(mode="after")
    def _accel_needs_qp(self) -> ControlSpec:
        if self.solver != "qp":
            asked = [key for key in QP_ONLY if getattr(self, key) not in (None, "free")]
            if asked:
                verb = "needs" if len(asked) == 1 else "need"
                raise ValueError(f"{', '.join(asked)} {verb} solver: qp")
        return self


#: Control keys only the ``qp`` solver can honour (hard rows).
QP_ONLY = (
    "max_linear_accel",
    "max_angular_accel",
    "max_linear_jerk",
    "max_angular_jerk",
    "horizon",
    "distance_band",
)


# ----------------------------------------------------------------------------- shot


class StopSpec(Strict):
    error_below: Positive | None = Field(None, description="stop once ||e|| is under this")
    converged_below: Positive = Field(
        1e-3,
        description="||e|| that counts as converged (a run that error_below stopped is"
        " converged too)",
    )


class ExportSpec(Strict):
    gltf: bool = Field(
        False, description="write camera.glb: the camera and the scene, animated (glTF 2.0)"
    )
    usd: bool = Field(
        False, description="write camera.usda: the camera and the scene, time-sampled (USD)"
    )


#: Most grid lines along each axis (``2 extent / spacing + 1``).
MAX_GRID_LINES = 401


class GradientSpec(Strict):
    """A vertical background gradient."""

    top: RGB = Field(description="colour of the top row, RGB each in [0, 1]")
    bottom: RGB = Field(description="colour of the bottom row, RGB each in [0, 1]")


class GridSpec(Strict):
    """A ground grid in the frames (``grid: {}`` for the defaults)."""

    spacing: Length = Field(1.0, description="distance between lines (m)")
    extent: Length = Field(10.0, description="half side of the grid around the origin (m)")
    z: Coord = Field(0.0, description="height of the grid's plane (m)")
    color: RGB = Field((0.45, 0.45, 0.5), description="line colour (unlit), RGB each in [0, 1]")

    @model_validator(mode="after")
    def _lines(self) -> GridSpec:
        n = 2 * int(self.extent / self.spacing) + 1
        if n > MAX_GRID_LINES:
            raise ValueError(
                f"{n} lines per axis (2 extent / spacing + 1): at most {MAX_GRID_LINES}"
            )
        return self


Overlay = Literal["thirds", "safe_frame", "desired", "burn_in"]


class OutputSpec(Strict):
    size: tuple[FrameSide, FrameSide] | None = Field(
        None, description="frame size (default: the camera resolution)"
    )
    frames: bool = Field(True, description="render the PNG frames (frames/) at timing.fps")
    frames_every: Annotated[Int, Field(ge=1)] = Field(
        1,
        description="write every N-th frame as PNG (frame_00000, frame_0000N, ...; videos and"
        " the contact sheet still have every frame)",
    )
    video: Literal["mp4", "gif"] | None = Field(
        None,
        description="also write the frames as video.mp4 (H.264; needs the shotkit[video] extra)"
        " or video.gif; with frames: false the frames are rendered for the video only",
    )
    contact_sheet: bool | None = Field(
        None,
        description="write contact_sheet.png: 12 frames spread over the shot on a grid, with"
        " their times (default: when a video is written)",
    )
    plots: bool = Field(True, description="write the figures (plots/)")
    visibility: list[ObjectRef] | None = Field(
        None,
        description="objects whose visible fraction is measured per frame (default: the"
        " targets of occlusion tasks)",
    )
    composition: list[ObjectRef] | None = Field(
        None,
        description="objects whose composition is measured per step (headroom, lead room,"
        " thirds, shot size; the balance of every pair of them) into trajectory.csv and"
        " plots/composition.png, besides those the expect: composition checks name"
        " (docs/guide/composition.md)",
    )
    visibility_threshold: Unit = Field(
        0.95, description="summary counts the frames where a target is less visible"
    )
    clearance_threshold: Coord = Field(
        0.0, description="summary counts the steps closer than this to an obstacle (m)"
    )
    export: ExportSpec = Field(
        ExportSpec(),
        description="camera and scene files for DCC tools and engines (needs shotkit[export])",
    )
    look: Literal["film", "flat"] = Field(
        "film",
        description="film: shadows from the directional and spot lights, a sky, a ground"
        " grid on the floor and a filmic (ACES) tone map with exposure, so highlights roll"
        " off; flat: no shadows, sky, grid or tone map (shadows, background and grid as"
        " set here), the look of shotkit 0.2 and before",
    )
    exposure: Annotated[float, StrictNumber(), Field(ge=-6.0, le=6.0)] = Field(
        -1.0,
        description="exposure of the film look in stops (EV): +1 doubles the light"
        " before the tone curve, 0 keeps an 18% grey at 18%; the default -1 suits lights"
        " that take a white surface to 2-4 times the flat look's white, as the example"
        " scenes' do",
    )
    depth_of_field: bool | None = Field(
        None,
        description="blur the frames by the lens's circle of confusion (f-stop, focus,"
        " focal length; docs/depth_of_field.md); default: when camera.lens has an"
        " f_stop and a focus; true needs both",
    )
    shadows: bool | None = Field(
        None,
        description="directional and spot lights cast shadows in the frames (point lights"
        " never do; images in the loop never have shadows); default: under look: film"
        " (false there renders about twice as fast: benchmarks/bench_look.py)",
    )
    background: RGB | GradientSpec | None = Field(
        None,
        description="frame background: an RGB colour, or a gradient {top, bottom}"
        " (default: dark grey [0.12, 0.12, 0.14]; look: film shows a sky instead unless"
        " this is set)",
    )
    grid: GridSpec | None = Field(
        None,
        description="a ground grid in the frames (look: film draws one on the floor unless"
        " this is set)",
    )
    overlays: list[Overlay] = Field(
        default_factory=list,
        description="guides drawn on the written frames: thirds (rule of thirds),"
        " safe_frame (action 90% and title 80%), desired (desired feature positions),"
        " burn_in (shot name, frame, time)",
    )


#: The sink settings of ``output:`` beyond the built-in keys (:class:`OutputEntry`
#: models, ``OUTPUTS.add`` or the ``shotkit.outputs`` entry points).
OUTPUTS = Outputs(reserved=OutputSpec.model_fields, group="shotkit.outputs")

_OUTPUT_MODELS: dict[int, type[OutputSpec]] = {}


def output_model() -> type[OutputSpec]:
    """The ``output:`` model with every registered sink setting.

    :class:`OutputSpec` while none is registered; else a subclass of it with an optional
    field per :class:`OutputEntry` model (None by default), rebuilt when the registry
    changes.
    """
    key = OUTPUTS.version
    model = _OUTPUT_MODELS.get(key)
    if model is None:
        fields: dict[str, Any] = {
            m.key: (m | None, Field(None, description=m.key_description)) for m in OUTPUTS
        }
        model = (
            create_model("OutputSpec", __base__=OutputSpec, __module__=__name__, **fields)
            if fields
            else OutputSpec
        )
        _OUTPUT_MODELS.clear()
        _OUTPUT_MODELS[key] = model
    return model


def _scene_form(value: object) -> str:
    return "file" if isinstance(value, str) else "inline"


# A path or an inline scene, told apart by the value's type, so an error inside an
# inline scene is reported once (not also as "not a valid string").
SceneRef = Annotated[
    Annotated[str, Tag("file")] | Annotated[SceneSpec, Tag("inline")],
    Discriminator(_scene_form),
]


_MOVE_DOC = "a named camera move; it adds its features, control and costs"
_OUTPUT_DOC = "what a render writes"
_TASK_DOC = "the primary task, stacked in order (after a move's)"
_SECONDARY_DOC = "secondary tasks: costs, constraints and rigs, by kind"
_BEATS_DOC = (
    "changes of the task at times or events, in the order they fire: new desired"
    " features or a new task stack, ramped in image space (docs/beats.md)"
)
_PATH_DOC = (
    "a camera made elsewhere (glTF node, USD camera, CSV or JSON of poses), measured"
    " instead of simulated: give it instead of task and move (docs/guide/measure.md)"
)
_EXPECT_DOC = (
    "what a run must show, for shotkit check (without it: the default gates of the shot's profile)"
)


class ShotSpec(Strict):
    """A shot file.

    Validate files with :func:`shot_model`, the model whose ``task``, ``secondary`` and
    ``move`` take the registered kinds; this class is its base and its type.
    """

    name: Name | None = Field(None, description="default: the file name without extension")
    scene: SceneRef = Field(
        description="path of a scene file (relative to this file), or the scene inline"
    )
    camera: CameraSpec = Field(
        description="intrinsics, resolution, initial pose, and optional lens and shake"
    )
    timing: TimingSpec = Field(description="duration, control step and frame rate")
    move: MoveEntryBase | None = Field(None, description=_MOVE_DOC)
    task: list[FeatureEntry] = Field(default_factory=list, description=_TASK_DOC)
    control: ControlSpec = Field(
        ControlSpec(), description="the control law: gain, solver, rig, limits, zoom"
    )
    secondary: list[SecondaryEntry] = Field(default_factory=list, description=_SECONDARY_DOC)
    beats: list[BeatSpec] = Field(default_factory=list, description=_BEATS_DOC)
    stop: StopSpec = Field(StopSpec(), description="early stop and convergence thresholds")
    output: OutputSpec = Field(OutputSpec(), description=_OUTPUT_DOC)
    expect: ExpectSpec | None = Field(None, description=_EXPECT_DOC)
    camera_path: CameraPathSpec | None = Field(None, description=_PATH_DOC)

    @model_validator(mode="before")
    @classmethod
    def _path_camera(cls, data: Any) -> Any:
        """A measured camera's pose is its path's: ``camera.position`` is not asked for."""
        if isinstance(data, dict) and data.get("camera_path") is not None:
            cam = data.get("camera", {})
            if isinstance(cam, dict) and "position" not in cam:
                return {**data, "camera": {**cam, "position": (0.0, 0.0, 0.0)}}
        return data

    @model_validator(mode="after")
    def _some_task(self) -> ShotSpec:
        if not self.task and self.move is None and self.camera_path is None:
            raise ValueError(
                "the shot needs a primary task: give 'task' or a 'move' (or a 'camera_path'"
                " to measure)"
            )
        return self


_BUILT: dict[tuple[int, int, int, int, int], type[ShotSpec]] = {}


def _beat_model() -> type[BeatSpec]:
    """The beat model whose ``task`` takes the registered feature kinds."""
    task_doc = BeatSpec.model_fields["task"].description
    return create_model(
        "BeatSpec",
        __base__=BeatSpec,
        __module__=__name__,
        __doc__=BeatSpec.__doc__,
        task=(list[FEATURES.union()] | None, Field(None, description=task_doc)),  # type: ignore[misc,arg-type]
    )


def shot_model() -> type[ShotSpec]:
    """The shot-file model with every registered feature, secondary and move kind,
    ``expect:`` check and ``output:`` setting.

    A subclass of :class:`ShotSpec`, rebuilt when a registry changes
    (``shotkit.shotfile.registry``; the first call registers the plug-ins').
    """
    key = (FEATURES.version, SECONDARY.version, MOVES.version, CHECKS.version, OUTPUTS.version)
    model = _BUILT.get(key)
    if model is None:
        fields: dict[str, Any] = {
            "move": (MOVES.union() | None, Field(None, description=_MOVE_DOC)),
            "task": (list[FEATURES.union()], Field(default_factory=list, description=_TASK_DOC)),  # type: ignore[misc]
            "secondary": (
                list[SECONDARY.union()],  # type: ignore[misc]
                Field(default_factory=list, description=_SECONDARY_DOC),
            ),
            "expect": (expect_model() | None, Field(None, description=_EXPECT_DOC)),
            "beats": (list[_beat_model()], Field(default_factory=list, description=_BEATS_DOC)),  # type: ignore[misc]
        }
        outputs = output_model()
        if outputs is not OutputSpec:
            fields["output"] = (outputs, Field(outputs(), description=_OUTPUT_DOC))
        model = create_model(
            "ShotSpec", __base__=ShotSpec, __module__=__name__, __doc__="A shot file.", **fields
        )
        _BUILT.clear()
        _BUILT[key] = model
    return model
