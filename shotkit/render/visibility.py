"""Measured visibility: the fraction of a target's pixels seen in each output frame.

For every frame (the same times and poses as the PNG sequence), segmentation passes:
the scene (one for all targets), and each target rendered alone; the visible fraction
is the target's pixels in the first over its pixels in the second (0 when it is out of
the frame or hidden: then its alone pass is not made). This is
the honest way to report occlusion: it measures the rendered image, not the model the
control law reasons with. A target may be a part of an object
(:class:`~shotkit.scene.regions.Region`: the pixel of an anchor, or the disc of a sphere
about it), measured the same way inside that part.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array
from shotkit.render.renderer import Renderer
from shotkit.render.sampling import sample_fovs, step_index, trajectory_frames
from shotkit.scene.regions import Region
from shotkit.scene.world import World
from shotkit.trajectory import Trajectory

#: Segmentation resolution: fractions are stable to ~1% at this size and it is ~8x
#: cheaper than a 640x480 pass.
VISIBILITY_SIZE = (320, 240)


def measure_visibility(
    traj: Trajectory,
    world: World,
    camera: PinholeCamera,
    targets: Sequence[str | Region],
    fps: float,
    size: tuple[int, int] = VISIBILITY_SIZE,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[Array, dict[str, Array]]:
    """Visible fraction of each target at each output frame.

    Parameters
    ----------
    targets : sequence of str or Region
        Objects (a string) or parts of them
        (:meth:`~shotkit.render.renderer.Renderer.visible_fractions`).

    Returns
    -------
    times : (F,)
        Frame times (s).
    fractions : dict[str, (F,)]
        Per target (its :attr:`~shotkit.scene.regions.Region.name`), visible pixels /
        pixels when rendered alone, in [0, 1].
    """
    times, poses = trajectory_frames(traj.t, traj.T_wc, traj.v, fps)
    fovs = None if traj.fov is None else sample_fovs(traj.t, traj.fov, times)
    regions = [Region.of(x) for x in targets]
    out = {reg.name: np.empty(times.shape[0]) for reg in regions}
    with Renderer(world, camera.scaled(*size)) as r:
        for k, (tk, T) in enumerate(zip(times, poses, strict=True)):
            if fovs is not None:  # a zooming shot: each frame's own field of view
                r.set_fov(float(fovs[k]))
            for name, f in r.visible_fractions(regions, T, float(tk)).items():
                out[name][k] = f
            if progress is not None:
                progress(k + 1, times.shape[0])
    return times, out


def per_step(traj: Trajectory, times: Array, values: Array) -> Array:
    """Spread per-frame values onto control steps (N,): the smallest value of the frames
    inside each step's interval, NaN for steps without a frame."""
    out = np.full(traj.n, np.nan)
    idx = step_index(traj.t, times)
    for i, v in zip(idx, values, strict=True):
        out[i] = v if np.isnan(out[i]) else min(out[i], v)
    return out
