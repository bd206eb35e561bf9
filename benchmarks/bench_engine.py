"""Speed of one closed-loop control step: shotkit vs machinevision-toolbox-python's IBVS.

The problem is the classic 4-point positioning task: a 0.2 m square target, a 640x480
camera with a 60 degree vertical field of view, the camera starts at an oblique pose and
must reach the fronto-parallel pose 1 m above the target. Constant gain 1/s, dt = 0.01 s,
10 s of simulated time (1001 control steps), exact current depths.

Figures printed, in microseconds per control step (median and min over repeats):

1. shotkit ``simulate(plan)`` total time / steps: measure, interaction matrix,
   pseudo-inverse, twist, SE(3) integration and recording of the trajectory;
2. the same with three weighted secondary costs (MoveToward, KeepDistance, MoveToward);
3. machinevision-toolbox-python's ``IBVS.step()`` on the same problem (same intrinsics,
   initial and desired poses; its gain is per step, so ``lmbda = gain * dt``), with
   graphics off (matplotlib Agg backend, ``graphics=False``).

Both simulations are checked to reach comparable final errors, then the ratio
peer / shotkit is compared to the targets (<= 100 us per step, >= 3x faster than the
peer). This is a measurement: the script exits 0 whether the targets are met or not.

Run: ``python benchmarks/bench_engine.py`` (``--quick`` for a short run).
"""

from __future__ import annotations

import argparse
import dataclasses
import gc
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

import matplotlib

matplotlib.use("Agg")  # before anything imports pyplot (machinevisiontoolbox does)

import numpy as np

from shotkit.compile.plan import FeatureTask, Plan, StopSettings
from shotkit.features.point import PointFeature
from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.rotations import look_at
from shotkit.scene.world import BoxShape, SceneObject, Source, World
from shotkit.sim import simulate
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.secondary import KeepDistance, MoveToward, WeightedCost
from shotkit.trajectory import Trajectory

TARGET_US = 100.0  # shotkit us per 4-point step
TARGET_RATIO = 3.0  # peer / shotkit

