"""The local engine (ProcessPoolExecutor): tasks write into their folders, results come
back here, a task's ShotkitError keeps its class, and a dead worker is reported with
the tasks it took down -- never a hang."""

from __future__ import annotations

import errno
import os
import signal
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from shotkit.errors import EngineError, SolveError, UsageError
from shotkit.parallel import Task, make_engine, run_tasks
from shotkit.parallel.base import Failed, call_task
from shotkit.parallel.local import LocalEngine, lp_threads

HERE = Path(__file__).resolve().parent


@pytest.fixture
def tasks(monkeypatch: pytest.MonkeyPatch) -> Any:
    # spawned workers unpickle the functions by module name: make it a top-level module
    monkeypatch.syspath_prepend(str(HERE))
    import worker_tasks

    return worker_tasks


class Recorder:
    """The three callbacks of ``run_tasks``, recording what they saw."""

    def __init__(self, root: Path, fn: Any) -> None:
        self.root, self.fn = root, fn
        self.started: list[str] = []
        self.finished: dict[str, Any] = {}
        self.aborted: dict[str, BaseException | None] = {}

    def start(self, name: str) -> Task:
        folder = self.root / name
        folder.mkdir()
        self.started.append(name)
        return Task(f"shot {name}", self.fn, (name,), folder)

    def finish(self, name: str, value: Any) -> None:
        self.finished[name] = value

    def abort(self, name: str, error: BaseException | None) -> None:
        self.aborted[name] = error


@pytest.mark.slow
@pytest.mark.floors
def test_tasks_write_into_their_folders_and_results_come_back(tmp_path: Path, tasks: Any) -> None:
    rec = Recorder(tmp_path, tasks.work)
    with LocalEngine(2) as engine:
        run_tasks(engine, ["a", "b", "c"], rec.start, rec.finish, rec.abort)
    assert rec.started == ["a", "b", "c"]  # in order, at most two in flight
    assert rec.finished == {"a": "A", "b": "B", "c": "C"} and rec.aborted == {}
    for name in "abc":
        assert (tmp_path / name / f"{name}.txt").read_text() == f"made by {name}\n"
        assert (tmp_path / name / "sub" / "more.bin").read_bytes() == name.encode() * 3


def test_a_shot_error_keeps_its_class() -> None:
    """A task's ShotkitError comes back as a value (a cluster does not retry it)."""

    def unsolvable(folder: Path | None) -> None:
        raise SolveError("shot x: the task is singular")

    out = call_task(unsolvable, (), None, scratch=False)
    assert isinstance(out, Failed) and isinstance(out.error, SolveError)


@pytest.mark.slow
@pytest.mark.floors
def test_a_full_disk_in_a_worker_is_the_parents_oserror(tmp_path: Path, tasks: Any) -> None:
    """ENOSPC in a worker comes back as the OSError it is (the output folder reports it
    as with --jobs 1, exit 2), not as a failed worker (exit 5) or a render error (4)."""
    out = call_task(tasks.full_disk, ("a",), str(tmp_path), scratch=False)
    assert isinstance(out, Failed) and isinstance(out.error, OSError)
    rec = Recorder(tmp_path, tasks.full_disk)
    with LocalEngine(2) as engine, pytest.raises(OSError) as caught:
        run_tasks(engine, ["a", "b"], rec.start, rec.finish, rec.abort)
    assert caught.value.errno == errno.ENOSPC
    assert caught.value.filename in {str(tmp_path / n / f"{n}.png") for n in "ab"}
    assert not isinstance(caught.value, EngineError)


def test_other_oserrors_stay_worker_failures(tasks: Any) -> None:
    def denied(folder: Path | None) -> None:
        raise PermissionError(errno.EACCES, "Permission denied", "x")

    with pytest.raises(PermissionError):
        call_task(denied, (), None, scratch=False)


@pytest.mark.slow
@pytest.mark.floors
@pytest.mark.parametrize("how", ["os._exit", "SIGKILL"])
def test_a_dead_worker_is_reported_not_a_hang(tmp_path: Path, tasks: Any, how: str) -> None:
    victim = "die" if how == "os._exit" else "sleep"
    rec = Recorder(tmp_path, tasks.work)

    def kill_the_sleeper() -> None:  # SIGKILL the worker once it has started its task
        pid_file = tmp_path / "sleep" / "pid.txt"
        deadline = time.monotonic() + 60
        while not pid_file.exists() or not pid_file.read_text():
            if time.monotonic() > deadline:
                return
            time.sleep(0.05)
        os.kill(int(pid_file.read_text()), signal.SIGKILL)

    killer = threading.Thread(target=kill_the_sleeper, daemon=True)
    if how == "SIGKILL":
        killer.start()
    with pytest.raises(EngineError) as info, LocalEngine(2) as engine:
        run_tasks(engine, ["a", victim, "c", "d"], rec.start, rec.finish, rec.abort)
    # the dead task ran once and never to its end (the sleeper writes sleep.txt after
    # 60 s): reported when its worker died, neither retried nor waited for
    assert rec.started.count(victim) == 1
    assert not (tmp_path / victim / f"{victim}.txt").exists()
    msg = str(info.value)
    assert msg.startswith("a worker process died (BrokenProcessPool) while running"), msg
    assert f"shot {victim}" in msg and "\n" not in msg
    assert info.value.exit_code == 5
    assert victim in rec.aborted and victim not in rec.finished
    assert "d" not in rec.started or "d" in rec.aborted or "d" in rec.finished
    assert set(rec.started) == set(rec.finished) | set(rec.aborted)


def test_jobs_and_llvmpipe_threads(monkeypatch: pytest.MonkeyPatch) -> None:
    assert make_engine(None) is None and make_engine(1) is None
    with pytest.raises(UsageError, match="--jobs must be 1 to 64"):
        make_engine(0)
    with pytest.raises(UsageError, match="expected a Dask scheduler address"):
        make_engine(None, "127.0.0.1:8786")
    monkeypatch.delenv("LP_NUM_THREADS", raising=False)
    cpus = os.cpu_count() or 1
    assert lp_threads(1) == cpus and lp_threads(2) == max(1, cpus // 2)
    assert lp_threads(cpus * 4) == 1
    monkeypatch.setenv("LP_NUM_THREADS", "3")
    assert lp_threads(2) is None  # the user's setting reaches every worker
