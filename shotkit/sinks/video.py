"""The ``video`` and ``contact_sheet`` sinks: what is made of the frames besides PNGs.

Both are *frame sinks* (``consumes_frames``): they do not render. The frames sink
renders each frame once and hands it, in order, to the PNG writer (every N-th frame,
or none) and to each frame sink of the job (``shotkit.sinks.stream``). A frame sink
makes a :class:`FrameConsumer`, which receives the frames and writes its file at the
end:

- ``video``: ``video.mp4`` (H.264, yuv420p, CRF :data:`MP4_CRF`, through the ffmpeg
  binary that the ``imageio-ffmpeg`` package ships: ``pip install shotkit[video]``) or
  ``video.gif`` (Pillow, one 256-colour palette per frame, durations in 1/100 s);
- ``contact_sheet``: ``contact_sheet.png``, up to :data:`SHEET_FRAMES` frames spread
  evenly over the shot on a grid, each with its number and time.

Every file is written into the run's temporary output folder (``shotkit.outdir``): an
interrupted or failed encoding leaves nothing that looks complete.
"""

from __future__ import annotations

import errno
import itertools
import math
import os
import re
import tempfile
from pathlib import Path
from typing import IO, Any, ClassVar, Protocol

import numpy as np

from shotkit.errors import UsageError
from shotkit.pngfile import write_png
from shotkit.safeio import errno_in_text, fd2_to
from shotkit.sinks.base import BaseSink, RenderJob, register
from shotkit.sinks.output_plan import OutputPlan

__all__ = [
    "CONTACT_SHEET",
    "MP4_CRF",
    "SHEET_FRAMES",
    "VIDEO_FORMATS",
    "ContactSheet",
    "FrameConsumer",
    "GifEncoder",
    "Mp4Encoder",
    "require_video",
    "video_name",
]

#: The video formats (``output.video``, ``--video``).
VIDEO_FORMATS = ("mp4", "gif")
#: x264's constant rate factor of the MP4 (0 lossless ... 51 worst; 18: visually lossless).
MP4_CRF = 18
#: The contact sheet's file name and its number of frames (at most; 4 a row).
CONTACT_SHEET = "contact_sheet.png"
SHEET_FRAMES = 12
_SHEET_COLUMNS = 4
_THUMB_WIDTH = 320
#: GIF frame durations are whole 1/100 s: faster than this is refused.
GIF_MAX_FPS = 50.0


def video_name(fmt: str) -> str:
    """The video file of format ``fmt``: ``video.mp4`` or ``video.gif``."""
    return f"video.{fmt}"


def require_video(fmt: str, fps: float | None = None) -> None:
    """Check that the video format ``fmt`` can be written here (at ``fps``, if given).

    Raises
    ------
    UsageError
        An unknown format, ``mp4`` without the ``imageio-ffmpeg`` package (one line:
        ``install shotkit[video]``), or ``gif`` over :data:`GIF_MAX_FPS`.
    """
    if fmt not in VIDEO_FORMATS:
        raise UsageError(f"video: expected one of {', '.join(VIDEO_FORMATS)}, got {fmt!r}")
    if fmt == "gif" and fps is not None and fps > GIF_MAX_FPS:
        raise UsageError(
            f"video gif: {fps:g} fps is over the {GIF_MAX_FPS:g} a GIF can play (its"
            " frame durations are whole hundredths of a second); use video mp4"
        )
    if fmt == "mp4":
        try:
            import imageio_ffmpeg  # noqa: F401  (optional: shotkit[video])
        except ImportError:
            raise UsageError(
                "video mp4 needs the imageio-ffmpeg package: install shotkit[video]"
                " (pip install 'shotkit[video]')"
            ) from None


class FrameConsumer(Protocol):
    """Receives the rendered frames of a job, in order, and writes one file at the end."""

    def add(self, k: int, rgb: np.ndarray) -> None:
        """Frame ``k`` (0, 1, ... in order), RGB (H, W, 3) uint8."""
        ...

    def finish(self) -> list[str]:
        """Write the file; returns its name (relative to the output folder)."""
        ...

    def abort(self) -> None:
        """Stop without writing (the run failed): release processes and memory."""
        ...


