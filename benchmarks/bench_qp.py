"""QP backends of the task-priority solver, timed on the problems the loop produces.

The ``qp`` shots (``shots/museum_full.yaml``, ``shots/corridor.yaml``) are
simulated once with a recording backend: every QP the hierarchy solves (a level under
the bounds and dampers: 2-7 variables, 20-60 two-sided rows; the slack problems of
infeasible dampers) is kept. Each candidate then solves all of them ``--repeats`` times
(a candidate slower than ``--budget`` s per pass is timed on the QPs it solved in
that time):

- ``daqp``: DAQP's Python API directly (dual active set, two-sided rows natively);
- ``quadprog``: Goldfarb-Idnani (rows stacked both ways, infinite sides dropped);
- ``proxsuite``: ProxSuite's dense ProxQP (a fresh QP object per problem);
- ``qpsolvers[daqp]``: DAQP through ``qpsolvers.solve_qp`` (the wrapper's overhead).

Printed per candidate: median time per solve (us, over the repeats of the whole set),
ratio to the fastest, failures (no solution where DAQP found one) and the largest
distance of its solution to DAQP's (robustness: the same optimum). A candidate not
installed is skipped. Run: ``python benchmarks/bench_qp.py [--repeats 3] [--budget 20]``; a
measurement, it exits 0 whatever the figures.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.tasks import qp

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ["museum_full", "corridor"]
Problem = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def record() -> list[Problem]:
    """Every QP the hierarchy solves on the qp shots (H, f, G, lo, hi)."""
    problems: list[Problem] = []
    inner = qp.BACKENDS[qp.DEFAULT_BACKEND]

    def recording(H, f, G, lo, hi):  # type: ignore[no-untyped-def]
        problems.append((H.copy(), f.copy(), G.copy(), lo.copy(), hi.copy()))
        return inner(H, f, G, lo, hi)

    qp.BACKENDS[qp.DEFAULT_BACKEND] = recording
    try:
        for name in SHOTS:
            simulate(compile_shot(load_shot(ROOT / "shots" / f"{name}.yaml")))
    finally:
        qp.BACKENDS[qp.DEFAULT_BACKEND] = inner
    return problems


def solve_qpsolvers_daqp(H, f, G, lo, hi):  # type: ignore[no-untyped-def]
    import qpsolvers

    fin_hi, fin_lo = np.isfinite(hi), np.isfinite(lo)
    Gs = np.vstack([G[fin_hi], -G[fin_lo]])
    hs = np.concatenate([hi[fin_hi], -lo[fin_lo]])
    return qpsolvers.solve_qp(H, f, Gs, hs, solver="daqp")


def candidates() -> dict[str, Callable[..., np.ndarray | None]]:
    out: dict[str, Callable[..., np.ndarray | None]] = {}
    for name, module in [("daqp", "daqp"), ("quadprog", "quadprog"), ("proxsuite", "proxsuite")]:
        try:
            __import__(module)
        except ImportError:
            print(f"{name}: not installed, skipped")
            continue
        out[name] = qp.BACKENDS[name]
    try:
        import qpsolvers

        if "daqp" in qpsolvers.available_solvers:
            out["qpsolvers[daqp]"] = solve_qpsolvers_daqp
    except ImportError:
        print("qpsolvers: not installed, skipped")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--budget", type=float, default=20.0, help="seconds per pass at most")
    args = ap.parse_args()
    problems = record()
    nv = [p[0].shape[0] for p in problems]
    nr = [p[2].shape[0] for p in problems]
    print(
        f"{len(problems)} QPs from {', '.join(SHOTS)}: {min(nv)}-{max(nv)} variables,"
        f" {min(nr)}-{max(nr)} two-sided rows"
    )
    ref = [qp.solve_daqp(*p) for p in problems]
    results = {}
    for name, solve in candidates().items():
        for p in problems[:5]:  # warm up (imports, first-call costs)
            solve(*p)
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            sols: list[np.ndarray | None] = []
            for p in problems:
                sols.append(solve(*p))
                if time.perf_counter() - t0 > args.budget:  # a slow candidate
                    break
            elapsed = time.perf_counter() - t0
            times.append(elapsed / len(sols) * 1e6)
            if len(sols) < len(problems):
                print(
                    f"  {name}: {len(sols)} of {len(problems)} QPs in the {args.budget:g} s budget"
                )
                break
        ref_n = ref[: len(sols)]
        fails = sum(1 for s, r in zip(sols, ref_n, strict=True) if s is None and r is not None)
        err = max(
            (
                float(np.abs(np.asarray(s) - r).max())
                for s, r in zip(sols, ref_n, strict=True)
                if s is not None and r is not None
            ),
            default=0.0,
        )
        results[name] = (statistics.median(times), fails, err)
        print(f"  {name}: done", flush=True)
    best = min(t for t, _, _ in results.values())
    print(f"{'backend':18s} {'us/solve':>9s} {'ratio':>6s} {'fails':>5s} {'max |x - x_daqp|':>17s}")
    for name, (t, fails, err) in sorted(results.items(), key=lambda kv: kv[1][0]):
        print(f"{name:18s} {t:9.1f} {t / best:6.2f} {fails:5d} {err:17.2e}")


if __name__ == "__main__":
    main()
