"""Cost of the reactive constraints per control step, against the number of obstacles.

The problem: a ball (radius 0.5 m) moving at 0.5 m/s across a field of random boxes,
followed by a focusing task (sphere centre and size, 3 dof; 640x480, 60 degree FOV,
gain 2/s, feed-forward on), dt = 0.02 s, 10 s = 501 control steps. The secondary tasks
are the three reactive constraints, each over all N boxes (the worst case):

- ``avoid_obstacles`` (influence 1.5 m),
- ``avoid_occlusions`` of the ball's centre,
- ``predict_occlusions`` (horizon 2 s, 40 samples),

with N = 1, 10, 30, 100 boxes (0.3 to 0.9 m, scattered over 24 m x 24 m, kept clear of
the camera's start and of the ball's path; one box in ten moves at 0.3 to 0.8 m/s on a
straight line). The same seed gives the same field. Shots go through the shot language
(YAML written to a temporary folder, then ``load_shot`` / ``compile_shot``), so this is
what a user's shot costs.

The same shots run under both control laws: the gradient-projection law of the paper
(``solver: projection``, the baseline) and the task-priority QP (``solver: qp``, its
obstacle dampers and speed bounds as rows); the qp rows print the ratio to projection.

Figures printed, in microseconds per control step (``simulate(plan)`` wall time / steps,
median and min over interleaved repeats): for each N, the focusing task alone in the
same scene (the baseline: same trajectory bookkeeping, no constraint) and with the three
constraints, the extra time over the baseline and the ratio to it. A breakdown times
each constraint's ``evaluate`` alone on the N = 100 trajectory's poses.

Verdicts (on medians): growth is linear if a straight line through the step times at
N = 1, 10, 30, 100 fits each within 5 %; and the whole step at N = 100 is within 300 us.
A measurement: the script exits 0 whether they hold or not.

Run: ``python benchmarks/bench_constraints.py`` (``--quick`` for 3 repeats).
"""

from __future__ import annotations

import argparse
import gc
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.compile.plan import Plan
from shotkit.tasks.secondary import StepContext

COUNTS = (1, 10, 30, 100)
TARGET_US = 300.0  # whole control step at N = 100
LINEAR_TOL = 0.05  # straight-line fit of the step time against N: largest relative residual
SEED = 20000515
DURATION, DT = 10.0, 0.02

SHOT = """\
name: {name}
scene: scene.yaml
camera:
  fov: 60
  resolution: [640, 480]
  position: [-3.0, -4.0, 1.6]
  look_at: [-3.0, 0.0, 1.0]
timing: {{duration: {duration}, dt: {dt}, fps: 25}}
task:
  - kind: sphere
    name: ball
    object: ball
    desired:
      from_camera: {{position: [-3.0, -4.0, 1.6], look_at: [-3.0, 0.0, 1.0]}}
control:
  gain: 2.0
  feedforward: 1.0
  max_linear: 2.0
  solver: {solver}
{secondary}"""

SECONDARY = """\
secondary:
  - {kind: avoid_obstacles, weight: 0.5, influence: 1.5}
  - {kind: avoid_occlusions, targets: [ball], weight: 1.0}
  - {kind: predict_occlusions, targets: [ball], weight: 1.0, horizon: 2.0}
"""


def scene_yaml(n: int, rng: np.random.Generator, half: float = 12.0) -> str:
    """A scene with the moving ball and ``n`` random boxes (every tenth one moving) over
    ``[-half, half]^2`` (m)."""
    lines = [
        "objects:",
        "  - name: ball",
        "    shape: {kind: sphere, radius: 0.5}",
        "    pose: {position: [-3.0, 0.0, 1.0]}",
        "    motion: {kind: line, direction: [1.0, 0.0, 0.0], speed: 0.5}",
    ]
    k = 0
    while k < n:
        x, y = rng.uniform(-half, half, size=2)
        if -6.0 < x < 0.0 and -5.5 < y < -2.5:  # clear of the camera's start
            continue
        if abs(y) < 1.0 and x < 4.0:  # clear of the ball's path
            continue
        sx, sy, sz = rng.uniform(0.3, 0.9, size=3)
        box = (
            f"  - {{name: box{k:03d}, shape: {{kind: box, size: [{sx:.3f}, {sy:.3f}, {sz:.3f}]}}, "
            f"pose: {{position: [{x:.3f}, {y:.3f}, {sz / 2:.3f}]}}"
        )
        if k % 10 == 0:
            a = rng.uniform(0.0, 2.0 * np.pi)
            speed = rng.uniform(0.3, 0.8)
            box += (
                f", motion: {{kind: line, direction: [{np.cos(a):.4f}, {np.sin(a):.4f}, 0.0], "
                f"speed: {speed:.3f}}}"
            )
        lines.append(box + "}")
        k += 1
    side = f"{2 * half + 6:.1f}"
    lines += [
        f"  - {{name: floor, shape: {{kind: plane, size: [{side}, {side}]}}, "
        "pose: {position: [0, 0, 0]}}",
        "lights:",
        "  - {kind: directional, direction: [0.3, 0.5, -1.0], intensity: 3.0}",
    ]
    return "\n".join(lines) + "\n"


def make_plan(
    folder: Path, name: str, scene: str, secondary: bool, solver: str = "projection"
) -> Plan:
    sub = folder / name
    sub.mkdir()
    (sub / "scene.yaml").write_text(scene, encoding="utf-8")
    text = SHOT.format(
        name=name,
        duration=DURATION,
        dt=DT,
        secondary=SECONDARY if secondary else "",
        solver=solver,
    )
    (sub / "shot.yaml").write_text(text, encoding="utf-8")
    return compile_shot(load_shot(sub / "shot.yaml"))


