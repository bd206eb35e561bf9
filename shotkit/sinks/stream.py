"""The frames sink's writer: each rendered frame to its PNG (every N-th, or none) and to
the job's frame sinks (video, contact sheet), in order, in one pass.

Without frame sinks the stream is a plain picklable writer, and the frames render in
``job.workers`` processes as before. With them the frames render in this process: the
encoders need the frames in order, in one place (``render_frames`` hands them over one
at a time from its writer thread, in order).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shotkit.render.sampling import frame_times
from shotkit.sinks.base import RenderJob, sink_class
from shotkit.sinks.frames import FRAMES_DIR, PngWriter

__all__ = ["FrameStream", "frame_count", "frame_index"]


def frame_index(path: Path) -> int:
    """The frame number of ``frame_00012.png``: 12."""
    return int(path.stem.rsplit("_", 1)[1])


def frame_count(job: RenderJob) -> int:
    """Number of frames ``render_frames`` renders for ``job``."""
    t = job.trajectory.t
    return 0 if t.size == 0 else int(frame_times(float(t[-1]), job.plan.fps, float(t[0])).size)


class FrameStream:
    """The ``FrameWriter`` of the frames sink (see the module docstring).

    Parameters
    ----------
    job : RenderJob
        ``frame_every`` (0: no PNG), ``compress_level``, ``workers`` and the frame sinks
        among ``outputs``.
    folder : Path
        The output folder.
    """

    suffix = ".png"

    def __init__(self, job: RenderJob, folder: Path) -> None:
        self.every = job.outputs.frame_every
        self.png = PngWriter(job.compress_level)
        self.folder = folder
        # no PNG: the frame paths point into the output folder itself, never written
        self.out_dir = folder / FRAMES_DIR if self.every > 0 else folder
        self.count = frame_count(job)
        self.consumers = [
            cls().consumer(job, folder, self.count)  # type: ignore[attr-defined]
            for cls in (sink_class(n) for n in job.outputs.sinks)
            if getattr(cls, "consumes_frames", False)
        ]
        self.workers = 1 if self.consumers else job.workers
        self.pngs: list[str] = []

    def __getstate__(self) -> dict[str, object]:
        if self.consumers:  # pragma: no cover - render_frames forks only without them
            raise TypeError("a FrameStream with frame sinks stays in its process")
        return self.__dict__.copy()

    def __call__(self, path: Path, rgb: np.ndarray) -> None:
        k = frame_index(path)
        if self.every > 0 and k % self.every == 0:
            self.png(path, rgb)
        for c in self.consumers:
            c.add(k, rgb)

    def finish(self, paths: list[Path]) -> list[str]:
        """After the frames: the files written (PNGs, then each frame sink's)."""
        names = [
            f"{FRAMES_DIR}/{p.name}"
            for p in paths
            if self.every > 0 and frame_index(p) % self.every == 0
        ]
        pending, self.consumers = self.consumers, []
        try:
            while pending:
                names += pending[0].finish()
                pending.pop(0)
        except BaseException:
            for c in pending[1:]:
                c.abort()
            raise
        return names

    def abort(self) -> None:
        """The render failed: stop every frame sink (their files go with the folder)."""
        consumers, self.consumers = self.consumers, []
        for c in consumers:
            c.abort()
