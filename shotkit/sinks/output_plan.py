"""What a run writes, resolved once: the shot's ``output:``, the flags and the defaults.

:func:`resolve_outputs` (``shotkit render`` and the API) and :func:`check_outputs`
(``shotkit check``) are the two places an :class:`OutputPlan` is made. Every sink says
from the plan alone whether it runs (``Sink.wanted``) and what it needs installed
(``Sink.require``); nothing else lists sinks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from shotkit.composition import CompositionAsk
from shotkit.measure import MeasureOptions
from shotkit.render.look import ground_grid
from shotkit.render.style import DEFAULT_BACKGROUND, FrameStyle, GridLines, Sky, ToneMap
from shotkit.scene.regions import Region, unique
from shotkit.shotfile.constraints import AvoidOcclusionsSpec  # and predict_occlusions
from shotkit.shotfile.expect import COMPOSITION_CHECKS
from shotkit.shotfile.shot import OUTPUTS, GradientSpec, OutputSpec

if TYPE_CHECKING:
    from shotkit.compile.plan import Plan
    from shotkit.shotfile.shot import ShotSpec

__all__ = [
    "EXPORT_FORMATS",
    "OutputFlags",
    "OutputPlan",
    "check_outputs",
    "composition_ask",
    "depth_of_field",
    "frame_style",
    "measure_options",
    "output_visibility",
    "rendered_camera",
    "resolve_outputs",
    "sink_settings",
]

#: The ``output.export`` formats, in the order their sinks run.
EXPORT_FORMATS = ("gltf", "usd")


@dataclass(frozen=True)
class OutputFlags:
    """A command line's say over the outputs (``shotkit render``'s flags); None leaves
    the shot file's ``output:``.

    Attributes
    ----------
    size : (width, height) or None
        Frame size (pixels).
    frames, plots : bool or None
        Write frames / plots.
    overlays : tuple of str or None
        Overlays of the frames (``shotkit.render.style.OVERLAYS``) in place of
        ``output.overlays`` (``()``: none).
    frames_every : int or None
        Write every N-th frame as PNG.
    video : {"mp4", "gif"} or None
        Also write ``video.mp4`` / ``video.gif``.
    contact_sheet : bool or None
        Write ``contact_sheet.png`` (None: as the shot file says, else with a video).
    gate_visibility : tuple of (str or Region)
        More targets whose visibility the run measures when it renders frames anyway
        (``shotkit render``: those of the shot's default gates, so that its warning line
        names a failed visibility gate); measured besides the shot's own.
    measure_gates : bool
        Measure ``gate_visibility`` even when no frame is rendered (``shotkit measure``,
        whose purpose the gates are).
    """

    size: tuple[int, int] | None = None
    frames: bool | None = None
    plots: bool | None = None
    overlays: tuple[str, ...] | None = None
    frames_every: int | None = None
    video: str | None = None
    contact_sheet: bool | None = None
    gate_visibility: tuple[str | Region, ...] = ()
    measure_gates: bool = False


@dataclass(frozen=True)
class OutputPlan:
    """The outputs of one run, every choice made: what the sinks read.

    Attributes
    ----------
    size : (width, height)
        Frame size (pixels); the camera is scaled to it (same field of view).
    frame_every : int
        Every N-th frame as PNG (0: none; the frames may still render for a video).
    video : {"mp4", "gif"} or None
        Format of ``video.*``.
    contact_sheet : bool
        Write ``contact_sheet.png``.
    plots : bool
        Write ``plots/``.
    export : tuple of str
        The :data:`EXPORT_FORMATS` written (``camera.glb``, ``camera.usda``).
    rendered_camera : bool
        Write ``camera_rendered.csv`` (the camera has a lens or a shake).
    visibility : tuple of (str or Region)
        Objects (or anchors' spheres) whose visibility the run measures.
    visibility_threshold : float
        Visible fraction under which the summary counts a frame.
    clearance_threshold : float
        Clearance (m) under which the summary counts a step.
    style : FrameStyle or None
        The look of the frames; None: the default style.
    settings : tuple of (str, object)
        The registered sink settings (``shotkit.shotfile.shot.OUTPUTS``), each key with
        the shot's validated value (None: not set): read with :meth:`setting`.
    composition : CompositionAsk
        The subjects (and pairs) whose composition the run measures (none: nothing).
    """

    size: tuple[int, int]
    frame_every: int = 0
    video: str | None = None
    contact_sheet: bool = False
    plots: bool = True
    export: tuple[str, ...] = ()
    rendered_camera: bool = False
    visibility: tuple[str | Region, ...] = ()
    visibility_threshold: float = OutputSpec.model_fields["visibility_threshold"].default
    clearance_threshold: float = OutputSpec.model_fields["clearance_threshold"].default
    style: FrameStyle | None = None
    settings: tuple[tuple[str, Any], ...] = ()
    composition: CompositionAsk = field(default_factory=CompositionAsk)

    def setting(self, key: str) -> Any:
        """The value of the sink setting ``key`` (its ``OutputEntry`` model), or
        None when the shot does not set it or no such setting is registered."""
        return dict(self.settings).get(key)

    @property
    def renders_frames(self) -> bool:
        """Whether the frames render: for PNGs, a video or a contact sheet."""
        return self.frame_every > 0 or self.video is not None or self.contact_sheet

    @property
    def sinks(self) -> tuple[str, ...]:
        """The registered sinks that say they are wanted, in their running order."""
        from shotkit.sinks.base import sink_classes  # import cycle: sinks.base imports this module

        return tuple(cls.name for cls in sink_classes() if cls.wanted(self))

    def require(self, fps: float) -> None:
        """Check, before any work, that every wanted sink can write here.

        Raises
        ------
        UsageError
            A sink's optional library is missing or its format cannot play ``fps``.
        """
        from shotkit.sinks.base import sink_classes  # import cycle: sinks.base imports this

        for cls in sink_classes():
            if cls.wanted(self):
                cls.require(self, fps)


def frame_style(
    out_spec: OutputSpec,
    overlays: Sequence[str] | None = None,
    plan: Plan | None = None,
) -> FrameStyle | None:
    """The frames' look from a shot's ``output`` section; None when it is the flat
    default.

    ``overlays`` replaces ``output.overlays`` when given (``render --overlay``).
    ``output.look: film`` (the default) adds shadows (unless ``shadows: false``), a sky
    (unless ``background`` is set), a grid on the floor of ``plan.world`` (unless
    ``grid`` is set; ``render.look.ground_grid``) and the tone map at
    ``output.exposure``. The depth
    of field is on as :func:`depth_of_field` says (``plan``'s lens; off without a plan).
    """
    bg = out_spec.background
    film = out_spec.look == "film"
    grid = None
    if out_spec.grid is not None:
        g = out_spec.grid
        grid = GridLines(g.spacing, g.extent, g.color, g.z)
    elif film and plan is not None:
        grid = ground_grid(plan.world)
    chosen = tuple(out_spec.overlays if overlays is None else overlays)
    kw: dict[str, Any] = {
        "shadows": film if out_spec.shadows is None else out_spec.shadows,
        "grid": grid,
        "overlays": chosen,
        "depth_of_field": plan is not None and depth_of_field(out_spec, plan),
    }
    if film:
        kw["tone"] = ToneMap(exposure=out_spec.exposure)
        kw["sky"] = Sky() if bg is None else None
    if isinstance(bg, GradientSpec):
        style = FrameStyle.with_gradient(bg.top, bg.bottom, **kw)
    else:
        style = FrameStyle(background=bg or DEFAULT_BACKGROUND, **kw)
    return None if style == FrameStyle() else style


def depth_of_field(out_spec: OutputSpec, plan: Plan) -> bool:
    """Whether the frames are blurred by the lens (``output.depth_of_field``; by
    default when the plan's lens has an f-stop and a focus)."""
    lens = plan.lens
    has = lens is not None and lens.f_stop is not None and lens.has_focus
    if out_spec.depth_of_field is None:
        return has
    return bool(out_spec.depth_of_field) and has


def rendered_camera(plan: Plan) -> bool:
    """Whether a run of ``plan`` writes the rendered camera (``camera_rendered.csv``): its
    camera has a lens or a shake (``render`` and ``check`` alike)."""
    return plan.lens is not None or plan.shake is not None


def output_visibility(spec: ShotSpec) -> list[str]:
    """Objects whose visibility a run measures: as ``output.visibility`` says, else the
    objects that the shot's occlusion tasks protect."""
    if spec.output.visibility is not None:
        return [r.object for r in spec.output.visibility]
    names: list[str] = []
    for s in spec.secondary:
        if isinstance(s, AvoidOcclusionsSpec):
            names += [r.object for r in s.targets]
    return list(dict.fromkeys(names))


def composition_ask(spec: ShotSpec) -> CompositionAsk:
    """The composition a run of ``spec`` measures: the subjects of ``output.composition``
    (and the balance of every pair of them), then those the ``expect:`` composition
    checks name, in file order, each once; measured in the shot's frame
    (``output.size``, else the camera's: ``render --size`` does not change the figures).
    """
    listed = [r.object for r in spec.output.composition or []]
    subjects, pairs = list(listed), []
    for i, a in enumerate(listed):
        pairs += [(a, b) for b in listed[i + 1 :] if b != a]
    expect = spec.expect
    if expect is not None:
        for model in COMPOSITION_CHECKS:
            entry = getattr(expect, model.key, None)
            if entry is not None:
                subjects.append(entry.subject.object)
        if expect.balance is not None:
            a, b = (r.object for r in expect.balance.subjects)
            pairs.append((a, b))
    return CompositionAsk(
        tuple(dict.fromkeys(subjects)), tuple(dict.fromkeys(pairs)), spec.output.size
    )


def measure_options(outputs: OutputPlan) -> MeasureOptions:
    """What the measure phase adds for ``outputs``: the visibility and the composition
    they ask for."""
    return MeasureOptions(visibility=outputs.visibility, composition=outputs.composition)


def resolve_outputs(spec: ShotSpec, flags: OutputFlags, plan: Plan) -> OutputPlan:
    """The outputs of ``shotkit render``: the flags over the shot's ``output:``.

    Parameters
    ----------
    spec : ShotSpec
        The shot file.
    flags : OutputFlags
        The command line's (or the API caller's) choices.
    plan : Plan
        The compiled shot (camera resolution, lens and shake).

    Returns
    -------
    OutputPlan
    """
    out_spec = spec.output
    size = flags.size or out_spec.size or (plan.camera.width, plan.camera.height)
    frames = out_spec.frames if flags.frames is None else flags.frames
    video = flags.video or out_spec.video
    sheet = flags.contact_sheet
    if sheet is None:
        sheet = out_spec.contact_sheet if out_spec.contact_sheet is not None else bool(video)
    every = flags.frames_every or out_spec.frames_every
    renders = frames or video is not None or sheet
    own = output_visibility(spec)
    return OutputPlan(
        size=size,
        frame_every=every if frames else 0,
        video=video,
        contact_sheet=sheet,
        plots=out_spec.plots if flags.plots is None else flags.plots,
        export=tuple(f for f in EXPORT_FORMATS if getattr(out_spec.export, f)),
        rendered_camera=rendered_camera(plan),
        visibility=(
            unique([*own, *flags.gate_visibility])
            if flags.gate_visibility and (renders or flags.measure_gates)
            else tuple(own)
        ),
        visibility_threshold=out_spec.visibility_threshold,
        clearance_threshold=out_spec.clearance_threshold,
        style=frame_style(out_spec, flags.overlays, plan),
        settings=sink_settings(out_spec),
        composition=composition_ask(spec),
    )


def check_outputs(
    spec: ShotSpec, plan: Plan, gates: Sequence[str | Region], *, plots: bool = True
) -> OutputPlan:
    """The outputs of ``shotkit check``: the render's files but the frames, the video
    and the exports, at the camera's resolution.

    Parameters
    ----------
    spec : ShotSpec
    plan : Plan
    gates : sequence of (str or Region)
        What the checks need measured (``check.expectations.visibility_targets``),
        measured besides what the render measures.
    plots : bool
        Write ``plots/`` (False: ``check --no-plots``).
    """
    return OutputPlan(
        size=(plan.camera.width, plan.camera.height),
        plots=plots,
        rendered_camera=rendered_camera(plan),
        visibility=unique([*gates, *output_visibility(spec)]),
        visibility_threshold=spec.output.visibility_threshold,
        clearance_threshold=spec.output.clearance_threshold,
        settings=sink_settings(spec.output),
        composition=composition_ask(spec),
    )


def sink_settings(out_spec: OutputSpec) -> tuple[tuple[str, Any], ...]:
    """Every registered sink setting of ``output:`` with its value (None: not set)."""
    return tuple((m.key, getattr(out_spec, m.key, None)) for m in OUTPUTS)
