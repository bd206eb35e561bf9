"""The Dask engine on a real cluster: a scheduler and two worker processes on the loopback
address (``LocalCluster``). Shots and frame chunks come back byte-identical to a run in
this process, a worker killed mid-run does not stop the suite, and a failing task is
retried once, then reported with its shot."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from shotkit.errors import EngineError

distributed = pytest.importorskip("distributed")

from shotkit.api import RunOptions, compile_shot, load_shot, run_shot, run_shots  # noqa: E402
from shotkit.parallel import Task, run_tasks  # noqa: E402
from shotkit.parallel.dask import DaskEngine  # noqa: E402

from ..cli.conftest import output_files  # noqa: E402

HERE = Path(__file__).resolve().parent
SHOTKIT = Path(sys.executable).with_name("shotkit")
TINY = HERE.parent / "cli" / "data"

pytestmark = [pytest.mark.render, pytest.mark.slow]


def local_cluster() -> Any:
    """A two-worker cluster on this machine, every port from the OS (0): two runs on one
    machine never collide (no dashboard address still starts the scheduler's HTTP
    server, on 8787, unless it is given one)."""
    from distributed import LocalCluster

    return LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        scheduler_port=0,
        dashboard_address="127.0.0.1:0",
        worker_dashboard_address=None,
    )


@pytest.fixture(scope="module")
def cluster() -> Any:
    with local_cluster() as c:
        yield c


@pytest.mark.floors
def test_a_second_cluster_takes_other_free_ports(cluster: Any) -> None:
    """Two test runs on one machine: no port is taken twice, none is the default."""
    import warnings

    with warnings.catch_warnings(record=True) as seen, local_cluster() as other:
        warnings.simplefilter("always")
        ports = {c.scheduler.port for c in (cluster, other)}
        http = {c.scheduler.http_server.port for c in (cluster, other)}
    assert len(ports) == 2 and len(http) == 2 and not ports & {8786} and not http & {8787}
    assert not [w for w in seen if "already in use" in str(w.message)]


@pytest.fixture
def tasks(monkeypatch: pytest.MonkeyPatch) -> Any:
    monkeypatch.syspath_prepend(str(HERE))
    import worker_tasks

    return worker_tasks


def _shots(tmp_path: Path, n: int) -> list[Path]:
    """``n`` tiny shots (tests/cli/data/tiny.yaml), each from its own start."""
    folder = tmp_path / "shots"
    folder.mkdir()
    (folder / "board.yaml").write_bytes((TINY / "board.yaml").read_bytes())
    text = (TINY / "tiny.yaml").read_text(encoding="utf-8")
    paths = []
    for i in range(n):
        shot = text.replace("name: tiny", f"name: tiny{i}").replace(
            "position: [0.3, -1.6, 1.2]", f"position: [{0.1 * i:.1f}, -1.6, 1.2]"
        )
        shot = shot.replace("duration: 0.5", "duration: 1.5")
        paths.append(folder / f"tiny{i}.yaml")
        paths[-1].write_text(shot, encoding="utf-8")
    return paths


def _assert_same(a: Path, b: Path) -> None:
    fa, fb = output_files(a), output_files(b)
    assert sorted(fa) == sorted(fb)
    assert any(k.startswith("frames/") for k in fa)
    for name in fa:
        assert fa[name] == fb[name], f"{a.name}/{name} differs"


def test_shots_on_the_cluster_survive_a_killed_worker(tmp_path: Path, cluster: Any) -> None:
    paths = _shots(tmp_path, 4)
    loaded = [load_shot(p) for p in paths]
    plans = [compile_shot(s) for s in loaded]
    for s, plan in zip(loaded, plans, strict=True):  # the sequential reference, here
        run_shot(s, RunOptions(out=tmp_path / "seq" / s.name, size=(64, 48)), plan=plan)

    engine = DaskEngine(cluster.scheduler_address)
    assert engine.slots == 2 and not engine.shares_files
    client = engine.client
    killed: list[str] = []
    over = threading.Event()

    def kill_a_busy_worker() -> None:  # SIGKILL a worker while it runs a shot
        while not over.is_set():
            busy = [a for a, keys in client.processing().items() if keys]
            if busy:
                pids = client.run(os.getpid, workers=busy[:1])
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(busy[0])
                return
            time.sleep(0.02)

    killer = threading.Thread(target=kill_a_busy_worker, daemon=True)
    landed: list[str] = []
    opts = [RunOptions(out=tmp_path / "dask" / s.name, size=(64, 48)) for s in loaded]
    with engine:
        killer.start()
        run_shots(
            list(zip(loaded, plans, opts, strict=True)),
            engine,
            lambda i, folder, data: landed.append(loaded[i].name),
        )
        over.set()
        killer.join(timeout=5)
    assert killed, "no worker was running a shot to be killed"
    assert sorted(landed) == [s.name for s in loaded]
    for s in loaded:
        _assert_same(tmp_path / "seq" / s.name, tmp_path / "dask" / s.name)
    assert not list((tmp_path / "dask").glob(".*"))  # no temporary folder left


@pytest.mark.floors
def test_frame_chunks_on_the_cluster(tmp_path: Path, cluster: Any) -> None:
    """One shot here, its frames in chunks on the workers, sent back into the folder."""
    (path,) = _shots(tmp_path, 1)
    shot = load_shot(path)
    run_shot(shot, RunOptions(out=tmp_path / "seq", size=(64, 48)))
    progress: list[tuple[str, int, int]] = []
    with DaskEngine(cluster.scheduler_address) as engine:
        run_shot(
            shot,
            RunOptions(out=tmp_path / "dask", size=(64, 48)),
            lambda phase, d, n: progress.append((phase, d, n)),
            engine=engine,
        )
    _assert_same(tmp_path / "seq", tmp_path / "dask")
    render = [d for phase, d, n in progress if phase == "render"]
    assert render and render[-1] == 16 and len(render) <= 2  # per chunk, two chunks


@pytest.mark.floors
def test_a_failing_task_is_retried_once_then_named(
    tmp_path: Path, cluster: Any, tasks: Any
) -> None:
    log = tmp_path / "attempts.txt"
    aborted: list[str] = []
    with DaskEngine(cluster.scheduler_address) as engine, pytest.raises(EngineError) as info:
        engine.client.upload_file(str(HERE / "worker_tasks.py"))  # the workers import it
        run_tasks(
            engine,
            ["flaky"],
            lambda name: Task("shot flaky (flaky.yaml)", tasks.flaky, (str(log),), tmp_path),
            lambda name, value: None,
            lambda name, error: aborted.append(name),
        )
    assert log.read_text().splitlines() == ["attempt", "attempt"]
    msg = str(info.value)
    lines = (HERE / "worker_tasks.py").read_text().splitlines()
    line = next(i for i, t in enumerate(lines, 1) if "raise RuntimeError" in t)
    assert msg == (
        "shot flaky (flaky.yaml): failed on the cluster, and again on its retry:"
        f" RuntimeError: the task broke (worker_tasks.py:{line})"
    )
    assert aborted == ["flaky"] and info.value.exit_code == 5


@pytest.mark.floors
def test_an_unreachable_scheduler_is_one_line() -> None:
    import socket

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    from shotkit.parallel import dask as dask_engine

    old = dask_engine.CONNECT_TIMEOUT
    dask_engine.CONNECT_TIMEOUT = 2.0
    try:
        with pytest.raises(EngineError, match=r"^--scheduler tcp://127\.0\.0\.1:\d+: cannot reach"):
            DaskEngine(f"tcp://127.0.0.1:{port}")
    finally:
        dask_engine.CONNECT_TIMEOUT = old


CLUSTER = """
import sys, time
from distributed import LocalCluster
if __name__ == "__main__":
    c = LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                     scheduler_port=0, dashboard_address="127.0.0.1:0",
                     worker_dashboard_address=None)
    print(c.scheduler_address, flush=True)
    time.sleep(600)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process groups")
