"""The Python API the CLI and the tests call: load -> compile -> simulate -> measure -> sinks.

Each phase is a function with a typed result; ``run_shot`` chains them and writes the
output folder atomically (a failed or interrupted run leaves nothing behind).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from shotkit.compile.compiler import compile_shot as compile_plan
from shotkit.compile.plan import Plan
from shotkit.errors import OutputError, SpecError, UsageError
from shotkit.footage import attach_path, path_file, path_trajectory
from shotkit.geometry import se3
from shotkit.geometry.pinhole import zoomed_vfov
from shotkit.limits import Limits
from shotkit.measure import measure
from shotkit.outdir import TaskFolders, add_to_marker, output_folder, write_marker
from shotkit.parallel import Task, run_tasks
from shotkit.report import build_report
from shotkit.safeio import open_regular
from shotkit.shotfile.load import (
    LoadedShot,
    load_scene,
    load_shot,
    load_shot_data,
    load_shot_text,
)
from shotkit.shotfile.load_sequence import LoadedSequence, document_kind, load_sequence
from shotkit.shotfile.yamlio import load_yaml
from shotkit.sim.simulate import simulate as closed_loop
from shotkit.sim.stack import evaluate_tasks
from shotkit.sinks import Progress, RenderJob, shot_summary, write_outputs
from shotkit.sinks.output_plan import (
    OutputFlags,
    OutputPlan,
    measure_options,
    output_visibility,
    resolve_outputs,
)
from shotkit.tasks.control import control_law
from shotkit.tasks.linalg import pinv
from shotkit.tasks.zoom import ZoomSettings
from shotkit.trajectory import Trajectory

if TYPE_CHECKING:
    from shotkit.parallel import Engine

__all__ = [
    "Limits",
    "PreparedRun",
    "RunOptions",
    "build_report",
    "compile_shot",
    "describe",
    "export_shot",
    "load_shot",
    "load_shot_data",
    "load_shot_text",
    "run_shot",
    "run_shots",
    "simulate",
    "simulate_with_sensor",
    "validate_files",
]


def validate_files(paths: list[Path], limits: Limits | None = None) -> list[str]:
    """Validate shot, scene or sequence files; returns every problem found (empty: all good).

    A file with ``kind: sequence`` is a sequence, one with a top-level ``objects`` or
    ``gltf`` key a scene, anything else a shot. Shots, and the shots of a sequence, are
    also compiled (semantic checks that need the geometry).
    """
    limits = limits or Limits()
    problems: list[str] = []
    for p in paths:
        try:
            kind = document_kind(load_yaml(p, max_bytes=limits.max_yaml_bytes).data)
            if kind == "sequence":
                problems.extend(_compile_sequence(load_sequence(p, limits)))
            elif kind == "scene":
                load_scene(p, limits)
            else:
                compile_shot(load_shot(p, limits, keep_going=True))
        except SpecError as exc:
            problems.extend(exc.lines())
    return problems


def _compile_sequence(seq: LoadedSequence) -> list[str]:
    """The compile problems of a loaded sequence's shots, each told at every entry that
    names the shot (``seq.yaml:line:col: shots[i].shot: shot.yaml:...``)."""
    found: dict[int, list[str]] = {}
    problems: list[str] = []
    for entry in seq.entries:
        for j, shot in enumerate(entry.shots):
            if id(shot) not in found:
                try:
                    compile_shot(shot)
                    found[id(shot)] = []
                except SpecError as exc:
                    found[id(shot)] = exc.lines()
            at = seq.src.problem(("shots", entry.index, *entry.spec.path_loc(j)), "")
            problems += [at + line for line in found[id(shot)]]
    return problems


def compile_shot(loaded: LoadedShot) -> Plan:
    """Compile phase (``compile.compiler.compile_shot``), then, for a ``camera_path:``
    shot, the import of its camera (``footage.attach_path``: ``Plan.camera_path``).

    Raises
    ------
    SpecError
        Problems of the shot (all of them, located), or of its camera file (one line).
    """
    return attach_path(loaded, compile_plan(loaded))


def describe(plan: Plan) -> dict[str, Any]:
    """What a shot became: tasks, dimensions, rank at the start, free axes, secondary tasks
    and the row sources that are no cost (``Plan.rows``: the horizon band...).

    The task stack is evaluated as the first control step of ``simulate`` evaluates it
    (``shotkit.sim.stack.evaluate_tasks``: the same interaction matrix mode and rows).

    Raises
    ------
    SolveError
        A feature cannot be measured from the start pose.
    """
    zoom = plan.control.zoom
    tasks, rank, e_norm = _stack_info(plan)
    axes: tuple[str, ...] = ("vx", "vy", "vz", "wx", "wy", "wz")
    free = [a for a, f in zip(axes, plan.control.free_axes, strict=True) if f]
    if zoom is not None:  # the focal length: a seventh axis, always free
        axes = (*axes, "zoom")
        free.append("zoom")
    return {
        "shot": plan.name,
        "dt": plan.dt,
        "duration": plan.stop.duration,
        "steps": plan.n_steps + 1,  # the poses t = 0 .. duration, as render counts them
        "fps": plan.fps,
        "camera": _camera_info(plan),
        **({} if zoom is None else {"zoom": _zoom_info(zoom)}),
        "tasks": tasks,
        "rows": plan.dim,
        "rank_at_start": rank,
        "free_axes": free,
        "locked_axes": [a for a in axes if a not in free],
        "null_space_dim": len(free) - rank,
        "initial_error": e_norm,
        "gain": repr(plan.control.gain),
        "interaction": plan.control.interaction,
        "feedforward": plan.control.feedforward,
        "secondary": [
            {"name": w.cost.name, "kind": type(w.cost).__name__, "weight": w.weight}
            for w in plan.secondary
        ],
        "profile": plan.profile,
        "control": {
            k.key: {"value": k.value, "unit": k.unit, "from": k.source}
            for k in plan.control_keys
            if k.key != "profile"
        },
        "row_sources": [
            {"name": str(getattr(r, "name", type(r).__name__)), "kind": type(r).__name__}
            for r in plan.rows
        ],
        **({"guide": plan.metadata["guide"]} if "guide" in plan.metadata else {}),
        **(
            {} if plan.camera_path is None else {"camera_path": {"source": plan.camera_path.source}}
        ),
    }


def _stack_info(plan: Plan) -> tuple[list[dict[str, Any]], int, float]:
    """``describe``'s tasks (name, kind, rows, objects, rank), the rank of the stack and
    ``||e||`` at the start; a measured camera (no task): none, 0 and 0."""
    if not plan.tasks:
        return [], 0, 0.0
    zoom = plan.control.zoom
    stack = evaluate_tasks(plan, se3.inv(plan.T_wc0), 0.0, None, None if zoom is None else 0.0)
    tasks = [
        {
            "name": task.name,
            "kind": task.kind or task.feature.kind,  # as the shot file wrote it
            "rows": task.dim,
            "objects": list(task.source.objects),
            "rank": pinv(L).rank,
        }
        for task, L in zip(plan.tasks, stack.L_parts, strict=True)
    ]
    out = control_law(stack.L, stack.e, plan.control)
    return tasks, int(out.rank), float(np.linalg.norm(stack.e))


def _camera_info(plan: Plan) -> dict[str, Any]:
    """``describe``'s camera entry: the intrinsics (pixels), the lens and the shake."""
    camera = plan.camera
    info: dict[str, Any] = {
        "width": camera.width,
        "height": camera.height,
        "fx": camera.fx,
        "fy": camera.fy,
        "vfov_deg": float(np.degrees(camera.vfov)),
    }
    if plan.lens is not None:
        info.update(
            focal_length_mm=plan.lens.focal_mm,
            sensor_mm=list(plan.lens.sensor_mm),
            sensor_fit=plan.lens.fit,
            f_stop=plan.lens.f_stop,
        )
    if plan.shake is not None:
        info["shake_seed"] = plan.shake.seed
    return info


