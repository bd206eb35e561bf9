"""The jerk bound as hard rows of the ``qp`` solver: what the rows promise, what a
simulated camera does under them, and that with the jerk off nothing changes."""

from __future__ import annotations

import copy
import hashlib
import itertools
import math
import sys
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data
from shotkit.geometry.so3 import so3_exp, so3_log
from shotkit.scene.motion import LinePath
from shotkit.sim.motion import motion_summary
from shotkit.sim.simulate import simulate
from shotkit.tasks import qp
from shotkit.tasks.control import ControlSettings, LawState
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.qp import (
    ACCELERATION,
    BACKENDS,
    JERK,
    VELOCITY,
    _bounds,
    bound_rows,
    left_jacobian,
)
from shotkit.tasks.shaping import SHARE
from shotkit.tasks.zoom import ZoomSettings
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[2]
LOCKS = [
    (True,) * 6,
    (True, False, True, True, True, False),  # corridor: vy, wz locked
    (False, False, False, True, True, True),  # tripod
    (True, True, True, False, False, False),  # no rotation
]
A_LIN, A_ANG = 3.0, math.radians(180.0)
J_LIN, J_ANG = 20.0, math.radians(1500.0)
SPEED = 0.6


# --------------------------------------------------------------------------- jerk off


def _jerk_off_cases() -> Iterator[tuple[ControlSettings, Any, float, Any]]:
    """Settings, previous twist, dt and zoom bounds of the recorded jerk-off rows."""
    bounds = [
        {"max_linear": 0.7},
        {"max_angular": 1.1},
        {"max_linear_accel": 2.0},
        {"max_angular_accel": math.radians(180)},
        {"max_linear": 0.7, "max_linear_accel": 3.0},
        {"max_linear_accel": 3.0, "max_angular_accel": math.radians(180)},
        {
            "max_linear": 2.0,
            "max_angular": 1.5,
            "max_linear_accel": 3.0,
            "max_angular_accel": math.radians(120),
        },
        {"max_linear": 2.0, "max_angular": 1.5, "max_linear_accel": 3.0},
    ]
    rng = np.random.default_rng(24)
    for free, b, dt in itertools.product(LOCKS, bounds, (0.01, 0.02)):
        s = ControlSettings(free_axes=free, solver="qp", **b)  # type: ignore[arg-type]
        for _ in range(2):
            yield s, rng.normal(size=6) * np.asarray(free), dt, None
    zoom = ZoomSettings(40.0, -0.5, 0.7, 0.3)
    for b in bounds:
        s = ControlSettings(solver="qp", zoom=zoom, **b)  # type: ignore[arg-type]
        yield s, rng.normal(size=7), 0.02, (-0.2, 0.25)
    yield ControlSettings(solver="qp", max_linear=1.0, max_linear_accel=2.0), None, 0.02, None


def _digest(out: tuple[np.ndarray, ...]) -> str:
    h = hashlib.sha256()
    for a in out:
        h.update(f"{a.dtype}{a.shape}".encode())
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]


#: sha256 (first 16 hex digits) of bound_rows(settings, v_prev, dt, zoom_bounds) for each
#: of _jerk_off_cases(), recorded at main (28002fb) before the jerk rows existed.
MAIN_DIGEST = "2ae3f3634597e400"


def test_with_the_jerk_off_the_rows_are_those_of_main():
    """Byte for byte the rows of 28002fb (before the jerk rows), whatever ``v_prev2``."""
    h = hashlib.sha256()
    for s, vp, dt, zb in _jerk_off_cases():
        d = _digest(bound_rows(s, vp, dt, zb))
        h.update(d.encode())
        vp2 = None if vp is None else 0.5 * vp - 0.1
        assert _digest(bound_rows(s, vp, dt, zb, vp2)) == d
        assert _digest(_bounds(s, LawState(zoom_bounds=zb, v_prev=vp, v_prev2=vp2), dt)) == d
    assert h.hexdigest()[:16] == MAIN_DIGEST