def test_a_lost_scheduler_is_one_line(tmp_path: Path) -> None:
    """The scheduler dies mid-run: shotkit's one line, exit 5, and nothing of
    distributed's logging (some 37 lines of its tracebacks came first)."""
    script = tmp_path / "cluster.py"
    script.write_text(CLUSTER, encoding="utf-8")
    cluster = subprocess.Popen(
        [sys.executable, str(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        start_new_session=True,  # the scheduler and its worker: one process group
    )
    try:
        address = cluster.stdout.readline().strip() if cluster.stdout else ""
        assert address.startswith("tcp://"), "the cluster did not start"
        # the CLI's tiny shot made a minute long: 1,501 frames, long enough to be on the
        # worker when the cluster dies (not an example shot: those run once per session)
        (tmp_path / "board.yaml").write_bytes((TINY / "board.yaml").read_bytes())
        text = (TINY / "tiny.yaml").read_text(encoding="utf-8")
        long = "timing: {duration: 60, dt: 0.05, fps: 25}"
        shot = tmp_path / "long.yaml"
        shot.write_text(text.replace("timing: {duration: 0.5, dt: 0.01, fps: 10}", long))
        args = [str(SHOTKIT), "render", str(shot), "--size", "320x240", "--no-plots", "-q"]
        args += ["--scheduler", address, "--out", str(tmp_path / "out")]
        run = subprocess.Popen(args, cwd=tmp_path, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 120
        while not list(tmp_path.glob(".out.tmp-*")) and time.monotonic() < deadline:
            assert run.poll() is None, run.stderr.read() if run.stderr else ""
            time.sleep(0.1)
        time.sleep(2.0)  # the frames' task is on the worker
        os.killpg(cluster.pid, signal.SIGKILL)
        _, err = run.communicate(timeout=120)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(cluster.pid, signal.SIGKILL)
        cluster.wait(timeout=30)
    assert run.returncode == 5, err
    assert len(err.splitlines()) == 1, err
    assert err.startswith("shot tiny frames 0-1500: "), err
    assert not (tmp_path / "out").exists()


@pytest.mark.floors
def test_distributed_is_quiet_while_an_engine_is_open(cluster: Any, capsys: Any) -> None:
    import logging

    client_log = logging.getLogger("distributed.client")
    was = client_log.disabled
    with DaskEngine(cluster.scheduler_address):
        assert client_log.disabled
        client_log.error("a traceback of distributed's")
    assert client_log.disabled == was
    assert "a traceback of distributed's" not in capsys.readouterr().err
