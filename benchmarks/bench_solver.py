"""The task-priority solver (``solver: qp``) against the projection law, in one run.

Issue 11, item 6. Every problem runs under both control laws in the same process,
interleaved, and each qp figure is printed with its ratio to the projection law:

- the 4-point positioning step of ``bench_engine.py`` (1001 steps; no row binds, so qp
  returns the projection law's twist): target <= 50 us per step under qp;
- the same with acceleration bounds (0.5 m/s^2, 0.5 rad/s^2) binding every step (a QP
  per step; the projection law cannot bound accelerations, its figure is the unbounded
  step);
- the same with jerk bounds too (2 m/s^3, 2 rad/s^3: the rows are rebuilt around the
  constant-acceleration continuation every step; same row count), printed also against
  the acceleration-bound case, with the steps where a jerk row binds;
- the focusing task with the three reactive constraints of ``bench_constraints.py``
  (avoid obstacles, avoid occlusions, predict occlusions) among N = 25, 50, 100, 200
  boxes (501 steps): target <= 300 us per step under qp at N = 100, growing linearly.

Linear growth: a straight line through the qp step times against N, with every point
within 5 % of it (its slope, us per object, is printed, and the projection law's), on
two series:

- a new random field per N (the rows above): what the constraints do changes with the
  field (at N <= 50 no box comes near the line of sight), so this series measures where
  the boxes fall as much as the cost per object; the projection law itself misses the 5 %
  on these fields;
- one field, padded (``far N``): the N = 25 field plus N - 25 boxes 40 to 60 m away
  (every tenth moving, as in the field), which every constraint looks at and none acts
  on (the script checks that the camera path is N = 25's bit for bit): the same
  interactions at every N, so the growth is the cost per object alone.

A measurement: the script exits 0 whatever the figures; times are medians over the
interleaved repeats (min printed too); the machine's other load is not controlled.

Run: ``python benchmarks/bench_solver.py`` (``--quick``: 3 repeats; ``--repeats K``).
"""

from __future__ import annotations

import argparse
import gc
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_constraints as bc  # the benchmarks folder (not a package)
import bench_engine as be

from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array
from shotkit.sim import simulate
from shotkit.tasks.qp import JERK
from shotkit.trajectory import Trajectory

COUNTS = (25, 50, 100, 200)
TARGET_4PT_US = 50.0
TARGET_N100_US = 300.0
LINEAR_TOL = 0.05
JERK_BOUND = 2.0  # m/s^3 and rad/s^3, with the 0.5 acceleration bounds: binds most steps


def per_step(plan: Plan) -> float:
    """Microseconds per control step of one ``simulate(plan)``."""
    gc.collect()
    t0 = time.perf_counter()
    tr = simulate(plan)
    return (time.perf_counter() - t0) / tr.n * 1e6


def traj_active(tr: Trajectory) -> NDArray[np.int64]:
    """The ``qp_active`` bits (categories of the rows that bound) of every step."""
    return np.asarray(tr.metrics["qp_active"], dtype=np.int64)


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def padded_scene_yaml(n: int, base: int = COUNTS[0]) -> str:
    """The field of ``bench_constraints.scene_yaml(base)`` plus ``n - base`` boxes 40 to
    60 m from its centre (every tenth moving on a tangent, 0.3 to 0.8 m/s: 8 m at most
    in the 10 s shot), beyond the reach of every constraint."""
    text = bc.scene_yaml(base, np.random.default_rng(bc.SEED + base))
    rng = np.random.default_rng(bc.SEED + 7 * n)
    far = []
    for k in range(n - base):
        a, r = rng.uniform(0.0, 2.0 * np.pi), rng.uniform(40.0, 60.0)
        sx, sy, sz = rng.uniform(0.3, 0.9, size=3)
        box = (
            f"  - {{name: far{k:04d}, shape: {{kind: box, size: [{sx:.3f}, {sy:.3f}, {sz:.3f}]}}, "
            f"pose: {{position: [{r * np.cos(a):.3f}, {r * np.sin(a):.3f}, {sz / 2:.3f}]}}"
        )
        if k % 10 == 0:
            box += (
                f", motion: {{kind: line, direction: [{-np.sin(a):.4f}, {np.cos(a):.4f}, 0.0], "
                f"speed: {rng.uniform(0.3, 0.8):.3f}}}"
            )
        far.append(box + "}")
    at = text.index("  - {name: floor")
    return text[:at] + "".join(line + "\n" for line in far) + text[at:]