def _zoom_info(zoom: ZoomSettings) -> dict[str, Any]:
    """``describe``'s zoom entry: the fov range (degrees) and the rate bound (1/s)."""
    narrow, wide = (float(zoomed_vfov(zoom.vfov0, g)) for g in (zoom.log_max, zoom.log_min))
    return {"fov": [narrow, wide], "max_rate": zoom.max_rate}


@dataclass(frozen=True)
class RunOptions(OutputFlags):
    """Options of ``run_shot``: the output flags (:class:`~shotkit.sinks.OutputFlags`:
    ``size``, ``frames``, ``plots``, ``overlays``, ``frames_every``, ``video``,
    ``contact_sheet``, ``gate_visibility``; None leaves the shot file's ``output:``) and
    where and how to run.

    Attributes
    ----------
    out : Path or None
        Output folder (default ``out/<shot>``).
    workers : int
        Frame-rendering processes.
    force : bool
        Replace an existing ``out`` folder even if shotkit did not write it
        (``shotkit.outdir``: a protected folder is never replaced).
    """

    out: Path | None = None
    workers: int = 1
    force: bool = False


def output_target(shot: LoadedShot, options: RunOptions = RunOptions()) -> Path:
    """The folder ``run_shot`` writes: ``options.out``, else ``out/<shot name>``."""
    return options.out if options.out is not None else Path("out") / shot.name


