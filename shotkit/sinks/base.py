"""The output sinks of a run: one small interface, one job object, a registry by name.

A :class:`RenderJob` holds everything the outputs of one shot are made from: the
measured Trajectory, the Plan (world, camera, frame rate), the :class:`OutputPlan` (what
is written, resolved once), the per-frame visibility and how to work (PNG level, worker
processes, progress). A sink turns a job into files of the output folder and returns
their names (relative POSIX paths), which the ``.shotkit-output`` marker lists. Sinks
are registered by ``name`` (:func:`register`); an output kind is one module with one
class, which says from the OutputPlan whether it is wanted, and a package outside
shotkit adds one with an entry point of the group ``shotkit.sinks`` naming its class
(registered on the registry's first use).

``write_outputs(job, folder)`` runs the wanted sinks (``job.outputs.sinks``) stage by stage (the
summary, stage 1, lists the files of stage 0). Within a stage, *background* sinks (CPU
work without OpenGL: the plots) run in one helper thread while the others run here (the
frame renderer spends its time in OpenGL calls that release the GIL); when the job forks
worker processes they run after, since no other thread may run while workers are forked.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypeVar

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array
from shotkit.measure import Measured
from shotkit.pngfile import PNG_COMPRESS_LEVEL
from shotkit.shotfile.registry import PluginGroup
from shotkit.sinks.output_plan import OutputPlan
from shotkit.trajectory import Trajectory

if TYPE_CHECKING:
    from shotkit.parallel import Engine

__all__ = [
    "Progress",
    "RenderJob",
    "Sink",
    "known_sinks",
    "register",
    "sink_class",
    "sink_classes",
    "write_outputs",
]

#: ``progress(phase, done, total)``: phases ``"render"`` (frames) and any a sink adds.
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class RenderJob:
    """What the outputs of one shot are made from.

    Attributes
    ----------
    trajectory : Trajectory
        The simulated and measured shot (``shotkit.measure``).
    plan : Plan
        Its plan: ``world``, ``camera`` (intrinsics), ``fps`` and ``name``.
    outputs : OutputPlan
        What the run writes (``sinks.output_plan``): the sinks' one source of settings.
    frame_times : (F,)
        Times (s) of the frames the visibility was measured at.
    visibility : dict[str, (F,)]
        Per target, its measured visible fraction at each of those frames.
    source : str
        The shot file, for the summary.
    workers : int
        Frame-rendering processes (1: in this process).
    compress_level : int
        PNG zlib level 0-9 of the frames.
    progress : callable, optional
        ``progress(phase, done, total)``.
    written : tuple of str
        Files the sinks of earlier stages wrote (filled by :func:`write_outputs`).
    engine : shotkit.parallel.Engine or None
        Where the frames sink renders its frames, as chunks (None: ``workers``).
    """

    trajectory: Trajectory
    plan: Plan
    outputs: OutputPlan
    frame_times: Array = field(default_factory=lambda: np.zeros(0))
    visibility: Mapping[str, Array] = field(default_factory=dict)
    source: str = ""
    workers: int = 1
    compress_level: int = PNG_COMPRESS_LEVEL
    progress: Progress | None = None
    written: tuple[str, ...] = ()
    engine: Engine | None = field(default=None, compare=False)

    @classmethod
    def of(
        cls, measured: Measured, plan: Plan, outputs: OutputPlan, source: str, **how: Any
    ) -> RenderJob:
        """The job of a measured run (``shotkit.measure``): its trajectory, frame times
        and visibility; ``how``: ``workers``, ``progress``, ``engine``, ``compress_level``."""
        return cls(
            trajectory=measured.trajectory,
            plan=plan,
            outputs=outputs,
            frame_times=measured.frame_times,
            visibility=measured.visibility,
            source=source,
            **how,
        )

    @property
    def forks(self) -> bool:
        """Whether the frames sink may fork worker processes (``workers``; an engine's
        processes were started before)."""
        return (
            self.engine is None
            and self.workers > 1
            and self.outputs.renders_frames
            and not self.frame_sinks
        )

    @property
    def frame_sinks(self) -> tuple[str, ...]:
        """The sinks of ``outputs`` fed by the frames sink (``consumes_frames``): with
        them the frames render in this process, in order."""
        return tuple(
            n for n in self.outputs.sinks if getattr(sink_class(n), "consumes_frames", False)
        )

    def report(self, phase: str) -> Callable[[int, int], None]:
        """A ``progress(done, total)`` callback that reports ``phase`` to ``progress``."""

        def progress(done: int, total: int) -> None:
            if self.progress is not None:
                self.progress(phase, done, total)

        return progress


class Sink(Protocol):
    """An output kind: writes files of a job into a folder.

    Attributes
    ----------
    name : str
        Registry name (``RenderJob.outputs``).
    stage : int
        Sinks run by increasing stage; a sink sees in ``job.written`` the files of the
        stages before its own.
    background : bool
        Runs in the helper thread, beside the others of its stage (no OpenGL, no
        processes).
    """

    name: ClassVar[str]
    stage: ClassVar[int]
    background: ClassVar[bool]

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """Whether a run with ``outputs`` writes this sink's files."""
        ...

    @classmethod
    def require(cls, outputs: OutputPlan, fps: float) -> None:
        """Raise ``UsageError`` before any work when this sink cannot write here (an
        optional library missing, a format that cannot play ``fps``)."""
        ...

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        """Write into ``folder``; returns the files written (POSIX paths relative to it)."""
        ...


