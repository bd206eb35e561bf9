"""Fixtures of the lighting tests: the light_sphere geometry, poses, reference maths.

Tests marked ``@pytest.mark.render`` need an OpenGL context: one probe per session
decides, and they are skipped with the probe's reason when no context can be made.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.rotations import look_at

ROOT = Path(__file__).resolve().parents[2]
#: The light_sphere scene: ball of radius 0.3 at (0, 0, 1), light at (3.5, 0, 1).
CENTRE = np.array([0.0, 0.0, 1.0])
RADIUS = 0.3
LIGHT = np.array([3.5, 0.0, 1.0])
CAMERA = PinholeCamera.from_fov(50.0, 640, 480)


def orbit_pose(azimuth_deg: float, distance: float = 2.5, height: float = 1.3) -> np.ndarray:
    """Camera ``distance`` from the ball at ``azimuth_deg`` from the ball-light axis (+x),
    looking at a point slightly off the ball's centre (a generic view)."""
    a = np.radians(azimuth_deg)
    eye = np.array([distance * np.cos(a), distance * np.sin(a), height])
    return look_at(eye, np.array([0.05, 0.02, 1.0]), np.array([0.0, 0.0, 1.0]))


@pytest.fixture
def make_orbit_pose() -> Callable[..., np.ndarray]:
    return orbit_pose


def fibonacci_sphere(n: int) -> np.ndarray:
    """``n`` nearly uniform unit vectors (n, 3) (equal areas 4 pi / n)."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    phi = np.pi * (1.0 + 5.0**0.5) * k
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], 1)


_DIRS = fibonacci_sphere(200_000)


def continuous_mean_intensity(
    T_wc: np.ndarray, albedo: float = 0.8, ambient: float = 0.02
) -> float:
    """The FakeSensor's mean intensity with infinitely many pixels: an integral.

    A surface element ``dS`` at ``P`` (camera frame, distance ``r``, unit normal ``n``)
    covers ``dA = (-n . P / r) / r^2 / (Z / r)^3 dS`` of the normalized image plane
    (solid angle over cos^3 of the off-axis angle); visible where ``-n . P > 0``. So
    ``mean = int I dA / int dA`` over the sphere, by quadrature on 200 000 points.
    """
    T_cw = se3.inv(T_wc)
    n_w = _DIRS
    P_w = CENTRE + RADIUS * n_w
    P = P_w @ T_cw[:3, :3].T + T_cw[:3, 3]
    n = n_w @ T_cw[:3, :3].T
    r = np.linalg.norm(P, axis=1)
    facing = -(n * P).sum(1) / r
    w = np.where(facing > 0, facing * r / P[:, 2] ** 3, 0.0)
    to_l = LIGHT - P_w
    nl = (n_w * to_l).sum(1) / np.linalg.norm(to_l, axis=1)
    intensity = ambient + albedo * np.maximum(nl, 0.0)
    return float((w * intensity).sum() / w.sum())


@pytest.fixture
def continuous_h() -> Callable[[np.ndarray], float]:
    """``h(T_wc) = -mean`` of the analytic sphere, without pixels."""
    return lambda T: -continuous_mean_intensity(T)
