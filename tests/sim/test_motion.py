"""Motion figures: against closed-form motions, an independent implementation, and shots."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from shotkit.api import compile_shot, load_shot, load_shot_data, simulate
from shotkit.cli import make_app
from shotkit.geometry.rotations import pose_from
from shotkit.geometry.so3 import so3_exp
from shotkit.sim.motion import (
    JERK_SETTLE,
    jerk_after,
    motion_metrics,
    motion_summary,
    reversals,
    roll_error,
    roll_metrics,
    zigzag,
)
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[2]


def _with_path(traj: Trajectory, T_wc: np.ndarray, v: np.ndarray | None = None) -> Trajectory:
    n = T_wc.shape[0]
    return dataclasses.replace(
        traj,
        t=np.arange(n) * traj.dt,
        T_wc=T_wc,
        v=np.zeros((n, 6)) if v is None else v,
    )


@pytest.fixture(scope="module")
def base() -> Trajectory:
    return simulate(compile_shot(load_shot(ROOT / "tests" / "cli" / "data" / "tiny.yaml")))


def test_constant_acceleration_and_spin(base: Trajectory) -> None:
    """p = a t^2 / 2 has acceleration |a| and no jerk; a constant spin has no angular
    acceleration; a spin at a constant angular acceleration alpha has alpha."""
    n, dt = 40, base.dt
    t = np.arange(n) * dt
    a = np.array([0.3, -0.4, 1.2])
    axis = np.array([0.0, 0.6, 0.8])
    alpha = 2.0  # rad/s^2
    T = np.array([pose_from(so3_exp(axis * 0.5 * alpha * ti * ti), 0.5 * a * ti * ti) for ti in t])
    m = motion_metrics(_with_path(base, T))
    inner = slice(1, n - 1)
    assert np.allclose(m["acc_linear"][inner], np.linalg.norm(a), rtol=1e-9)
    assert np.allclose(m["acc_angular"][inner], math.degrees(alpha), rtol=1e-6)
    assert np.allclose(m["jerk_linear"][2 : n - 1], 0.0, atol=1e-6)
    assert np.allclose(m["jerk_angular"][2 : n - 1], 0.0, atol=1e-3)
    for key, first in (("acc_linear", 1), ("jerk_linear", 2)):
        assert np.all(np.isnan(m[key][:first])) and np.isnan(m[key][-1])
    spin = np.array([pose_from(so3_exp(axis * 0.7 * ti), np.zeros(3)) for ti in t])
    assert np.allclose(motion_metrics(_with_path(base, spin))["acc_angular"][inner], 0.0, atol=1e-6)


def test_first_step_speed_and_chatter(base: Trajectory) -> None:
    n, dt = 20, base.dt
    T = np.array([pose_from(np.eye(3), np.array([0.5 * k * dt, 0.0, 0.0])) for k in range(n)])
    v = np.zeros((n, 6))
    v[:, 1] = 0.2 * (-1.0) ** np.arange(n)  # vy flips every step, fast enough to count
    v[:, 4] = 0.01 * (-1.0) ** np.arange(n)  # wy flips too, below the threshold
    s = motion_summary(_with_path(base, T, v))
    assert s["first_step_speed"]["linear"] == pytest.approx(0.5)
    assert s["chatter"]["reversals"] == {"vx": 0, "vy": n - 1, "vz": 0, "wx": 0, "wy": 0, "wz": 0}
    assert s["chatter"]["per_s"] == pytest.approx((n - 1) / ((n - 1) * dt))
    assert list(reversals(np.zeros((1, 6)))) == [0] * 6


def test_zigzag_counts_a_sawtooth_not_a_push(base: Trajectory) -> None:
    """A velocity sawtooth (the acceleration flips every step while the velocity keeps its
    sign: chatter does not see it) is counted step by step; a push then a brake (one
    reversal) and a small sawtooth under the threshold are not."""
    n, dt = 30, base.dt
    # x velocity 1 +- 0.05 m/s alternately: acceleration +-0.1/dt, far above 0.5 m/s^2
    vel = 1.0 + 0.05 * (-1.0) ** np.arange(n - 1)
    x = np.concatenate([[0.0], np.cumsum(vel) * dt])
    T = np.array([pose_from(np.eye(3), np.array([xi, 0.0, 0.0])) for xi in x])
    v = np.zeros((n, 6))
    v[:-1, 0] = vel
    traj = _with_path(base, T, v)
    # accelerations at the n-2 inner steps, each reversing: n-3 reversals, n-4 zigzags
    assert zigzag(traj) == {"linear": n - 4, "angular": 0}
    s = motion_summary(traj)
    assert s["chatter"]["per_s"] == 0.0 and s["zigzag"]["linear"] == n - 4
    # push for half the shot then brake at the same rate: one reversal, no zigzag
    acc = np.where(np.arange(n - 1) < n // 2, 1.0, -1.0)
    vel2 = np.cumsum(acc) * dt
    x2 = np.concatenate([[0.0], np.cumsum(vel2) * dt])
    T2 = np.array([pose_from(np.eye(3), np.array([xi, 0.0, 0.0])) for xi in x2])
    assert zigzag(_with_path(base, T2)) == {"linear": 0, "angular": 0}
    # a sawtooth of 0.002 m/s (acceleration 0.2 m/s^2 at dt 0.01): under the threshold
    small = 1.0 + 0.001 * (-1.0) ** np.arange(n - 1)
    x3 = np.concatenate([[0.0], np.cumsum(small) * dt])
    T3 = np.array([pose_from(np.eye(3), np.array([xi, 0.0, 0.0])) for xi in x3])
    assert zigzag(_with_path(base, T3))["linear"] == 0


def _reference(traj: Trajectory) -> dict[str, float]:
    """An independent implementation (quaternion-free arccos angle, as a reviewer would
    write it from the definition)."""
    P = traj.T_wc[:, :3, 3]
    vel = np.diff(P, axis=0) / traj.dt
    acc = np.linalg.norm(np.diff(vel, axis=0), axis=1) / traj.dt
    om = []
    for a, b in zip(traj.T_wc[:-1, :3, :3], traj.T_wc[1:, :3, :3], strict=True):
        D = a.T @ b
        ang = np.arccos(np.clip((np.trace(D) - 1) / 2, -1, 1))
        ax = np.array([D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]])
        nrm = np.linalg.norm(ax)
        om.append(a @ (ax / nrm * ang) / traj.dt if nrm > 1e-12 else np.zeros(3))
    angacc = np.degrees(np.linalg.norm(np.diff(np.array(om), axis=0), axis=1) / traj.dt)
    big = np.abs(traj.v) > 0.05
    flips = np.sum((np.sign(traj.v[1:]) != np.sign(traj.v[:-1])) & big[1:] & big[:-1])
    return {
        "acc_max": float(acc.max()),
        "acc_p99": float(np.percentile(acc, 99)),
        "angacc_max": float(angacc.max()),
        "chatter": float(flips / (traj.t[-1] - traj.t[0])),
        "v0": float(np.linalg.norm(vel[0])),
    }


@pytest.mark.parametrize(
    "shot",
    [
        pytest.param(s, marks=pytest.mark.shots(s))
        for s in ("museum_full_paper", "museum_full", "positioning", "corridor")
    ],
)
def test_figures_of_the_shots_match_a_reference(shot: str, example_runs: Any) -> None:
    traj = example_runs.trajectory(shot)
    got, ref = motion_summary(traj), _reference(traj)
    assert got["acc_linear"]["max"] == pytest.approx(ref["acc_max"], rel=1e-9)
    assert got["acc_linear"]["p99"] == pytest.approx(ref["acc_p99"], rel=1e-9)
    assert got["acc_angular"]["max"] == pytest.approx(ref["angacc_max"], rel=1e-6)
    assert got["chatter"]["per_s"] == pytest.approx(ref["chatter"])
    assert got["first_step_speed"]["linear"] == pytest.approx(ref["v0"], rel=1e-9)


@pytest.mark.shots("museum_full_paper")
def test_museum_full_chatter_is_measured(example_runs: Any) -> None:
    """The defect issue 11 is about, as the figures show it (the projection law)."""
    m = motion_summary(example_runs.trajectory("museum_full_paper"))
    assert m["chatter"]["per_s"] == pytest.approx(4.556, abs=1e-3)
    assert m["acc_linear"]["max"] == pytest.approx(166.5, abs=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("shot", ["museum_full", "follow", "track", "corridor", "positioning"])
def test_smooth_start_starts_the_whole_twist_from_rest(shot: str) -> None:
    """With a smooth start the first step does not jump, secondary costs and feed-forward
    included (they used to start at full speed)."""
    data = yaml.safe_load((ROOT / "shots" / f"{shot}.yaml").read_text(encoding="utf-8"))
    data.setdefault("control", {})["smooth_start"] = 4.0
    traj = simulate(compile_shot(load_shot_data(data, name=shot, base=ROOT / "shots")))
    first = motion_summary(traj)["first_step_speed"]
    assert first["linear"] <= 0.05 and first["angular"] <= 3.0
    assert np.all(np.isfinite(traj.v))


def test_summary_and_cli_report_the_motion(tmp_path: Path) -> None:
    out = tmp_path / "out"
    shot = ROOT / "tests" / "cli" / "data" / "tiny.yaml"
    result = CliRunner().invoke(make_app(), ["render", str(shot), "--no-frames", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert ", motion: acceleration <= " in result.stdout and "chatter 0/s" in result.stdout
    data = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    motion = data["motion"]
    assert set(motion) >= {"acc_linear", "acc_angular", "jerk_linear", "jerk_angular"}
    assert motion["units"]["acc_angular"] == "deg/s^2"
    assert motion["chatter"]["per_s"] == 0.0
    header = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    assert {
        f"metric:{k}" for k in ("acc_linear", "acc_angular", "jerk_linear", "jerk_angular")
    } <= set(header)
    assert (out / "plots" / "motion.png").is_file()
    assert not list((out / "plots").glob("metric_acc_*.png"))  # drawn together, once


@pytest.mark.slow
def test_a_run_stopped_by_error_below_is_converged() -> None:
    """The stop threshold and the converged test agree."""
    data = yaml.safe_load((ROOT / "shots" / "positioning.yaml").read_text(encoding="utf-8"))
    data["stop"] = {"error_below": 0.05, "converged_below": 1e-6}
    traj = simulate(compile_shot(load_shot_data(data, name="early", base=ROOT / "shots")))
    final = float(np.linalg.norm(traj.e[-1]))
    assert 1e-6 < final < 0.05 and traj.n < 601
    assert traj.converged


def test_jerk_after_start_leaves_out_the_first_fifth_of_a_second(base: Trajectory) -> None:
    """A jolt at 0.1 s (the acceleration jumps 0 -> 2 m/s^2) and a constant acceleration
    after it: the whole-shot jerk sees the jolt (2 / dt m/s^3), the jerk after 0.2 s none;
    a second jolt at 0.5 s is seen by both, at the same size."""
    n, dt = 80, base.dt
    t = np.arange(n) * dt
    acc = np.where(t >= 0.1 - 1e-9, 2.0, 0.0) + np.where(t >= 0.5 - 1e-9, 1.0, 0.0)
    vel = np.concatenate([[0.0], np.cumsum(acc[:-1]) * dt])
    x = np.concatenate([[0.0], np.cumsum(vel[:-1]) * dt])
    T = np.array([pose_from(np.eye(3), np.array([xi, 0.0, 0.0])) for xi in x])
    s = motion_summary(_with_path(base, T))
    assert s["jerk_linear"]["max"] == pytest.approx(2.0 / dt, rel=1e-6)
    assert s["jerk_linear"]["max_after_start"] == pytest.approx(1.0 / dt, rel=1e-6)
    # without the second jolt nothing is left after the start
    acc1 = np.where(t >= 0.1 - 1e-9, 2.0, 0.0)
    vel1 = np.concatenate([[0.0], np.cumsum(acc1[:-1]) * dt])
    x1 = np.concatenate([[0.0], np.cumsum(vel1[:-1]) * dt])
    T1 = np.array([pose_from(np.eye(3), np.array([xi, 0.0, 0.0])) for xi in x1])
    m = motion_metrics(_with_path(base, T1))
    assert jerk_after(m["jerk_linear"], t) == pytest.approx(0.0, abs=1e-6)
    assert jerk_after(m["jerk_linear"], t, 0.0) == pytest.approx(2.0 / dt, rel=1e-6)
    # the rule: a step's jerk reads the poses k-2 .. k+1, all of them at t >= 0.2
    spike = np.zeros(n)
    k = round(JERK_SETTLE / dt)
    spike[k + 1] = 5.0
    assert jerk_after(spike, t) == 0.0
    spike[k + 2] = 7.0
    assert jerk_after(spike, t) == 7.0
    assert jerk_after(np.full(2, np.nan), t[:2]) is None


def _rolled(psi_deg: np.ndarray, pitch_deg: float = 0.0) -> np.ndarray:
    """Poses (n, 4, 4) of a camera looking along +y (x right, y down), pitched up by
    ``pitch_deg`` then rolled by ``psi_deg`` about its optical axis."""
    level = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # columns x, y, z
    pitch = so3_exp(np.array([math.radians(pitch_deg), 0.0, 0.0]))
    out = []
    for p in psi_deg:
        roll = so3_exp(np.array([0.0, 0.0, math.radians(p)]))  # about the camera's z
        out.append(pose_from(pitch @ level @ roll, np.zeros(3)))
    return np.array(out)


def test_roll_is_the_rotation_about_the_optical_axis_in_degrees(base: Trajectory) -> None:
    """A camera rolled by a known angle (looking level, and pitched 40 degrees up) reads
    that angle; against a target the figure is the wrapped difference; near vertical the
    roll is not defined and reads 0."""
    psi = np.array([0.0, 3.0, -12.5, 45.0, 170.0, -179.0])
    for pitch in (0.0, 40.0, -30.0):
        r = roll_metrics(_with_path(base, _rolled(psi, pitch)))
        np.testing.assert_allclose(r, psi, atol=1e-9)
    np.testing.assert_allclose(
        roll_error(psi, 178.0), [178.0, 175.0, 169.5, 133.0, 8.0, 3.0], atol=1e-9
    )
    np.testing.assert_allclose(roll_error(psi, None), np.abs(psi))
    looking_up = roll_metrics(_with_path(base, _rolled(np.array([30.0]), 87.0)))
    assert looking_up[0] == 0.0
    s = motion_summary(_with_path(base, _rolled(np.linspace(0.0, 3.0, 20))), horizon=0.0)
    assert s["roll"] == {"max": pytest.approx(3.0), "target": 0.0, "units": "deg"}
    dutch = motion_summary(_with_path(base, _rolled(np.full(20, 12.0))), horizon=10.0)
    assert dutch["roll"]["max"] == pytest.approx(2.0)