class BaseSink:
    """Defaults of a :class:`Sink`: stage 0, in this thread (subclasses set ``name``)."""

    name: ClassVar[str]
    stage: ClassVar[int] = 0
    background: ClassVar[bool] = False
    #: Fed the rendered frames by the frames sink instead of run by ``write_outputs``.
    consumes_frames: ClassVar[bool] = False

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """Every run writes it (the default of a sink without a setting)."""
        return True

    @classmethod
    def require(cls, outputs: OutputPlan, fps: float) -> None:
        """Needs nothing optional (the default)."""


_REGISTRY: dict[str, type[Sink]] = {}
S = TypeVar("S", bound=type[Sink])


def register(cls: S) -> S:
    """Class decorator: make ``cls`` the sink named ``cls.name``."""
    if cls.name in _REGISTRY:
        raise ValueError(f"sink {cls.name!r} registered twice")
    _REGISTRY[cls.name] = cls
    return cls


def _register_plugin(obj: Any) -> None:
    """Register the sink class an entry point names (unless it registered itself)."""
    if not isinstance(obj, type) or not isinstance(getattr(obj, "name", None), str):
        raise TypeError(f"names {obj!r}, not a sink class (with a name and write)")
    if not callable(getattr(obj, "write", None)):
        raise TypeError(f"sink class {obj.__name__} has no write method")
    if not callable(getattr(obj, "wanted", None)):
        raise TypeError(
            f"sink class {obj.__name__} has no wanted method (derive it from"
            " shotkit.sinks.BaseSink)"
        )
    sink: type[Sink] = obj  # checked above: a class with a name and write
    if _REGISTRY.get(sink.name) is not sink:
        register(sink)


#: The sinks of other packages (entry points of ``shotkit.sinks``), registered on first use.
_PLUGINS = PluginGroup("shotkit.sinks", _register_plugin)


def sink_class(name: str) -> type[Sink]:
    """The sink class registered as ``name``; KeyError names the known sinks."""
    import shotkit.sinks  # noqa: F401  (importing the package registers every sink)

    _PLUGINS.load()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown sink {name!r}; known: {', '.join(known_sinks())}") from None


def sink_classes() -> list[type[Sink]]:
    """The registered sink classes in their running order: the order of registration
    (``shotkit.sinks`` imports the built-in modules in that order; plug-ins after)."""
    import shotkit.sinks  # noqa: F401  (import cycle: the package imports this module)

    _PLUGINS.load()
    return list(_REGISTRY.values())


def known_sinks() -> list[str]:
    """Names of the registered sinks, sorted."""
    import shotkit.sinks  # noqa: F401  (import cycle: the package imports this module)

    _PLUGINS.load()
    return sorted(_REGISTRY)


def write_outputs(job: RenderJob, folder: Path) -> RenderJob:
    """Run the wanted sinks of ``job.outputs`` into ``folder`` (module docstring: the order).

    Returns
    -------
    RenderJob
        ``job`` with ``written`` listing every file the sinks wrote.

    Raises
    ------
    Exception
        Whatever a sink raised; every sink already started has finished by then (nothing
        writes into ``folder`` any more).
    """
    sinks = [sink_class(name)() for name in job.outputs.sinks if name not in job.frame_sinks]
    for stage in sorted({s.stage for s in sinks}):
        here = [s for s in sinks if s.stage == stage and not s.background]
        beside = [s for s in sinks if s.stage == stage and s.background]
        names: list[str] = []
        with ThreadPoolExecutor(max_workers=1) as pool:
            # leaving the block waits for the helper thread, also when a sink here fails
            pending: list[Future[list[str]]] = []
            if not job.forks:
                pending = [pool.submit(s.write, job, folder) for s in beside]
            for s in here:
                names += s.write(job, folder)
            if job.forks:
                pending = [pool.submit(s.write, job, folder) for s in beside]
            for p in pending:
                names += p.result()
        job = replace(job, written=job.written + tuple(names))
    return job
