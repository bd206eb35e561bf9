"""Shared helpers of the constraint tests: scenes, contexts, finite differences.

The step context gains the camera's previous twist ``v_prev`` here (a subclass), the
field this package asks ``shotkit.tasks.secondary.StepContext`` to grow.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Twist
from shotkit.tasks.secondary import StepContext

CAMERA = PinholeCamera.from_fov(60.0, 640, 480)
EPS = 1e-6


@dataclass(frozen=True)
class Ctx(StepContext):
    """StepContext with the proposed ``v_prev`` field (camera twist, camera frame)."""

    v_prev: Twist | None = None


def ctx(T_wc, world, t=0.0, v_prev=None):
    return Ctx(t, np.asarray(T_wc, dtype=np.float64), world, CAMERA, None, v_prev)


def fd_gradient(cost, T_wc, world, t=0.0, eps=EPS, v_prev=None):
    """Central differences of ``h`` along the six camera-frame twist axes."""
    g = np.zeros(6)
    for i in range(6):
        d = np.zeros(6)
        d[i] = eps
        hp = cost.evaluate(ctx(T_wc @ se3.exp(d), world, t, v_prev)).value
        hm = cost.evaluate(ctx(T_wc @ se3.exp(-d), world, t, v_prev)).value
        g[i] = (hp - hm) / (2.0 * eps)
    return g


@pytest.fixture
def cx():
    return SimpleNamespace(ctx=ctx, fd_gradient=fd_gradient, camera=CAMERA, Ctx=Ctx)
