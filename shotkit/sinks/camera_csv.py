"""The ``camera`` sink: ``camera_rendered.csv``, the camera of every frame, for hand-off.

One row per output frame (the frames' times, whether frames are written or not): the
rendered pose (the simulated pose with the shake on top), its vertical field of view,
the lens (focal length, focus distance from the rendered pose, f-stop) and the shake
offsets. ``trajectory.csv`` keeps the clean, simulated path. Written for shots whose
camera has a ``lens`` or a ``shake``; other runs do not have it. Floats are written so
they read back bit for bit; a value that does not exist (no focus: the target is behind
the camera) is an empty field.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.geometry.rotations import quat_from_matrix
from shotkit.sim.rendered import RenderedCamera, rendered_camera
from shotkit.sim.writers import _fmt
from shotkit.sinks.base import BaseSink, RenderJob, register
from shotkit.sinks.output_plan import OutputPlan

if TYPE_CHECKING:
    pass

__all__ = ["CAMERA_CSV", "CameraSink", "camera_columns", "write_camera_csv"]

CAMERA_CSV = "camera_rendered.csv"
#: Columns of the shake offsets: translation (m) and rotation (degrees), camera frame.
SHAKE_COLUMNS = ("shake_x", "shake_y", "shake_z", "shake_rx", "shake_ry", "shake_rz")


def camera_columns(cam: RenderedCamera, f_stop: bool, shake: bool) -> list[str]:
    """The columns of ``camera_rendered.csv`` for this camera."""
    cols = ["frame", "t", "x", "y", "z", "qx", "qy", "qz", "qw", "vfov_deg"]
    if cam.focal_mm is not None:
        cols.append("focal_length_mm")
    if cam.focus is not None:
        cols.append("focus_distance")
    if f_stop:
        cols.append("f_stop")
    if shake:
        cols += SHAKE_COLUMNS
    return cols


def write_camera_csv(job: RenderJob, path: Path) -> None:
    """Write ``camera_rendered.csv`` of ``job`` (module docstring)."""
    cam = rendered_camera(job.trajectory, job.plan)
    lens, shake = job.plan.lens, job.plan.shake
    f_stop = lens.f_stop if lens is not None else None
    offsets = np.concatenate([cam.offsets[:, :3], np.degrees(cam.offsets[:, 3:])], axis=1)
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(",".join(camera_columns(cam, f_stop is not None, shake is not None)) + "\n")
        for k in range(cam.n):
            T = cam.T_wc[k]
            row = [str(k), _fmt(cam.times[k])]
            row += [_fmt(c) for c in T[:3, 3]]
            row += [_fmt(c) for c in quat_from_matrix(T[:3, :3])]
            row.append(_fmt(cam.vfov_deg[k]))
            if cam.focal_mm is not None:
                row.append(_fmt(cam.focal_mm[k]))
            if cam.focus is not None:
                row.append(_fmt(cam.focus[k]))
            if f_stop is not None:
                row.append(_fmt(f_stop))
            if shake is not None:
                row += [_fmt(c) for c in offsets[k]]
            fh.write(",".join(row) + "\n")


@register
class CameraSink(BaseSink):
    """The rendered camera per frame (``camera_rendered.csv``)."""

    name: ClassVar[str] = "camera"

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """The camera has a lens or a shake (``output_plan.rendered_camera``)."""
        return outputs.rendered_camera

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        write_camera_csv(job, folder / CAMERA_CSV)
        return [CAMERA_CSV]
