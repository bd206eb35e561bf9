"""Lighting benchmark: control steps per second with the rendered image in the loop.

Run: ``python benchmarks/bench_lighting.py [--steps 150] [--rounds 3]``.

The problem is ``shots/light_sphere.yaml`` (Figure 10): a sphere focusing task (3 rows)
plus ``maximize_intensity`` on the ball and ``level_horizon``, dt 0.04 s, one rendered
observation per control step through ``RenderSensor`` (colour, depth and label passes at
the control resolution, linearized gray, finite-volume gradient). It is run at the
control resolutions 160 x 120 and 320 x 240, and, as the baseline in the same process,
without the intensity cost (pure numpy loop). Figures are medians over ``--rounds``
interleaved rounds of ``--steps`` steps each, the GL context made once per resolution
beforehand (its set-up and the first frame's shader compilation are printed apart:
they are paid once per shot). Per step the time is split into the sensor's rendering
(``observe``), the cost's own numpy work, and the rest of the loop.

Target: >= 50 steps/s at 160 x 120 on a 2-core machine (PASS/MISS). Timings are noisy on
shared machines; always exits 0.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shotkit.api import compile_shot, load_shot  # noqa: E402
from shotkit.compile.plan import Plan, StopSettings  # noqa: E402
from shotkit.lighting.build import make_sensor  # noqa: E402
from shotkit.lighting.intensity import MaximizeIntensity  # noqa: E402
from shotkit.sim.simulate import simulate  # noqa: E402
from shotkit.tasks.secondary import CostEval, StepContext, WeightedCost  # noqa: E402

TARGET_STEPS_PER_S = 50.0


class TimedSensor:
    """Forwards ``observe`` and accumulates its wall time."""

    def __init__(self, sensor: Any) -> None:
        self.sensor = sensor
        self.seconds = 0.0

    @property
    def camera(self) -> Any:
        return self.sensor.camera

    def observe(self, T_wc: Any, t: float) -> Any:
        t0 = time.perf_counter()
        try:
            return self.sensor.observe(T_wc, t)
        finally:
            self.seconds += time.perf_counter() - t0


@dataclasses.dataclass
class TimedCost:
    """Forwards ``evaluate`` and accumulates its wall time (observation included)."""

    cost: Any
    seconds: float = 0.0

    @property
    def name(self) -> str:
        return self.cost.name

    def evaluate(self, ctx: StepContext) -> CostEval:
        t0 = time.perf_counter()
        try:
            return self.cost.evaluate(ctx)
        finally:
            self.seconds += time.perf_counter() - t0


def with_resolution(plan: Plan, res: tuple[int, int] | None, steps: int) -> Plan:
    """The plan at control resolution ``res`` (None: without the intensity cost)."""
    secondary = []
    for wc in plan.secondary:
        if isinstance(wc.cost, MaximizeIntensity):
            if res is None:
                continue
            wc = WeightedCost(dataclasses.replace(wc.cost, resolution=res), wc.weight)
        secondary.append(wc)
    return dataclasses.replace(
        plan, secondary=tuple(secondary), stop=StopSettings(duration=(steps - 1) * plan.dt)
    )


def run_once(plan: Plan, sensor: Any) -> dict[str, float]:
    timed_sensor = TimedSensor(sensor) if sensor is not None else None
    costs = [WeightedCost(TimedCost(wc.cost), wc.weight) for wc in plan.secondary]
    timed_plan = dataclasses.replace(plan, secondary=tuple(costs))
    t0 = time.perf_counter()
    traj = simulate(timed_plan, sensor=timed_sensor)
    wall = time.perf_counter() - t0
    n = traj.n
    cost_s = sum(wc.cost.seconds for wc in costs if isinstance(wc.cost.cost, MaximizeIntensity))
    obs_s = timed_sensor.seconds if timed_sensor is not None else 0.0
    return {
        "steps": float(n),
        "steps_per_s": n / wall,
        "ms_step": 1e3 * wall / n,
        "ms_observe": 1e3 * obs_s / n,
        "ms_cost": 1e3 * (cost_s - obs_s) / n,
        "ms_rest": 1e3 * (wall - cost_s) / n,
        "final_mean": float(traj.metrics.get("mean_intensity", [float("nan")])[-1]),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=150, help="control steps per run")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds")
    args = ap.parse_args(argv)

    base = compile_shot(load_shot(ROOT / "shots" / "light_sphere.yaml"))
    plat = os.environ.get("PYOPENGL_PLATFORM", "")
    print(
        f"shotkit lighting benchmark: {args.steps} steps x {args.rounds} rounds, "
        f"{os.cpu_count()} CPU(s), PYOPENGL_PLATFORM={plat!r} (empty: egl by default)"
    )
    cases: dict[str, tuple[int, int] | None] = {
        "160x120": (160, 120),
        "320x240": (320, 240),
        "baseline (no image)": None,
    }
    results: dict[str, list[dict[str, float]]] = {k: [] for k in cases}
    setup: dict[str, list[tuple[float, float]]] = {k: [] for k in cases}
    for _ in range(args.rounds):
        for label, res in cases.items():
            plan = with_resolution(base, res, args.steps)
            # one GL context alive at a time: pyrender's EGL contexts share one display,
            # and closing one context terminates it under the others
            t0 = time.perf_counter()
            sensor = make_sensor(plan)
            t1 = time.perf_counter()
            if sensor is not None:
                sensor.observe(plan.T_wc0, -1.0)  # first frame: shader compilation
            t2 = time.perf_counter()
            setup[label].append((t1 - t0, t2 - t1))
            try:
                results[label].append(run_once(plan, sensor))
            finally:
                if sensor is not None:
                    sensor.close()
    for label in ("160x120", "320x240"):
        ctx = statistics.median(a for a, _ in setup[label])
        first = statistics.median(b for _, b in setup[label])
        print(
            f"  {label}: GL context + scene {1e3 * ctx:.0f} ms, first frame {1e3 * first:.0f} ms"
            " (once per shot, not in the figures below)"
        )

    print()
    head = ("case", "steps/s", "ms/step", "observe", "cost", "rest", "mean I end")
    print(f"{head[0]:<22}{head[1]:>9}{head[2]:>9}{head[3]:>9}{head[4]:>8}{head[5]:>8}{head[6]:>12}")
    med: dict[str, dict[str, float]] = {}
    for label, runs in results.items():
        m = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
        med[label] = m
        print(
            f"{label:<22}{m['steps_per_s']:>9.1f}{m['ms_step']:>9.2f}{m['ms_observe']:>9.2f}"
            f"{m['ms_cost']:>8.2f}{m['ms_rest']:>8.2f}{m['final_mean']:>12.3f}"
        )
    low = med["160x120"]["steps_per_s"]
    base_rate = med["baseline (no image)"]["steps_per_s"]
    print()
    print(
        f"the image in the loop makes a step {base_rate / low:.0f}x slower than the numpy-only"
        f" step at 160x120, {base_rate / med['320x240']['steps_per_s']:.0f}x at 320x240"
    )
    verdict = "PASS" if low >= TARGET_STEPS_PER_S else "MISS"
    print(f"{verdict}: {low:.1f} steps/s at 160x120 (target >= {TARGET_STEPS_PER_S:.0f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
