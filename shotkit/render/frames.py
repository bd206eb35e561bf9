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

import multiprocessing as mp
import os
import queue as queue_mod
import sys
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from shotkit.errors import RenderError, ShotkitError, UsageError
from shotkit.geometry.camera import PinholeCamera
from shotkit.render import gl
from shotkit.render.overlays import burn_in_text, draw_overlays
from shotkit.render.renderer import DEFAULT_BACKGROUND, Renderer
from shotkit.render.sampling import sample_fovs, step_index, trajectory_frames
from shotkit.render.style import FrameStyle
from shotkit.scene.world import World
from shotkit.sim.trajectory import Trajectory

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


def _render_chunk(
    world: World,
    camera: PinholeCamera,
    poses: np.ndarray,
    times: np.ndarray,
    indices: Sequence[int],
    out_dir: Path,
    writer: FrameWriter,
    background: tuple[float, float, float],
    done: Callable[[int], None],
    current: list[int] | None = None,
    fovs: np.ndarray | None = None,
    look: _Look | None = None,
) -> None:
    """Render frames ``indices`` (poses (n, 4, 4), times (n,)) and write them.

    ``fovs`` (n,), degrees: a zooming shot's vertical field of view at each frame.
    ``look``: shadows, gradient, grid and overlays (None: the default style).

    Encoding runs in one helper thread, overlapped with the next render (Pillow and
    zlib release the GIL); ``done(k)`` is called once frame ``k`` is on disk.
    ``current[0]``, if given, holds the frame being rendered (for error reports).
    """
    st = look.style if look is not None else FrameStyle(background=background)
    with (
        Renderer(
            world,
            camera,
            background=background,
            shadows=st.shadows,
            gradient=st.gradient,
            grid=st.grid,
            smooth_meshes=True,
        ) as r,
        ThreadPoolExecutor(1) as pool,
    ):
        pending: Future[None] | None = None
        last = -1
        for j, (k, T, t) in enumerate(zip(indices, poses, times, strict=True)):
            if current is not None:
                current[0] = k
            if fovs is not None:
                r.set_fov(float(fovs[j]))
            rgb = r.render(T, float(t))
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


def _report_done(q: Any, k: int, parent_pid: int) -> None:
    if os.getppid() != parent_pid:  # orphaned (where PR_SET_PDEATHSIG is not available)
        os._exit(1)
    q.put(("done", k))


def _worker(
    wid: int,
    world: World,
    camera: PinholeCamera,
    poses: np.ndarray,
    times: np.ndarray,
    indices: list[int],
    out_dir: Path,
    writer: FrameWriter,
    background: tuple[float, float, float],
    lp_threads: int | None,
    q: Any,
    parent_pid: int,
    fovs: np.ndarray | None = None,
    look: _Look | None = None,
) -> None:
    """Entry point of a worker process: render its chunk, report on ``q``.

    Messages: ``("done", k)`` per frame, ``("error", wid, message)``, ``("exit", wid)``.
    """
    _die_with_parent(parent_pid)
    if lp_threads is not None:
        os.environ.setdefault("LP_NUM_THREADS", str(lp_threads))
    current = [-1]
    try:
        _render_chunk(
            world,
            camera,
            poses,
            times,
            indices,
            out_dir,
            writer,
            background,
            lambda k: _report_done(q, k, parent_pid),
            current,
            fovs,
            look,
        )
    except BaseException as exc:  # report everything, KeyboardInterrupt included
        if isinstance(exc, ShotkitError):
            msg = str(exc)
        else:
            tb = traceback.extract_tb(exc.__traceback__)
            where = f" ({tb[-1].filename}:{tb[-1].lineno})" if tb else ""
            msg = f"{type(exc).__name__}: {exc}{where}"
        if current[0] >= 0:
            msg = f"frame {current[0]}: {msg}"
        q.put(("error", wid, msg))
    else:
        q.put(("exit", wid))
    finally:
        q.close()
        q.join_thread()


