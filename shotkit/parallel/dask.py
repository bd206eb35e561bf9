"""A ``dask.distributed`` cluster: ``--scheduler tcp://HOST:PORT`` (or ``SHOTKIT_SCHEDULER``).

Tasks go to the cluster with ``client.submit(..., retries=1, pure=False)``: a task whose
function raised (other than a shot's own ``ShotkitError``, returned as a value:
``base.call_task``) runs once more, then is reported with its label. A worker that dies
mid-task is the scheduler's business: it runs the task again on another worker (up to
``distributed.scheduler.allowed-failures`` times, then ``KilledWorker``, reported here).

The workers need not see this machine's folders: every task writes into a scratch folder
of its worker and sends the files back (``base.Files``); they land in the temporary
output folder here, which this process renames into place. Each worker must have the same
shotkit (and the files of nothing: shots travel as compiled Plans, meshes included).
llvmpipe's threads are the worker's: start it with ``LP_NUM_THREADS`` set (one or two
threads per worker on a small machine; ``benchmarks/bench_suite.py``).

While the engine is open, distributed's own loggers (and tornado's and asyncio's, which
it logs through) are silenced: a lost scheduler made them print some 37 lines of
tracebacks before shotkit's one-line report, which says what happened.
"""

from __future__ import annotations

import logging
import secrets
import time
from collections.abc import Iterable, Sequence
from typing import Any

from shotkit import __version__
from shotkit.errors import EngineError, UsageError
from shotkit.parallel.base import Engine, Failed, Task, call_task, describe_exception, unpack

__all__ = ["DaskEngine", "require_dask"]

#: How long to wait for the scheduler, and for its first worker (seconds).
CONNECT_TIMEOUT = 30.0


def require_dask() -> Any:
    """The ``distributed`` module, or a one-line UsageError naming the extra (exit 2)."""
    try:
        import distributed  # optional: shotkit[dask]
    except ImportError:
        raise UsageError(
            "--scheduler needs Dask's distributed package: pip install 'shotkit[dask]'"
        ) from None
    return distributed


#: The loggers silenced while an engine is open (and their children).
QUIET_LOGGERS = ("distributed", "tornado", "asyncio")


class _Quiet:
    """Disables the loggers of :data:`QUIET_LOGGERS` (those that exist) until
    :meth:`restore`, which puts back each one's ``disabled`` flag as it was."""

    def __init__(self) -> None:
        names = list(logging.Logger.manager.loggerDict)
        self._saved: dict[logging.Logger, bool] = {}
        for name in names:
            if name and name.split(".")[0] in QUIET_LOGGERS:
                logger = logging.getLogger(name)
                self._saved[logger] = logger.disabled
                logger.disabled = True

    def restore(self) -> None:
        for logger, disabled in self._saved.items():
            logger.disabled = disabled
        self._saved.clear()


def _worker_version() -> str:
    """Run on each worker: its shotkit's version (or why it has none)."""
    try:
        from shotkit import __version__  # on the worker, which may have no shotkit
    except ImportError as exc:
        return f"no shotkit: {exc}"
    return str(__version__)


class DaskEngine(Engine):
    """The cluster whose scheduler is at ``address`` (``tcp://HOST:PORT``).

    Parameters
    ----------
    address : str
        The scheduler's address.
    slots : int, optional
        Tasks kept in flight (default: the cluster's worker threads when it connects).
    """

    shares_files = False

    def __init__(self, address: str, slots: int | None = None) -> None:
        distributed = require_dask()
        self.name = address
        self._distributed = distributed
        self._quiet = _Quiet()
        try:
            self._client = distributed.Client(
                address, timeout=CONNECT_TIMEOUT, set_as_default=False
            )
        except (OSError, TimeoutError, ValueError) as exc:
            self._quiet.restore()
            raise EngineError(
                f"--scheduler {address}: cannot reach the Dask scheduler: {exc}"
            ) from None
        try:
            self._client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
        except (TimeoutError, OSError) as exc:
            self.close()
            raise EngineError(
                f"--scheduler {address}: no worker joined within {CONNECT_TIMEOUT:g} s ({exc})"
            ) from None
        self._check_workers(address)
        threads = sum(self._client.nthreads().values())
        self.slots = slots or max(1, threads)
        self._run_id = secrets.token_hex(4)
        self._n = 0

    def _check_workers(self, address: str) -> None:
        """Every worker must import this shotkit: a task it cannot unpickle would
        otherwise wait for ever."""
        try:
            found = self._client.run(_worker_version)
        except Exception as exc:
            self.close()
            raise EngineError(
                f"--scheduler {address}: a worker cannot run shotkit: {describe_exception(exc)}"
            ) from None
        bad = sorted(f"{w} ({v})" for w, v in found.items() if v != __version__)
        if bad:
            self.close()
            raise EngineError(
                f"--scheduler {address}: these workers do not have shotkit {__version__}:"
                f" {', '.join(bad)}; install the same shotkit on every worker"
            )

    @property
    def client(self) -> Any:
        """The ``distributed.Client``."""
        return self._client

    def submit(self, task: Task) -> Any:
        self._n += 1
        key = f"shotkit-{self._run_id}-{self._n}-{task.label}"
        return self._client.submit(
            call_task, task.fn, task.args, None, True, key=key, retries=1, pure=False
        )

    def wait(self, handles: Sequence[Any]) -> list[Any]:
        deadline = time.monotonic() + 0.5
        while True:  # short sleeps: a signal (Ctrl-C) is seen at once
            done = [h for h in handles if h.done()]
            if done or time.monotonic() > deadline:
                return done
            time.sleep(0.02)

    def outcome(self, handle: Any, task: Task) -> Any:
        if handle.status == "error":
            exc = handle.exception()
            if type(exc).__name__ == "KilledWorker":
                raise EngineError(
                    f"{task.label}: its workers died while running it ({exc}); nothing of"
                    " it was written"
                ) from None
            raise EngineError(
                f"{task.label}: failed on the cluster, and again on its retry:"
                f" {describe_exception(exc)}"
            ) from None
        if handle.status == "cancelled":
            raise EngineError(f"{task.label}: cancelled by the cluster (was it restarted?)")
        try:
            result = handle.result()
        except Exception as exc:  # lost on the way back (a connection drop)
            raise EngineError(f"{task.label}: no result from the cluster: {exc}") from None
        if isinstance(result, Failed):
            raise result.error
        return unpack(result, task.folder)

    def cancel(self, handles: Iterable[Any]) -> None:
        handles = list(handles)
        if handles:
            try:
                self._client.cancel(handles)
            except Exception:  # the connection may be gone already
                pass

    def close(self, *, kill: bool = False) -> None:
        try:
            self._client.close()
        except Exception:  # never hide the error that made us close
            pass
        finally:
            self._quiet.restore()
