"""The horizon band (``control.horizon``): its roll-rate row by finite differences, and
the roll measured from simulated camera poses (level, Dutch, locked roll, near vertical).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, describe, load_shot_data, simulate
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at
from shotkit.moves.horizon import (
    HORIZON_BAND,
    NEAR_VERTICAL,
    HorizonBand,
    horizon_roll,
    roll_rate_row,
    wrap_angle,
)
from shotkit.tasks.qp import HORIZON
from shotkit.trajectory import Trajectory

BAND_DEG = math.degrees(HORIZON_BAND)


def _rolled(T_wc: np.ndarray, phi: float) -> np.ndarray:
    """``T_wc`` turned by ``phi`` (rad) about its optical axis."""
    return T_wc @ se3.exp(np.array([0.0, 0.0, 0.0, 0.0, 0.0, phi]))


def test_roll_rate_row_matches_finite_differences(rng, make_random_pose):
    """``d psi / dt = G v`` under ``T <- T exp(v dt)``: central differences over random
    poses and twists (translations included), away from the vertical."""
    h = 1e-6
    seen = 0
    for _ in range(200):
        T = make_random_pose(rng, scale=2.0)
        v = rng.normal(size=6)
        G = roll_rate_row(T)
        if G is None:
            assert 1.0 - T[2, 2] ** 2 < NEAR_VERTICAL
            continue
        fd = wrap_angle(horizon_roll(T @ se3.exp(h * v)) - horizon_roll(T @ se3.exp(-h * v)))
        assert fd / (2.0 * h) == pytest.approx(float(G @ v), rel=1e-5, abs=1e-6)
        seen += 1
    assert seen > 180


def test_the_rows_of_a_band(ctx):
    """Level camera pitched down, rolled 2 degrees: the upper row asks the roll to fall
    at ``k (|e| - b)`` at least; inside the band both bounds are positive."""
    level = look_at([3.0, -2.0, 1.5], [0.0, 0.0, 0.5])
    q = HorizonBand().inequalities(ctx(_rolled(level, math.radians(2.0))))
    assert q.category == HORIZON and q.G.shape == (2, 6)
    np.testing.assert_allclose(q.G[0, :3], 0.0)
    np.testing.assert_allclose(q.upper, [math.radians(0.5 - 2.0), math.radians(0.5 + 2.0)])
    inside = HorizonBand().inequalities(ctx(_rolled(level, math.radians(0.2))))
    assert np.all(inside.upper > 0.0)
    dutch = HorizonBand(math.radians(12.0)).inequalities(ctx(_rolled(level, math.radians(12.0))))
    np.testing.assert_allclose(dutch.upper, [HORIZON_BAND, HORIZON_BAND])


def test_near_vertical_gives_no_rows_and_a_finite_roll(ctx):
    for tilt in (0.0, 3.0, 4.9):  # degrees off straight down
        a = math.radians(tilt)
        T = look_at([0.0, 0.0, 5.0], [5.0 * math.tan(a), 0.0, 0.0], up=[0.0, 1.0, 0.0])
        band = HorizonBand()
        assert band.inequalities(ctx(T)).G.shape == (0, 6)
        assert band.metrics(ctx(T)) == {"roll_deg": 0.0}
    T = look_at([0.0, 0.0, 5.0], [5.0 * math.tan(math.radians(6.0)), 0.0, 0.0])
    assert HorizonBand().inequalities(ctx(T)).G.shape == (2, 6)


def test_locked_roll_looking_horizontally(ctx):
    """``wz`` locked and a horizontal optical axis: no free axis turns the roll. A row
    that holds anyway is kept, one that never could is dropped."""
    level = look_at([0.0, -4.0, 1.0], [0.0, 0.0, 1.0])
    locked = HorizonBand(free_axes=(True,) * 5 + (False,))
    q = locked.inequalities(ctx(_rolled(level, math.radians(10.0))))
    assert q.G.shape == (1, 6) and q.upper[0] > 0.0  # only the row with a bound >= 0
    assert locked.inequalities(ctx(level)).G.shape == (2, 6)
    pitched = look_at([0.0, -4.0, 3.0], [0.0, 0.0, 1.0])  # wx, wy do turn the roll
    assert locked.inequalities(ctx(_rolled(pitched, math.radians(10.0)))).G.shape == (2, 6)


# ----------------------------------------------------------------------------- closed loop


def _shot(
    control: dict[str, Any],
    *,
    up: tuple[float, float, float] = (0.0, 0.0, 1.0),
    position: tuple[float, float, float] = (0.0, -4.0, 2.2),
    duration: float = 8.0,
) -> dict[str, Any]:
    """A walker crossing the frame, kept at its centre by a point task (2 rows: the
    roll is in the null space, nothing but the band holds it)."""
    return {
        "name": "horizon",
        "scene": {"objects": [{"name": "walker", "shape": {"kind": "sphere", "radius": 0.1},
                               "pose": {"position": [-1.5, 0, 1.0]},
                               "motion": {"kind": "line", "direction": [1, 0, 0],
                                          "speed": 0.4}}]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": list(position),
                   "look_at": [-1.5, 0, 1.0], "up": list(up)},
        "timing": {"duration": duration, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "walker", "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"gain": 1.5, "feedforward": 1.0, "max_linear_accel": 3.0,
                    "max_angular_accel": 180, **control},
    }  # fmt: skip


def _roll_deg(traj: Trajectory, target_deg: float = 0.0) -> np.ndarray:
    """``wrap(psi - target)`` (degrees) of every step, from the camera poses."""
    target = math.radians(target_deg)
    return np.array([math.degrees(wrap_angle(horizon_roll(T) - target)) for T in traj.T_wc])


def _tilted_up(deg: float) -> tuple[float, float, float]:
    """An ``up`` that rolls a camera looking along +y by about ``deg`` degrees."""
    a = math.radians(deg)
    return (math.sin(a), 0.0, math.cos(a))


def test_a_rolled_start_comes_back_within_the_band_and_stays():
    """Started rolled 10 degrees: the band brings it back (the rows are a damper at
    1/s, so it closes in exponentially) and it stays within 0.5 degrees after it
    enters; without the band it is still off by more than 1.5 degrees after 6 s."""
    traj = simulate(compile_shot(load_shot_data(_shot({"horizon": "level"}, up=_tilted_up(10)))))
    roll = _roll_deg(traj)
    assert abs(roll[0]) > 9.0
    tol = 0.05
    inside = np.flatnonzero(np.abs(roll) <= BAND_DEG + tol)
    assert inside.size and traj.t[inside[0]] < 6.0
    assert np.abs(roll[inside[0] :]).max() <= BAND_DEG + tol
    assert np.all(np.abs(np.diff(np.abs(roll[: inside[0]]))) < 0.5)  # no jump: a damper
    np.testing.assert_allclose(
        traj.metrics["roll_deg"], [math.degrees(horizon_roll(T)) for T in traj.T_wc]
    )
    # Without the band: horizon free explicitly (the cinematic profile's default is level).
    free = simulate(compile_shot(load_shot_data(_shot({"horizon": "free"}, up=_tilted_up(10)))))
    assert np.abs(_roll_deg(free)[free.t > 6.0]).max() > BAND_DEG + 1.0
    assert "roll_deg" not in free.metrics


def test_a_dutch_angle_is_held():
    """``horizon: 12``: started at the Dutch angle, the camera pans after the walker
    (pitched down, a pan alone would turn the roll) and holds 12 +- 0.5 degrees."""
    held = simulate(compile_shot(load_shot_data(_shot({"horizon": 12.0}, up=_tilted_up(12)))))
    assert _roll_deg(held, 12.0)[0] == pytest.approx(0.0, abs=0.1)
    assert np.abs(_roll_deg(held, 12.0)).max() <= BAND_DEG + 1e-3
    assert np.abs(held.error_norm[-1]) < 1e-2  # and the walker is still framed
    # Without the band: horizon free explicitly (the cinematic profile's default is level).
    drift = simulate(compile_shot(load_shot_data(_shot({"horizon": "free"}, up=_tilted_up(12)))))
    assert np.abs(_roll_deg(drift, 12.0)).max() > BAND_DEG + 0.2


def test_a_locked_roll_levels_through_pan_and_tilt():
    """``lock: [wz]``: a pitched camera rolled 10 degrees levels with the other axes (the
    roll rate is ``G_free v``, ``G`` has wx and wy parts when pitched); wz stays 0."""
    data = _shot({"horizon": "level", "lock": ["wz"]}, up=_tilted_up(10), position=(0, -3, 3.5))
    traj = simulate(compile_shot(load_shot_data(data)))
    assert np.all(traj.v[:, 5] == 0.0)
    roll = _roll_deg(traj)
    assert abs(roll[0]) > 8.0
    assert np.abs(roll[traj.t > 7.0]).max() <= BAND_DEG + 0.1
    # looking horizontally nothing free turns the roll: the rows give way, no NaN
    data = _shot({"horizon": "level", "lock": ["wz"]}, up=_tilted_up(10), position=(-1.5, -4, 1))
    data["scene"]["objects"][0]["motion"]["speed"] = 0.0
    still = simulate(compile_shot(load_shot_data(data)))
    assert np.all(np.isfinite(still.v)) and np.all(still.v[:, 5] == 0.0)
    assert np.abs(_roll_deg(still)).min() > 9.0


def test_looking_straight_down_runs_without_rows():
    data = _shot({"horizon": "level"}, position=(-1.5, 0.0, 5.0), up=(0.0, 1.0, 0.0))
    data["scene"]["objects"][0]["motion"]["speed"] = 0.01
    plan = compile_shot(load_shot_data(data))
    traj = simulate(plan)
    assert np.all(np.isfinite(traj.T_wc)) and np.all(np.isfinite(traj.v))
    np.testing.assert_array_equal(traj.metrics["roll_deg"], 0.0)
    assert not np.any(traj.metrics["qp_active"].astype(int) & HORIZON)


def test_the_band_is_a_row_source_not_a_cost():
    plan = compile_shot(load_shot_data(_shot({"horizon": -5.0})))
    assert plan.secondary == ()
    (band,) = plan.rows
    assert isinstance(band, HorizonBand) and band.target == pytest.approx(math.radians(-5.0))
    assert describe(plan)["row_sources"] == [{"name": "horizon", "kind": "HorizonBand"}]
    # The cinematic profile's default is a level band; the paper profile has none.
    (level,) = compile_shot(load_shot_data(_shot({}))).rows
    assert isinstance(level, HorizonBand) and level.target == 0.0
    assert compile_shot(load_shot_data(_shot({"profile": "paper", "solver": "qp"}))).rows == ()
    assert compile_shot(load_shot_data(_shot({"horizon": "free"}))).rows == ()
