"""Suite benchmark: every shot of ``shots/`` in one ``shotkit render`` run, three ways.

Run: ``python benchmarks/bench_suite.py [--size 320x240] [--rounds 1] [--quick]
[--shots 'shots/*.yaml'] [--settle 30]``. Needs the ``dask`` extra for the cluster cases.

Each timed run is a fresh process, ``shotkit render SHOTS... --size WxH --out TMP -q``,
timed wall-clock from outside (start-up, imports, load and compile of every shot,
simulation, measure, plots, CSV, npz, frames, summary), in the variants:

- **sequential**: one process (the baseline, ``LP_NUM_THREADS`` as the user has it:
  unset, llvmpipe uses a thread per CPU);
- **sequential LP=1**: the same with one llvmpipe thread (what a worker gets by default);
- **--jobs 2**: two local worker processes, whole shots side by side
  (``LP_NUM_THREADS`` = cpus // 2 per worker, shotkit's default);
- **--jobs 2 LP=2**: the same with two llvmpipe threads per worker;
- **dask 2w**: ``--scheduler`` on a cluster of this machine, ``dask scheduler`` and two
  ``dask worker --nthreads 1`` processes on 127.0.0.1, started before the timed runs (their
  start-up is printed, not counted: the user points shotkit at an existing cluster),
  workers started with ``LP_NUM_THREADS=1``;
- **dask 2w LP=2**: a second cluster whose workers have ``LP_NUM_THREADS=2``.

Runs are interleaved (the order rotates every round), each figure is the median over
``--rounds``. Printed per variant: wall seconds, the ratio to the sequential run
(speed-up), the cores the whole machine kept busy during it (``/proc/stat``; the
cluster's workers are not children of the run, so its CPU is counted there), the
1-minute load average after it, and whether its output is byte-identical to the
sequential run (every file but ``.shotkit-output``, whose pid differs between any two
runs). The ceiling: the sequential run keeps ``c`` cores busy (llvmpipe's own threads
included), so on ``n`` cores no schedule of the same work can finish faster than
``n / c`` times the sequential wall time, nor faster than its longest shot.
Nothing is asserted; the script always exits 0.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHOTKIT = Path(sys.executable).with_name("shotkit")
DASK = Path(sys.executable).with_name("dask")

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_render import children_cpu, machine_busy, wait_idle  # noqa: E402  (this folder)


@dataclass
class Variant:
    name: str
    args: list[str]
    env: dict[str, str] = field(default_factory=dict)
    walls: list[float] = field(default_factory=list)
    cpus: list[float] = field(default_factory=list)  # the run's own CPU seconds
    others: list[float] = field(default_factory=list)  # cores other processes kept busy
    cores: list[float] = field(default_factory=list)
    loads: list[float] = field(default_factory=list)
    out: Path | None = None
    failed: str = ""


class Cluster:
    """``dask scheduler`` and ``workers`` x ``dask worker`` on 127.0.0.1."""

    def __init__(self, workers: int, lp: str, tmp: Path) -> None:
        self.procs: list[subprocess.Popen[bytes]] = []
        self.file = tmp / f"scheduler-lp{lp}.json"
        env = {**os.environ, "LP_NUM_THREADS": lp}
        t0 = time.perf_counter()
        quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
        self.procs.append(
            subprocess.Popen(
                [
                    str(DASK),
                    "scheduler",
                    "--host",
                    "127.0.0.1",
                    "--port",
                    "0",
                    "--no-dashboard",
                    "--scheduler-file",
                    str(self.file),
                ],
                env=env,
                **quiet,
            )
        )
        while not self.file.exists():
            time.sleep(0.1)
            if time.perf_counter() - t0 > 60:
                raise RuntimeError("dask scheduler did not start")
        for _ in range(workers):
            self.procs.append(
                subprocess.Popen(
                    [
                        str(DASK),
                        "worker",
                        "--scheduler-file",
                        str(self.file),
                        "--nthreads",
                        "1",
                        "--nworkers",
                        "1",
                        "--no-dashboard",
                        "--host",
                        "127.0.0.1",
                    ],
                    env=env,
                    **quiet,
                )
            )
        from distributed import Client

        with Client(scheduler_file=str(self.file), timeout=60) as c:
            c.wait_for_workers(workers, timeout=120)
            self.address = c.scheduler.address
            c.run(lambda: __import__("shotkit.api"))  # the workers' imports, done
        self.startup = time.perf_counter() - t0

    def close(self) -> None:
        for p in reversed(self.procs):
            p.send_signal(signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


def files(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != ".shotkit-output"
    }


def execute(v: Variant, shots: list[str], size: str, out: Path, settle: float) -> None:
    shutil.rmtree(out, ignore_errors=True)
    wait_idle(settle, threshold=0.2)
    argv = [str(SHOTKIT), "render", *shots, "--size", size, "--out", str(out), "-q", *v.args]
    env = {**os.environ, **v.env}
    b0, c0 = machine_busy(), children_cpu()
    t0 = time.perf_counter()
    res = subprocess.run(argv, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    busy, cpu = machine_busy() - b0, children_cpu() - c0
    if res.returncode != 0:
        v.failed = f"exit {res.returncode}: {res.stderr.strip()[-300:]}"
        return
    v.walls.append(wall)
    v.cpus.append(cpu)
    v.cores.append(busy / wall)
    if not v.args or v.args[0] != "--scheduler":  # a cluster's workers are not children
        v.others.append(max(0.0, busy - cpu) / wall)
    v.loads.append(os.getloadavg()[0])
    v.out = out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", default="320x240")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--shots", default="shots/*.yaml", help="glob, from the repository root")
    ap.add_argument("--quick", action="store_true", help="sequential, --jobs 2, dask 2w only")
    ap.add_argument("--settle", type=float, default=30.0, help="wait up to this for idle")
    args = ap.parse_args()

    shots = sorted(str(p) for p in ROOT.glob(args.shots))
    ncpu = os.cpu_count() or 1
    tmp = Path(tempfile.mkdtemp(prefix="shotkit-bench-suite-"))
    lp_env = {k: v for k, v in os.environ.items() if k == "LP_NUM_THREADS"}
    print(
        f"# suite: {len(shots)} shots ({args.shots}), frames {args.size}, {ncpu} CPUs,"
        f" {args.rounds} round(s), LP_NUM_THREADS {lp_env.get('LP_NUM_THREADS', 'unset')}"
        f" for the sequential run; load average before: {os.getloadavg()[0]:.2f}"
    )
    variants = [
        Variant("sequential", []),
        Variant("--jobs 2", ["--jobs", "2"]),
    ]
    if not args.quick:
        variants.insert(1, Variant("sequential LP=1", [], {"LP_NUM_THREADS": "1"}))
        variants.append(Variant("--jobs 2 LP=2", ["--jobs", "2"], {"LP_NUM_THREADS": "2"}))
    clusters: list[Cluster] = []
    try:
        try:
            lps = ["1"] if args.quick else ["1", "2"]
            for lp in lps:
                c = Cluster(2, lp, tmp)
                clusters.append(c)
                print(f"# dask cluster LP={lp}: {c.address}, up in {c.startup:.1f} s (not timed)")
                name = "dask 2w" if lp == "1" else f"dask 2w LP={lp}"
                variants.append(Variant(name, ["--scheduler", c.address]))
        except (ImportError, OSError, RuntimeError) as exc:
            print(f"# no dask cluster: {exc}")
        for r in range(args.rounds):
            order = variants[r % len(variants) :] + variants[: r % len(variants)]
            for v in order:
                execute(v, shots, args.size, tmp / f"{v.name.replace(' ', '_')}-{r}", args.settle)
                shown = f"{v.walls[-1]:.1f} s" if not v.failed else v.failed
                print(f"#   round {r + 1}: {v.name}: {shown}", flush=True)
    finally:
        for c in clusters:
            c.close()

    base = variants[0]
    if not base.walls:
        print(f"the sequential run failed: {base.failed}")
        return
    ref = files(base.out) if base.out else {}
    seq_wall = statistics.median(base.walls)
    print()
    print(
        "| variant | wall (s) | speed-up vs sequential | CPU (s) | cores busy (all) |"
        " others' cores | load avg 1 min | bytes |"
    )
    print("|---|---|---|---|---|---|---|---|")
    differing: dict[str, list[str]] = {}
    for v in variants:
        if not v.walls:
            print(f"| {v.name} | failed: {v.failed} | | | | | | |")
            continue
        w = statistics.median(v.walls)
        got = files(v.out) if v.out is not None else {}
        diff = sorted(k for k in set(ref) | set(got) if ref.get(k) != got.get(k))
        same = "identical" if not diff else f"{len(diff)} files differ"
        if diff:
            differing[v.name] = diff
        cpu = f"{statistics.median(v.cpus):.1f}" if v.others else "-"
        others = f"{statistics.median(v.others):.2f}" if v.others else "-"
        print(
            f"| {v.name} | {w:.1f} | {seq_wall / w:.2f}x | {cpu}"
            f" | {statistics.median(v.cores):.2f} | {others}"
            f" | {statistics.median(v.loads):.2f} | {same} |"
        )
    for name, diff in differing.items():
        shown = ", ".join(diff[:8]) + (f" and {len(diff) - 8} more" if len(diff) > 8 else "")
        print(f"- {name}: differs from the sequential run in {shown}")
    # The work: the CPU seconds of the leanest sequential run (llvmpipe's extra threads
    # cost CPU without shortening a frame much); on ncpu cores nothing beats work / ncpu.
    lean = [v for v in variants[:2] if v.walls and not v.args]
    work = min(statistics.median(v.cpus) for v in lean)
    best = work / ncpu
    print()
    print(
        f"ceiling on {ncpu} cores: the sequential run keeps"
        f" {statistics.median(base.cpus) / seq_wall:.2f} cores busy (llvmpipe's threads"
        f" included); the leanest sequential run's work is {work:.1f} CPU s, so no schedule"
        f" finishes under {best:.1f} s: at most {seq_wall / best:.2f}x the sequential run"
    )
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
