"""Fixtures of the rendered-frames tier.

Tests marked ``@pytest.mark.render`` need an OpenGL context: one probe per session
decides, and they are skipped with the probe's reason when no context can be made.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.trajectory import Trajectory


def pose(p: tuple[float, float, float] | np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def integrated_trajectory(T_wc0: np.ndarray, v: np.ndarray, dt: float) -> Trajectory:
    """A Trajectory of N = len(v) steps integrated exactly: ``T[i+1] = T[i] exp(v[i] dt)``."""
    v = np.asarray(v, dtype=np.float64)
    n = v.shape[0]
    T = np.empty((n, 4, 4))
    T[0] = T_wc0
    for i in range(n - 1):
        T[i + 1] = T[i] @ se3.exp(v[i] * dt)
    z = np.zeros((n, 0))
    return Trajectory(
        name="hand",
        dt=dt,
        t=np.arange(n) * dt,
        T_wc=T,
        s=z,
        s_star=z,
        e=z,
        v=v,
        lam=np.zeros(n),
        rank=np.zeros(n, dtype=np.int64),
        cond=np.zeros(n),
        labels=(),
        costs={},
        metrics={},
        image_points=np.zeros((n, 0, 2)),
        image_points_star=np.zeros((n, 0, 2)),
        image_labels=(),
        intrinsics=np.zeros(6),
    )


@pytest.fixture
def make_pose() -> Callable[..., np.ndarray]:
    """Factory: ``make_pose((x, y, z)) -> (4, 4)`` translation."""
    return pose


@pytest.fixture
def make_trajectory() -> Callable[..., Trajectory]:
    """Factory: ``make_trajectory(T_wc0, v (N, 6), dt) -> Trajectory``."""
    return integrated_trajectory