def test_the_bounds_are_memoized_only_without_accel_jerk_or_zoom(rng):
    speed = ControlSettings(max_linear=0.7, max_angular=1.1, solver="qp")
    jerk = ControlSettings(max_linear=0.7, max_linear_jerk=J_LIN, solver="qp")
    ang_jerk = ControlSettings(max_angular=1.1, max_angular_jerk=J_ANG, solver="qp")
    v1, v2 = rng.normal(size=6), rng.normal(size=6)
    assert all(
        a is b
        for a, b in zip(
            _bounds(speed, LawState(v_prev=v1), 0.02),
            _bounds(speed, LawState(v_prev=v2), 0.02),
            strict=True,
        )
    )
    for s in (jerk, ang_jerk):
        a, b = _bounds(s, LawState(v_prev=v1, v_prev2=v2), 0.02), bound_rows(s, v1, 0.02, None, v2)
        assert all(x.tobytes() == y.tobytes() for x, y in zip(a, b, strict=True))
        assert (
            _bounds(s, LawState(v_prev=v1, v_prev2=v2), 0.02)[2].tobytes()
            != _bounds(s, LawState(v_prev=v1), 0.02)[2].tobytes()
        )


# --------------------------------------------------------------------------- the rows


def _sample_boundary(G, lo, hi, n, rng, count=12):
    """Points of ``lo <= G x <= hi`` on its boundary, along random directions."""
    for _ in range(count):
        x = BACKENDS["daqp"](1e-6 * np.eye(n), -rng.normal(size=n), G, lo, hi)
        assert x is not None
        yield x


@pytest.mark.parametrize("free", LOCKS)
@pytest.mark.parametrize("accel", [True, False])
def test_the_rows_bound_the_inertial_jerk(rng, free, accel):
    """``lo <= G v <= hi`` implies, with the exact ``V(w dt)`` of the twist itself, an
    inertial second difference ``||V(w dt) v - c_j|| <= J dt^2`` (all linear axes free)
    and ``||w - (2 w1 - E w2)|| <= J_ang dt^2`` on the free angular axes, checked on the
    feasible set's boundary, with the acceleration bounds as before; and as many rows
    (13 + 13) as with the acceleration bounds alone."""
    dt = 0.02
    acc = {"max_linear_accel": A_LIN, "max_angular_accel": A_ANG} if accel else {}
    s = ControlSettings(
        free_axes=free, max_linear_jerk=J_LIN, max_angular_jerk=J_ANG, solver="qp", **acc
    )
    mask = np.asarray(free)
    idx = np.flatnonzero(free)
    for _ in range(6):
        v2 = rng.normal(size=6) * 0.5 * mask
        v1 = v2 + rng.normal(size=6) * 0.02 * mask  # a small change, as the rows allow
        G, lo, hi, cl, ch = bound_rows(s, v1, dt, None, v2)
        assert np.all(lo <= hi)
        assert set(np.unique(np.concatenate([cl, ch]))) <= {ACCELERATION, JERK}
        assert np.any(cl == JERK) and np.any(ch == JERK)
        if accel:
            G_a, *_ = bound_rows(ControlSettings(free_axes=free, solver="qp", **acc), v1, dt)
            assert G.shape == G_a.shape
        w1, w2 = v1[3:], v2[3:]
        E = so3_exp(-w1 * dt)
        c_a = left_jacobian(w1 * dt).T @ v1[:3]
        c_j = 2.0 * c_a - E @ (left_jacobian(w2 * dt).T @ v2[:3])
        w_hat = 2.0 * w1 - E @ w2
        for x in _sample_boundary(G, lo, hi, idx.size, rng):
            v = np.zeros(6)
            v[idx] = x
            w = v[3:]
            assert np.linalg.norm((w - w_hat)[mask[3:]]) <= J_ANG * dt * dt
            if accel:
                assert np.linalg.norm(w - w1) <= A_ANG * dt * (1 + 1e-9)
            if mask[:3].all():
                u = left_jacobian(w * dt) @ v[:3]  # the inertial velocity, this frame
                assert np.linalg.norm(u - c_j) <= J_LIN * dt * dt
                if accel:
                    assert np.linalg.norm(u - c_a) <= A_LIN * dt


def test_viable_speed_rows_keep_the_previous_speed_reachable():
    """At the speed bound along a direction, with no acceleration left, the viable row
    lets the camera hold that speed; below it the speed may grow, never past the bound."""
    s = ControlSettings(
        free_axes=(True, True, True, False, False, False),
        max_linear=1.0,
        max_linear_jerk=J_LIN,
        solver="qp",
    )
    D, sc = qp._block_rows((True, True, True))
    for speed in (0.2, 0.8, 1.0):
        v1 = np.zeros(6)
        v1[0] = speed * sc[0] * D[0, 0]  # along the first direction's x
        G, lo, hi, cl, ch = bound_rows(s, v1, 0.01, None, v1)
        vel = (cl == VELOCITY) & (ch == VELOCITY)
        assert vel.sum() == D.shape[0]
        g1 = G[vel] @ v1[:3]
        assert np.all(g1 <= hi[vel] + 1e-12) and np.all(g1 >= lo[vel] - 1e-12)
        assert np.all(hi[vel] <= sc * 1.0 + 1e-15)