def shot_inputs(shot: LoadedShot) -> list[Path]:
    """Every file the shot reads -- the shot and scene files, its meshes, a glTF file and
    its buffers and images: an output folder never replaces a folder holding one."""
    paths = [shot.path]
    if shot.scene_path is not None:
        paths.append(shot.scene_path)
    paths.extend(shot.scene.files)
    camera = path_file(shot)
    if camera is not None:
        paths.append(camera)
    return list(dict.fromkeys(paths))


@dataclass(frozen=True)
class PreparedRun:
    """One shot's run once loaded and compiled: all a worker needs (it pickles: the
    ``LoadedShot`` does not travel, its Plan does). Made by :func:`prepare_run`.

    Attributes
    ----------
    plan : Plan
    outputs : OutputPlan
        What the run writes and measures (``sinks.resolve_outputs``).
    source : str
        The shot file (for the summary).
    workers : int
        Frame-rendering processes when the frames render here without an engine.
    """

    plan: Plan
    outputs: OutputPlan
    source: str
    workers: int = 1


def prepare_run(
    shot: LoadedShot, options: RunOptions = RunOptions(), plan: Plan | None = None
) -> PreparedRun:
    """What ``run_shot`` runs for ``shot`` (CLI flags over the shot's ``output``).

    Raises
    ------
    UsageError
        A video or export format whose optional library is missing (before any work).
    """
    if plan is None:
        plan = compile_shot(shot)
    outputs = resolve_outputs(shot.spec, options, plan)
    outputs.require(plan.fps)  # before any work: a missing extra is one line, exit 2
    return PreparedRun(
        plan=plan,
        outputs=outputs,
        source=str(Path(shot.path).absolute()),  # export OUT reads it from any folder
        workers=options.workers,
    )


def execute_run(
    run: PreparedRun,
    folder: Path,
    progress: Progress | None = None,
    engine: Engine | None = None,
) -> tuple[tuple[str, ...], dict[str, Any]]:
    """Simulate, measure and write the sinks of ``run`` into ``folder`` (no marker).

    ``engine``: render the frames as chunks on its workers (``render_frames``).

    Returns
    -------
    written : tuple of str
        The files written (relative POSIX paths): what the marker lists.
    summary : dict
        What ``summary.json`` holds.
    """
    plan = run.plan
    traj = simulate(plan, progress=_phase(progress, "simulate"))
    measured = measure(
        traj,
        plan,
        measure_options(run.outputs),
        progress=_phase(progress, "visibility"),
    )
    job = RenderJob.of(
        measured,
        plan,
        run.outputs,
        run.source,
        workers=run.workers,
        progress=progress,
        engine=engine,
    )
    done = write_outputs(job, folder)
    return done.written, shot_summary(done)


def shot_task(run: PreparedRun, folder: Path) -> tuple[tuple[str, ...], dict[str, Any]]:
    """A whole shot as one task of an engine (``shotkit.parallel``): ``execute_run``
    into ``folder``, its frames rendered in the worker."""
    return execute_run(replace(run, workers=1), folder)


def run_shot(
    shot: str | Path | LoadedShot,
    options: RunOptions = RunOptions(),
    progress: Progress | None = None,
    *,
    plan: Plan | None = None,
    engine: Engine | None = None,
) -> tuple[Path, dict[str, Any]]:
    """Load, compile, simulate, measure, then write the output folder of one shot.

    The phases: ``load_shot`` -> ``compile_shot`` (once) -> ``simulate`` -> ``measure``
    (clearance, visibility) -> the sinks (``shotkit.sinks``: frames, video, contact sheet,
    plots, CSV, npz, summary), into a temporary folder renamed into place at the end (``outdir``).

    Parameters
    ----------
    shot : path or LoadedShot
        The shot file, or the shot already loaded (the CLI loads and compiles every
        shot first, to report every broken one before anything runs).
    options : RunOptions
    progress : callable, optional
        ``progress(phase, done, total)``; phases ``simulate``, ``visibility``, ``render``.
    plan : Plan, optional
        ``compile_shot(shot)`` when the caller already has it (it is not compiled again).
    engine : shotkit.parallel.Engine, optional
        Where the frames render, as chunks (``--jobs``, ``--scheduler``); the rest of
        the shot runs here.

    Returns
    -------
    out_dir : Path
    summary : dict
        What ``summary.json`` holds.
    """
    loaded = shot if isinstance(shot, LoadedShot) else load_shot(shot)
    run = prepare_run(loaded, options, plan)
    final = output_target(loaded, options)
    # The folder is checked and made first: a refused or unwritable target is reported
    # before any simulating, and nothing is half-written if the run fails.
    with output_folder(
        final, run.plan.name, force=options.force, inputs=shot_inputs(loaded)
    ) as tmp:
        written, summary = execute_run(run, tmp, progress, engine)
        write_marker(tmp, run.plan.name, written)
    return final, summary


