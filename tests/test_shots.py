"""Golden trajectories: every shot in ``shots/`` is a regression case (DESIGN.md section 8).

Each ``shots/<shot>.yaml`` (found by glob: a new shot is covered at once) goes through
``load_shot -> compile_shot -> simulate`` and is compared with ``tests/golden/<shot>.npz``
(written by ``Trajectory.save``).

Regenerate on purpose, after a change that is meant to move trajectories, and review the
diff of the summaries before committing::

    pytest tests/test_shots.py --update-goldens      # or SHOTKIT_UPDATE_GOLDENS=1 pytest ...

Tolerances
----------
The simulation is deterministic numpy: on one machine two runs give the same bytes
(asserted below). Across machines the last bits of matrix products and SVDs may differ
(BLAS kernels, SIMD paths), i.e. relative changes of ~1e-16. The loop is contracting:
perturbing the initial pose of each example shot by 1e-13 m moves its trajectory by at
most 1.4e-13 m and 6e-14 in the features, so such noise stays around 1e-13. Positions
are compared to 1e-9 m, rotation-matrix entries and image features (normalized
coordinates) to 1e-9, twists to 1e-8: four orders of magnitude above that noise and far
below any real change of the maths (a gain changed in its fifth digit moves these
trajectories by 5e-7 to 4e-6 m). Step counts, ranks, labels and the converged flag must
match exactly. Shots with the image in the loop (lighting) also depend on the renderer
(Mesa llvmpipe): they are deterministic on one machine (asserted) and carry the
``render`` mark; against their goldens the tolerances are ``RENDERED_SCALE`` times
larger (1 mm), since another host's renderer may flip a few pixels.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.sim.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = Path(__file__).resolve().parent / "golden"
SHOTS = sorted((ROOT / "shots").glob("*.yaml"))
REGENERATE = "pytest tests/test_shots.py --update-goldens (or SHOTKIT_UPDATE_GOLDENS=1)"


@dataclass(frozen=True)
class Quantity:
    """One per-step array compared with its golden: ``|new - old| <= atol + rtol |old|``."""

    name: str
    unit: str
    atol: float
    rtol: float = 0.0


POSITION = Quantity("camera position", "m", 1e-9)
ROTATION = Quantity("camera rotation (matrix entries)", "", 1e-9)
FEATURES = Quantity("features s", "normalized", 1e-9)
DESIRED = Quantity("desired features s*", "normalized", 1e-9)
TWIST = Quantity("twist v", "m/s, rad/s", 1e-8)
FOV = Quantity("field of view", "degrees", 1e-9)


def needs_gl(path: Path) -> bool:
    """Shots with an image in the loop (lighting) render during the simulation."""
    return "kind: maximize_" in path.read_text(encoding="utf-8")


def shot_params() -> list[object]:
    """One parameter per shot; image-in-the-loop shots carry the ``render`` mark."""
    return [
        pytest.param(p, id=p.stem, marks=[pytest.mark.render] if needs_gl(p) else []) for p in SHOTS
    ]


def simulate_shot(path: Path) -> Trajectory:
    return simulate(compile_shot(load_shot(path)))  # the README's API example, on every shot


def worst_step(q: Quantity, new: np.ndarray, old: np.ndarray, t: np.ndarray) -> str | None:
    """A one-line description of the worst step beyond tolerance, or None if all are within."""
    n = new.shape[0]
    a, b = new.reshape(n, -1), old.reshape(n, -1)
    excess = np.abs(a - b) - (q.atol + q.rtol * np.abs(b))
    bad = ~(excess <= 0.0)  # NaN counts as beyond
    if not bad.any():
        return None
    per_step = np.where(np.isnan(excess), np.inf, excess).max(axis=1)
    i = int(np.argmax(per_step))
    diff = float(np.nanmax(np.abs(a[i] - b[i]))) if np.isfinite(a[i]).all() else float("nan")
    unit = f" {q.unit}" if q.unit else ""
    return (
        f"{q.name}: differs by {diff:.3g}{unit} at step {i} (t = {t[i]:.3f} s), tolerance "
        f"{q.atol:g}{unit}; {int(bad.any(axis=1).sum())} of {n} steps beyond it, "
        f"first at step {int(np.argmax(bad.any(axis=1)))}"
    )


#: Image-in-the-loop shots: their costs read 8-bit rendered pixels, so a renderer built
#: for another CPU (llvmpipe JIT-compiles for the host) may flip a few pixels and move the
#: trajectory by ~1e-5; a millimetre still catches any real change (a gain in its third
#: digit moves them by centimetres).
RENDERED_SCALE = 1e6
#: Shots whose path amplifies the last-bit noise of another BLAS more than the others, by
#: shot, measured: museum_full's released occlusion amplitudes and pinned acceleration
#: bound (6.2-7 s, while it dodges the trolley) carry numpy 1.23's and 2.4's last-bit
#: differences up to 1.8e-9 m (the CI floors run, 2026-12-15; the other shots stay under
#: 1e-9). Ten times the tolerance (1e-8 m) is still far below any real change (a gain in
#: its fifth digit moves these paths by 5e-7 m and more).
SENSITIVE = {"museum_full": 10.0}


def compare(
    shot: str, new: Trajectory, old: Trajectory, golden: Path, scale: float = 1.0
) -> list[str]:
    """Every difference between a trajectory and its golden, each on one line.

    ``scale`` multiplies every tolerance (``RENDERED_SCALE`` for image-in-the-loop shots).
    """
    problems: list[str] = []
    if new.n != old.n:
        return [f"{new.n} steps, the golden has {old.n} (stop or duration changed?)"]
    if new.labels != old.labels:
        return [f"task rows {list(new.labels)}, the golden has {list(old.labels)}"]
    if not np.array_equal(new.t, old.t):
        problems.append("the step times t differ")
    for q, a, b in (
        (POSITION, new.positions, old.positions),
        (ROTATION, new.T_wc[:, :3, :3], old.T_wc[:, :3, :3]),
        (FEATURES, new.s, old.s),
        (DESIRED, new.s_star, old.s_star),
        (TWIST, new.v, old.v),
    ):
        line = worst_step(replace(q, atol=q.atol * scale, rtol=q.rtol * scale), a, b, new.t)
        if line:
            problems.append(line)
    if (new.fov is None) != (old.fov is None):
        problems.append(f"zoom {'on' if new.fov is not None else 'off'}, not in the golden")
    elif new.fov is not None and old.fov is not None:
        line = worst_step(replace(FOV, atol=FOV.atol * scale), new.fov, old.fov, new.t)
        if line:
            problems.append(line)
    if sorted(new.costs) != sorted(old.costs):
        problems.append(f"secondary costs {sorted(new.costs)}, the golden has {sorted(old.costs)}")
    else:
        for k in sorted(new.costs):
            line = worst_step(
                Quantity(f"cost {k}", "", 1e-9 * scale, 1e-9 * scale),
                new.costs[k],
                old.costs[k],
                new.t,
            )
            if line:
                problems.append(line)
    if not np.array_equal(new.rank, old.rank):
        i = int(np.argmax(new.rank != old.rank))
        problems.append(f"rank {new.rank[i]} at step {i}, the golden has {old.rank[i]}")
    if new.converged != old.converged:
        problems.append(f"converged is {new.converged}, the golden says {old.converged}")
    return problems


@pytest.mark.parametrize("path", shot_params())
def test_shot_matches_its_golden(path: Path, update_goldens: bool) -> None:
    golden = GOLDEN / f"{path.stem}.npz"
    traj = simulate_shot(path)
    if update_goldens:
        GOLDEN.mkdir(exist_ok=True)
        traj.save(golden)
        pytest.skip(f"golden regenerated: {golden.relative_to(ROOT)} ({traj.n} steps)")
    if not golden.is_file():
        pytest.fail(
            f"shot '{path.stem}' has no golden trajectory {golden.relative_to(ROOT)}: "
            f"run {REGENERATE}, check the new trajectory, and commit the file",
            pytrace=False,
        )
    scale = RENDERED_SCALE if needs_gl(path) else SENSITIVE.get(path.stem, 1.0)
    problems = compare(path.stem, traj, Trajectory.load(golden), golden, scale)
    if problems:
        pytest.fail(
            f"shot '{path.stem}' ({path.relative_to(ROOT)}) no longer matches "
            f"{golden.relative_to(ROOT)}:\n  "
            + "\n  ".join(problems)
            + f"\nIf the change is intended, run {REGENERATE} and review the new goldens.",
            pytrace=False,
        )


def test_every_golden_has_a_shot() -> None:
    """A golden left behind by a renamed or deleted shot is an error, not dead weight."""
    orphans = sorted(p.name for p in GOLDEN.glob("*.npz") if p.stem not in {s.stem for s in SHOTS})
    assert not orphans, f"goldens without a shot in shots/: {orphans}; delete them"


@pytest.mark.parametrize("path", shot_params())
def test_simulation_is_deterministic(path: Path, tmp_path: Path) -> None:
    """Same input, same bytes: two runs give bit-identical poses and trajectory files."""
    plan = compile_shot(load_shot(path))
    a, b = simulate(plan), simulate(plan)
    assert a.T_wc.tobytes() == b.T_wc.tobytes(), f"{path.stem}: T_wc differs between two runs"
    c = simulate_shot(path)  # loaded and compiled afresh
    assert a.T_wc.tobytes() == c.T_wc.tobytes(), f"{path.stem}: T_wc differs after a reload"
    a.save(tmp_path / "a.npz")
    c.save(tmp_path / "c.npz")
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "c.npz").read_bytes()


def test_comparison_reports_the_worst_step() -> None:
    """The failure message names the quantity and the worst step (checked on a fake change)."""
    if not SHOTS:
        pytest.skip("no shots in shots/")
    traj = simulate_shot(SHOTS[0])
    T = traj.T_wc.copy()
    T[7:, 0, 3] += 1e-6
    T[12, 0, 3] += 1e-3
    moved = Trajectory(**{**traj.__dict__, "T_wc": T})
    problems = compare(SHOTS[0].stem, moved, traj, GOLDEN / "x.npz")
    assert len(problems) == 1, problems
    assert problems[0].startswith("camera position: differs by 0.001 m at step 12 (t = 0.120 s)")
    assert f"{traj.n - 7} of {traj.n} steps beyond it, first at step 7" in problems[0]
    assert compare(SHOTS[0].stem, traj, traj, GOLDEN / "x.npz") == []
