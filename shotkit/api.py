"""The Python API the CLI and the tests call: load -> compile -> simulate -> render/plot.

Each phase is a function with a typed result; ``run_shot`` chains them and writes the
output folder atomically (a failed or interrupted run leaves nothing behind).
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from shotkit import __version__
from shotkit.compile.compiler import compile_shot
from shotkit.compile.plan import Plan
from shotkit.constraints.clearance import clearance
from shotkit.errors import SpecError
from shotkit.geometry import se3
from shotkit.limits import Limits
from shotkit.outdir import output_folder, write_marker
from shotkit.sim.export import clearance_summary, summary, write_csv, write_summary
from shotkit.sim.simulate import simulate as closed_loop
from shotkit.sim.stack import evaluate_tasks
from shotkit.sim.trajectory import Trajectory
from shotkit.spec.load import LoadedShot, load_scene, load_shot
from shotkit.spec.yamlio import load_yaml
from shotkit.tasks.linalg import pinv

__all__ = [
    "Limits",
    "RunOptions",
    "compile_shot",
    "describe",
    "load_shot",
    "run_shot",
    "simulate",
    "simulate_with_sensor",
    "validate_files",
]

Progress = Callable[[str, int, int], None]


def validate_files(paths: list[Path], limits: Limits | None = None) -> list[str]:
    """Validate shot or scene files; returns every problem found (empty: all good).

    A file with a top-level ``objects`` key is a scene, anything else a shot. Shots are
    also compiled (semantic checks that need the geometry).
    """
    limits = limits or Limits()
    problems: list[str] = []
    for p in paths:
        try:
            doc = load_yaml(p, max_bytes=limits.max_yaml_bytes)
            if isinstance(doc.data, dict) and "objects" in doc.data and "camera" not in doc.data:
                load_scene(p, limits)
            else:
                compile_shot(load_shot(p, limits))
        except SpecError as exc:
            problems.extend(exc.lines())
    return problems


def describe(plan: Plan) -> dict[str, Any]:
    """What a shot became: tasks, dimensions, rank at the start, free axes, secondary tasks.

    The task stack is evaluated as the first control step of ``simulate`` evaluates it
    (``shotkit.sim.stack.evaluate_tasks``: the same interaction matrix mode and rows).

    Raises
    ------
    SolveError
        A feature cannot be measured from the start pose.
    """
    from shotkit.tasks.control import control_law

    stack = evaluate_tasks(plan, se3.inv(plan.T_wc0), 0.0)
    tasks = [
        {
            "name": task.name,
            "kind": task.feature.kind,
            "rows": task.dim,
            "objects": list(task.source.objects),
            "rank": pinv(L).rank,
        }
        for task, L in zip(plan.tasks, stack.L_parts, strict=True)
    ]
    e_all = stack.e
    out = control_law(stack.L, e_all, plan.control)
    axes = ("vx", "vy", "vz", "wx", "wy", "wz")
    free = [a for a, f in zip(axes, plan.control.free_axes, strict=True) if f]
    return {
        "shot": plan.name,
        "dt": plan.dt,
        "duration": plan.stop.duration,
        "steps": plan.n_steps,
        "fps": plan.fps,
        "camera": {
            "width": plan.camera.width,
            "height": plan.camera.height,
            "fx": plan.camera.fx,
            "fy": plan.camera.fy,
            "vfov_deg": float(np.degrees(plan.camera.vfov)),
        },
        "tasks": tasks,
        "rows": plan.dim,
        "rank_at_start": out.rank,
        "free_axes": free,
        "locked_axes": [a for a in axes if a not in free],
        "null_space_dim": len(free) - out.rank,
        "initial_error": float(np.linalg.norm(e_all)),
        "gain": repr(plan.control.gain),
        "interaction": plan.control.interaction,
        "feedforward": plan.control.feedforward,
        "secondary": [
            {"name": w.cost.name, "kind": type(w.cost).__name__, "weight": w.weight}
            for w in plan.secondary
        ],
    }


@dataclass(frozen=True)
class RunOptions:
    """Options of ``run_shot`` (CLI flags override the shot file's output section).

    Attributes
    ----------
    out : Path or None
        Output folder (default ``out/<shot>``).
    size : (width, height) or None
        Frame size (default: the shot's output size, else the camera resolution).
    frames, plots : bool or None
        Write frames / plots (None: as the shot file says).
    workers : int
        Frame-rendering processes.
    force : bool
        Replace an existing ``out`` folder even if shotkit did not write it
        (``shotkit.outdir``: a protected folder is never replaced).
    """

    out: Path | None = None
    size: tuple[int, int] | None = None
    frames: bool | None = None
    plots: bool | None = None
    workers: int = 1
    force: bool = False


def output_target(shot: LoadedShot, options: RunOptions = RunOptions()) -> Path:
    """The folder ``run_shot`` writes: ``options.out``, else ``out/<shot name>``."""
    return options.out if options.out is not None else Path("out") / shot.name


def shot_inputs(shot: LoadedShot) -> list[Path]:
    """The shot and scene files: an output folder never replaces a folder holding them."""
    paths = [shot.path]
    if shot.scene_path is not None:
        paths.append(shot.scene_path)
    return paths


def run_shot(
    path: str | Path | LoadedShot,
    options: RunOptions = RunOptions(),
    progress: Progress | None = None,
) -> tuple[Path, dict[str, Any]]:
    """Load, compile, simulate, then write the output folder of one shot.

    ``path`` may be an already loaded shot (the CLI loads every shot first, to report
    every broken one before anything runs).

    Returns
    -------
    out_dir : Path
    summary : dict
        What ``summary.json`` holds.
    """
    shot = path if isinstance(path, LoadedShot) else load_shot(path)
    plan = compile_shot(shot)
    out_spec = shot.spec.output
    size = options.size or out_spec.size or (plan.camera.width, plan.camera.height)
    want_frames = out_spec.frames if options.frames is None else options.frames
    want_plots = out_spec.plots if options.plots is None else options.plots
    final = output_target(shot, options)

    def sim_progress(done: int, total: int) -> None:
        if progress:
            progress("simulate", done, total)

    # The folder is checked and made first: a refused or unwritable target is reported
    # before any simulating, and nothing is half-written if the run fails.
    with output_folder(final, plan.name, force=options.force, inputs=shot_inputs(shot)) as tmp:
        traj = simulate(plan, progress=sim_progress)
        if "clearance" not in traj.metrics:  # the obstacle cost reports its own
            task_objects = [o for task in plan.tasks for o in task.source.objects]
            c = clearance(traj.positions, traj.t, plan.world, task_objects)
            if not np.all(np.isnan(c)):
                traj = replace(traj, metrics={**traj.metrics, "clearance": c})
        vis_targets = visibility_targets(shot)
        files = ["trajectory.csv", "trajectory.npz"]
        n_frames = 0
        # Plots (matplotlib, CPU) are drawn in a thread while the frames render: the
        # renderer spends its time in OpenGL calls that release the GIL. Leaving the
        # pool's block waits for the plots, also when rendering fails, so nothing is
        # still writing into the temporary folder when it is removed.
        with ThreadPoolExecutor(max_workers=1) as pool:
            plots_done = None
            from shotkit.plots import plot_all

            # Worker processes are forked: no other thread may run while they start.
            overlap = options.workers == 1 or not want_frames
            if want_plots and overlap:
                plots_done = pool.submit(plot_all, traj, tmp / "plots")
            if want_frames:
                from shotkit.render import render_frames

                def frame_progress(done: int, total: int) -> None:
                    if progress:
                        progress("render", done, total)

                frames = render_frames(
                    traj,
                    plan.world,
                    plan.camera,
                    tmp / "frames",
                    plan.fps,
                    size=size,
                    workers=options.workers,
                    progress=frame_progress,
                )
                n_frames = len(frames)
            if want_plots and not overlap:
                plots_done = pool.submit(plot_all, traj, tmp / "plots")
            vis_summary: dict[str, Any] = {}
            if vis_targets:
                from shotkit.render.visibility import measure_visibility, per_step

                def vis_progress(done: int, total: int) -> None:
                    if progress:
                        progress("visibility", done, total)

                times, fractions = measure_visibility(
                    traj, plan.world, plan.camera, vis_targets, plan.fps, progress=vis_progress
                )
                thr = out_spec.visibility_threshold
                extra = {f"visibility:{n}": per_step(traj, times, f) for n, f in fractions.items()}
                traj = replace(traj, metrics={**traj.metrics, **extra})
                vis_summary = {
                    n: {
                        "frames": int(f.size),
                        "min": float(f.min()) if f.size else None,
                        "mean": float(f.mean()) if f.size else None,
                        "threshold": thr,
                        "frames_under": int(np.count_nonzero(f < thr)),
                    }
                    for n, f in fractions.items()
                }
            if plots_done is not None:
                files += [f"plots/{p.name}" for p in plots_done.result()]
            if want_plots and vis_targets:
                from shotkit.plots import series

                for n in vis_targets:
                    path = series(
                        traj,
                        f"visibility:{n}",
                        tmp / "plots" / f"visibility_{n}.png",
                        ylabel=f"visible fraction of {n}",
                    )
                    files.append(f"plots/{path.name}")
        traj.save(tmp / "trajectory.npz")
        write_csv(traj, tmp / "trajectory.csv")
        data = summary(
            traj,
            {
                "shotkit_version": __version__,
                "source": str(shot.path),
                "frames": n_frames,
                "fps": plan.fps,
                "size": list(size),
                "files": sorted(files + ["summary.json"] + (["frames/"] if n_frames else [])),
                "visibility": vis_summary,
                "clearance": clearance_summary(traj, out_spec.clearance_threshold),
            },
        )
        write_summary(data, tmp / "summary.json")
        write_marker(tmp, plan.name)
    return final, data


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
    """
    if sensor is not None:
        return closed_loop(plan, sensor=sensor, progress=progress)
    from shotkit.lighting.spec import make_sensor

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
    """Objects whose visibility a run measures: as the shot says, else the objects that
    its occlusion tasks protect."""
    if shot.spec.output.visibility is not None:
        return list(shot.spec.output.visibility)
    names: list[str] = []
    for s in shot.spec.secondary:
        if s.kind in ("avoid_occlusions", "predict_occlusions"):
            names += [r.partition(".")[0] for r in s.targets]
    return list(dict.fromkeys(names))