def shots_in_parallel(n_shots: int, engine: Engine | None) -> bool:
    """Whether :func:`run_shots` runs whole shots as tasks: with an engine and at least
    as many shots as its slots (else each shot runs here, its frames in chunks there)."""
    return engine is not None and n_shots > 1 and n_shots >= engine.slots


def run_shots(
    shots: Sequence[tuple[LoadedShot, Plan, RunOptions]],
    engine: Engine,
    on_done: Callable[[int, Path, dict[str, Any]], None] | None = None,
) -> None:
    """Run whole shots on ``engine``, each into its own atomic output folder.

    Every shot is prepared here first (a missing extra: nothing runs). A shot's folder is
    opened here when its task starts (``output_folder``: checked, a temporary sibling),
    the task writes into it (or sends its files back from a cluster), and this process
    writes the marker and renames it into place when the task is done. A failed or
    interrupted shot leaves nothing behind; the shots finished before stay.

    Parameters
    ----------
    shots : sequence of (LoadedShot, Plan, RunOptions)
    engine : shotkit.parallel.Engine
    on_done : callable, optional
        ``on_done(index, folder, summary)`` as each shot lands, in completion order.

    Raises
    ------
    ShotkitError
        The first shot that failed (the shots running then are finished first), or
        ``EngineError`` (a dead worker, a cluster failure) naming the shot.
    """
    runs = [prepare_run(loaded, opts, plan) for loaded, plan, opts in shots]
    folders = TaskFolders(_Cancelled())
    opened = folders.opened

    def start(i: int) -> Task:
        loaded, _, opts = shots[i]
        cm = output_folder(
            output_target(loaded, opts),
            runs[i].plan.name,
            force=opts.force,
            inputs=shot_inputs(loaded),
        )
        tmp = cm.__enter__()
        opened[i] = (cm, tmp)
        return Task(f"shot {runs[i].plan.name} ({loaded.path})", shot_task, (runs[i],), tmp)

    def finish(i: int, value: tuple[tuple[str, ...], dict[str, Any]]) -> None:
        cm, tmp = opened.pop(i)
        written, summary = value
        try:
            write_marker(tmp, runs[i].plan.name, written)
        except BaseException:
            cm.__exit__(*sys.exc_info())
            raise
        cm.__exit__(None, None, None)  # renamed into place
        if on_done is not None:
            on_done(i, output_target(shots[i][0], shots[i][2]), summary)

    folders.run(lambda: run_tasks(engine, range(len(shots)), start, finish, folders.abort))


class _Cancelled(Exception):
    """A shot that never ran (an earlier one failed)."""


def _phase(progress: Progress | None, phase: str) -> Callable[[int, int], None] | None:
    """``progress`` as a ``(done, total)`` callback of one phase (None stays None)."""
    if progress is None:
        return None
    return lambda done, total: progress(phase, done, total)


def simulate(
    plan: Plan, sensor: Any = None, progress: Callable[[int, int], None] | None = None
) -> Trajectory:
    """Simulate phase: the closed loop of ``shotkit.sim.simulate`` on a Plan.

    Parameters
    ----------
    plan : Plan
    sensor : optional
        The image sensor of image-in-the-loop (lighting) costs. None: when the plan has
        such costs, the renderer-backed one is made here and closed before returning,
        so every shot simulates with this one call.
    progress : callable, optional
        ``progress(done, total)`` during the loop.

    Returns
    -------
    Trajectory
        The closed loop's; for a plan with a ``camera_path`` its path sampled at the
        control steps (``footage.path_trajectory``), not simulated.
    """
    if plan.camera_path is not None:
        return path_trajectory(plan)
    if sensor is not None:
        return closed_loop(plan, sensor=sensor, progress=progress)
    from shotkit.lighting.build import make_sensor  # start-up: scipy.ndimage; validate needs none

    try:
        made = make_sensor(plan)
    except ValueError as exc:
        raise SpecError(f"{plan.metadata.get('shot', plan.name)}: {exc}") from None
    try:  # closed before returning: pyrender keeps one EGL context alive at a time
        return closed_loop(plan, sensor=made, progress=progress)
    finally:
        if made is not None:
            made.close()


