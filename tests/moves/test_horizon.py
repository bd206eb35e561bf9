"""LevelHorizon: gradient vs finite differences, values and roll at known poses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at
from shotkit.moves.horizon import LevelHorizon, horizon_roll
from shotkit.scene.world import World


def _rolled(T_wc: np.ndarray, phi: float) -> np.ndarray:
    """``T_wc`` turned by ``phi`` about its optical axis (camera +z)."""
    return T_wc @ se3.exp(np.array([0.0, 0.0, 0.0, 0.0, 0.0, phi]))


def test_gradient_matches_finite_differences(rng, make_random_pose, ctx, grad_fd):
    cost = LevelHorizon()
    for _ in range(40):
        T_wc = make_random_pose(rng, scale=2.0)
        ev = cost.evaluate(ctx(T_wc))
        np.testing.assert_allclose(
            ev.gradient, grad_fd(cost, T_wc, World({})), rtol=1e-6, atol=1e-9
        )
        np.testing.assert_array_equal(ev.gradient[:4], np.zeros(4))  # no translation, no tilt
        x_c = T_wc[:3, 0]
        assert ev.value == pytest.approx(0.5 * x_c[2] ** 2, rel=1e-14, abs=1e-300)


@pytest.mark.parametrize("phi", [0.0, 0.3, -0.7, 1.2, 2.5, -3.0])
def test_roll_and_value_of_a_rolled_camera(ctx, phi):
    level = look_at([3.0, -2.0, 1.5], [0.0, 0.0, 0.5])  # pitched down
    rho = math.sqrt(1.0 - level[2, 2] ** 2)  # norm of (u_x, u_y), u = world up in the camera
    T_wc = _rolled(level, phi)
    ev = LevelHorizon().evaluate(ctx(T_wc))
    assert ev.metrics is not None
    assert ev.metrics["horizon_roll"] == pytest.approx(phi, abs=1e-12)
    assert horizon_roll(T_wc) == pytest.approx(phi, abs=1e-12)
    assert ev.value == pytest.approx(0.5 * (rho * math.sin(phi)) ** 2, abs=1e-15)


def test_level_camera_is_a_minimum(ctx):
    level = look_at([3.0, -2.0, 1.5], [0.0, 0.0, 0.5])
    ev = LevelHorizon().evaluate(ctx(level))
    assert ev.value == pytest.approx(0.0, abs=1e-30)
    np.testing.assert_allclose(ev.gradient, 0.0, atol=1e-16)
    # a small positive roll: the gradient's wz component pushes it back (descent: -g)
    ev = LevelHorizon().evaluate(ctx(_rolled(level, 0.1)))
    assert ev.gradient[5] > 0.0


def test_upside_down_is_level_too(ctx):
    T_wc = _rolled(look_at([3.0, -2.0, 1.5], [0.0, 0.0, 0.5]), math.pi)
    ev = LevelHorizon().evaluate(ctx(T_wc))
    assert ev.value == pytest.approx(0.0, abs=1e-30)
    assert abs(ev.metrics["horizon_roll"]) == pytest.approx(math.pi)  # type: ignore[index]


def test_vertical_optical_axis(ctx):
    T_wc = look_at([0.0, 0.0, 2.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    for phi in (0.0, 0.8):
        ev = LevelHorizon().evaluate(ctx(_rolled(T_wc, phi)))
        assert ev.value == pytest.approx(0.0, abs=1e-30)
        np.testing.assert_allclose(ev.gradient, 0.0, atol=1e-15)
        assert ev.metrics == {"horizon_roll": 0.0}