# --------------------------------------------------------------------------- closed loop


def _figures(traj: Trajectory) -> dict[str, float]:
    """Motion figures from the path, as /work/shared/tools/motion_figures.py takes them
    (world-frame finite differences of the centre, angular velocity from successive
    rotations), with the camera at rest before t = 0."""
    dt = traj.dt
    P = traj.T_wc[:, :3, 3]
    R = traj.T_wc[:, :3, :3]
    vel = np.diff(P, axis=0) / dt
    om = np.array([R[k] @ so3_log(R[k].T @ R[k + 1]) for k in range(len(R) - 1)]) / dt
    rest = np.zeros((2, 3))
    vel, om = np.vstack([rest, vel]), np.vstack([rest, om])
    acc, aacc = np.diff(vel, axis=0) / dt, np.diff(om, axis=0) / dt
    return {
        "acc": float(np.linalg.norm(acc, axis=1).max()),
        "angacc": float(np.linalg.norm(aacc, axis=1).max()),
        "jerk": float(np.linalg.norm(np.diff(acc, axis=0), axis=1).max() / dt),
        "angjerk": float(np.linalg.norm(np.diff(aacc, axis=0), axis=1).max() / dt),
        "speed": float(np.linalg.norm(traj.v[:, :3], axis=1).max()),
        "v0": float(np.linalg.norm(vel[2])),
    }


@pytest.fixture
def hard_row_check(monkeypatch):
    """Counts the steps whose hard rows (bound_rows, as qp_law gets them) have no
    solution at all, and those where the jerk rows bind."""
    sim = sys.modules["shotkit.sim.simulate"]
    law = sim.qp_law
    count = {"infeasible": 0, "jerk": 0}

    def checked(levels, settings, dt, state, *args, **kw):
        G, lo, hi, _, _ = bound_rows(settings, state.v_prev, dt, state.zoom_bounds, state.v_prev2)
        n = G.shape[1]
        if G.shape[0] and BACKENDS["daqp"](np.eye(n), np.zeros(n), G, lo, hi) is None:
            count["infeasible"] += 1
        out = law(levels, settings, dt, state, *args, **kw)
        count["jerk"] += bool(out.active & JERK)
        return out

    monkeypatch.setattr(sim, "qp_law", checked)
    return count


def _control(accel: bool, speed: float | None = SPEED) -> ControlSettings:
    acc = {"max_linear_accel": A_LIN, "max_angular_accel": A_ANG} if accel else {}
    return ControlSettings(
        ConstantGain(2.0),
        solver="qp",
        feedforward=1.0,
        max_linear=speed,
        max_linear_jerk=J_LIN,
        max_angular_jerk=J_ANG,
        **acc,  # type: ignore[arg-type]
    )


#: A target that starts walking at t = 0.5 s (0.5 m/s), the camera on target at rest.
WALK = LinePath(np.zeros(3), np.array([1.0, 0.3, 0.0]), 0.5, t_start=0.5)


@pytest.mark.parametrize("shaping", [False, True], ids=["greedy", "shaped"])
@pytest.mark.parametrize("dt", [0.01, 0.02])
@pytest.mark.parametrize("target", ["step", "walking"])
def test_a_chasing_camera_keeps_jerk_accel_and_speed(
    make_positioning_plan, T_desired, hard_row_check, dt, target, shaping
):
    """A step (the classic 0.8 m displacement, up to the speed bound) and a target that
    starts walking: measured jerk, acceleration and speed within the bounds, from rest;
    the greedy law against its jerk rows (which bind), the shaped law (the default) inside
    them, with no velocity reversal."""
    kw: dict[str, Any] = {"T_wc0": T_desired, "motion": WALK} if target == "walking" else {}
    speed = 1.0 if target == "walking" else SPEED  # faster than the target
    control = replace(_control(True, speed), shaping=shaping)
    plan = make_positioning_plan(dt=dt, duration=6.0, control=control, **kw)
    traj = simulate(plan)
    assert np.all(np.isfinite(traj.v)) and np.all(np.isfinite(traj.T_wc))
    f = _figures(traj)
    assert f["jerk"] <= J_LIN
    assert f["angjerk"] <= J_ANG
    assert f["acc"] <= A_LIN * (1 + 1e-6)
    assert f["angacc"] <= A_ANG * (1 + 1e-6)
    assert f["speed"] <= speed * (1 + 1e-12)
    assert f["v0"] <= J_LIN * dt * dt + 1e-12  # from rest: v_{-1} = v_{-2} = 0
    assert hard_row_check["infeasible"] == 0
    if shaping:  # the follower keeps inside the rows: they bind on a few steps at most
        assert hard_row_check["jerk"] < 0.02 * traj.n
        assert motion_summary(traj)["chatter"]["per_s"] == 0.0
    else:
        assert hard_row_check["jerk"] > 0.1 * traj.n  # the rows did bind
    # and the camera still does its job
    e = np.linalg.norm(traj.e, axis=1)
    assert e[-1] < 0.2 * e.max()


