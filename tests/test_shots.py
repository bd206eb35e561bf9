"""Golden trajectories: every shot in ``shots/`` is a regression case (DESIGN.md section 8).

Every ``shots/<shot>.yaml`` (found by glob: a new shot is covered at once) is run once,
by ``shotkit check`` (the ``example_runs`` fixture of ``tests/conftest.py``), and:

- its trajectory (``trajectory.npz``) is held to ``shots/goldens/<shot>.steps.csv``, the
  engine's guard: every control step's time, pose, twist, rank, fov, features, desired
  features and secondary costs, as text that reads back bit for bit;
- ``shotkit check`` holds it to its ``expect:`` and to the goldens users also get:
  ``shots/goldens/<shot>.path.csv`` and ``<shot>.metrics.json``.

One golden set, in ``shots/goldens/``; one command re-blesses all three files of every
shot, after a change that is meant to move trajectories (review the diff before
committing)::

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
trajectories by 5e-7 to 4e-6 m). Step times, step counts, ranks, labels and the
converged flag must match exactly. Shots with the image in the loop (lighting) also
depend on the renderer (Mesa llvmpipe): they are deterministic on one machine
(asserted) and carry the ``render`` mark; against their goldens the tolerances are
``RENDERED_SCALE`` times larger (1 mm), since another host's renderer may flip a few
pixels.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "shots" / "goldens"
SHOTS = sorted((ROOT / "shots").glob("*.yaml"))
REGENERATE = "pytest tests/test_shots.py --update-goldens (or SHOTKIT_UPDATE_GOLDENS=1)"
#: Short shots run a second time, in this process: one plain, one with moving objects
#: and occlusion, one with the image in the loop.
DETERMINISM = ("positioning", "museum_static", "light_sphere")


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


#: The shots whose goldens CI's floors leg holds too (``floors``): the paper's law with
#: ViSP's iteration counts (positioning, the towers), the cinematic QP with its safety
#: rows (apex) and the zoom (dolly_zoom), 16 s of the example run of 190 s (one process
#: a shot): the lowest declared numpy and scipy give the same trajectories within the
#: goldens' tolerances. The newest leg holds every golden.
FLOORS_SHOTS = ("positioning", "tower_points", "tower_line", "apex", "dolly_zoom")


def shot_params(names: list[str] | None = None) -> list[object]:
    """One parameter per shot, each marked to be in the shared run (``shots``);
    image-in-the-loop shots carry the ``render`` mark, :data:`FLOORS_SHOTS` ``floors``."""
    paths = SHOTS if names is None else [ROOT / "shots" / f"{n}.yaml" for n in names]
    return [
        pytest.param(
            p.stem,
            id=p.stem,
            marks=[
                pytest.mark.shots(p.stem),
                *([pytest.mark.render] if needs_gl(p) else []),
                *([pytest.mark.floors] if p.stem in FLOORS_SHOTS else []),
            ],
        )
        for p in paths
    ]


# --------------------------------------------------------------------------- the engine's golden

#: Header of a steps golden.
STEPS_FORMAT = "# shotkit steps golden 1"


def _f(x: float) -> str:
    """Shortest text that reads back as the same float (``repr``; ``nan``, ``inf``)."""
    return repr(float(x))


def steps_text(traj: Trajectory) -> str:
    """The steps golden of ``traj``: a fixed-format text that reads back bit for bit.

    Comment lines give the format, the step count, ``converged``, the task rows'
    labels and the cost names; then one CSV row per control step: ``t``, the position
    ``x, y, z`` (m, world), the rotation matrix ``r00 .. r22`` (row by row), the twist
    ``v0 .. v5``, the rank, the ``fov`` (degrees, with a zoom), the features ``s``, the
    desired features ``s*`` (in the order of the labels) and the costs.
    """
    costs = sorted(traj.costs)
    head = [
        STEPS_FORMAT,
        f"# steps {traj.n}",
        f"# converged {json.dumps(bool(traj.converged))}",
        f"# labels {json.dumps(list(traj.labels))}",
        f"# costs {json.dumps(costs)}",
    ]
    cols = ["t", "x", "y", "z", *(f"r{i}{j}" for i in range(3) for j in range(3))]
    cols += [f"v{i}" for i in range(6)] + ["rank"] + (["fov"] if traj.fov is not None else [])
    cols += [f"s{k}" for k in range(traj.s.shape[1])]
    cols += [f"s*{k}" for k in range(traj.s_star.shape[1])] + [f"cost:{k}" for k in costs]
    lines = [*head, ",".join(cols)]
    for i in range(traj.n):
        T = traj.T_wc[i]
        row = [_f(traj.t[i]), *(_f(c) for c in T[:3, 3]), *(_f(c) for c in T[:3, :3].ravel())]
        row += [_f(c) for c in traj.v[i]] + [str(int(traj.rank[i]))]
        if traj.fov is not None:
            row.append(_f(traj.fov[i]))
        row += [_f(c) for c in traj.s[i]] + [_f(c) for c in traj.s_star[i]]
        row += [_f(traj.costs[k][i]) for k in costs]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Steps:
    """A steps golden read back: what :func:`compare` holds a run to."""

    n: int
    converged: bool
    labels: tuple[str, ...]
    t: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray
    v: np.ndarray
    rank: np.ndarray
    fov: np.ndarray | None
    s: np.ndarray
    s_star: np.ndarray
    costs: dict[str, np.ndarray]


def read_steps(path: Path) -> Steps:
    """Read a steps golden (:func:`steps_text`)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    if not lines or lines[0] != STEPS_FORMAT:
        raise ValueError(f"{path}: not a steps golden (first line {lines[:1]})")
    meta: dict[str, Any] = {}
    for line in lines[1:5]:
        key, value = line[2:].split(" ", 1)
        meta[key] = json.loads(value)
    cols = lines[5].split(",")
    rows = [r.split(",") for r in lines[6:]]
    if len(rows) != meta["steps"] or any(len(r) != len(cols) for r in rows):
        raise ValueError(f"{path}: {len(rows)} rows for {meta['steps']} steps, or short rows")
    table = np.array([[float(c) for c in r] for r in rows], dtype=np.float64)
    table = table.reshape(len(rows), len(cols))
    at = {c: k for k, c in enumerate(cols)}

    def block(prefix: str) -> np.ndarray:
        ks = [at[c] for c in cols if c.startswith(prefix) and c[len(prefix) :].isdigit()]
        return table[:, ks]

    return Steps(
        n=int(meta["steps"]),
        converged=bool(meta["converged"]),
        labels=tuple(meta["labels"]),
        t=table[:, at["t"]],
        positions=table[:, [at["x"], at["y"], at["z"]]],
        rotations=block("r").reshape(-1, 3, 3),
        v=block("v"),
        rank=table[:, at["rank"]].astype(np.int64),
        fov=table[:, at["fov"]] if "fov" in at else None,
        s=block("s"),
        s_star=block("s*"),
        costs={k: table[:, at[f"cost:{k}"]] for k in meta["costs"]},
    )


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


