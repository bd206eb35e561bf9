"""Render a trajectory to an image sequence, optionally in parallel worker processes.

Frames are independent once the trajectory is known. ``render_frames`` samples the
frame poses (``shotkit.render.sampling``), then renders them either in this process
(``workers=1``) or in ``workers`` processes, each with its own Renderer and a
contiguous chunk of frames, and hands each image to a :class:`FrameWriter` (the file
format: ``shotkit.sinks.frames.PngWriter``). Output bytes do not depend on the number of
workers.

Worker processes
----------------
A process that has made a GL context must not fork (Mesa's state and threads do not
survive it), so the parent of workers never makes one here. Workers are forked when that
is safe (POSIX, no context made in this process yet): they start in milliseconds and
share the parent's imports. Otherwise they are spawned (a fresh interpreter each, about
a second of imports). llvmpipe rasterizes with several threads of its own
(``LP_NUM_THREADS``, default: the number of CPUs); each worker gets
``max(1, cpus // workers)`` unless the user set the variable.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from shotkit.errors import RenderError, ShotkitError, UsageError
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.parallel.base import Task, describe_exception, run_tasks, tick
from shotkit.render.dof import FrameFocus, defocus
from shotkit.render.overlays import burn_in_text, draw_overlays
from shotkit.render.renderer import DEFAULT_BACKGROUND, Renderer
from shotkit.render.sampling import sample_fovs, step_index, trajectory_frames
from shotkit.render.style import FrameStyle
from shotkit.safeio import ENVIRONMENT_ERRNOS
from shotkit.scene.world import World
from shotkit.trajectory import Trajectory

if TYPE_CHECKING:
    from shotkit.parallel.base import Engine

FRAME_STEM = "frame_{:05d}"

Progress = Callable[[int, int], None]


class FrameWriter(Protocol):
    """Writes one rendered frame: an image file format.

    It is called in worker processes too, so it must pickle (a module-level class).
    """

    @property
    def suffix(self) -> str:
        """File name suffix, such as ``".png"``."""
        ...

    def __call__(self, path: Path, rgb: np.ndarray) -> None:
        """Write the RGB image ``rgb`` (H, W, 3) uint8 to ``path``."""
        ...


@dataclass(frozen=True)
class _Look:
    """A chunk's frame style and what its overlays need (pickled to workers).

    ``desired_px`` (n, m, 2): pixel coordinates of the desired feature positions at each
    frame of the chunk; ``name``: the burn-in's shot name.
    """

    style: FrameStyle
    name: str = ""
    desired_px: np.ndarray | None = None

    def chunk(self, a: int, b: int) -> _Look:
        d = None if self.desired_px is None else self.desired_px[a:b]
        return _Look(self.style, self.name, d)


def frame_path(out_dir: Path, k: int, suffix: str) -> Path:
    """Path of frame ``k``: ``out_dir / frame_{k:05d}<suffix>``."""
    return out_dir / (FRAME_STEM.format(k) + suffix)


@dataclass(frozen=True)
class FrameLook:
    """What the frames show and how they look (``render_frames``).

    Attributes
    ----------
    size : (width, height), optional
        Frame size; the camera is re-derived at it (``PinholeCamera.resized``: same
        vertical field of view, square pixels stay square; another aspect ratio shows
        more or less of the scene horizontally, never a stretched image).
    background : (3,) float
        Clear colour, linear RGB in [0, 1].
    style : FrameStyle, optional
        Shadows, background gradient, ground grid and overlays
        (``shotkit.render.style``); its ``background`` replaces ``background``. The
        ``desired`` overlay marks the trajectory's desired image points (at the step
        of each frame, through that frame's camera); ``burn_in`` writes ``traj.name``,
        the frame number and its time.
    poses : (F, 4, 4), optional
        The camera pose ``T_wc`` of each frame, in place of the trajectory's (the
        rendered camera of a handheld shot: ``shotkit.sim.rendered``); the frame times
        stay the trajectory's, and there must be one pose per frame.
    focus : FrameFocus, optional
        Each frame's focus, focal length and the f-stop: the depth of field of a style
        with ``depth_of_field`` (``shotkit.render.dof``); one per frame.
    """

    size: tuple[int, int] | None = None
    background: tuple[float, float, float] = DEFAULT_BACKGROUND
    style: FrameStyle | None = None
    poses: np.ndarray | None = None
    focus: FrameFocus | None = None


@dataclass(frozen=True)
class FrameWork:
    """Where and how the frames render (``render_frames``).

    Attributes
    ----------
    workers : int
        Rendering processes (a ``LocalEngine`` made for the call); 1 renders in this
        process. Ignored when ``engine`` is given.
    start_method : {"fork", "spawn", "forkserver"}, optional
        Worker start method of ``workers`` (default:
        ``shotkit.parallel.local.choose_start_method()``).
    engine : shotkit.parallel.Engine, optional
        Render the frames as ``engine.slots`` chunks on its workers (``--jobs``,
        ``--scheduler``); progress is then reported per chunk.
    progress : callable, optional
        ``progress(done, total)`` after each frame is written.
    """

    workers: int = 1
    start_method: str | None = None
    engine: Engine | None = None
    progress: Progress | None = None


@dataclass(frozen=True)
class _Frames:
    """Frames to render, all a worker needs (it pickles): the scene, the camera at the
    frame size, each frame's pose (F, 4, 4), time (F,) and vertical field of view (F,)
    in degrees (a zooming shot's; None: the camera's), the writer, the clear colour,
    the look of the overlays (None: the default style) and each frame's focus (None:
    no depth of field)."""

    world: World
    camera: PinholeCamera
    poses: np.ndarray
    times: np.ndarray
    writer: FrameWriter
    background: tuple[float, float, float]
    fovs: np.ndarray | None = None
    look: _Look | None = None
    focus: FrameFocus | None = None

    def chunk(self, a: int, b: int) -> _Frames:
        """Frames ``a`` to ``b - 1``."""
        return _Frames(
            self.world,
            self.camera,
            self.poses[a:b],
            self.times[a:b],
            self.writer,
            self.background,
            None if self.fovs is None else self.fovs[a:b],
            None if self.look is None else self.look.chunk(a, b),
            None if self.focus is None else self.focus.chunk(a, b),
        )


def _render_chunk(
    frames: _Frames,
    indices: Sequence[int],
    out_dir: Path,
    done: Callable[[int], None],
    current: list[int] | None = None,
) -> None:
    """Render ``frames`` (numbered ``indices``) and write them into ``out_dir``.

    Encoding runs in one helper thread, overlapped with the next render (Pillow and
    zlib release the GIL); ``done(k)`` is called once frame ``k`` is on disk.
    ``current[0]``, if given, holds the frame being rendered (for error reports).
    """
    look, writer, fovs, focus = frames.look, frames.writer, frames.fovs, frames.focus
    st = look.style if look is not None else FrameStyle(background=frames.background)
    with (
        Renderer(
            frames.world, frames.camera, background=frames.background, style=st, smooth_meshes=True
        ) as r,
        ThreadPoolExecutor(1) as pool,
    ):
        pending: Future[None] | None = None
        last = -1
        for j, (k, T, t) in enumerate(zip(indices, frames.poses, frames.times, strict=True)):
            if current is not None:
                current[0] = k
            if fovs is not None:
                r.set_fov(float(fovs[j]))
            if focus is None:
                rgb = r.render(T, float(t))
            else:
                rgb, depth = r.render_rgbd(T, float(t))
                rgb = defocus(rgb, depth, focus, j, r.view.fy)
            if look is not None and st.overlays:
                rgb = draw_overlays(
                    rgb,
                    st.overlays,
                    desired_px=None if look.desired_px is None else look.desired_px[j],
                    text=burn_in_text(look.name, k, float(t)),
                )
            if pending is not None:
                pending.result()
                done(last)
            pending = pool.submit(writer, frame_path(out_dir, k, writer.suffix), rgb)
            last = k
        if pending is not None:
            pending.result()
            done(last)


def _split(n: int, parts: int) -> list[list[int]]:
    """Contiguous chunks of ``range(n)``, sizes differing by at most one."""
    bounds = np.linspace(0, n, parts + 1).round().astype(int)
    return [list(range(bounds[i], bounds[i + 1])) for i in range(parts)]


def render_chunk_task(label: str, frames: _Frames, indices: list[int], folder: Path) -> int:
    """A frame chunk's task (``shotkit.parallel``): render ``indices`` into ``folder``.

    Any failure becomes a :class:`RenderError` naming the chunk and its frame (exit 4,
    as in this process). Returns the number of frames written.
    """
    current = [-1]
    try:
        _render_chunk(frames, indices, folder, lambda k: tick(), current)
    except ShotkitError as exc:
        where = f"frame {current[0]}: " if current[0] >= 0 else ""
        raise RenderError(f"{label}: {where}{exc}") from None
    except OSError as exc:
        if exc.errno in ENVIRONMENT_ERRNOS:  # a full disk: the output folder's error
            raise
        where = f"frame {current[0]}: " if current[0] >= 0 else ""
        raise RenderError(f"{label}: {where}{describe_exception(exc)}") from None
    except Exception as exc:
        where = f"frame {current[0]}: " if current[0] >= 0 else ""
        raise RenderError(f"{label}: {where}{describe_exception(exc)}") from None
    return len(indices)


def _render_on(
    engine: Engine, name: str, frames: _Frames, out_dir: Path, progress: Progress | None
) -> None:
    """The frames in ``engine.slots`` contiguous chunks, one task each (``run_tasks``)."""
    n = frames.poses.shape[0]
    chunks = _split(n, min(engine.slots, n))
    done = [0]  # frames on disk: by ticks (local workers), else by whole chunks
    ticked: dict[int, int] = {}

    def on_tick(a: int) -> None:
        ticked[a] = ticked.get(a, 0) + 1
        done[0] += 1
        if progress is not None:
            progress(done[0], n)

    def start(idx: list[int]) -> Task:
        a, b = idx[0], idx[-1] + 1
        label = f"shot {name or '?'} frames {a}-{b - 1}"
        args = (label, frames.chunk(a, b), idx)
        return Task(label, render_chunk_task, args, out_dir, lambda: on_tick(a))

    def finish(idx: list[int], count: int) -> None:
        done[0] += count - ticked.get(idx[0], 0)
        if progress is not None and count > ticked.get(idx[0], 0):
            progress(done[0], n)

    def abort(idx: list[int], error: BaseException | None) -> None:
        pass  # the frames go with the output folder (render_frames' caller removes it)

    run_tasks(engine, chunks, start, finish, abort)


def render_frames(
    traj: Trajectory,
    world: World,
    camera: PinholeCamera,
    out_dir: str | Path,
    fps: float,
    *,
    writer: FrameWriter,
    look: FrameLook = FrameLook(),
    work: FrameWork = FrameWork(),
) -> list[Path]:
    """Render the frames of a trajectory into ``out_dir/frame_00000<suffix>``, ...

    Parameters
    ----------
    traj : Trajectory
        Camera poses ``T_wc`` (N, 4, 4) and twists ``v`` (N, 6) at times ``t`` (N,).
        Frame ``k`` is at time ``t[0] <= k / fps <= t[-1]``, its pose exact under the
        step's constant twist (``shotkit.render.sampling``). A zooming trajectory's
        ``fov`` (N,) gives each frame its field of view (``sample_fovs``).
    world : World
        The scene; moving objects are placed at each frame's time.
    camera : PinholeCamera
        Intrinsics.
    out_dir : path
        Folder of the frame files (created; older ``frame_*<suffix>`` in it are removed).
    fps : float
        Frame rate.
    writer : FrameWriter
        Writes each frame (its file format and ``suffix``).
    look : FrameLook
        Size, background, style and the frames' own poses.
    work : FrameWork
        Worker processes or an engine, and progress.

    Returns
    -------
    list of Path
        The frame files, in order.

    Raises
    ------
    RenderError
        No OpenGL context, or a frame failed (in any worker: the message names its
        chunk and frame).
    EngineError
        A worker died (``BrokenProcessPool``), or the cluster failed.
    UsageError
        ``fps <= 0``, ``workers < 1``, a size that is not two positive integers, or
        ``poses`` that are not one (4, 4) pose per frame.
    """
    camera = _checked(fps, work.workers, look.size, camera)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob(f"frame_*{writer.suffix}"):
        old.unlink()
    frames = _sampled(traj, world, camera, fps, writer, look)
    n = frames.times.shape[0]
    paths = [frame_path(out, k, writer.suffix) for k in range(n)]
    if n == 0:
        return paths
    progress = work.progress
    if work.engine is None and min(work.workers, n) > 1:
        from shotkit.parallel.local import LocalEngine  # start-up: multiprocessing

        with LocalEngine(min(work.workers, n), work.start_method) as local:
            _render_on(local, traj.name, frames, out, progress)
    elif work.engine is not None:
        _render_on(work.engine, traj.name, frames, out, progress)
    else:
        count = [0]

        def done(_k: int) -> None:
            count[0] += 1
            if progress is not None:
                progress(count[0], n)

        _render_chunk(frames, range(n), out, done)
    return paths


def _checked(
    fps: float, workers: int, size: tuple[int, int] | None, camera: PinholeCamera
) -> PinholeCamera:
    """The camera at the frame size, once the options are checked (``UsageError``)."""
    if not fps > 0:
        raise UsageError(f"fps must be positive, got {fps}")
    if workers < 1:
        raise UsageError(f"workers must be at least 1, got {workers}")
    if size is not None:
        w, h = (int(x) for x in size)
        if w <= 0 or h <= 0:
            raise UsageError(f"frame size must be positive, got {size}")
        camera = camera.resized(w, h)
    return camera


def _sampled(
    traj: Trajectory,
    world: World,
    camera: PinholeCamera,
    fps: float,
    writer: FrameWriter,
    look: FrameLook,
) -> _Frames:
    """The frames of ``traj`` at ``fps``: times, poses (the look's, else sampled),
    fields of view and the overlays' data."""
    times, sampled = trajectory_frames(traj.t, traj.T_wc, traj.v, fps)
    fovs = None if traj.fov is None else sample_fovs(traj.t, traj.fov, times)
    n = times.shape[0]
    poses = look.poses
    if poses is None:
        poses = sampled
    elif np.shape(poses) != (n, 4, 4) or not np.all(np.isfinite(poses)):
        raise UsageError(f"need {n} finite frame poses (4, 4), got shape {np.shape(poses)}")
    background, style, focus = look.background, None, None
    if look.style is not None and n:
        background = look.style.background
        style = _Look(look.style, traj.name, _desired_px(traj, camera, times, look.style))
        if look.style.depth_of_field and look.focus is not None:
            focus = look.focus
            if np.shape(focus.focus_m) != (n,) or np.shape(focus.focal_mm) != (n,):
                raise UsageError(f"need the focus and focal length of {n} frames")
    return _Frames(world, camera, poses, times, writer, background, fovs, style, focus)


def _desired_px(
    traj: Trajectory,
    camera: PinholeCamera,
    times: np.ndarray,
    style: FrameStyle,
) -> np.ndarray | None:
    """Pixels (F, m, 2) of the desired image points at each frame (``desired`` overlay).

    Under a zoom the desired points are zoomed features (``s(z) = z s(1)``,
    ``docs/zoom.md``): the base camera's intrinsics put them on the zoomed frame's
    pixels, whatever the frame's fov (the zoomed camera's pushed them off the frame).
    """
    if "desired" not in style.overlays or traj.image_points_star.shape[1] == 0:
        return None
    return camera.to_pixels(traj.image_points_star[step_index(traj.t, times)])
