"""Shared helpers of the scene tests: an independent closest-point oracle, shape samples.

The oracle is the per-kind closest-point code shotkit had before the rounded-box kernel
(:func:`shotkit.scene.distance.rounded_box_local`) took over: each kind written out on
its own (sphere, box, capped cylinder, rectangle), so the kernel is checked against code
that shares nothing with it but the conventions.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from shotkit.geometry.types import Array, Pose, Vec3
from shotkit.scene.distance import Closest
from shotkit.scene.world import BoxShape, CylinderShape, PlaneShape, Shape, SphereShape

_TINY = 1e-12


def _to_local(q: Vec3, R: Array, c: Array) -> Array:
    """Query point in each object frame: ``R_i^T (q - c_i)`` (n, 3)."""
    return np.einsum("nji,nj->ni", R, q - c)


def _to_world(P: Array, R: Array, c: Array) -> Array:
    return np.einsum("nij,nj->ni", R, P) + c


def _rotate(D: Array, R: Array) -> Array:
    return np.einsum("nij,nj->ni", R, D)


def _safe_unit(v: Array, fallback: Array) -> tuple[Array, Array]:
    """Rows of ``v`` (n, 3) normalized, ``fallback`` (n, 3) where a row is ~0; and norms."""
    n = np.sqrt(np.einsum("ni,ni->n", v, v))
    ok = n > _TINY
    out = np.where(ok[:, None], v / np.where(ok, n, 1.0)[:, None], fallback)
    return out, n


def closest_on_spheres(q: Vec3, centres: Array, radii: Array) -> Closest:
    """Spheres of ``centres`` (n, 3) and ``radii`` (n,) (world)."""
    q = np.asarray(q, dtype=np.float64)
    v = q - centres
    up = np.broadcast_to(np.array([0.0, 0.0, 1.0]), v.shape)
    u, r = _safe_unit(v, up)
    return Closest(centres + radii[:, None] * u, r - radii, u)


def closest_on_boxes(q: Vec3, R: Array, centres: Array, half: Array) -> Closest:
    """Oriented boxes: rotations ``R`` (n, 3, 3), ``centres`` (n, 3), half sides ``half`` (n, 3)."""
    q = np.asarray(q, dtype=np.float64)
    ql = _to_local(q, R, centres)
    clamped = np.minimum(np.maximum(ql, -half), half)
    off = ql - clamped
    d_out = np.sqrt(np.einsum("ni,ni->n", off, off))
    outside = d_out > 0.0
    # inside (or on the surface): leave through the nearest face
    gap = half - np.abs(ql)
    k = np.argmin(gap, axis=1)
    rows = np.arange(ql.shape[0])
    sgn = np.where(ql[rows, k] < 0.0, -1.0, 1.0)
    p_in = ql.copy()
    p_in[rows, k] = sgn * half[rows, k]
    n_in = np.zeros_like(ql)
    n_in[rows, k] = sgn
    point = np.where(outside[:, None], clamped, p_in)
    normal = np.where(outside[:, None], off / np.where(outside, d_out, 1.0)[:, None], n_in)
    dist = np.where(outside, d_out, -gap[rows, k])
    return Closest(_to_world(point, R, centres), dist, _rotate(normal, R))


def closest_on_cylinders(
    q: Vec3, R: Array, centres: Array, radii: Array, half_heights: Array
) -> Closest:
    """Closed (capped) cylinders along each object's z: ``radii`` (n,), ``half_heights`` (n,)."""
    q = np.asarray(q, dtype=np.float64)
    ql = _to_local(q, R, centres)
    n = ql.shape[0]
    xy = ql[:, :2]
    rho = np.sqrt(np.einsum("ni,ni->n", xy, xy))
    radial = np.where(
        (rho > _TINY)[:, None], xy / np.where(rho > _TINY, rho, 1.0)[:, None], [1.0, 0.0]
    )
    z = ql[:, 2]
    outside = (rho > radii) | (np.abs(z) > half_heights)
    # outside: clamp radius and height
    p_out = np.empty((n, 3))
    p_out[:, :2] = radial * np.minimum(rho, radii)[:, None]
    p_out[:, 2] = np.minimum(np.maximum(z, -half_heights), half_heights)
    off = ql - p_out
    d_out = np.sqrt(np.einsum("ni,ni->n", off, off))
    # inside: the side or a cap, whichever is nearer
    side_gap = radii - rho
    cap_gap = half_heights - np.abs(z)
    to_side = side_gap < cap_gap
    zs = np.where(z < 0.0, -1.0, 1.0)
    p_in = ql.copy()
    p_in[:, :2] = np.where(to_side[:, None], radial * radii[:, None], xy)
    p_in[:, 2] = np.where(to_side, z, zs * half_heights)
    n_in = np.zeros((n, 3))
    n_in[:, :2] = np.where(to_side[:, None], radial, 0.0)
    n_in[:, 2] = np.where(to_side, 0.0, zs)
    ok = outside & (d_out > 0.0)
    point = np.where(outside[:, None], p_out, p_in)
    normal = np.where(ok[:, None], off / np.where(ok, d_out, 1.0)[:, None], n_in)
    dist = np.where(outside, d_out, -np.minimum(side_gap, cap_gap))
    return Closest(_to_world(point, R, centres), dist, _rotate(normal, R))