GAIN = 1.0  # 1/s
DT = 0.01  # s
DURATION = 10.0  # s -> 1001 steps
POINTS = np.array([[-0.1, -0.1, 0.0], [0.1, -0.1, 0.0], [0.1, 0.1, 0.0], [-0.1, 0.1, 0.0]])
T_DESIRED = look_at([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
T_INITIAL = look_at([0.6, -0.5, 1.6], [0.05, 0.0, 0.0], [0.0, 1.0, 0.3])
CAMERA = PinholeCamera.from_fov(60.0, 640, 480)


# --------------------------------------------------------------------------- problems


def shotkit_plan(secondary: bool = False, **control: Any) -> Plan:
    """The 4-point positioning Plan (optionally with three weighted secondary costs)."""
    world = World(
        {"target": SceneObject("target", BoxShape(np.array([0.2, 0.2, 0.01])), np.eye(4))}
    )
    feature = PointFeature(4)
    T_cw_star = se3.inv(T_DESIRED)
    prim = PointSet(POINTS)
    task = FeatureTask(
        "target",
        feature,
        Source((("target", prim),)),
        feature.measure(T_cw_star, prim),
        feature.depth(T_cw_star, prim),
    )
    plan = Plan(
        "bench_4pt",
        CAMERA,
        T_INITIAL,
        DT,
        world,
        (task,),
        ControlSettings(ConstantGain(GAIN), **control),
        StopSettings(DURATION),
    )
    if not secondary:
        return plan
    costs = (
        WeightedCost(MoveToward(np.array([0.3, 0.0, 1.2]), name="toward_a"), 0.5),
        WeightedCost(KeepDistance("target", 1.0, name="keep_distance"), 0.3),
        WeightedCost(MoveToward(np.array([-0.2, 0.1, 0.9]), name="toward_b"), 0.2),
    )
    return dataclasses.replace(plan, secondary=costs)


class PeerRun:
    """machinevision-toolbox-python IBVS on the same problem, stepped without graphics."""

    def __init__(self, n_steps: int) -> None:
        from machinevisiontoolbox import IBVS, CentralCamera
        from spatialmath import SE3

        if CAMERA.fx != CAMERA.fy:
            raise ValueError("the comparison assumes square pixels")
        # f / rho = focal length in pixels
        self.camera = CentralCamera(
            f=CAMERA.fx, rho=1.0, pp=(CAMERA.cx, CAMERA.cy), imagesize=(CAMERA.width, CAMERA.height)
        )
        # mvtb's velocity is a displacement per step (pose <- pose * Delta(v)): lmbda = gain dt.
        # eterm = 0: never stop early (shotkit runs the whole duration as well).
        # depth = None: exact current depths, like shotkit's "current" interaction.
        self.ibvs = IBVS(
            self.camera,
            P=POINTS.T,
            pose_0=SE3(T_INITIAL, check=False),
            pose_d=SE3(T_DESIRED, check=False),
            lmbda=GAIN * DT,
            eterm=0.0,
            depth=None,
            graphics=False,
        )
        self.n_steps = n_steps

    def run(self) -> None:
        """``n_steps`` calls of ``IBVS.step`` (what ``IBVS.run`` loops over, minus prints)."""
        ibvs = self.ibvs
        for i in range(self.n_steps):
            if ibvs.step(i) != 0:
                raise RuntimeError(f"peer IBVS stopped at step {i}")

    def timed(self) -> float:
        """Seconds for ``n_steps`` steps; ``init()`` (pose reset, history clear) untimed."""
        self.ibvs.init()
        gc.collect()
        t0 = time.perf_counter()
        self.run()
        return time.perf_counter() - t0

    def error_norm(self) -> np.ndarray:
        """||e|| per step in normalized image coordinates (pixels / f)."""
        return np.array([h.enorm for h in self.ibvs.history]) / CAMERA.fx

    def poses(self) -> np.ndarray:
        """Camera poses (n, 4, 4) *after* each step."""
        return np.array([h.pose.A for h in self.ibvs.history])


def time_shotkit(plan: Plan) -> tuple[float, int]:
    gc.collect()
    t0 = time.perf_counter()
    tr = simulate(plan)
    return time.perf_counter() - t0, tr.n


# --------------------------------------------------------------------------- report


def pose_gap(T: np.ndarray, T_ref: np.ndarray) -> tuple[float, float]:
    """Translation (m) and rotation (deg) distance between two poses."""
    dT = se3.inv(T_ref) @ T
    c = (np.trace(dT[:3, :3]) - 1.0) / 2.0
    return float(np.linalg.norm(dT[:3, 3])), math.degrees(math.acos(max(-1.0, min(1.0, c))))


def fmt_stats(xs: list[float]) -> str:
    return f"{statistics.median(xs):9.1f} {min(xs):9.1f}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 repeats instead of 21")
    ap.add_argument("--repeats", type=int, default=None, help="timed repeats per case")
    args = ap.parse_args(argv)
    repeats = args.repeats or (3 if args.quick else 21)

    import machinevisiontoolbox
    import spatialmath

    print("shotkit engine benchmark: 4-point positioning, one control step")
    print(
        f"  python {platform.python_version()}, numpy {np.__version__}, "
        f"machinevision-toolbox-python {machinevisiontoolbox.__version__}, "
        f"spatialmath-python {spatialmath.__version__}, {platform.machine()}"
    )
    print(f"  OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}")
    plan = shotkit_plan()
    plan_sec = shotkit_plan(secondary=True)
    print(
        f"  camera {CAMERA.width}x{CAMERA.height} f={CAMERA.fx:.2f}px, gain {GAIN}/s, dt {DT}s, "
        f"{DURATION}s = {plan.n_steps + 1} steps per run, {repeats} repeats (interleaved)"
    )

    # Untimed warm-up runs, also the results checked below.
    tr: Trajectory = simulate(plan)
    tr_sec: Trajectory = simulate(plan_sec)
    n_steps = tr.n
    peer = PeerRun(n_steps)
    peer.timed()

    p_star_px = peer.ibvs.p_star.T.reshape(-1)
    s_star_px = (tr.s_star[0].reshape(-1, 2) * CAMERA.fx + [CAMERA.cx, CAMERA.cy]).reshape(-1)
    star_gap = float(np.max(np.abs(p_star_px - s_star_px)))

    plan_qp = shotkit_plan(solver="qp")
    plan_qp_bound = shotkit_plan(solver="qp", max_linear_accel=0.5, max_angular_accel=0.5)
    cases: dict[str, Callable[[], tuple[float, int]]] = {
        "shotkit, 4 points": lambda: time_shotkit(plan),
        "shotkit qp, 4 points": lambda: time_shotkit(plan_qp),
        "shotkit qp, 4 points, acceleration-bound": lambda: time_shotkit(plan_qp_bound),
        "shotkit, 4 points + 3 secondary costs": lambda: time_shotkit(plan_sec),
        "mvtb IBVS, 4 points": lambda: (peer.timed(), n_steps),
    }
    us: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(repeats):
        for name, fn in cases.items():
            secs, n = fn()
            us[name].append(secs / n * 1e6)

    print(f"\n  {'us per control step':44s}{'median':>9s} {'min':>9s}")
    for name, xs in us.items():
        print(f"  {name:44s}{fmt_stats(xs)}")
    base = statistics.median(us["shotkit, 4 points"])
    for name in ("shotkit qp, 4 points", "shotkit qp, 4 points, acceleration-bound"):
        q = statistics.median(us[name])
        print(
            f"  {name}: {q / base:.2f}x the projection law;"
            f" target <= 50 us: {'PASS' if q <= 50.0 else 'MISS'}"
        )

    # ---- honesty checks: same problem, same convergence
    en_sk = tr.error_norm
    en_pe = peer.error_norm()
    T_sk_final = tr.T_wc[-1]
    T_pe_final = peer.poses()[-1]
    # shotkit records the pose *before* step i, mvtb the pose *after* step i.
    traj_gap = float(np.max(np.linalg.norm(tr.T_wc[1:, :3, 3] - peer.poses()[:-1, :3, 3], axis=1)))
    print("\nconvergence (||e|| in normalized image coordinates)")
    print(f"  desired features: max |shotkit - mvtb| = {star_gap:.1e} px")
    idx = [0, n_steps // 10, n_steps // 2, n_steps - 1]
    print("  step:               " + "".join(f"{i:>11d}" for i in idx))
    print("  shotkit:            " + "".join(f"{en_sk[i]:11.3e}" for i in idx))
    print("  shotkit + secondary:" + "".join(f"{tr_sec.error_norm[i]:11.3e}" for i in idx))
    print("  mvtb IBVS:          " + "".join(f"{en_pe[i]:11.3e}" for i in idx))
    sec_gap = float(np.max(np.abs(tr_sec.T_wc - tr.T_wc)))
    print(f"  secondary costs change the shotkit poses by {sec_gap:.1e} at most: the task")
    print("    has rank 6, so P = I - L+ L ~ 0 (costs evaluated and recorded, no motion left)")
    for name, T in (("shotkit", T_sk_final), ("mvtb IBVS", T_pe_final)):
        dt_m, dr_deg = pose_gap(T, T_DESIRED)
        print(f"  final pose error {name:10s}: {dt_m:.2e} m, {dr_deg:.2e} deg")
    print(f"  max camera-centre gap between the two trajectories: {traj_gap:.2e} m")
    print("    (mvtb integrates with I + [v] then trnorm, shotkit with the exact exponential)")
    e_sk, e_pe = float(en_sk[-1]), float(en_pe[-1])
    comparable = (
        e_sk < plan.stop.converged_below
        and e_pe < plan.stop.converged_below
        and abs(math.log10(e_pe / e_sk)) < 1.0
    )
    print(
        f"  final errors comparable (both < {plan.stop.converged_below:g}, within 10x): "
        f"{'yes' if comparable else 'NO'}"
    )

    import matplotlib.pyplot as plt

    n_figs = len(plt.get_fignums())
    print(f"  matplotlib backend {matplotlib.get_backend()}, figures created: {n_figs}")

    # ---- targets
    sk = statistics.median(us["shotkit, 4 points"])
    sk_sec = statistics.median(us["shotkit, 4 points + 3 secondary costs"])
    pe = statistics.median(us["mvtb IBVS, 4 points"])
    ratio = pe / sk
    mins = {k: min(xs) for k, xs in us.items()}
    pe_min = mins["mvtb IBVS, 4 points"]
    r_min = pe_min / mins["shotkit, 4 points"]
    r_sec, r_sec_min = pe / sk_sec, pe_min / mins["shotkit, 4 points + 3 secondary costs"]
    print("\nratio peer / shotkit                medians      mins")
    print(f"  4 points:                       {ratio:6.2f}x  {r_min:6.2f}x")
    print(
        f"  4 points + 3 secondary:         {r_sec:6.2f}x  {r_sec_min:6.2f}x  (peer: no secondary)"
    )
    print("\ntargets (on medians)")
    ok1 = sk <= TARGET_US
    ok2 = ratio >= TARGET_RATIO
    v1, v2 = ("PASS" if ok else "MISS" for ok in (ok1, ok2))
    print(f"  shotkit <= {TARGET_US:.0f} us per 4-point step: {sk:6.1f} us   {v1}")
    print(f"  >= {TARGET_RATIO:.0f}x faster than the peer:      {ratio:6.2f}x   {v2}")
    if not comparable:
        print("  (warning: the final errors differ, the speed comparison is not like for like)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
