"""Worker processes of this machine: ``concurrent.futures.ProcessPoolExecutor``.

A process that has made a GL context must not fork (Mesa's state and threads do not
survive it), and no process with other threads should. Workers are therefore forked only
when that is safe -- POSIX (not macOS), no GL context made in this process yet, a single
thread -- and then all at once when the engine starts (the executor forks every worker at
its first task, before its own manager thread: :meth:`LocalEngine.start`), so this
process may make a GL context afterwards (the measure phase's visibility pass). Otherwise
they are spawned (a fresh interpreter each, about a second of imports). llvmpipe
rasterizes with threads of its own (``LP_NUM_THREADS``, default: the number of CPUs);
each worker gets ``max(1, cpus // jobs)`` unless the user set the variable.

A worker ends with this process however it ends (``PR_SET_PDEATHSIG`` on Linux, else
at its next task), ignores SIGINT (the parent stops it) and takes SIGTERM's default
action. A worker that dies (a crash, the OOM killer, SIGKILL) breaks the pool: every
task still running is reported as :class:`~shotkit.errors.EngineError` naming its label
(``BrokenProcessPool``), never a hang.
"""

from __future__ import annotations

import ctypes
import multiprocessing as mp
import os
import signal
import sys
import threading
from collections.abc import Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor
from concurrent.futures import wait as wait_futures
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from shotkit import glplatform as gl
from shotkit.errors import EngineError, ShotkitError, UsageError
from shotkit.parallel import base
from shotkit.parallel.base import Engine, Failed, Task, call_task, describe_exception, unpack

__all__ = ["LocalEngine", "choose_start_method", "lp_threads"]


def choose_start_method() -> str:
    """``fork`` when safe (POSIX but not macOS, no GL context, one thread), else
    ``spawn``."""
    if "fork" in mp.get_all_start_methods() and sys.platform != "darwin":
        if not gl.context_created() and threading.active_count() == 1:
            return "fork"
    return "spawn"


