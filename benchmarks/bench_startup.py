"""Start-up time of the commands a user types most: ``--help``, ``validate``, the models.

Each case is a fresh process (start-up is what is measured), run ``--repeats`` times,
interleaved with the baseline ``python -c pass`` so that machine drift hits every case.
Printed: the median and min wall time (ms) of each case, the time over the baseline
(what shotkit itself costs) and the ratio to the baseline.

With ``--against REV`` the same cases also run on a checkout of that revision (a
temporary ``git worktree``, imported through ``PYTHONPATH``) and the ratio of this tree's
shotkit cost to the revision's is printed: e.g. ``--against 72de50e`` for the layout
before the shot language became the bottom layer.

Cases: ``shotkit --help``; ``shotkit validate shots/positioning.yaml`` (load and
compile); ``import shotkit.shotfile.load`` (the file models and the loader).

Run: ``python benchmarks/bench_startup.py [--repeats 15] [--against REV]``. A
measurement: it exits 0 whatever the figures.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = "import sys; from shotkit.cli import main; sys.argv[0] = 'shotkit'; main()"
CASES = {
    "baseline: python -c pass": ["-c", "pass"],
    "shotkit --help": ["-c", CLI, "--help"],
    "shotkit validate positioning": ["-c", CLI, "validate", "shots/positioning.yaml"],
    "import shotkit.shotfile.load": ["-c", "import shotkit.shotfile.load"],
}
OLD_MODELS = "import shotkit.spec.load"  # the models' module before the shotfile layer


#: Every case drops the editable install's import hook first, so that ``PYTHONPATH`` picks
#: the tree (the baseline too, so that the cost is the same for all).
_FROM_PATH = (
    "import sys; sys.meta_path[:] = [f for f in sys.meta_path"
    " if '__editable__' not in str(getattr(f, '__module__', ''))"
    " and '__editable__' not in type(f).__module__]; "
)


def _time(args: list[str], path: Path) -> float:
    env = {**os.environ, "PYTHONPATH": str(path)}
    args = [args[0], _FROM_PATH + args[1], *args[2:]]
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, *args], cwd=path, env=env, stdout=subprocess.DEVNULL, check=False
    )
    return time.perf_counter() - t0


def _measure(trees: dict[str, Path], repeats: int) -> dict[tuple[str, str], list[float]]:
    times: dict[tuple[str, str], list[float]] = {}
    for _ in range(repeats):
        for tree, path in trees.items():
            for case, args in CASES.items():
                if tree != "this tree" and case == "import shotkit.shotfile.load":
                    has_shotfile = (path / "shotkit" / "shotfile").is_dir()
                    args = args if has_shotfile else ["-c", OLD_MODELS]
                times.setdefault((tree, case), []).append(_time(args, path))
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--against", metavar="REV", help="also time this git revision")
    args = parser.parse_args()
    trees = {"this tree": ROOT}
    with tempfile.TemporaryDirectory() as tmp:
        if args.against:
            other = Path(tmp) / "rev"
            subprocess.run(
                ["git", "worktree", "add", "--detach", str(other), args.against],
                cwd=ROOT,
                check=True,
                capture_output=True,
            )
            trees[args.against] = other
        try:
            times = _measure(trees, args.repeats)
        finally:
            if args.against:
                subprocess.run(
                    ["git", "worktree", "remove", "--force", str(trees[args.against])],
                    cwd=ROOT,
                    check=False,
                )
    print(
        f"{'tree':<10} {'case':<32} {'median ms':>10} {'min ms':>8} {'over base':>10} {'x base':>7}"
    )
    over: dict[tuple[str, str], float] = {}
    for tree in trees:
        base = statistics.median(times[(tree, "baseline: python -c pass")])
        for case in CASES:
            ts = times[(tree, case)]
            med = statistics.median(ts)
            over[(tree, case)] = med - base
            print(
                f"{tree:<10} {case:<32} {1e3 * med:>10.0f} {1e3 * min(ts):>8.0f}"
                f" {1e3 * (med - base):>10.0f} {med / base:>7.2f}"
            )
    if args.against:
        print(f"\nshotkit's own start-up cost, this tree / {args.against}:")
        for case in list(CASES)[1:]:
            ratio = over[("this tree", case)] / max(over[(args.against, case)], 1e-9)
            print(f"  {case:<32} {ratio:.2f}")


if __name__ == "__main__":
    main()