def line_fit(ns: Array, y: Array) -> tuple[float, float, Array]:
    """Slope, intercept and relative residuals (every point) of a straight line through
    ``y`` against ``ns``."""
    slope, icpt = np.polyfit(ns, y, 1)
    return float(slope), float(icpt), np.abs(y - (icpt + slope * ns)) / y


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 9")
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 9)
    print("shotkit solver benchmark: task-priority qp against the projection law")
    print(f"  python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")

    # (label, projection plan, qp plan)
    cases: list[tuple[str, Plan, Plan]] = [
        ("4 points", be.shotkit_plan(), be.shotkit_plan(solver="qp")),
        (
            "4 points, accel-bound",
            be.shotkit_plan(),
            be.shotkit_plan(solver="qp", max_linear_accel=0.5, max_angular_accel=0.5),
        ),
        (
            "4 points, accel+jerk",
            be.shotkit_plan(),
            be.shotkit_plan(
                solver="qp",
                max_linear_accel=0.5,
                max_angular_accel=0.5,
                max_linear_jerk=JERK_BOUND,
                max_angular_jerk=JERK_BOUND,
            ),
        ),
    ]
    with tempfile.TemporaryDirectory(prefix="bench_solver_") as tmp:
        folder = Path(tmp)
        for n in COUNTS:
            scene = bc.scene_yaml(n, np.random.default_rng(bc.SEED + n))
            cases.append(
                (
                    f"N={n}",
                    bc.make_plan(folder, f"p{n}", scene, True, "projection"),
                    bc.make_plan(folder, f"q{n}", scene, True, "qp"),
                )
            )
        for n in COUNTS[1:]:  # far 25 is the N = 25 field itself
            scene = padded_scene_yaml(n)
            cases.append(
                (
                    f"far N={n}",
                    bc.make_plan(folder, f"fp{n}", scene, True, "projection"),
                    bc.make_plan(folder, f"fq{n}", scene, True, "qp"),
                )
            )
    runs: dict[str, Callable[[], float]] = {}
    paths: dict[str, bytes] = {}
    jerk_binds = ""
    for label, proj, qpp in cases:
        for law, p in (("projection", proj), ("qp", qpp)):
            tr = simulate(p)  # warm-up, and a check that every shot runs to its end
            assert tr.n == p.n_steps + 1, f"{p.name}: stopped after {tr.n} steps"
            paths[f"{label}|{law}"] = tr.T_wc.tobytes()
            if law == "qp" and p.control.max_linear_jerk is not None:
                active = traj_active(tr)
                jerk_binds = f"{int(np.count_nonzero(active & JERK))} of {tr.n} steps"
        runs[f"{label}|projection"] = lambda p=proj: per_step(p)
        runs[f"{label}|qp"] = lambda p=qpp: per_step(p)
    for label, _, _ in cases:  # the far boxes change nothing the camera does
        if label.startswith("far "):
            for law in ("projection", "qp"):
                same = paths[f"{label}|{law}"] == paths[f"N={COUNTS[0]}|{law}"]
                assert same, f"{label} ({law}): the far boxes moved the camera"
    print(f"  {repeats} interleaved repeats of {len(runs)} runs")
    print(f"  far N: the camera path of N={COUNTS[0]} bit for bit (checked)")
    us: dict[str, list[float]] = {k: [] for k in runs}
    for _ in range(repeats):
        for k, run in runs.items():
            us[k].append(run())
    med = {k: statistics.median(v) for k, v in us.items()}

    head = f"{'projection':>11s}{'qp':>9s}{'qp min':>9s}{'ratio':>8s}"
    print(f"\n  {'us per control step':24s}{head}")
    for label, _, _ in cases:
        p, q = med[f"{label}|projection"], med[f"{label}|qp"]
        print(f"  {label:24s}{p:11.1f}{q:9.1f}{min(us[f'{label}|qp']):9.1f}{q / p:7.2f}x")
    jq, aq = med["4 points, accel+jerk|qp"], med["4 points, accel-bound|qp"]
    print(f"  accel+jerk / accel-bound under qp: {jq / aq:.2f}x (a jerk row binds on {jerk_binds})")

    ns = np.array(COUNTS, dtype=np.float64)
    series = {
        "a new random field per N": {n: f"N={n}" for n in COUNTS},
        "one field + far boxes": {n: f"far N={n}" if n > COUNTS[0] else f"N={n}" for n in COUNTS},
    }
    fits: dict[tuple[str, str], tuple[float, float, Array]] = {}
    for name, rows in series.items():
        print(f"\n  growth with the number of objects, {name} (straight-line fit of the medians)")
        for law in ("projection", "qp"):
            y = np.array([med[f"{rows[n]}|{law}"] for n in COUNTS])
            fits[name, law] = slope, icpt, resid = line_fit(ns, y)
            print(
                f"  {law:11s} {icpt:7.1f} us + {slope:5.2f} us per object; residuals "
                + ", ".join(f"{r:.1%}" for r in resid)
            )
        ratio = fits[name, "qp"][0] / fits[name, "projection"][0]
        print(f"  qp slope / projection slope: {ratio:.2f}")

    q4, q100 = med["4 points|qp"], med["N=100|qp"]
    print("\nverdicts (medians)")
    print(
        f"  4-point step under qp <= {TARGET_4PT_US:.0f} us: {q4:7.1f} us"
        f" ({q4 / med['4 points|projection']:.2f}x projection)   {verdict(q4 <= TARGET_4PT_US)}"
    )
    print(
        f"  focusing + 3 constraints, N=100, under qp <= {TARGET_N100_US:.0f} us: {q100:7.1f} us"
        f" ({q100 / med['N=100|projection']:.2f}x projection)   {verdict(q100 <= TARGET_N100_US)}"
    )
    for name in series:
        slope, _, resid = fits[name, "qp"]
        ok = bool(resid.max() <= LINEAR_TOL)
        print(
            f"  linear in N under qp, {name} (every residual within {LINEAR_TOL:.0%},"
            f" {slope:.2f} us per object): {'yes' if ok else 'no'}   {verdict(ok)}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
