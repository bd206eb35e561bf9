"""Cost of a control step and of loading against the size of a layout, with and without
the broad phase (issue 15, item 4).

The problem is ``bench_constraints.py``'s (a ball at 0.5 m/s followed by a focusing
task, avoid obstacles / avoid occlusions / predict occlusions over every box, solver
``qp``, 501 steps), in a *layout*: N boxes at a constant density (100 boxes in 24 m x
24 m, as bench_constraints' N = 100), the floor growing with N; one box in ten moves.
N = 100, 300, 1,000, 3,000, 10,000.

Each N is compiled twice in this process: with the defaults (the k-d trees of
``geometry/broadphase.py`` from ``INDEX_FROM`` static objects on: 1,000 for the
prediction, 3,000 for the occluder images, 5,000 for the obstacles, the crossovers this
benchmark measured) and with no tree at all (``INDEX_FROM`` out of reach); the runs are
interleaved. Printed, in us per control step (median and min over the repeats): both,
their ratio, and whether the two trajectories are the same bit for bit; then a
straight-line fit of each against N with its residuals. Then the time to load and
compile the shot (``load_shot`` + ``compile_shot``, YAML scene) at N = 1,000, 3,000 and
10,000, with its fit.

Verdicts (medians): the step at N = 1,000 with the defaults <= 1 ms; the 10,000-box
layout loads and compiles within 10 s, and its time per object is within 1.5x that of
the 1,000-box one (no worse than linear). A
measurement: the script exits 0 whatever the figures.

Run: ``python benchmarks/bench_scale.py`` (``--quick``: 2 repeats, N <= 3,000 for the
steps; ``--repeats K``).
"""

from __future__ import annotations

import argparse
import gc
import math
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_constraints as bc  # the benchmarks folder (not a package)

from shotkit.compile.plan import Plan
from shotkit.constraints import closest, silhouette, sweep
from shotkit.sim import simulate

COUNTS = (100, 300, 1000, 3000, 10000)
LOAD_COUNTS = (1000, 3000, 10000)
TARGET_STEP_US = 1000.0  # at N = 1,000
TARGET_LOAD_S = 10.0  # at N = 10,000
PER_OBJECT_GROWTH = 1.5  # load time per object, N = 10,000 against N = 1,000
DENSITY = 100 / 24.0**2  # boxes per square metre


def layout_yaml(n: int, rng: np.random.Generator) -> str:
    """bench_constraints' scene of ``n`` boxes over a floor grown to :data:`DENSITY`."""
    return bc.scene_yaml(n, rng, half=max(12.0, 0.5 * math.sqrt(n / DENSITY)))


@contextmanager
def broad_phase(on: bool) -> Iterator[None]:
    """Plans compiled inside are built with the default trees (``on``) or none at all."""
    mods = (closest, silhouette, sweep)
    saved = [m.INDEX_FROM for m in mods]
    if not on:
        for m in mods:
            m.INDEX_FROM = 10**12
    try:
        yield
    finally:
        for m, v in zip(mods, saved, strict=True):
            m.INDEX_FROM = v


def per_step(plan: Plan) -> tuple[float, np.ndarray]:
    gc.collect()
    t0 = time.perf_counter()
    tr = simulate(plan)
    return (time.perf_counter() - t0) / tr.n * 1e6, tr.T_wc


