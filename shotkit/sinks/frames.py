"""The ``frames`` sink: the rendered frames as ``frames/frame_00000.png``, ...

The one place frames become PNG files (:class:`PngWriter`); the rendering itself, in
this process or in workers, is ``shotkit.render.render_frames``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from shotkit.errors import UsageError
from shotkit.pngfile import PNG_COMPRESS_LEVEL, write_png
from shotkit.sim.rendered import rendered_camera
from shotkit.sinks.base import BaseSink, RenderJob, register
from shotkit.sinks.output_plan import OutputPlan

#: The folder of the frames in an output folder.
FRAMES_DIR = "frames"


@dataclass(frozen=True)
class PngWriter:
    """The PNG ``FrameWriter`` of ``render_frames``: zlib level ``compress_level`` (0-9).

    Raises
    ------
    UsageError
        A level outside 0-9.
    """

    compress_level: int = PNG_COMPRESS_LEVEL
    suffix: str = ".png"

    def __post_init__(self) -> None:
        if not 0 <= self.compress_level <= 9:
            raise UsageError(f"PNG compress level must be 0-9, got {self.compress_level}")

    def __call__(self, path: Path, rgb: np.ndarray) -> None:
        write_png(path, rgb, self.compress_level)


@register
class FramesSink(BaseSink):
    """Renders every frame of the job (``plan.fps``, ``size``, ``workers``), from the
    rendered camera: the simulated one, shaken when the plan has a shake; writes every
    ``job.outputs.frame_every``-th as PNG (0: none) and feeds the job's frame sinks (video,
    contact sheet: ``shotkit.sinks.stream``)."""

    name: ClassVar[str] = "frames"

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """PNG frames, a video or a contact sheet."""
        return outputs.renders_frames

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        from shotkit import render  # looked up here: tests replace render_frames
        from shotkit.sinks.stream import FrameStream  # import cycle: stream imports this module

        poses, focus = None, None
        style, lens = job.outputs.style, job.plan.lens
        dof = style is not None and style.depth_of_field and lens is not None
        if job.plan.shake is not None or dof:
            cam = rendered_camera(job.trajectory, job.plan)
            if job.plan.shake is not None:  # handheld: the rendered camera, not the simulated
                poses = cam.T_wc
            if dof and lens is not None and lens.f_stop is not None and cam.focus is not None:
                assert cam.focal_mm is not None  # a lens gives both
                focus = render.FrameFocus(cam.focus, cam.focal_mm, lens.f_stop)
        stream = FrameStream(job, folder)
        try:
            paths = render.render_frames(
                job.trajectory,
                job.plan.world,
                job.plan.camera,
                stream.out_dir,
                job.plan.fps,
                writer=stream,
                look=render.FrameLook(size=job.outputs.size, style=style, poses=poses, focus=focus),
                work=render.FrameWork(
                    workers=stream.workers,
                    engine=None if stream.consumers else job.engine,  # frame sinks: here
                    progress=job.report("render"),
                ),
            )
        except BaseException:
            stream.abort()
            raise
        return stream.finish(paths)
