"""The rendered camera: what each output frame is rendered from, and what is handed off.

Frame ``k`` is at ``k / fps`` (``shotkit.render.sampling``); its clean pose is sampled
exactly from the trajectory, the plan's shake (if any) is applied on top, and the lens
(if any) gives its focal length and its focus distance, measured from the shaken pose.
The frames sink renders ``T_wc``; the ``camera`` sink writes the whole record to
``camera_rendered.csv``. The Trajectory (``trajectory.csv``, ``.npz``, plots) keeps the
clean path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.camera.lens import FOCAL_METRIC
from shotkit.compile.plan import Plan
from shotkit.geometry.lens import fov_deg
from shotkit.geometry.types import Array
from shotkit.render.sampling import sample_fovs, step_index, trajectory_frames
from shotkit.trajectory import Trajectory

__all__ = ["RenderedCamera", "rendered_camera"]


@dataclass(frozen=True)
class RenderedCamera:
    """The camera of each output frame.

    Attributes
    ----------
    times : (F,)
        Frame times (s).
    T_clean : (F, 4, 4)
        Poses sampled from the simulated trajectory (world).
    offsets : (F, 6)
        Shake offsets ``(dx, dy, dz)`` (m) and ``(rx, ry, rz)`` (rad), camera frame;
        zeros without shake.
    T_wc : (F, 4, 4)
        The rendered poses: ``T_clean`` shaken.
    vfov_deg : (F,)
        Vertical field of view (degrees).
    focal_mm : (F,) or None
        Focal length (mm); None without a lens.
    focus : (F,) or None
        Focus distance (m, along the optical axis of the rendered camera; NaN where the
        focus target is not in front of it); None without a lens focus.
    """

    times: Array
    T_clean: Array
    offsets: Array
    T_wc: Array
    vfov_deg: Array
    focal_mm: Array | None = None
    focus: Array | None = None

    @property
    def n(self) -> int:
        return int(self.times.shape[0])


def rendered_camera(traj: Trajectory, plan: Plan) -> RenderedCamera:
    """The rendered camera of every output frame of ``traj`` (at ``plan.fps``).

    A per-step focal length in ``traj.metrics`` (``focal_length_mm``) is taken at each
    frame's step, so a focal length that changes along the shot is followed.
    """
    times, T_clean = trajectory_frames(traj.t, traj.T_wc, traj.v, plan.fps)
    n = times.shape[0]
    if plan.shake is not None and n:
        offsets = plan.shake.offsets(times)
        T_wc = plan.shake.apply(T_clean, times)
    else:
        offsets, T_wc = np.zeros((n, 6)), T_clean
    idx = step_index(traj.t, times) if n else np.zeros(0, dtype=np.int64)
    focal = traj.metrics.get(FOCAL_METRIC)
    cam = plan.camera
    if plan.lens is None:
        if traj.fov is not None:  # a zoom: the fov the frames are rendered with
            vfov = sample_fovs(traj.t, traj.fov, times)
        else:
            vfov = np.full(n, fov_deg(cam.fy, cam.height))
        return RenderedCamera(times, T_clean, offsets, T_wc, vfov)
    focal_mm = focal[idx] if focal is not None else np.full(n, plan.lens.focal_mm)
    pitch = plan.lens.pitch(cam.width, cam.height)
    vfov = np.array([fov_deg(f / pitch, cam.height) for f in focal_mm])
    focus = plan.lens.focus(plan.world, T_wc, times)
    return RenderedCamera(times, T_clean, offsets, T_wc, vfov, focal_mm, focus)
