"""Hand-made trajectories for the plot tests (no simulation: plots read only a Trajectory)."""

from __future__ import annotations

import struct
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from shotkit.geometry.rotations import look_at
from shotkit.trajectory import ObjectTrack, Trajectory

BOX_CENTRE = np.array([0.0, 0.0, 0.5])
INTRINSICS = np.array([500.0, 500.0, 320.0, 240.0, 640.0, 480.0])


def square(cx: float, cy: float, half_x: float, half_y: float) -> np.ndarray:
    return np.array(
        [
            [cx - half_x, cy - half_y],
            [cx + half_x, cy - half_y],
            [cx + half_x, cy + half_y],
            [cx - half_x, cy + half_y],
        ]
    )


def circle(cx: float, cy: float, r: float, n: int = 24) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.stack([cx + r * np.cos(a), cy + r * np.sin(a)], 1)


def make_trajectory(
    n: int = 60,
    m: int = 4,
    name: str = "circle_box",
    radius: float = 4.0,
    phase: float = 0.0,
    nan_metric: bool = True,
) -> Trajectory:
    """A camera circling a box and looking at it, a ball moving past, a wall, two lights,
    ``m`` image points converging exponentially to their desired positions."""
    dt = 0.05
    t = np.arange(n) * dt
    ang = phase - 0.5 * np.pi + np.linspace(0.0, 0.75 * np.pi, n)
    eyes = np.stack([radius * np.cos(ang), radius * np.sin(ang), np.full(n, 1.5)], 1)
    T_wc = np.array([look_at(eye, BOX_CENTRE) for eye in eyes])

    fractions = np.array([[1 / 3, 1 / 3], [2 / 3, 1 / 3], [2 / 3, 2 / 3], [1 / 3, 2 / 3]])
    fractions = np.vstack([fractions, np.full((max(m - 4, 0), 2), 0.5)])[:m]
    fx, fy, cx, cy, w, h = INTRINSICS
    star = np.stack([(fractions[:, 0] * w - cx) / fx, (fractions[:, 1] * h - cy) / fy], 1)
    start = star * 0.4 + np.array([0.15, -0.1])
    decay = np.exp(-2.0 * t)[:, None, None]
    pts = star[None] + (start - star)[None] * decay
    pts_star = np.broadcast_to(star, (n, m, 2)).copy()
    s = pts.reshape(n, 2 * m)
    s_star = pts_star.reshape(n, 2 * m)
    e = s - s_star
    labels = tuple(f"p{j}.{c}" for j in range(m) for c in "xy")
    image_labels = tuple(f"p{j}" for j in range(m))

    v = np.stack(
        [
            0.3 * np.exp(-t),
            -0.1 * np.exp(-t),
            0.05 * np.sin(t),
            0.02 * np.cos(t),
            -0.2 * np.exp(-2 * t),
            0.05 * np.ones(n),
        ],
        1,
    )
    ball_path = np.stack([np.linspace(2.0, 3.0, n), np.linspace(-3.0, 1.0, n), np.full(n, 0.3)], 1)
    objects = {
        "box": ObjectTrack(
            square(0.0, 0.0, 0.5, 0.5), BOX_CENTRE[None].copy(), False, (0.8, 0.2, 0.2, 1.0)
        ),
        "ball": ObjectTrack(circle(2.0, -3.0, 0.3), ball_path, True, (0.2, 0.4, 0.9, 1.0)),
        "wall": ObjectTrack(
            square(-5.5, 0.0, 0.1, 3.0), np.array([[-5.5, 0.0, 1.0]]), False, (0.6, 0.6, 0.6, 1.0)
        ),
    }
    dist = 0.2 * np.exp(-t)
    if nan_metric:
        dist[: n // 5] = np.nan
    return Trajectory(
        name=name,
        dt=dt,
        t=t,
        T_wc=T_wc,
        s=s,
        s_star=s_star,
        e=e,
        v=v,
        lam=np.full(n, 0.5),
        rank=np.full(n, min(6, 2 * m), dtype=np.int64),
        cond=np.full(n, 3.0),
        labels=labels,
        costs={"clearance": 1.0 / (1.0 + t)},
        metrics={"distance_to_curve": dist, "visibility": np.clip(1.0 - 0.5 * t, 0.0, 1.0)},
        image_points=pts,
        image_points_star=pts_star,
        image_labels=image_labels,
        intrinsics=INTRINSICS.copy(),
        objects=objects,
        lights=np.array([[3.0, 3.0, 4.0], [-3.0, 2.0, 4.0]]),
        converged=bool(np.linalg.norm(e[-1]) < 1e-2),
    )


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from a PNG header; fails if the file is not a PNG."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert data[12:16] == b"IHDR"
    w, h = struct.unpack(">II", data[16:24])
    return int(w), int(h)


@pytest.fixture
def make_traj() -> Callable[..., Trajectory]:
    return make_trajectory


@pytest.fixture
def traj() -> Trajectory:
    return make_trajectory()


@pytest.fixture(name="png_size")
def _png_size() -> Callable[[Path], tuple[int, int]]:
    return png_size