def lp_threads(jobs: int) -> int | None:
    """llvmpipe's threads per worker: ``max(1, cpus // jobs)``; None when the user set
    ``LP_NUM_THREADS`` (every worker inherits it)."""
    if "LP_NUM_THREADS" in os.environ:
        return None
    return max(1, (os.cpu_count() or 1) // jobs)


def _die_with_parent(parent_pid: int) -> None:
    """Make this worker end with its parent, however the parent ends (SIGKILL included).

    The parent stops its workers itself on an error, Ctrl-C or SIGTERM; these signals are
    therefore left to it (SIGINT ignored here, SIGTERM back to its default action). On
    Linux the kernel also kills the worker when the parent dies (``PR_SET_PDEATHSIG``);
    elsewhere a worker finds out at its next task (``os.getppid``).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:  # the parent died before the line above
        os._exit(1)


_PARENT: list[int] = []
_TICKS: list[Any] = []  # [queue]: the parent's queue of ticks
_TASK: list[int] = [0]  # the id of the task running in this worker


def _init_worker(parent_pid: int, lp: int | None, ticks: Any) -> None:
    """Initializer of every worker process."""
    _PARENT[:] = [parent_pid]
    _die_with_parent(parent_pid)
    if lp is not None:
        os.environ.setdefault("LP_NUM_THREADS", str(lp))
    _TICKS[:] = [ticks]
    base._TICKER[:] = [_put_tick]


def _put_tick() -> None:
    _TICKS[0].put(_TASK[0])


def _run(task_id: int, fn: Any, args: tuple[Any, ...], folder: str | None) -> Any:
    if _PARENT and os.getppid() != _PARENT[0]:  # orphaned (no PR_SET_PDEATHSIG here)
        os._exit(1)
    _TASK[0] = task_id
    return call_task(fn, args, folder, scratch=False)


def _ready() -> int:
    return os.getpid()


class LocalEngine(Engine):
    """``jobs`` worker processes of this machine (module docstring).

    Parameters
    ----------
    jobs : int
        Worker processes, 1 to 64.
    start_method : {"fork", "spawn", "forkserver"}, optional
        Default: :func:`choose_start_method`.
    """

    shares_files = True

    def __init__(self, jobs: int, start_method: str | None = None) -> None:
        if not 1 <= jobs <= 64:
            raise UsageError(f"--jobs must be 1 to 64, got {jobs}")

        self.slots = jobs
        self.name = f"{jobs} local worker process{'es' if jobs > 1 else ''}"
        self.method = start_method or choose_start_method()
        if self.method == "fork" and gl.context_created():
            raise EngineError("cannot fork worker processes after an OpenGL context was made")
        gl.ensure_platform()  # the workers inherit the choice (no GL is loaded here)
        ctx: Any = mp.get_context(self.method)
        self._ticks = ctx.SimpleQueue()
        self._pool = ProcessPoolExecutor(
            max_workers=jobs,
            mp_context=ctx,
            initializer=_init_worker,
            initargs=(os.getpid(), lp_threads(jobs), self._ticks),
        )
        self._labels: dict[Future[Any], str] = {}
        self._on_tick: dict[int, Any] = {}
        self._next_id = 0
        self._broken = False
        if self.method == "fork":  # every worker is forked now, before any GL or thread
            try:
                self._pool.submit(_ready).result()
            except BrokenProcessPool:
                self._broken = True
                raise EngineError("a worker process died as it started") from None

    def submit(self, task: Task) -> Future[Any]:
        folder = None if task.folder is None else str(task.folder)
        self._next_id += 1
        if task.on_tick is not None:
            self._on_tick[self._next_id] = task.on_tick
        try:
            fut = self._pool.submit(_run, self._next_id, task.fn, task.args, folder)
        except BrokenProcessPool:  # a worker died since the last task was collected
            self._broken = True
            running = [*self._labels.values(), task.label]
            self._labels.clear()
            raise EngineError(self._death(running)) from None
        self._labels[fut] = task.label
        return fut

    def wait(self, handles: Sequence[Future[Any]]) -> list[Future[Any]]:
        done, _ = wait_futures(handles, timeout=0.1, return_when=FIRST_COMPLETED)
        self._drain_ticks()
        return list(done)

    def _drain_ticks(self) -> None:
        while not self._ticks.empty():
            task_id = self._ticks.get()
            callback = self._on_tick.get(task_id)
            if callback is not None:
                callback()

    def _death(self, labels: list[str]) -> str:
        return (
            f"a worker process died (BrokenProcessPool) while running {', '.join(labels)};"
            " nothing of it was written"
        )

    def outcome(self, handle: Future[Any], task: Task) -> Any:
        try:
            result = handle.result()
        except BrokenProcessPool:
            self._broken = True
            running = list(self._labels.values())  # every task not yet collected
            self._labels.clear()
            raise EngineError(self._death(running or [task.label])) from None
        except ShotkitError:
            self._labels.pop(handle, None)
            raise
        except Exception as exc:
            self._labels.pop(handle, None)
            raise EngineError(
                f"{task.label}: failed in a worker: {describe_exception(exc)}"
            ) from None
        self._labels.pop(handle, None)
        if isinstance(result, Failed):
            raise result.error
        return unpack(result, task.folder)

    def broken(self) -> bool:
        return self._broken

    def cancel(self, handles: Iterable[Future[Any]]) -> None:
        for h in handles:
            h.cancel()

    def close(self, *, kill: bool = False) -> None:
        if kill or self._broken:
            procs = list(getattr(self._pool, "_processes", {}).values())
            self._pool.shutdown(wait=False, cancel_futures=True)
            for p in procs:
                if p.is_alive():
                    p.terminate()
            for p in procs:
                p.join(timeout=5.0)
        else:
            self._pool.shutdown(wait=True)