class Mp4Encoder:
    """Streams the frames into ``ffmpeg`` (``imageio_ffmpeg.write_frames``): H.264 MP4.

    Parameters
    ----------
    folder : Path
        The output folder.
    fps : float
        Frame rate of the file.
    crf : int
        x264's constant rate factor.

    Notes
    -----
    yuv420p needs even sides: an odd width or height is padded by one black column or
    row (the right or bottom edge).

    ffmpeg's stderr (at log level ``error``: it prints only when it fails) goes to a
    scratch file, not the terminal. Anything there means the file is not good (ffmpeg
    exits 0-less but ``imageio_ffmpeg`` does not say so: a full disk gave a truncated
    video): it is removed and one OSError raised, the errno of a full disk and the like
    when ffmpeg names it, else ffmpeg's last line.
    """

    def __init__(self, folder: Path, fps: float, crf: int = MP4_CRF) -> None:
        require_video("mp4")
        self.name = video_name("mp4")
        self.path = folder / self.name
        self.fps = fps
        self.crf = crf
        self._gen: Any = None
        self._log: IO[bytes] | None = None
        self._count = 0

    def _open(self, width: int, height: int) -> None:
        import imageio_ffmpeg  # optional: shotkit[video]

        self._log = tempfile.TemporaryFile()
        self._gen = imageio_ffmpeg.write_frames(
            str(self.path),
            (width, height),
            fps=float(self.fps),
            codec="libx264",
            quality=None,
            macro_block_size=1,
            ffmpeg_log_level="error",
            output_params=[
                "-crf",
                str(self.crf),
                "-preset",
                "medium",
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-movflags",
                "+faststart",
            ],
        )
        with fd2_to(self._log):
            self._gen.send(None)  # starts ffmpeg: its stderr is the log

    def _failure(self) -> OSError | None:
        """What ffmpeg's log says went wrong (None: nothing, the file is good)."""
        if self._log is None:
            return None
        self._log.seek(0)
        text = self._log.read(1 << 20).decode("utf-8", "replace")
        lines = [x.strip() for x in text.splitlines() if x.strip()]
        lines = [x for x in lines if not x.startswith("Last message repeated")]
        if not lines:
            return None
        code = errno_in_text(text)
        if code is not None:
            return OSError(code, os.strerror(code), str(self.path))
        last = re.sub(r"^(\[[^]]*\]\s*)+", "", lines[-1])
        return OSError(errno.EIO, f"ffmpeg: {last}", str(self.path))

    def _close_log(self) -> None:
        log, self._log = self._log, None
        if log is not None:
            log.close()

    def add(self, k: int, rgb: np.ndarray) -> None:
        if self._gen is None:
            self._open(rgb.shape[1], rgb.shape[0])
        try:
            self._gen.send(np.ascontiguousarray(rgb))
        except OSError:  # ffmpeg has gone (imageio's IOError holds its command line)
            error = self._failure() or OSError(errno.EIO, "ffmpeg stopped", str(self.path))
            self.abort()
            raise error from None
        self._count += 1

    def finish(self) -> list[str]:
        if self._gen is None:
            return []
        gen, self._gen = self._gen, None
        gen.close()  # ffmpeg finishes the file and exits
        error = self._failure()
        self._close_log()
        if error is not None:
            self.path.unlink(missing_ok=True)
            raise error
        return [self.name]

    def abort(self) -> None:
        gen, self._gen = self._gen, None
        try:
            if gen is not None:
                try:
                    gen.close()
                finally:
                    self.path.unlink(missing_ok=True)
        finally:
            self._close_log()


class GifEncoder:
    """Collects the frames as 256-colour images (one palette each) and writes a looping
    GIF; frame ``k`` starts at ``round(100 k / fps)`` hundredths of a second, so the
    file's length is the shot's to 5 ms.

    Raises
    ------
    UsageError
        ``fps`` over :data:`GIF_MAX_FPS`.

    Notes
    -----
    Pillow merges a frame identical to the one before into it (durations added): a
    still stretch of a shot has fewer GIF frames, the same length.
    """

    def __init__(self, folder: Path, fps: float) -> None:
        require_video("gif", fps)
        self.name = video_name("gif")
        self.path = folder / self.name
        self.fps = fps
        self._frames: list[Any] = []

    def add(self, k: int, rgb: np.ndarray) -> None:
        from PIL import Image  # start-up: PIL loads to draw only

        self._frames.append(Image.fromarray(rgb).quantize(256, method=Image.Quantize.MEDIANCUT))

    def durations_ms(self, n: int) -> list[int]:
        """Durations (ms) of ``n`` frames: whole hundredths, summing to ``100 n / fps``
        rounded."""
        starts = [round(100 * k / self.fps) for k in range(n + 1)]
        return [10 * (b - a) for a, b in itertools.pairwise(starts)]

    def finish(self) -> list[str]:
        frames, self._frames = self._frames, []
        if not frames:
            return []
        frames[0].save(
            self.path,
            format="GIF",
            save_all=True,
            append_images=frames[1:],
            duration=self.durations_ms(len(frames)),
            loop=0,
            disposal=1,
        )
        return [self.name]

    def abort(self) -> None:
        self._frames = []


