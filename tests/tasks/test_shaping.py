"""Command shaping under a jerk bound (shotkit/tasks/shaping.py): the follower alone, and
the law in the loop against the greedy one it replaces."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.shaping import RESPONSE, SHARE, shaped, shaped_blocks

ROOT = Path(__file__).resolve().parents[2]
A_LIN, J_LIN = 3.0, 20.0  # m/s^2, m/s^3
A_ANG, J_ANG = math.radians(180.0), math.radians(1500.0)  # rad/s^2, rad/s^3
BOUNDS = ControlSettings(
    solver="qp",
    max_linear_accel=A_LIN,
    max_angular_accel=A_ANG,
    max_linear_jerk=J_LIN,
    max_angular_jerk=J_ANG,
)


def _follow(v_des: np.ndarray, dt: float, settings: ControlSettings = BOUNDS) -> np.ndarray:
    """The shaped twists (n, 6) following ``v_des`` (n, 6) from rest, with the law's own
    bookkeeping: the two previous twists and the two previous desired ones."""
    out = np.zeros_like(v_des)
    v1 = v2 = d1 = d2 = None
    for k, vd in enumerate(v_des):
        out[k] = shaped(vd, v1, v2, settings, dt, d1, d2)
        v2, v1, d2, d1 = v1, out[k], d1, vd
    return out


def _rates(v: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Acceleration and jerk (n, 6) of a twist sequence that starts at rest."""
    a = np.diff(np.vstack([np.zeros((2, 6)), v]), axis=0) / dt
    return a[1:], np.diff(a, axis=0) / dt


@pytest.mark.parametrize("dt", [0.01, 0.02, 0.04])
def test_a_step_becomes_an_s_curve_inside_the_bounds(dt):
    """A step of the desired twist (0.5 m/s, 0.3 rad/s along one axis each): reached with
    the acceleration and jerk within ``SHARE`` of their bounds, without overshoot (the
    greedy law overshot and rang), and held once reached."""
    n = round(3.0 / dt)
    v_des = np.tile([0.5, 0.0, 0.0, 0.0, 0.3, 0.0], (n, 1))
    v = _follow(v_des, dt)
    a, j = _rates(v, dt)
    assert np.linalg.norm(a[:, :3], axis=1).max() <= SHARE * A_LIN + 1e-12
    assert np.linalg.norm(a[:, 3:], axis=1).max() <= SHARE * A_ANG + 1e-12
    assert np.linalg.norm(j[:, :3], axis=1).max() <= SHARE * J_LIN + 1e-9
    assert np.linalg.norm(j[:, 3:], axis=1).max() <= SHARE * J_ANG + 1e-9
    assert np.all(np.diff(v[:, 0]) >= -1e-12) and np.all(np.diff(v[:, 4]) >= -1e-12)
    assert v[:, 0].max() <= 0.5 * (1 + 1e-3) and v[:, 4].max() <= 0.3 * (1 + 1e-3)
    np.testing.assert_allclose(v[-1], v_des[-1], atol=1e-6)
    # no twist leaks into the axes the step does not ask for
    assert np.abs(v[:, [1, 2, 3, 5]]).max() == 0.0


def test_a_ramp_is_followed_without_lag():
    """A desired twist that ramps at 1 m/s^2 (inside the bound) is followed with no
    steady lag: the rate and its change are fed forward (a second-order filter without
    them lags a ramp by ``2 r / w``: here 0.15 m/s)."""
    dt = 0.01
    t = np.arange(400) * dt
    v_des = np.zeros((t.size, 6))
    v_des[:, 0] = np.minimum(t, 2.0) * 1.0
    v = _follow(v_des, dt)
    late = (t > 1.5) & (t < 2.0)
    assert np.abs(v[late, 0] - v_des[late, 0]).max() < 1e-6
    omega = min(RESPONSE * SHARE * J_LIN / (SHARE * A_LIN), 0.5 / dt)
    assert 2.0 * 1.0 / omega > 0.1  # what the lag would have been


def test_a_block_is_shaped_only_under_its_jerk_and_acceleration_bounds():
    """A jerk bound alone (no acceleration bound) leaves that block to the greedy law,
    and ``shaping=False`` leaves both."""
    assert shaped_blocks(BOUNDS) == (True, True)
    assert shaped_blocks(replace(BOUNDS, max_angular_accel=None)) == (True, False)
    assert shaped_blocks(replace(BOUNDS, max_linear_jerk=None)) == (False, True)
    assert shaped_blocks(replace(BOUNDS, shaping=False)) == (False, False)
    vd = np.array([1.0, 0.0, 0.0, 0.5, 0.0, 0.0])
    out = shaped(vd, None, None, replace(BOUNDS, max_angular_accel=None), 0.02)
    assert out[3] == 0.5  # the rotation as desired
    assert 0.0 < out[0] <= SHARE * J_LIN * 0.02**2 + 1e-15  # the translation from rest


def _reversals(v: np.ndarray, dt: float) -> list[int]:
    """Sign reversals of each twist component's acceleration above 0.2 m/s^2 (linear) or
    0.02 rad/s^2 (angular): a camera that speeds up and slows down once has 1, one that
    rings at the jerk bound a dozen."""
    a = np.diff(v, axis=0) / dt
    out = []
    for j in range(6):
        x = a[:, j]
        s = np.sign(np.where(np.abs(x) > (0.2 if j < 3 else 0.02), x, 0.0))
        s = s[s != 0]
        out.append(int(np.count_nonzero(np.diff(s))))
    return out


@pytest.mark.slow
def test_apex_no_longer_rings():
    """``apex`` (two heads on the thirds, a static scene) under the cinematic bounds:
    the greedy law rang against its jerk rows (9-16 acceleration reversals per axis in
    3 s, 3 Hz); the shaped law speeds up and slows down once per axis."""
    plan = compile_shot(load_shot(ROOT / "shots" / "apex.yaml"))
    plan = replace(plan, stop=replace(plan.stop, duration=3.0))
    assert all(shaped_blocks(plan.control))
    greedy = simulate(replace(plan, control=replace(plan.control, shaping=False)))
    smooth = simulate(plan)
    assert min(_reversals(greedy.v, plan.dt)) > 4
    assert max(_reversals(smooth.v, plan.dt)) <= 1
    assert np.linalg.norm(smooth.e[-1]) < 0.05 * np.linalg.norm(smooth.e[0])