def closest_on_rectangles(q: Vec3, R: Array, centres: Array, half_sizes: Array) -> Closest:
    """Plane rectangles in each object's xy plane: ``half_sizes`` (n, 2). Unsigned distance."""
    q = np.asarray(q, dtype=np.float64)
    ql = _to_local(q, R, centres)
    point = np.zeros_like(ql)
    point[:, :2] = np.minimum(np.maximum(ql[:, :2], -half_sizes), half_sizes)
    off = ql - point
    side = np.where(ql[:, 2] < 0.0, -1.0, 1.0)
    fallback = np.zeros_like(ql)
    fallback[:, 2] = side
    normal, d = _safe_unit(off, fallback)
    return Closest(_to_world(point, R, centres), d, _rotate(normal, R))


def oracle_closest(shape: Shape, T_wo: Pose, q: Vec3) -> Closest:
    """The oracle's closest point of one primitive placed at ``T_wo`` (rows of length 1)."""
    R = T_wo[None, :3, :3]
    c = T_wo[None, :3, 3]
    if isinstance(shape, SphereShape):
        return closest_on_spheres(q, c, np.array([shape.radius], dtype=np.float64))
    if isinstance(shape, BoxShape):
        return closest_on_boxes(q, R, c, 0.5 * np.asarray(shape.extents, dtype=np.float64)[None])
    if isinstance(shape, CylinderShape):
        return closest_on_cylinders(
            q, R, c, np.array([shape.radius]), np.array([0.5 * shape.height])
        )
    if isinstance(shape, PlaneShape):
        return closest_on_rectangles(q, R, c, 0.5 * np.asarray(shape.size, dtype=np.float64)[None])
    raise TypeError(f"no oracle for {shape!r}")


def surface_samples(shape: Shape, n: int = 200_000, rng: np.random.Generator | None = None):
    """Dense points (n, 3) on the surface of a primitive (object frame)."""
    rng = np.random.default_rng(7) if rng is None else rng
    if isinstance(shape, SphereShape):
        v = rng.normal(size=(n, 3))
        return shape.radius * v / np.linalg.norm(v, axis=1, keepdims=True)
    if isinstance(shape, BoxShape):
        h = np.asarray(shape.extents) / 2.0
        p = rng.uniform(-1.0, 1.0, size=(n, 3)) * h
        k = rng.integers(0, 3, size=n)
        s = rng.choice([-1.0, 1.0], size=n)
        p[np.arange(n), k] = s * h[k]
        return p
    if isinstance(shape, CylinderShape):
        a = rng.uniform(0, 2 * np.pi, size=n)
        side = rng.uniform(size=n) < 0.6
        r = np.where(side, shape.radius, shape.radius * np.sqrt(rng.uniform(size=n)))
        z = np.where(
            side,
            rng.uniform(-0.5, 0.5, size=n) * shape.height,
            rng.choice([-0.5, 0.5], size=n) * shape.height,
        )
        return np.stack([r * np.cos(a), r * np.sin(a), z], 1)
    if isinstance(shape, PlaneShape):
        h = np.asarray(shape.size) / 2.0
        xy = rng.uniform(-1.0, 1.0, size=(n, 2)) * h
        return np.column_stack([xy, np.zeros(n)])
    raise TypeError(shape)


@pytest.fixture
def oracle():
    return SimpleNamespace(closest=oracle_closest, surface_samples=surface_samples)