class ContactSheet:
    """Keeps up to :data:`SHEET_FRAMES` thumbnails, spread evenly over ``count`` frames
    (the first and the last included), and writes them on a grid with their numbers and
    times (``k / fps``), under a title line.

    Parameters
    ----------
    folder : Path
    count : int
        Number of frames of the shot.
    fps : float
    title : str
        The first line (the shot's name).
    """

    def __init__(self, folder: Path, count: int, fps: float, title: str = "") -> None:
        self.path = folder / CONTACT_SHEET
        self.fps = fps
        self.count = count
        self.title = title
        m = min(SHEET_FRAMES, count)
        self.picks = sorted({int(i) for i in np.linspace(0, count - 1, m).round()}) if m else []
        self._thumbs: dict[int, Any] = {}

    def add(self, k: int, rgb: np.ndarray) -> None:
        if k not in self.picks:
            return
        from PIL import Image  # start-up: PIL loads to draw only

        im = Image.fromarray(rgb)
        if im.width > _THUMB_WIDTH:
            h = max(1, round(im.height * _THUMB_WIDTH / im.width))
            im = im.resize((_THUMB_WIDTH, h), Image.Resampling.LANCZOS)
        self._thumbs[k] = im

    def finish(self) -> list[str]:
        from PIL import Image, ImageDraw  # start-up: PIL loads to draw only

        thumbs, self._thumbs = self._thumbs, {}
        if not thumbs:
            return []
        tw = max(t.width for t in thumbs.values())
        th = max(t.height for t in thumbs.values())
        cols = min(_SHEET_COLUMNS, len(thumbs))
        rows = math.ceil(len(thumbs) / cols)
        pad, label, head = 6, 16, 22
        sheet = Image.new(
            "RGB",
            (cols * (tw + pad) + pad, head + rows * (th + label + pad) + pad),
            (24, 24, 24),
        )
        draw = ImageDraw.Draw(sheet)
        draw.text((pad, 5), f"{self.title}  {self.count} frames at {self.fps:g} fps", (230,) * 3)
        for i, (k, im) in enumerate(sorted(thumbs.items())):
            x = pad + (i % cols) * (tw + pad)
            y = head + (i // cols) * (th + label + pad)
            sheet.paste(im, (x, y))
            draw.text((x + 2, y + th + 2), f"#{k}  t = {k / self.fps:.2f} s", (230,) * 3)
        write_png(self.path, np.asarray(sheet), compress_level=6)
        return [CONTACT_SHEET]

    def abort(self) -> None:
        self._thumbs = {}


class _FrameSink(BaseSink):
    """A sink fed by the frames sink (``consumes_frames``): ``write_outputs`` does not run
    it; ``consumer`` makes what receives the frames."""

    consumes_frames: ClassVar[bool] = True

    def consumer(self, job: RenderJob, folder: Path, count: int) -> FrameConsumer:
        """What receives the ``count`` frames of ``job`` and writes into ``folder``."""
        raise NotImplementedError

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        """Not called: the frames sink feeds this sink (``shotkit.sinks.stream``)."""
        raise RuntimeError(f"sink {self.name!r} is fed by the frames sink, not run alone")


@register
class VideoSink(_FrameSink):
    """``video.mp4`` or ``video.gif`` (``job.outputs.video``) of every frame, at ``plan.fps``."""

    name: ClassVar[str] = "video"

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """``output.video`` (``--video``)."""
        return outputs.video is not None

    @classmethod
    def require(cls, outputs: OutputPlan, fps: float) -> None:
        """imageio-ffmpeg for MP4; a frame rate a GIF can play (:func:`require_video`)."""
        require_video(outputs.video or "mp4", fps)

    def consumer(self, job: RenderJob, folder: Path, count: int) -> FrameConsumer:
        """The encoder of ``job.outputs.video`` writing into ``folder``."""
        fmt = job.outputs.video or "mp4"
        require_video(fmt)
        if fmt == "gif":
            return GifEncoder(folder, job.plan.fps)
        return Mp4Encoder(folder, job.plan.fps)


@register
class ContactSheetSink(_FrameSink):
    """``contact_sheet.png``: frames of the shot on a grid, with their times."""

    name: ClassVar[str] = "contact_sheet"

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """``output.contact_sheet`` (default: with a video)."""
        return outputs.contact_sheet

    def consumer(self, job: RenderJob, folder: Path, count: int) -> FrameConsumer:
        """The sheet of ``count`` frames, writing into ``folder``."""
        return ContactSheet(folder, count, job.plan.fps, job.plan.name)
