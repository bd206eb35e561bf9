"""Figures that compare saved trajectories: ``python -m shotkit.plots.compare``.

Reads ``trajectory.npz`` files written by ``shotkit render`` (nothing else: like every
plot, it needs only Trajectories) and writes

- a bird's-eye overlay of several camera paths over the scene of the first one, with the
  objects' paths (``birdseye_overlay``, like Figure 5 of Marchand & Courty 2000);
- optionally, the camera's distance to a moving object of the scene over time: the
  ``target_distance`` metric, computed from the object's path that the trajectory
  stores (``ObjectTrack.path``, one position per step) and plotted with ``series``.

Usage::

    python -m shotkit.plots.compare OUT.png LABEL=out/dir/trajectory.npz [LABEL=...]
        [--title TEXT] [--limits XMIN XMAX YMIN YMAX]
        [--hide PATTERN ...] [--ground NAME ...]
        [--distance-to OBJECT [--offset DX DY DZ] --distance-plot DIST.png
         [--reference D]]

The scene drawn is that of the first trajectory, its moving objects listed first in the
legend (it shows ten entries). ``--hide`` leaves out objects whose names match the
shell-style patterns (a helper object such as an invisible bounding sphere);
``--ground`` marks further objects as floors, drawn as a backdrop (horizontal planes
are marked already).

``--offset`` is a point of the object in world axes relative to its origin (objects
translate, so an anchor is the origin plus a fixed offset); ``--reference`` draws the
distance the shot asks for as a dashed line.
"""

from __future__ import annotations

import argparse
import fnmatch
import sys
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from shotkit.geometry.types import Array
from shotkit.plots._base import save_figure, style
from shotkit.plots.birdseye import birdseye_overlay
from shotkit.plots.timeseries import series_figure
from shotkit.trajectory import Trajectory

__all__ = ["main", "scene_view", "target_distance", "with_target_distance"]

METRIC = "target_distance"


def target_distance(
    traj: Trajectory, name: str, offset: Sequence[float] = (0.0, 0.0, 0.0)
) -> Array:
    """Distance (N,) from the camera centre to a point of object ``name`` at each step.

    The point is the object's origin (its ``ObjectTrack.path``) plus ``offset`` (3,),
    world axes. A static object has a single position, used at every step.

    Raises
    ------
    KeyError
        ``traj`` has no object ``name``.
    """
    if name not in traj.objects:
        known = ", ".join(sorted(traj.objects)) or "none"
        raise KeyError(f"{traj.name}: no object {name!r} (objects: {known})")
    path = np.asarray(traj.objects[name].path, dtype=np.float64).reshape(-1, 3)
    point = path + np.asarray(offset, dtype=np.float64).reshape(1, 3)
    if point.shape[0] == 1:
        point = np.broadcast_to(point, (traj.n, 3))
    if point.shape[0] != traj.n:
        raise ValueError(f"{traj.name}: {name!r} has {point.shape[0]} positions for {traj.n} steps")
    return np.sqrt(((traj.positions - point) ** 2).sum(axis=1))


def with_target_distance(
    traj: Trajectory, name: str, offset: Sequence[float] = (0.0, 0.0, 0.0)
) -> Trajectory:
    """``traj`` with a ``target_distance`` metric (see :func:`target_distance`)."""
    return replace(traj, metrics={**traj.metrics, METRIC: target_distance(traj, name, offset)})


def scene_view(
    traj: Trajectory, hide: Sequence[str] = (), ground: Sequence[str] = ()
) -> Trajectory:
    """``traj`` with the objects a comparison draws: moving objects first, then static
    ones (each group in its own order), those matching a ``hide`` pattern left out,
    those named in ``ground`` marked as ground."""
    keep = {
        k: (replace(o, ground=True) if k in ground else o)
        for k, o in traj.objects.items()
        if not any(fnmatch.fnmatchcase(k, pat) for pat in hide)
    }
    order = [k for k, o in keep.items() if o.moving] + [k for k, o in keep.items() if not o.moving]
    return replace(traj, objects={k: keep[k] for k in order})


def distance_plot(
    traj: Trajectory, path: str | Path, target: str, reference: float | None = None
) -> Path:
    """Write the ``target_distance`` metric of ``traj`` over time to ``path``."""
    with style():
        fig = series_figure(traj, METRIC, f"camera distance to {target} (m)")
        ax = fig.axes[0]
        if reference is not None:
            ax.axhline(reference, color="0.35", ls="--", lw=1.0, label=f"asked: {reference:g} m")
            ax.legend(loc="lower right")
        d = np.asarray(traj.metrics[METRIC])
        i = int(np.argmin(d))
        ax.plot([traj.t[i]], [d[i]], "v", color="C3", ms=7, label=f"min {d[i]:.2f} m")
        ax.legend(loc="lower right")
        return save_figure(fig, path)


def _entry(text: str) -> tuple[str, Path]:
    label, sep, file = text.partition("=")
    if not sep or not label or not file:
        raise argparse.ArgumentTypeError(f"expected LABEL=path/to/trajectory.npz, got {text!r}")
    return label, Path(file)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m shotkit.plots.compare",
        description="Bird's-eye overlay of saved trajectories (and a distance plot).",
    )
    p.add_argument("out", type=Path, help="PNG of the bird's-eye overlay")
    p.add_argument("entries", nargs="+", type=_entry, metavar="LABEL=TRAJECTORY.npz")
    p.add_argument("--title", default=None)
    p.add_argument("--limits", nargs=4, type=float, metavar=("XMIN", "XMAX", "YMIN", "YMAX"))
    p.add_argument("--hide", nargs="+", default=[], metavar="PATTERN", help="objects not drawn")
    p.add_argument("--ground", nargs="+", default=[], metavar="NAME", help="floors (backdrop)")
    p.add_argument("--distance-to", metavar="OBJECT", help="object of the first trajectory")
    p.add_argument("--offset", nargs=3, type=float, default=(0.0, 0.0, 0.0), metavar="D")
    p.add_argument("--distance-plot", type=Path, metavar="PNG")
    p.add_argument("--reference", type=float, default=None, metavar="METRES")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit code (2 for bad arguments or files)."""
    args = _parser().parse_args(argv)
    if (args.distance_to is None) != (args.distance_plot is None):
        print("--distance-to and --distance-plot go together", file=sys.stderr)
        return 2
    trajs: dict[str, Trajectory] = {}
    for label, file in args.entries:
        try:
            trajs[label] = Trajectory.load(file)
        except (OSError, ValueError, KeyError) as exc:
            print(f"{file}: cannot read a trajectory: {exc}", file=sys.stderr)
            return 2
    kw: dict[str, object] = {"title": args.title}
    if args.limits:
        kw["limits"] = tuple(args.limits)
    first_label = next(iter(trajs))
    trajs[first_label] = scene_view(trajs[first_label], args.hide, args.ground)
    written = [birdseye_overlay(trajs, args.out, **kw)]
    if args.distance_to is not None:
        first = next(iter(trajs.values()))
        try:
            first = with_target_distance(first, args.distance_to, args.offset)
        except (KeyError, ValueError) as exc:
            print(exc.args[0], file=sys.stderr)
            return 2
        written.append(distance_plot(first, args.distance_plot, args.distance_to, args.reference))
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
