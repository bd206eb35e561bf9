"""What shows why a check failed, written beside the run (``<out>/<shot>/check/``).

- ``diff.png``: a bird's-eye view of the golden and the current camera path, the
  position error over time, and the visibility of the checked targets over time (not
  written without a golden and a measured visibility: nothing to show);
- ``failures.png``: when a failed check has a worst time, the camera's speed and
  acceleration over the shot with each such failure flagged in red at its time;
- ``worst_<check>.png``: the frame at the worst step of each failed per-step check
  (visibility, framing, clearance, distance, side), rendered from the current run,
  with the desired and actual image positions, the error between them and the
  check's message.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from shotkit.check.expectations import CheckResult
from shotkit.compile.plan import Plan
from shotkit.errors import RenderError
from shotkit.geometry.types import Array
from shotkit.pngfile import write_png
from shotkit.render.overlays import draw_error_marks
from shotkit.render.renderer import Renderer
from shotkit.render.sampling import pose_at, sample_fovs, step_index
from shotkit.sim.motion import world_velocities
from shotkit.trajectory import Trajectory


def diff_plot(
    path: Path, current: Array, golden: Array | None, traj: Trajectory, name: str
) -> Path | None:
    """Draw ``diff.png``: paths (x, y), position error (m) and visibility over time.

    Without a golden the error panel says so; without a golden and without a
    measured visibility there is nothing to compare or show, and nothing is written
    (None).

    Parameters
    ----------
    current, golden : (F, 9)
        Sampled paths (``shotkit.check.golden.sampled_path``); golden may be None.
    traj : Trajectory
        The measured run (its ``visibility:<target>`` metrics are drawn).
    """
    visibility = {
        key.split(":", 1)[1]: values
        for key, values in sorted(traj.metrics.items())
        if key.startswith("visibility:")
    }
    if golden is None and not visibility:
        return None
    from shotkit.plots._base import (  # start-up: matplotlib loads for a diff plot only
        new_figure,
        save_figure,
        style,
    )

    with style():
        fig = new_figure((10.0, 3.4))
        ax0, ax1, ax2 = fig.subplots(1, 3)
        if golden is not None:
            ax0.plot(golden[:, 1], golden[:, 2], color="0.5", lw=2.5, label="golden")
        ax0.plot(current[:, 1], current[:, 2], color="tab:red", lw=1.2, label="this run")
        ax0.set_aspect("equal", adjustable="datalim")
        ax0.set_title(f"{name}: camera path (bird's eye)")
        ax0.set_xlabel("x (m)")
        ax0.set_ylabel("y (m)")
        ax0.legend(loc="best")
        if golden is not None and golden.shape == current.shape:
            err = np.linalg.norm(current[:, 1:4] - golden[:, 1:4], axis=1)
            ax1.plot(current[:, 0], err, color="tab:red")
            ax1.set_title("distance to the golden (m)")
            ax1.set_xlabel("t (s)")
        else:
            why = "no golden" if golden is None else "the golden has other frame times"
            _note(ax1, f"{why}:\nnothing to compare\n(bless this run with --update)")
        for target, values in visibility.items():
            ok = np.isfinite(values)
            ax2.plot(traj.t[ok], values[ok], label=target)
        if visibility:
            ax2.set_title("visible fraction")
            ax2.set_xlabel("t (s)")
            ax2.set_ylim(-0.02, 1.02)
            ax2.legend(loc="best")
        else:
            _note(ax2, "no visibility measured")
        return save_figure(fig, path)


def failures_plot(path: Path, failed: Sequence[CheckResult], traj: Trajectory) -> Path | None:
    """Draw ``failures.png``: the camera centre's speed (m/s) and the measured linear
    acceleration (m/s^2) over the shot, each failed check with a worst time a red line
    at that time, named. None (nothing written) when no failed check has a time.

    Parameters
    ----------
    failed : sequence of CheckResult
        The failed checks (those without ``worst_time`` are left out).
    traj : Trajectory
        The measured run (its ``acc_linear`` metric, when measured, is drawn).
    """
    timed = sorted((r for r in failed if r.worst_time is not None), key=lambda r: r.worst_time or 0)
    if not timed or traj.n < 2:
        return None
    from shotkit.plots._base import (  # start-up: matplotlib loads for a failure only
        new_figure,
        save_figure,
        style,
    )

    speed = np.linalg.norm(world_velocities(traj)[0], axis=1)  # over each step
    mid = 0.5 * (traj.t[:-1] + traj.t[1:])
    acc = traj.metrics.get("acc_linear")
    with style():
        fig = new_figure((10.0, 4.2))
        ax_v, ax_a = fig.subplots(2, 1, sharex=True)
        ax_v.plot(mid, speed, color="0.25", lw=1.2)
        ax_v.set_ylabel("speed (m/s)")
        if acc is not None and np.isfinite(acc).any():
            ok = np.isfinite(acc)
            ax_a.plot(traj.t[ok], acc[ok], color="0.25", lw=1.2)
        ax_a.set_ylabel("acceleration (m/s^2)")
        ax_a.set_xlabel("t (s)")
        for k, res in enumerate(timed):
            t = float(res.worst_time or 0.0)
            for ax in (ax_v, ax_a):
                ax.axvline(t, color="tab:red", lw=1.4, alpha=0.85)
            ax_v.annotate(
                f"{res.name} ({t:.2f} s)", (t, 1.0), xycoords=("data", "axes fraction"),
                xytext=(3, -12 - 11 * (k % 4)), textcoords="offset points", color="tab:red",
                fontsize=8,
            )  # fmt: skip
        ax_v.set_title(f"{traj.name}: the failed checks at their times")
        return save_figure(fig, path)


def _caption(res: CheckResult, t: float) -> str:
    """``framing.fraction at t 0.02 s: 0.0342, not <= 0.001``: short enough for a frame."""
    figure = "no figure" if res.figure is None else f"{res.figure:.3g}"
    return f"{res.name} at t {t:.2f} s: {figure}, not {res.threshold}"


def _note(ax: Any, text: str) -> None:
    """An empty panel that says why it is empty: the text, no axes."""
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.35")
    ax.set_axis_off()


def worst_frames(
    folder: Path, failed: Sequence[CheckResult], plan: Plan, traj: Trajectory
) -> list[Path]:
    """Render the frame at the worst step of each failed per-step check.

    The frame is the run's at that time (through its fov when it zooms), with the
    tasks' desired and actual image positions, the error between them (off-frame ones
    on the edge) and the check's figure, threshold and time across the top
    (``shotkit.render.overlays.draw_error_marks``).

    Returns the written files (none when nothing failed per step, or when no OpenGL
    context can be made: the failure itself is reported by the caller's messages).
    """
    wanted = [r for r in failed if r.worst_time is not None]
    if not wanted:
        return []

    out: list[Path] = []
    try:
        with Renderer(plan.world, plan.camera, smooth_meshes=True) as r:
            for res in wanted:
                assert res.worst_time is not None
                t = res.worst_time
                if traj.fov is not None:
                    r.set_fov(float(sample_fovs(traj.t, traj.fov, np.array([t]))[0]))
                rgb = r.render(pose_at(traj.t, traj.T_wc, traj.v, t), t)
                k = int(step_index(traj.t, np.array([t]))[0])
                rgb = draw_error_marks(
                    rgb,
                    plan.camera.to_pixels(traj.image_points[k]),  # zoomed features: base camera
                    plan.camera.to_pixels(traj.image_points_star[k]),
                    _caption(res, t),
                )
                slug = re.sub(r"[^A-Za-z0-9_]+", "_", res.name).strip("_")
                p = folder / f"worst_{slug}.png"
                folder.mkdir(parents=True, exist_ok=True)
                write_png(p, rgb)
                out.append(p)
    except RenderError:
        return out
    return out