def fit(ns: np.ndarray, y: np.ndarray) -> tuple[float, float, np.ndarray]:
    slope, icpt = np.polyfit(ns, y, 1)
    return float(slope), float(icpt), np.abs(y - (icpt + slope * ns)) / y


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2 repeats, steps up to N = 3,000")
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args(argv)
    repeats = args.repeats or (2 if args.quick else 5)
    counts = tuple(n for n in COUNTS if not args.quick or n <= 3000)
    print("shotkit scale benchmark: a step and a load against the size of a layout")
    print(f"  python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    print(f"  layout: {DENSITY * 100:.2f} boxes per 100 m^2, 1 in 10 moving; solver qp")

    with tempfile.TemporaryDirectory(prefix="bench_scale_") as tmp:
        folder = Path(tmp)
        plans: dict[tuple[int, bool], Plan] = {}
        for n in counts:
            scene = layout_yaml(n, np.random.default_rng(bc.SEED + n))
            for on in (True, False):
                with broad_phase(on):
                    plans[n, on] = bc.make_plan(folder, f"s{n}{int(on)}", scene, True, "qp")
            print(f"  compiled N = {n}", flush=True)
        for p in plans.values():  # warm-up, and a check that every shot runs to its end
            tr = simulate(p)
            assert tr.n == p.n_steps + 1, f"{p.name}: stopped after {tr.n} steps"
        us: dict[tuple[int, bool], list[float]] = {k: [] for k in plans}
        same: dict[int, bool] = {}
        for _ in range(repeats):
            for n in counts:
                poses = {}
                for on in (True, False):
                    t, poses[on] = per_step(plans[n, on])
                    us[n, on].append(t)
                same[n] = bool(np.array_equal(poses[True], poses[False]))

        med = {k: statistics.median(v) for k, v in us.items()}
        print(f"\n  us per control step ({repeats} interleaved repeats; median, min)")
        print(
            f"  {'N':>7s}{'no tree':>10s}{'min':>8s}{'default':>9s}{'min':>8s}{'ratio':>8s}  same"
        )
        for n in counts:
            off, on = med[n, False], med[n, True]
            print(
                f"  {n:7d}{off:10.1f}{min(us[n, False]):8.1f}{on:9.1f}{min(us[n, True]):8.1f}"
                f"{off / on:7.2f}x  {'yes' if same[n] else 'NO'}"
            )
        ns = np.array(counts, dtype=np.float64)
        print("\n  straight-line fits of the medians against N")
        for on, label in ((False, "no tree"), (True, "default")):
            slope, icpt, resid = fit(ns, np.array([med[n, on] for n in counts]))
            print(
                f"  {label:8s} {icpt:7.1f} us + {slope:6.3f} us per object; residuals "
                + ", ".join(f"{r:.0%}" for r in resid)
            )

        print("\n  load + compile (YAML scene; median of the repeats)")
        loads: dict[int, float] = {}
        for n in LOAD_COUNTS:
            scene = layout_yaml(n, np.random.default_rng(bc.SEED + n))
            times = []
            for r in range(max(1, min(3, repeats))):
                gc.collect()
                t0 = time.perf_counter()
                bc.make_plan(folder, f"l{n}_{r}", scene, True, "qp")
                times.append(time.perf_counter() - t0)
            loads[n] = statistics.median(times)
            print(f"  N = {n:6d}: {loads[n]:6.2f} s ({loads[n] / n * 1e3:.3f} ms per object)")
        ln = np.array(LOAD_COUNTS, dtype=np.float64)
        slope, icpt, lres = fit(ln, np.array([loads[n] for n in LOAD_COUNTS]))
        print(
            f"  fit: {icpt:.2f} s + {slope * 1e3:.3f} ms per object; residuals "
            + ", ".join(f"{r:.0%}" for r in lres)
        )

    print("\nverdicts (medians)")
    if 1000 in counts:
        s1k = med[1000, True]
        print(
            f"  step among 1,000 objects <= {TARGET_STEP_US:.0f} us: {s1k:7.1f} us"
            f" (no tree / default: {med[1000, False] / s1k:.2f}x)"
            f"   {verdict(s1k <= TARGET_STEP_US)}"
        )
    alike = "yes" if all(same.values()) else "NO"
    print(f"  trajectories with and without the tree the same, bit for bit: {alike}")
    l10k = loads[10000]
    growth = (l10k / 10000) / (loads[1000] / 1000)
    ok = l10k <= TARGET_LOAD_S and growth <= PER_OBJECT_GROWTH
    print(
        f"  10,000 objects load + compile <= {TARGET_LOAD_S:.0f} s, per object <="
        f" {PER_OBJECT_GROWTH}x the 1,000-object figure: {l10k:.2f} s, {growth:.2f}x"
        f"   {verdict(ok)}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
