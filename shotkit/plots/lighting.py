"""The four panels of Figure 10 (Marchand & Courty 2000) for a lighting shot.

``figure10(traj, world, camera, out_dir)`` writes:

``views.png``
    The view at the start, half way and at the end (rendered, side by side).
``mean_intensity.png``
    The ``mean_intensity`` metric of the intensity cost over time.
``light_axis_distance.png``
    The ``light_axis_distance`` metric: the camera's distance to the target-light axis.
``birdseye.png``
    Camera path over the scene seen from above, with the light.

The time series and the bird's-eye view come from the Trajectory alone, like every other
plot; only ``views.png`` renders (``shotkit.render``: one GL context, closed after), which
is why ``shotkit.plots`` does not import this module.
``shotkit.plots.plot_all`` already draws every metric, so a ``shotkit render`` of a
lighting shot gets the middle two panels as ``metric_*.png`` without this module.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.plots import birdseye, series
from shotkit.pngfile import write_png
from shotkit.render.renderer import Renderer
from shotkit.scene.world import World
from shotkit.trajectory import Trajectory


def view_strip(
    traj: Trajectory,
    world: World,
    camera: PinholeCamera,
    path: str | Path,
    steps: Sequence[int] | None = None,
    size: tuple[int, int] = (320, 240),
) -> Path:
    """Render the views at ``steps`` (default: first, middle, last) side by side (PNG)."""
    idx = list(steps) if steps is not None else [0, traj.n // 2, traj.n - 1]
    cam = camera.scaled(*size)
    with Renderer(world, cam) as r:
        frames = [r.render(traj.T_wc[k], float(traj.t[k])) for k in idx]
    gap = np.full((size[1], 4, 3), 255, dtype=np.uint8)
    row: list[np.ndarray] = []
    for f in frames:
        row += [f, gap]
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_png(out, np.hstack(row[:-1]))
    return out


def figure10(
    traj: Trajectory,
    world: World,
    camera: PinholeCamera,
    out_dir: str | Path,
    *,
    views: bool = True,
) -> list[Path]:
    """Write the Figure 10 panels of ``traj`` into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    if views:
        paths.append(view_strip(traj, world, camera, out / "views.png"))
    paths.append(
        series(traj, "mean_intensity", out / "mean_intensity.png", "mean intensity (linear)")
    )
    paths.append(
        series(
            traj,
            "light_axis_distance",
            out / "light_axis_distance.png",
            "distance to the target-light axis (m)",
        )
    )
    paths.append(birdseye(traj, out / "birdseye.png"))
    return paths
