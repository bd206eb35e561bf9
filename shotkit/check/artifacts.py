"""What shows why a check failed, written beside the run (``<out>/<shot>/check/``).

- ``diff.png``: a bird's-eye view of the golden and the current camera path, the
  position error over time, and the visibility of the checked targets over time;
- ``worst_<check>.png``: the frame at the worst step of each failed per-step check
  (visibility, framing, clearance, distance, side), rendered from the current run.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from shotkit.check.expectations import CheckResult
from shotkit.compile.plan import Plan
from shotkit.errors import RenderError
from shotkit.geometry.types import Array
from shotkit.pngfile import write_png
from shotkit.render.renderer import Renderer
from shotkit.render.sampling import pose_at
from shotkit.trajectory import Trajectory


def diff_plot(
    path: Path, current: Array, golden: Array | None, traj: Trajectory, name: str
) -> Path:
    """Draw ``diff.png``: paths (x, y), position error (m) and visibility over time.

    Parameters
    ----------
    current, golden : (F, 9)
        Sampled paths (``shotkit.check.golden.sampled_path``); golden may be None.
    traj : Trajectory
        The measured run (its ``visibility:<target>`` metrics are drawn).
    """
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
        else:
            ax1.set_title("no comparable golden")
        ax1.set_xlabel("t (s)")
        shown = False
        for key, values in sorted(traj.metrics.items()):
            if key.startswith("visibility:"):
                ok = np.isfinite(values)
                ax2.plot(traj.t[ok], values[ok], label=key.split(":", 1)[1])
                shown = True
        ax2.set_title("visible fraction" if shown else "no visibility measured")
        ax2.set_xlabel("t (s)")
        if shown:
            ax2.set_ylim(-0.02, 1.02)
            ax2.legend(loc="best")
        return save_figure(fig, path)


def worst_frames(
    folder: Path, failed: Sequence[CheckResult], plan: Plan, traj: Trajectory
) -> list[Path]:
    """Render the frame at the worst step of each failed per-step check.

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
                T = pose_at(traj.t, traj.T_wc, traj.v, res.worst_time)
                rgb = r.render(T, res.worst_time)
                slug = re.sub(r"[^A-Za-z0-9_]+", "_", res.name).strip("_")
                p = folder / f"worst_{slug}.png"
                folder.mkdir(parents=True, exist_ok=True)
                write_png(p, rgb)
                out.append(p)
    except RenderError:
        return out
    return out
