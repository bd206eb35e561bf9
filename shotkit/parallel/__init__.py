"""Where shots and frame chunks run: this process, local worker processes, a Dask cluster.

``make_engine(jobs, scheduler)`` chooses: None (in this process) for one job and no
scheduler, a :class:`~shotkit.parallel.local.LocalEngine` for ``--jobs N``, a
:class:`~shotkit.parallel.dask.DaskEngine` for ``--scheduler`` (Dask is imported only
then). ``base.run_tasks`` drives either; ``shotkit.api.run_shots`` and
``shotkit.check.run.check_shots`` are its two users, and ``render_frames`` sends frame
chunks to the same engine.
"""

from __future__ import annotations

from shotkit.errors import UsageError
from shotkit.parallel.base import Engine, Task, run_tasks

__all__ = ["SCHEDULER_ENV", "Engine", "Task", "make_engine", "run_tasks"]

#: The environment variable that gives ``--scheduler`` when the option is not given.
SCHEDULER_ENV = "SHOTKIT_SCHEDULER"


def make_engine(jobs: int | None, scheduler: str | None = None) -> Engine | None:
    """The engine of ``--jobs`` / ``--scheduler`` (None: run in this process).

    ``scheduler``: a Dask scheduler's address (``tcp://HOST:PORT``); then ``jobs``, if
    given, is how many tasks are kept in flight (default: the cluster's threads).

    Raises
    ------
    UsageError
        ``jobs`` out of 1-64, a scheduler address that is not ``tcp://HOST:PORT`` (or
        ``tls://``), or ``--scheduler`` without the ``dask`` extra.
    EngineError
        The scheduler cannot be reached, or has no worker.
    """
    if jobs is not None and not 1 <= jobs <= 64:
        raise UsageError(f"--jobs must be 1 to 64, got {jobs}")
    if scheduler is not None and scheduler.strip():
        address = scheduler.strip()
        if "://" not in address or not address.split("://", 1)[1]:
            raise UsageError(
                f"--scheduler {address!r}: expected a Dask scheduler address such as"
                " tcp://127.0.0.1:8786"
            )
        from shotkit.parallel.dask import DaskEngine  # start-up: for --scheduler only

        return DaskEngine(address, jobs)
    if jobs is None or jobs == 1:
        return None
    from shotkit.parallel.local import LocalEngine  # start-up: multiprocessing, for --jobs

    return LocalEngine(jobs)