def simulate_with_sensor(
    plan: Plan, progress: Callable[[int, int], None] | None = None
) -> Trajectory:
    """``simulate(plan)``: the name of the sensor-making call before ``simulate`` made it."""
    return simulate(plan, progress=progress)


def visibility_targets(shot: LoadedShot) -> list[str]:
    """Objects whose visibility a run measures (``sinks.output_plan.output_visibility``)."""
    return output_visibility(shot.spec)


# The export phase of a shot file or an output folder (`shotkit export`).

_MAX_SUMMARY = 64 * 2**20  # a summary.json is some KB


def _recorded_source(folder: Path) -> str:
    """``summary.json``'s ``source`` ("" when it has none or cannot be read)."""
    try:
        with open_regular(folder / "summary.json") as fh:
            data = json.loads(fh.read(_MAX_SUMMARY))
        source = data["source"]
    except (OSError, ValueError, KeyError, TypeError):
        return ""
    return source if isinstance(source, str) else ""


def _shot_of_folder(folder: Path, shot: Path | None) -> Path:
    """The shot file an output folder was made from: ``shot``, else ``summary.json``'s
    ``source``. shotkit records it absolute; an older output's relative one is looked
    for from the current folder, then from each folder above the output (the run
    started in one of them, most often)."""
    if shot is not None:
        return shot
    source = _recorded_source(folder)
    candidates = [Path(source)] if source else []
    if source and not Path(source).is_absolute():
        candidates += [parent / source for parent in folder.resolve().parents]
    for path in candidates:
        if path.is_file():
            return path
    raise UsageError(
        f"{folder}: cannot find the shot file it was made from"
        f" ({source or 'no source in summary.json'}); give it with --shot"
    )


def _refuse_inputs(targets: list[tuple[str, Path]], inputs: list[Path]) -> None:
    """Refuse, even with ``force``, an export file that is a file the shot reads."""
    read = {p.resolve(): p for p in inputs}
    for _, target in targets:
        if target.resolve() in read:
            raise OutputError(
                f"{target}: refusing to replace it, even with --force: it is a file this"
                f" shot reads ({read[target.resolve()]})"
            )


def export_shot(
    source: Path,
    *,
    gltf: Path | None = None,
    usd: Path | None = None,
    shot: Path | None = None,
    force: bool = False,
) -> list[Path]:
    """Write the glTF and/or USD export of a shot.

    Parameters
    ----------
    source : Path
        A shot file (simulated here), or an output folder of ``shotkit render`` (its
        ``trajectory.npz``; the world is rebuilt from the shot file).
    gltf, usd : Path, optional
        The files to write (.glb; .usda, .usd or .usdc).
    shot : Path, optional
        With an output folder: its shot file, when ``summary.json``'s ``source`` is not
        where it was.
    force : bool
        Replace files shotkit did not write.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    UsageError
        Nothing to write, a missing library (``shotkit[export]``), no shot file.
    SpecError, OutputError
        A bad shot, a trajectory of another shot, a refused or unwritable file.
    """
    from shotkit.export.files import require, write_export  # start-up: export only
    from shotkit.export.scene import export_scene  # start-up: export only

    targets = [(fmt, p) for fmt, p in (("gltf", gltf), ("usd", usd)) if p is not None]
    if not targets:
        raise UsageError("nothing to export: give --gltf FILE and/or --usd FILE")
    for fmt, _ in targets:
        require(fmt)  # before any simulating
    source = Path(source)
    if source.is_dir():
        npz = source / "trajectory.npz"
        if not npz.is_file():
            raise UsageError(f"{source}: not an output folder (no trajectory.npz)")
        shot_path = _shot_of_folder(source, shot)
        loaded = load_shot(shot_path)
        _refuse_inputs(targets, shot_inputs(loaded))
        plan = compile_shot(loaded)
        try:
            traj = Trajectory.load(npz)
        except (OSError, ValueError, KeyError) as exc:
            raise SpecError(f"{npz}: cannot read: {exc}") from None
        if traj.name != plan.name:
            raise SpecError(
                f"{npz}: a trajectory of shot {traj.name!r}, not of {shot_path} ({plan.name!r})"
            )
    elif source.is_file():
        loaded = load_shot(source)
        _refuse_inputs(targets, shot_inputs(loaded))
        plan = compile_shot(loaded)
        traj = simulate(plan)
    else:
        raise UsageError(f"{source}: no such shot file or output folder")
    scene = export_scene(traj, plan)
    written = []
    for fmt, p in targets:
        written.append(write_export(scene, p, fmt, force=force))
        add_to_marker(p.parent, p.name)  # into an output folder: it stays replaceable
    return written