def compare(new: Trajectory, old: Steps, scale: float = 1.0) -> list[str]:
    """Every difference between a trajectory and its steps golden, each on one line.

    ``scale`` multiplies every tolerance (``RENDERED_SCALE`` for image-in-the-loop shots).
    """
    problems: list[str] = []
    if new.n != old.n:
        return [f"{new.n} steps, the golden has {old.n} (stop or duration changed?)"]
    if tuple(new.labels) != old.labels:
        return [f"task rows {list(new.labels)}, the golden has {list(old.labels)}"]
    if not np.array_equal(new.t, old.t):
        problems.append("the step times t differ")
    for q, a, b in (
        (POSITION, new.positions, old.positions),
        (ROTATION, new.T_wc[:, :3, :3], old.rotations),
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


def steps_file(shot: str) -> Path:
    return GOLDEN / f"{shot}.steps.csv"


@pytest.mark.parametrize("shot", shot_params())
def test_shot_matches_its_golden(shot: str, example_runs: Any, update_goldens: bool) -> None:
    traj = example_runs.trajectory(shot)
    golden = steps_file(shot)
    if update_goldens:
        GOLDEN.mkdir(exist_ok=True)
        golden.write_text(steps_text(traj), encoding="utf-8")
        pytest.skip(f"golden regenerated: {golden.relative_to(ROOT)} ({traj.n} steps)")
    if not golden.is_file():
        pytest.fail(
            f"shot '{shot}' has no golden trajectory {golden.relative_to(ROOT)}: "
            f"run {REGENERATE}, check the new trajectory, and commit the file",
            pytrace=False,
        )
    path = ROOT / "shots" / f"{shot}.yaml"
    scale = RENDERED_SCALE if needs_gl(path) else SENSITIVE.get(shot, 1.0)
    problems = compare(traj, read_steps(golden), scale)
    if problems:
        pytest.fail(
            f"shot '{shot}' ({path.relative_to(ROOT)}) no longer matches "
            f"{golden.relative_to(ROOT)}:\n  "
            + "\n  ".join(problems)
            + f"\nIf the change is intended, run {REGENERATE} and review the new goldens.",
            pytrace=False,
        )


@pytest.mark.shots
def test_the_example_shots_pass_check(example_runs: Any) -> None:
    """``shotkit check shots/`` passes: every shot holds its ``expect:`` and its goldens
    (the users' goldens, ``<shot>.path.csv`` and ``.metrics.json``)."""
    suite = json.loads((example_runs.out / "check-suite.json").read_text(encoding="utf-8"))
    failed = [s["shot"] for s in suite["shots"] if not s["passed"]]
    assert example_runs.returncode == 0 and not failed, (
        f"shotkit check failed on {failed} (exit {example_runs.returncode}):\n"
        + example_runs.stdout[-4000:]
        + example_runs.stderr[-2000:]
    )
    assert [s["shot"] for s in suite["shots"]] == list(example_runs.names)


def test_every_golden_has_a_shot() -> None:
    """A golden left behind by a renamed or deleted shot is an error, not dead weight;
    every shot has its three golden files."""
    names = {s.stem for s in SHOTS}
    kinds = (".steps.csv", ".path.csv", ".metrics.json")
    files = [p.name for p in GOLDEN.iterdir()]
    orphans = sorted(f for f in files if not any(f.endswith(k) for k in kinds))
    orphans += sorted(
        f for f in files for k in kinds if f.endswith(k) and f[: -len(k)] not in names
    )
    assert not orphans, f"files in shots/goldens without a shot in shots/: {orphans}; delete them"
    missing = sorted(f"{n}{k}" for n in names for k in kinds if f"{n}{k}" not in files)
    assert not missing, f"goldens missing: {missing}; run {REGENERATE}"


ENGINE_ARRAYS = ("t", "T_wc", "s", "s_star", "e", "v", "lam", "rank", "cond")


@pytest.mark.slow
@pytest.mark.parametrize("shot", shot_params(list(DETERMINISM)))
def test_simulation_is_deterministic(shot: str, example_runs: Any, tmp_path: Path) -> None:
    """Same input, same bytes: two runs of one plan here, and the shared run (loaded,
    compiled and simulated in another process), give bit-identical trajectories."""
    plan = compile_shot(load_shot(ROOT / "shots" / f"{shot}.yaml"))
    a, b = simulate(plan), simulate(plan)  # the plan is not changed by a run
    assert a.T_wc.tobytes() == b.T_wc.tobytes(), f"{shot}: T_wc differs between two runs"
    a.save(tmp_path / "a.npz")
    b.save(tmp_path / "b.npz")
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    shared = example_runs.trajectory(shot)
    for name in ENGINE_ARRAYS:
        x, y = getattr(a, name), getattr(shared, name)
        assert x.dtype == y.dtype and x.tobytes() == y.tobytes(), (
            f"{shot}: {name} differs from the run of shotkit check in another process"
        )
    assert sorted(a.costs) == sorted(shared.costs)
    for k in a.costs:
        assert a.costs[k].tobytes() == shared.costs[k].tobytes(), f"{shot}: cost {k} differs"


@pytest.mark.shots("positioning")
def test_comparison_reports_the_worst_step(example_runs: Any, tmp_path: Path) -> None:
    """The failure message names the quantity and the worst step (checked on a fake
    change), and a steps golden reads back bit for bit."""
    traj = example_runs.trajectory("positioning")
    (tmp_path / "x.steps.csv").write_text(steps_text(traj), encoding="utf-8")
    back = read_steps(tmp_path / "x.steps.csv")
    assert back.positions.tobytes() == traj.positions.tobytes()
    assert back.rotations.tobytes() == np.ascontiguousarray(traj.T_wc[:, :3, :3]).tobytes()
    assert back.s.tobytes() == traj.s.tobytes() and back.v.tobytes() == traj.v.tobytes()
    assert back.t.tobytes() == traj.t.tobytes() and back.rank.tolist() == traj.rank.tolist()
    assert compare(traj, back) == []
    T = traj.T_wc.copy()
    T[7:, 0, 3] += 1e-6
    T[12, 0, 3] += 1e-3
    moved = Trajectory(**{**traj.__dict__, "T_wc": T})
    problems = compare(moved, back)
    assert len(problems) == 1, problems
    assert problems[0].startswith("camera position: differs by 0.001 m at step 12 (t = 0.120 s)")
    assert f"{traj.n - 7} of {traj.n} steps beyond it, first at step 7" in problems[0]
