"""Shared helpers for the feature tests: random scenes and finite-difference checks.

Primitives are drawn in the camera frame (in front of the camera, non-degenerate) and
moved to the world with a random camera pose ``T_wc``, so every test exercises the
world-to-camera transform too. Helpers are handed to tests through the ``fd`` fixture.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.primitives import Circle, Cylinder, Line, PointSet, Sphere

EPS = 1e-6  # finite-difference step (metres, radians)
RTOL = 1e-6  # tolerance relative to max(1, max |L|)
N_POSES = 40  # random poses per feature


def random_pose(rng: np.random.Generator) -> np.ndarray:
    """A random camera pose ``T_wc`` (4, 4): rotation of any angle, translation in [-5, 5]."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    T = np.eye(4)
    T[:3, :3] = se3.so3_exp(axis * rng.uniform(0.0, np.pi))
    T[:3, 3] = rng.uniform(-5.0, 5.0, size=3)
    return T


def unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def point_in_front(rng: np.random.Generator, zmin: float = 1.0, zmax: float = 4.0) -> np.ndarray:
    """A camera-frame point seen within |x|, |y| <= 0.6 at depth in [zmin, zmax]."""
    Z = rng.uniform(zmin, zmax)
    x, y = rng.uniform(-0.6, 0.6, size=2)
    return np.array([x * Z, y * Z, Z])


def to_world(T_wc: np.ndarray, prim):
    """A camera-frame primitive expressed in the world frame."""
    return prim.transformed(T_wc)


def camera_points(rng, n):
    return PointSet(np.array([point_in_front(rng) for _ in range(n)]))


def camera_line(rng):
    while True:
        p = point_in_front(rng)
        d = unit(rng)
        n = np.cross(p, d)
        if np.linalg.norm(n) > 0.3 and np.hypot(n[0], n[1]) > 0.3 * np.linalg.norm(n):
            return Line(p, d)


def camera_sphere(rng):
    c = point_in_front(rng, 2.0, 5.0)
    r = rng.uniform(0.1, 0.7 * c[2])
    return Sphere(c, r)


def camera_circle(rng):
    while True:
        c = point_in_front(rng, 1.5, 5.0)
        n = unit(rng)
        r = rng.uniform(0.1, 0.8)
        zmin = c[2] - r * np.sqrt(1.0 - n[2] ** 2)
        if zmin > 0.5 and abs(n @ c) > 0.3:
            return Circle(c, n, r)


def camera_cylinder(rng):
    while True:
        p = point_in_front(rng, 1.5, 5.0)
        d = unit(rng)
        r = rng.uniform(0.1, 0.6)
        p0 = p - (p @ d) * d
        if np.linalg.norm(p0) > r + 0.5 and abs(d[2]) < 0.95:
            return Cylinder(p, d, r)


def fd_interaction(feature, T_wc, prim, s_star=None, eps=EPS):
    """Central-difference estimate (k, 6) of ``ds/dt`` along each camera twist axis.

    Column i is ``(error(s(+eps e_i), ref) - error(s(-eps e_i), ref)) / (2 eps)`` with the
    camera moved by ``T_wc @ exp(+-eps e_i)``; ``ref`` defaults to ``s(-eps e_i)`` (so the
    angle wrapping and line ambiguity are resolved by ``error``).
    """
    cols = []
    for i in range(6):
        xi = np.zeros(6)
        xi[i] = eps
        sp = feature.measure(se3.inv(T_wc @ se3.exp(xi)), prim)
        sm = feature.measure(se3.inv(T_wc @ se3.exp(-xi)), prim)
        if s_star is None:
            cols.append(feature.error(sp, sm) / (2.0 * eps))
        else:
            cols.append((feature.error(sp, s_star) - feature.error(sm, s_star)) / (2.0 * eps))
    return np.stack(cols, axis=1)


def analytic_interaction(feature, T_wc, prim):
    T_cw = se3.inv(T_wc)
    s = feature.measure(T_cw, prim)
    return feature.interaction(s, feature.depth(T_cw, prim))


def interaction_gap(feature, T_wc, prim, s_star=None) -> float:
    """max |L_fd - L| / max(1, max |L|): below RTOL when L is right."""
    L = analytic_interaction(feature, T_wc, prim)
    Lfd = fd_interaction(feature, T_wc, prim, s_star)
    assert L.shape == (feature.dim, 6)
    assert np.all(np.isfinite(L))
    return float(np.max(np.abs(Lfd - L)) / max(1.0, float(np.max(np.abs(L)))))


def check_interaction(feature, T_wc, prim, s_star=None) -> None:
    assert feature.in_front(se3.inv(T_wc), prim)
    gap = interaction_gap(feature, T_wc, prim, s_star)
    assert gap < RTOL, f"interaction matrix differs from finite differences by {gap:.3e}"


def rank(L: np.ndarray, rtol: float = 1e-8) -> int:
    """Numerical rank: singular values above ``rtol * s_max``."""
    sv = np.linalg.svd(L, compute_uv=False)
    return int(np.sum(sv > rtol * sv[0]))


@pytest.fixture
def fd():
    """The helpers above, as a namespace."""
    return SimpleNamespace(
        EPS=EPS,
        RTOL=RTOL,
        N_POSES=N_POSES,
        random_pose=random_pose,
        unit=unit,
        point_in_front=point_in_front,
        to_world=to_world,
        camera_points=camera_points,
        camera_line=camera_line,
        camera_sphere=camera_sphere,
        camera_circle=camera_circle,
        camera_cylinder=camera_cylinder,
        fd_interaction=fd_interaction,
        analytic_interaction=analytic_interaction,
        interaction_gap=interaction_gap,
        check_interaction=check_interaction,
        rank=rank,
    )


def polygon_moments(xy: np.ndarray) -> np.ndarray:
    """``(xg, yg, n20, n11, n02)`` of a closed polygon (m, 2) by Green's theorem."""
    x, y = xy[:, 0], xy[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    a = 0.5 * np.sum(cr)
    xg = np.sum((x + x1) * cr) / (6.0 * a)
    yg = np.sum((y + y1) * cr) / (6.0 * a)
    m20 = np.sum((x * x + x * x1 + x1 * x1) * cr) / 12.0
    m02 = np.sum((y * y + y * y1 + y1 * y1) * cr) / 12.0
    m11 = np.sum((x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y) * cr) / 24.0
    return np.array([xg, yg, m20 / a - xg * xg, m11 / a - xg * yg, m02 / a - yg * yg])


@pytest.fixture
def polygon():
    return polygon_moments