@pytest.mark.parametrize("dt", [0.01, 0.02])
def test_a_jerk_bound_without_accel_or_speed_bound(make_positioning_plan, hard_row_check, dt):
    """The jerk alone (no other row): bounded, from rest, never infeasible. (With the
    smooth start: without it the desired twist jumps at t = 0 and a loop whose only
    bound is the jerk can overshoot far.)"""
    control = replace(_control(False, None), gain=ConstantGain(0.5), smooth_start=3.0)
    plan = make_positioning_plan(dt=dt, duration=4.0, control=control)
    traj = simulate(plan)
    f = _figures(traj)
    assert np.all(np.isfinite(traj.v))
    assert f["jerk"] <= J_LIN and f["angjerk"] <= J_ANG
    assert f["v0"] <= J_LIN * dt * dt + 1e-12
    assert hard_row_check["infeasible"] == 0
    assert hard_row_check["jerk"] > 0
    assert np.linalg.norm(traj.e[-1]) < 0.2 * np.linalg.norm(traj.e[0])


def test_the_zoom_keeps_its_history_and_no_jerk_row():
    """With the zoom on, the twist's jerk is bounded (the control vector two steps back
    reaches the rows); the zoom rate has its own row only."""
    data: dict[str, Any] = {
        "name": "zoom_jerk",
        "scene": {
            "objects": [
                {
                    "name": "ball",
                    "shape": {"kind": "sphere", "radius": 0.3},
                    "pose": {"position": [0.5, 0.0, 1.2]},
                }
            ]
        },
        "camera": {"fov": 60, "position": [0.0, -4.0, 1.0], "look_at": [0.0, 0.0, 1.0]},
        "timing": {"duration": 3.0, "dt": 0.02, "fps": 10},
        "task": [
            {
                "kind": "sphere",
                "name": "ball",
                "object": "ball",
                "desired": {"fraction": [[0.5, 0.5]], "size": 0.15},
            }
        ],
        "control": {
            "gain": 2.0,
            "zoom": {"fov": [20, 70]},
            "max_linear_accel": 3.0,
            "max_angular_accel": 180,
            "max_linear_jerk": 20.0,
            "max_angular_jerk": 1500,
        },
    }
    traj = simulate(compile_shot(load_shot_data(copy.deepcopy(data), base=ROOT / "shots")))
    f = _figures(traj)
    assert traj.fov is not None and np.ptp(traj.fov) > 1.0  # the lens did work
    assert f["jerk"] <= J_LIN and f["angjerk"] <= J_ANG
    assert f["v0"] <= J_LIN * 0.02**2 + 1e-12


@pytest.mark.parametrize("dt", [0.01, 0.02])
@pytest.mark.parametrize("shaping", [False, True], ids=["greedy", "shaped"])
def test_the_first_step_from_rest_moves_at_most_j_dt_squared(rng, dt, shaping):
    """From rest (no previous twist: v_{-1} = v_{-2} = 0), whatever the error asks:
    against the jerk rows (greedy), or inside them (shaped: ``SHARE`` of the bound)."""
    s = replace(_control(True, None), smooth_start=None, shaping=shaping)
    L = rng.normal(size=(8, 6))
    e = rng.normal(size=8) * 5.0  # a large error: the unbounded law would jump
    out = qp.qp_law([(L, e, None)], s, dt)
    assert np.all(np.isfinite(out.v))
    share = SHARE if shaping else 1.0
    assert np.linalg.norm(out.v[:3]) <= share * J_LIN * dt * dt + 1e-12
    assert np.linalg.norm(out.v[3:]) <= share * J_ANG * dt * dt + 1e-12
    assert bool(out.active & JERK) != shaping