def timed(plan: Plan) -> float:
    """Microseconds per control step of one ``simulate(plan)``."""
    gc.collect()
    t0 = time.perf_counter()
    tr = simulate(plan)
    return (time.perf_counter() - t0) / tr.n * 1e6


def per_cost(plan: Plan) -> dict[str, float]:
    """Microseconds per ``evaluate`` of each secondary cost, on the plan's own poses."""
    tr = simulate(plan)
    idx = np.arange(0, tr.n, 5)
    out = {}
    for wc in plan.secondary:
        gc.collect()
        t0 = time.perf_counter()
        for i in idx:
            v_prev = tr.v[i - 1] if i else None
            wc.cost.evaluate(
                StepContext(float(tr.t[i]), tr.T_wc[i], plan.world, plan.camera, None, v_prev)
            )
        out[wc.cost.name] = (time.perf_counter() - t0) / idx.size * 1e6
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 11")
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 11)

    print("shotkit constraints benchmark: focusing task + obstacles / occlusions / prediction")
    print(f"  python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    with tempfile.TemporaryDirectory(prefix="bench_constraints_") as tmp:
        folder = Path(tmp)
        scenes = {n: scene_yaml(n, np.random.default_rng(SEED + n)) for n in COUNTS}
        plans: dict[str, Plan] = {}
        for n in COUNTS:  # the baseline in the same scene: the same trajectory bookkeeping
            plans[f"alone, N={n}"] = make_plan(folder, f"alone{n}", scenes[n], False)
            plans[f"N={n}"] = make_plan(folder, f"n{n}", scenes[n], True)
            plans[f"qp, N={n}"] = make_plan(folder, f"qp{n}", scenes[n], True, "qp")
        steps = plans[f"N={COUNTS[0]}"].n_steps + 1
        print(
            f"  {DURATION:g} s at dt {DT} s = {steps} steps per run, {repeats} repeats "
            "(interleaved), boxes: " + ", ".join(str(n) for n in COUNTS)
        )
        for p in plans.values():  # warm-up, and a check that every shot runs
            tr = simulate(p)
            assert tr.n == steps, f"{p.name}: stopped after {tr.n} steps"
        us: dict[str, list[float]] = {k: [] for k in plans}
        for _ in range(repeats):
            for k, p in plans.items():
                us[k].append(timed(p))
        last = f"N={COUNTS[-1]}"
        breakdown = per_cost(plans[last])
        tr_last = simulate(plans[last])

    med = {k: statistics.median(v) for k, v in us.items()}
    print(f"\n  {'us per control step':24s}{'median':>9s}{'min':>9s}{'extra':>9s}{'ratio':>8s}")
    for n in COUNTS:
        base = med[f"alone, N={n}"]
        print(f"  {'focusing task alone':24s}{base:9.1f}{min(us[f'alone, N={n}']):9.1f}")
        k = f"N={n}"
        print(
            f"  {'+ 3 constraints, ' + k:24s}{med[k]:9.1f}{min(us[k]):9.1f}"
            f"{med[k] - base:9.1f}{med[k] / base:7.2f}x"
        )
    print("\n  the task-priority solver (control.solver: qp), same shots, against projection:")
    for n in COUNTS:
        k, q = f"N={n}", f"qp, N={n}"
        print(f"  {'qp, ' + k:24s}{med[q]:9.1f}{min(us[q]):9.1f}{'':9s}{med[q] / med[k]:7.2f}x")
    qtotal = np.array([med[f"qp, N={n}"] for n in COUNTS])
    qb, qa = np.polyfit(np.array(COUNTS, dtype=np.float64), qtotal, 1)
    qresid = np.abs(qtotal - (qa + qb * np.array(COUNTS))) / qtotal
    print(
        f"  qp straight-line fit: {qa:.1f} us + {qb:.2f} us per box; residuals "
        + ", ".join(f"{r:.1%}" for r in qresid)
        + f"; whole step at N={COUNTS[-1]} <= {TARGET_US:.0f} us:"
        + f" {'PASS' if qtotal[-1] <= TARGET_US else 'MISS'}"
    )
    print(f"\n  per evaluate at {last} (us, every 5th pose of its trajectory):")
    for name, v in breakdown.items():
        print(f"    {name:22s}{v:9.1f}")
    c = tr_last.metrics.get("clearance")
    if c is not None:
        alpha = tr_last.metrics["occlusion_alpha"]
        print(
            f"  {last} run: min clearance {np.nanmin(c):.2f} m, an occlusion predicted"
            f" on {np.count_nonzero(alpha > 0)} of {tr_last.n} steps"
        )

    ns = np.array(COUNTS, dtype=np.float64)
    extra = np.array([med[f"N={n}"] - med[f"alone, N={n}"] for n in COUNTS])
    total = np.array([med[f"N={n}"] for n in COUNTS])
    b, a = np.polyfit(ns, total, 1)
    resid = np.abs(total - (a + b * ns)) / total
    linear = bool(resid.max() <= LINEAR_TOL)
    print("\ngrowth (on medians)")
    print("  extra over the focusing task: " + ", ".join(f"{e:.1f}" for e in extra) + " us")
    print(
        f"  straight-line fit: {a:.1f} us + {b:.2f} us per box; residuals "
        + ", ".join(f"{r:.1%}" for r in resid)
    )
    print(f"  linear (every residual within {LINEAR_TOL:.0%}): {'PASS' if linear else 'MISS'}")
    print(
        f"  whole step at {last} <= {TARGET_US:.0f} us: {total[-1]:7.1f} us   "
        f"{'PASS' if total[-1] <= TARGET_US else 'MISS'}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
