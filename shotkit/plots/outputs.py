"""``plot_all``: the standard set of plots of one trajectory, into a directory."""

from __future__ import annotations

from pathlib import Path

from shotkit.plots._base import safe_name
from shotkit.plots.birdseye import birdseye
from shotkit.plots.image import image_paths
from shotkit.plots.timeseries import feature_errors, series, velocities
from shotkit.sim.trajectory import Trajectory


def series_file_names(traj: Trajectory) -> dict[tuple[str, str], str]:
    """``{(kind, key): file name}`` of the series plots: ``cost_<key>.png`` /
    ``metric_<key>.png``, unique even when two keys sanitize to the same name."""
    names: dict[tuple[str, str], str] = {}
    used: set[str] = set()
    for kind, keys in (("cost", traj.costs), ("metric", traj.metrics)):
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

    ``birdseye.png``, ``errors.png``, ``velocities.png``, ``image_paths.png``, then one
    ``cost_<name>.png`` per secondary cost and one ``metric_<name>.png`` per metric
    (sorted by name). Returns the paths written, in that order.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [
        birdseye(traj, out / "birdseye.png"),
        feature_errors(traj, out / "errors.png"),
        velocities(traj, out / "velocities.png"),
        image_paths(traj, out / "image_paths.png"),
    ]
    for (_, key), name in series_file_names(traj).items():
        paths.append(series(traj, key, out / name))
    return paths
