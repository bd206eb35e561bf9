"""``composition.png``: a run's composition over time (``shotkit.composition``'s metrics)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from shotkit.composition import (
    BALANCE_METRIC,
    HEADROOM_METRIC,
    LEAD_ROOM_METRIC,
    SCREEN_HEIGHT_METRIC,
    SUBJECT_METRICS,
    THIRDS_METRIC,
)
from shotkit.geometry.composition import SHOT_SIZE_BOUNDS, SHOT_SIZES
from shotkit.geometry.types import Array
from shotkit.plots._base import DPI, legend_outside, line_marker, new_figure, style, write_figure
from shotkit.trajectory import Trajectory

__all__ = [
    "composition",
    "composition_figure",
    "composition_metrics_of",
    "composition_subjects",
]

_BALANCE = BALANCE_METRIC.split("{")[0]
#: The heights (frame heights) the middle axes show: every shot size's band.
_HEIGHT_RANGE = (0.15, 12.0)
_PREFIXES = (*(m.format("") for m in SUBJECT_METRICS), _BALANCE)


def composition_metrics_of(traj: Trajectory) -> list[str]:
    """The composition metrics ``traj`` holds (drawn in ``composition.png``), sorted."""
    return sorted(k for k in traj.metrics if k.startswith(_PREFIXES))


def composition_subjects(traj: Trajectory) -> tuple[list[str], list[str]]:
    """``(subjects, pairs)`` whose composition ``traj`` holds: the subjects' names (of
    ``headroom:<s>``) and the pairs' (``<a>+<b>`` of ``balance:<a>+<b>``), sorted."""
    head = HEADROOM_METRIC.format("")
    subjects = sorted(k[len(head) :] for k in traj.metrics if k.startswith(head))
    pairs = sorted(k[len(_BALANCE) :] for k in traj.metrics if k.startswith(_BALANCE))
    return subjects, pairs


def composition_figure(
    traj: Trajectory, *, size: tuple[float, float] = (8.0, 7.5), dpi: int = DPI
) -> Figure:
    """The composition of ``traj`` per step: headroom, lead room and the eyes' distance
    to the nearest third line (frame fractions) above, the subjects' heights in frame
    heights over the shot-size bands in the middle, the balance of pairs (frame widths)
    below. Empty steps (a figure that does not exist there) are gaps."""
    t = np.asarray(traj.t, dtype=np.float64)
    subjects, pairs = composition_subjects(traj)
    m = line_marker(t.size)
    with style():
        fig = new_figure(size, dpi)
        axes = fig.subplots(3 if pairs else 2, 1, sharex=True, squeeze=False)[:, 0]
        ax1, ax2 = axes[0], axes[1]
        n = 0
        for i, s in enumerate(subjects):
            for key, label, ls in (
                (HEADROOM_METRIC, "headroom", "-"),
                (LEAD_ROOM_METRIC, "lead room (share ahead)", "--"),
                (THIRDS_METRIC, "eyes to third line", ":"),
            ):
                ax1.plot(t, traj.metrics[key.format(s)], color=f"C{i}", ls=ls, marker=m,
                         label=f"{s}: {label}")  # fmt: skip
                n += 1
        ax1.axhline(0.5, color="0.6", lw=0.8, zorder=0)
        ax1.set_ylabel("frame fraction")
        legend_outside(ax1, n)
        for lo in SHOT_SIZE_BOUNDS:
            ax2.axhline(lo, color="0.7", lw=0.8, zorder=0)
        for i, s in enumerate(subjects):
            ax2.plot(t, traj.metrics[SCREEN_HEIGHT_METRIC.format(s)], color=f"C{i}", marker=m,
                     label=f"{s}: height in frame")  # fmt: skip
        ax2.set_yscale("log")
        ax2.set_ylim(*_HEIGHT_RANGE)
        _size_labels(ax2, t)
        ax2.set_ylabel("frame heights")
        legend_outside(ax2, len(subjects))
        if pairs:
            ax3 = axes[2]
            for j, p in enumerate(pairs):
                ax3.plot(t, traj.metrics[_BALANCE + p], color=f"C{j}", marker=m, label=p)
            ax3.axhline(0.0, color="0.6", lw=0.8, zorder=0)
            ax3.set_ylabel("balance (frame widths)")
            legend_outside(ax3, len(pairs))
        axes[-1].set_xlabel("t (s)")
        ax1.set_title(f"{traj.name}: composition")
    return fig


def _size_labels(ax: Axes, t: Array) -> None:
    """The shot sizes' names at the left of their bands (log axis of heights)."""
    edges = [_HEIGHT_RANGE[0], *SHOT_SIZE_BOUNDS, _HEIGHT_RANGE[1]]
    x = float(t[0]) if t.size else 0.0
    for name, lo, hi in zip(SHOT_SIZES, edges[:-1], edges[1:], strict=True):
        ax.text(x, float(np.sqrt(lo * hi)), name, fontsize=6, color="0.45", va="center")


def composition(traj: Trajectory, path: str | Path, **kw: object) -> Path:
    """Write the composition plot of ``traj`` to ``path`` (PNG)."""
    return write_figure(composition_figure, traj, path, **kw)
