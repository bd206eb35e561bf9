"""Where an object faces: ``facing_at`` (its +x made horizontal) and ``facing_rate``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry.so3 import so3_exp as exp_so3
from shotkit.scene.world import BoxShape, SceneObject, facing_at, facing_rate
from tests.conftest import Turning


def _yaw(deg: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = exp_so3(np.array([0.0, 0.0, math.radians(deg)]))
    return T


def _figure(yaw_deg: float = 0.0) -> SceneObject:
    return SceneObject("fig", BoxShape(np.full(3, 0.3)), _yaw(yaw_deg))


def test_facing_is_the_horizontal_local_x_axis():
    np.testing.assert_allclose(facing_at(_figure(), 0.0), [1.0, 0.0, 0.0])
    np.testing.assert_allclose(facing_at(_figure(90.0), 0.0), [0.0, 1.0, 0.0], atol=1e-15)
    T = np.eye(4)
    T[:3, :3] = exp_so3(np.array([0.0, -math.radians(30.0), 0.0]))  # nose tilted up 30 deg
    tilted = SceneObject("t", BoxShape(np.ones(3)), T)
    np.testing.assert_allclose(facing_at(tilted, 0.0), [1.0, 0.0, 0.0], atol=1e-15)
    T[:3, :3] = exp_so3(np.array([0.0, -math.pi / 2, 0.0]))  # +x straight up
    with pytest.raises(ValueError, match="vertical"):
        facing_at(SceneObject("up", BoxShape(np.ones(3)), T), 0.0)


def test_facing_rate_is_the_turn_rate_about_the_vertical():
    assert facing_rate(_figure(30.0), 1.0) == 0.0  # objects do not turn (yet)
    spin = Turning("fig", BoxShape(np.ones(3)), _yaw(20.0), rate=0.7)
    assert facing_rate(spin, 2.0) == pytest.approx(0.7)
    f = [facing_at(spin, t) for t in (1.999, 2.001)]
    psi = [math.atan2(v[1], v[0]) for v in f]
    assert (psi[1] - psi[0]) / 0.002 == pytest.approx(0.7, rel=1e-9)