def _die_with_parent(parent_pid: int) -> None:
    """Make this worker end with its parent, however the parent ends (SIGKILL included).

    The parent stops its workers itself on an error, Ctrl-C or SIGTERM; these signals are
    therefore left to it (SIGINT ignored here, SIGTERM back to its default action). On
    Linux the kernel also kills the worker when the parent dies (``PR_SET_PDEATHSIG``);
    elsewhere a worker finds out at its next frame (``os.getppid``).
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:  # the parent died before the line above
        os._exit(1)


def choose_start_method() -> str:
    """``fork`` when safe (POSIX, no GL context in this process), else ``spawn``."""
    if "fork" in mp.get_all_start_methods() and sys.platform != "darwin":
        if not gl.context_created():
            return "fork"
    return "spawn"


def _split(n: int, parts: int) -> list[list[int]]:
    """Contiguous chunks of ``range(n)``, sizes differing by at most one."""
    bounds = np.linspace(0, n, parts + 1).round().astype(int)
    return [list(range(bounds[i], bounds[i + 1])) for i in range(parts)]


def _run_workers(
    workers: int,
    world: World,
    camera: PinholeCamera,
    poses: np.ndarray,
    times: np.ndarray,
    out_dir: Path,
    writer: FrameWriter,
    background: tuple[float, float, float],
    progress: Progress | None,
    start_method: str | None,
    fovs: np.ndarray | None = None,
    look: _Look | None = None,
) -> None:
    method = start_method or choose_start_method()
    if method == "fork" and gl.context_created():
        raise RenderError("cannot fork render workers after an OpenGL context was made")
    gl.ensure_platform()  # children inherit the choice (no GL is loaded here)
    ctx: Any = mp.get_context(method)
    n = poses.shape[0]
    lp = None if "LP_NUM_THREADS" in os.environ else max(1, (os.cpu_count() or 1) // workers)
    q = ctx.Queue()
    procs = []
    for wid, idx in enumerate(_split(n, workers)):
        a, b = idx[0], idx[-1] + 1
        p = ctx.Process(
            target=_worker,
            args=(
                wid,
                world,
                camera,
                poses[a:b],
                times[a:b],
                idx,
                out_dir,
                writer,
                background,
                lp,
                q,
                os.getpid(),
                None if fovs is None else fovs[a:b],
                None if look is None else look.chunk(a, b),
            ),
            name=f"shotkit-render-{wid}",
            daemon=True,
        )
        procs.append(p)
    try:
        for p in procs:
            p.start()
        done, exited, silent = 0, 0, 0
        while exited < len(procs):
            try:
                msg = q.get(timeout=0.25)
            except queue_mod.Empty:
                for wid, p in enumerate(procs):
                    if p.exitcode not in (None, 0):
                        raise RenderError(
                            f"render worker {wid} died (exit code {p.exitcode}) "
                            f"before finishing its frames"
                        ) from None
                if all(p.exitcode is not None for p in procs):
                    silent += 1
                    if silent > 8:  # 2 s with every worker gone and nothing queued
                        raise RenderError("render workers ended without reporting") from None
                continue
            if msg[0] == "done":
                done += 1
                if progress is not None:
                    progress(done, n)
            elif msg[0] == "exit":
                exited += 1
            else:
                _, wid, text = msg
                raise RenderError(f"render worker {wid} failed: {text}")
        for p in procs:
            p.join()
    finally:
        for p in procs:
            if p.is_alive():
                p.terminate()
        for p in procs:
            if p.pid is not None:
                p.join(timeout=5.0)
        q.close()
        q.cancel_join_thread()


def render_frames(
    traj: Trajectory,
    world: World,
    camera: PinholeCamera,
    out_dir: str | Path,
    fps: float,
    size: tuple[int, int] | None = None,
    workers: int = 1,
    progress: Progress | None = None,
    *,
    writer: FrameWriter,
    background: tuple[float, float, float] = DEFAULT_BACKGROUND,
    start_method: str | None = None,
    poses: np.ndarray | None = None,
    style: FrameStyle | None = None,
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
    size : (width, height), optional
        Frame size; the camera is re-derived at it (``PinholeCamera.resized``: same
        vertical field of view, square pixels stay square; another aspect ratio shows
        more or less of the scene horizontally, never a stretched image).
    workers : int
        Rendering processes; 1 renders in this process.
    progress : callable, optional
        ``progress(done, total)`` after each frame is written.
    writer : FrameWriter
        Writes each frame (its file format and ``suffix``).
    background : (3,) float
        Clear colour, linear RGB in [0, 1].
    start_method : {"fork", "spawn", "forkserver"}, optional
        Worker start method (default: ``choose_start_method()``).
    poses : (F, 4, 4), optional
        The camera pose of each frame, in place of the trajectory's (the rendered
        camera of a handheld shot: ``shotkit.camera.rendered``); the frame times stay
        the trajectory's, and there must be one pose per frame.
    style : FrameStyle, optional
        Shadows, background gradient, ground grid and overlays
        (``shotkit.render.style``); its ``background`` replaces ``background``. The
        ``desired`` overlay marks the trajectory's desired image points (at the step
        of each frame, through that frame's camera); ``burn_in`` writes ``traj.name``,
        the frame number and its time.

    Returns
    -------
    list of Path
        The frame files, in order.

    Raises
    ------
    RenderError
        No OpenGL context, or a frame failed (in any worker).
    UsageError
        ``fps <= 0``, ``workers < 1``, a size that is not two positive integers, or
        ``poses`` that are not one (4, 4) pose per frame.
    """
    if not fps > 0:
        raise UsageError(f"fps must be positive, got {fps}")
    if workers < 1:
        raise UsageError(f"workers must be at least 1, got {workers}")
    if size is not None:
        w, h = (int(x) for x in size)
        if w <= 0 or h <= 0:
            raise UsageError(f"frame size must be positive, got {size}")
        camera = camera.resized(w, h)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob(f"frame_*{writer.suffix}"):
        old.unlink()
    times, sampled = trajectory_frames(traj.t, traj.T_wc, traj.v, fps)
    fovs = None if traj.fov is None else sample_fovs(traj.t, traj.fov, times)
    n = times.shape[0]
    if poses is None:
        poses = sampled
    elif np.shape(poses) != (n, 4, 4) or not np.all(np.isfinite(poses)):
        raise UsageError(f"need {n} finite frame poses (4, 4), got shape {np.shape(poses)}")
    paths = [frame_path(out, k, writer.suffix) for k in range(n)]
    if n == 0:
        return paths
    look = None
    if style is not None:
        background = style.background
        look = _Look(style, traj.name, _desired_px(traj, camera, times, fovs, style))
    workers = min(workers, n)
    if workers == 1:
        count = [0]

        def done(_k: int) -> None:
            count[0] += 1
            if progress is not None:
                progress(count[0], n)

        _render_chunk(
            world, camera, poses, times, range(n), out, writer, background, done, None, fovs, look
        )
    else:
        _run_workers(
            workers,
            world,
            camera,
            poses,
            times,
            out,
            writer,
            background,
            progress,
            start_method,
            fovs,
            look,
        )
    return paths


def _desired_px(
    traj: Trajectory,
    camera: PinholeCamera,
    times: np.ndarray,
    fovs: np.ndarray | None,
    style: FrameStyle,
) -> np.ndarray | None:
    """Pixels (F, m, 2) of the desired image points at each frame (``desired`` overlay)."""
    if "desired" not in style.overlays or traj.image_points_star.shape[1] == 0:
        return None
    xy = traj.image_points_star[step_index(traj.t, times)]
    if fovs is None:
        return camera.to_pixels(xy)
    return np.stack(
        [camera.with_vfov(float(f)).to_pixels(p) for f, p in zip(fovs, xy, strict=True)]
    )
