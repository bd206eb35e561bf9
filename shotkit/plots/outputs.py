"""``plot_all``: the standard set of plots of one trajectory, into a directory."""

from __future__ import annotations

from pathlib import Path

from shotkit.plots._base import safe_name
from shotkit.plots.birdseye import birdseye
from shotkit.plots.composition import composition, composition_metrics_of
from shotkit.plots.image import image_paths
from shotkit.plots.timeseries import (
    ZOOM_RATE_METRIC,
    feature_errors,
    fov,
    motion,
    series,
    velocities,
)
from shotkit.sim.motion import MOTION_METRICS
from shotkit.trajectory import VISIBILITY_METRIC, Trajectory

_VISIBILITY_PREFIX = VISIBILITY_METRIC.format("")


def visibility_targets(traj: Trajectory) -> list[str]:
    """Objects whose measured visibility ``traj`` holds (``visibility:<name>`` metrics),
    in the order they were measured."""
    return [k[len(_VISIBILITY_PREFIX) :] for k in traj.metrics if k.startswith(_VISIBILITY_PREFIX)]


def series_file_names(traj: Trajectory) -> dict[tuple[str, str], str]:
    """``{(kind, key): file name}`` of the series plots: ``cost_<key>.png`` /
    ``metric_<key>.png``, unique even when two keys sanitize to the same name (the
    measured visibility has plots of its own: ``plot_all``)."""
    names: dict[tuple[str, str], str] = {}
    used: set[str] = set()
    drawn = set(composition_metrics_of(traj))  # drawn in composition.png
    metrics = [
        k
        for k in traj.metrics
        if not k.startswith(_VISIBILITY_PREFIX)
        and k not in MOTION_METRICS
        and k not in drawn
        and not (k == ZOOM_RATE_METRIC and traj.fov is not None)  # drawn in fov.png
    ]
    for kind, keys in (("cost", list(traj.costs)), ("metric", metrics)):
        for key in sorted(keys):
            base = f"{kind}_{safe_name(key)}"
            name, i = f"{base}.png", 2
            while name in used:
                name, i = f"{base}_{i}.png", i + 1
            used.add(name)
            names[(kind, key)] = name
    return names


def plot_all(traj: Trajectory, out_dir: str | Path) -> list[Path]:
    """Write every plot of ``traj`` into ``out_dir`` (created if needed).

    ``birdseye.png``, ``errors.png``, ``velocities.png``, ``motion.png`` (acceleration
    and jerk), ``image_paths.png``, ``fov.png`` when the shot zooms (field of view and
    zoom rate), ``composition.png`` when it holds composition metrics
    (``shotkit.composition``), then one
    ``cost_<name>.png`` per secondary cost and one ``metric_<name>.png`` per metric
    (sorted by name), then one ``visibility_<object>.png`` per measured visibility
    (``visibility:<object>`` metrics, from ``shotkit.measure``); the motion metrics
    are drawn together in ``motion.png``. Returns the paths
    written, in that order.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [
        birdseye(traj, out / "birdseye.png"),
        feature_errors(traj, out / "errors.png"),
        velocities(traj, out / "velocities.png"),
        motion(traj, out / "motion.png"),
        image_paths(traj, out / "image_paths.png"),
    ]
    if traj.fov is not None:
        paths.append(fov(traj, out / "fov.png"))
    if composition_metrics_of(traj):
        paths.append(composition(traj, out / "composition.png"))
    for (_, key), name in series_file_names(traj).items():
        paths.append(series(traj, key, out / name))
    for n in visibility_targets(traj):
        key = VISIBILITY_METRIC.format(n)
        paths.append(
            series(traj, key, out / f"visibility_{n}.png", ylabel=f"visible fraction of {n}")
        )
    return paths
