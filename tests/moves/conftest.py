"""Helpers of the camera-move tests: step contexts and finite-difference gradients."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.scene.world import World
from shotkit.tasks.secondary import StepContext

CAMERA = PinholeCamera.from_fov(60.0, 640, 480)
EPS = 1e-6


def ctx_at(T_wc: np.ndarray, world: World | None = None, t: float = 0.0) -> StepContext:
    return StepContext(t, T_wc, world if world is not None else World({}), CAMERA)


def fd_gradient(cost: Any, T_wc: np.ndarray, world: World, t: float = 0.0) -> np.ndarray:
    """``g_i = d h(T_wc @ exp(eps e_i)) / d eps`` by central differences."""
    g = np.zeros(6)
    for i in range(6):
        d = np.zeros(6)
        d[i] = EPS
        hp = cost.evaluate(ctx_at(T_wc @ se3.exp(d), world, t)).value
        hm = cost.evaluate(ctx_at(T_wc @ se3.exp(-d), world, t)).value
        g[i] = (hp - hm) / (2.0 * EPS)
    return g


def fd_rate(cost: Any, T_wc: np.ndarray, world: World, t: float, h: float = 1e-6) -> np.ndarray:
    """Explicit time derivative of the gradient (camera held still), central differences."""
    gp = cost.evaluate(ctx_at(T_wc, world, t + h)).gradient
    gm = cost.evaluate(ctx_at(T_wc, world, t - h)).gradient
    return (gp - gm) / (2.0 * h)


def fd_velocity(position: Callable[[float], np.ndarray], t: float, h: float = 1e-6) -> np.ndarray:
    return (position(t + h) - position(t - h)) / (2.0 * h)


@pytest.fixture
def ctx() -> Callable[..., StepContext]:
    """Factory: ``ctx(T_wc, world=None, t=0.0) -> StepContext``."""
    return ctx_at


@pytest.fixture
def grad_fd() -> Callable[..., np.ndarray]:
    """Factory: ``grad_fd(cost, T_wc, world, t=0.0) -> (6,)``."""
    return fd_gradient


@pytest.fixture
def rate_fd() -> Callable[..., np.ndarray]:
    """Factory: ``rate_fd(cost, T_wc, world, t) -> (6,)``."""
    return fd_rate


@pytest.fixture
def vel_fd() -> Callable[..., np.ndarray]:
    """Factory: ``vel_fd(position_fn, t) -> (3,)``."""
    return fd_velocity
