"""Distance kernels: known cases, brute-force sampling, meshes against the shapes they model."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from shotkit.geometry import se3
from shotkit.geometry.rotations import pose_from
from shotkit.scene.distance import MeshGeometry, closest_on_triangles
from shotkit.scene.world import BoxShape, CylinderShape, MeshShape, PlaneShape, SphereShape


def _pose(rng):
    return pose_from(se3.so3_exp(rng.normal(size=3)), rng.normal(size=3))


def _mesh_shape(tm):
    return MeshShape("mem", np.asarray(tm.vertices, dtype=np.float64), np.asarray(tm.faces))


def _inside(shape, ql):
    if isinstance(shape, SphereShape):
        return np.linalg.norm(ql) < shape.radius
    if isinstance(shape, BoxShape):
        return bool(np.all(np.abs(ql) < np.asarray(shape.extents) / 2.0))
    if isinstance(shape, CylinderShape):
        return np.hypot(ql[0], ql[1]) < shape.radius and abs(ql[2]) < shape.height / 2.0
    return False


SHAPES = [
    SphereShape(0.7),
    BoxShape(np.array([1.2, 0.5, 0.3])),
    CylinderShape(0.4, 1.5),
    PlaneShape(np.array([2.0, 0.8])),
]


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: type(s).__name__)
def test_against_brute_force_sampling(rng, shape, oracle):
    samples = oracle.surface_samples(shape)
    for _ in range(25):
        T = _pose(rng)
        ql = rng.normal(scale=0.8, size=3)
        q = T[:3, :3] @ ql + T[:3, 3]
        res = shape.closest_point(T, q)
        p, d, n = res.point[0], float(res.distance[0]), res.normal[0]
        brute = float(np.min(np.linalg.norm(samples - ql, axis=1)))
        # the exact surface distance is the infimum of the sampled ones
        assert abs(d) <= brute + 1e-12
        assert abs(d) == pytest.approx(brute, abs=0.02)
        assert np.linalg.norm(q - p) == pytest.approx(abs(d), abs=1e-12)
        assert np.linalg.norm(n) == pytest.approx(1.0)
        assert (d < 0) == _inside(shape, ql)
        # the closest point is on the surface: its own distance is zero
        assert float(shape.closest_point(T, p).distance[0]) == pytest.approx(0.0, abs=1e-9)
        # the normal is the gradient of the signed distance
        h = 1e-6
        dp = float(shape.closest_point(T, q + h * n).distance[0])
        assert (dp - d) / h == pytest.approx(1.0, abs=1e-4)


def test_known_cases():
    I = np.eye(4)
    box = BoxShape(np.array([2.0, 2.0, 2.0]))
    r = box.closest_point(I, np.array([3.0, 0.5, 0.0]))
    np.testing.assert_allclose(r.point[0], [1.0, 0.5, 0.0])
    assert r.distance[0] == pytest.approx(2.0)
    np.testing.assert_allclose(r.normal[0], [1.0, 0.0, 0.0])
    r = box.closest_point(I, np.array([2.0, 2.0, 2.0]))  # corner region
    np.testing.assert_allclose(r.point[0], [1.0, 1.0, 1.0])
    assert r.distance[0] == pytest.approx(np.sqrt(3.0))
    r = box.closest_point(I, np.array([0.2, 0.9, 0.0]))  # inside: leave through +y
    np.testing.assert_allclose(r.point[0], [0.2, 1.0, 0.0])
    assert r.distance[0] == pytest.approx(-0.1)
    np.testing.assert_allclose(r.normal[0], [0.0, 1.0, 0.0])

    sph = SphereShape(1.0)
    r = sph.closest_point(pose_from(np.eye(3), [1.0, 0.0, 0.0]), np.array([1.0, 0.0, 3.0]))
    np.testing.assert_allclose(r.point[0], [1.0, 0.0, 1.0])
    assert r.distance[0] == pytest.approx(2.0)
    r = sph.closest_point(I, np.zeros(3))  # the centre: any direction, distance -r
    assert r.distance[0] == pytest.approx(-1.0)

    cyl = CylinderShape(1.0, 2.0)
    r = cyl.closest_point(I, np.array([3.0, 0.0, 0.5]))
    np.testing.assert_allclose(r.point[0], [1.0, 0.0, 0.5])
    r = cyl.closest_point(I, np.array([0.2, 0.0, 3.0]))
    np.testing.assert_allclose(r.point[0], [0.2, 0.0, 1.0])
    r = cyl.closest_point(I, np.array([2.0, 0.0, 2.0]))  # rim
    np.testing.assert_allclose(r.point[0], [1.0, 0.0, 1.0])
    assert r.distance[0] == pytest.approx(np.sqrt(2.0))
    r = cyl.closest_point(I, np.array([0.0, 0.0, 0.0]))  # axis centre: cap and side tie
    assert r.distance[0] == pytest.approx(-1.0)

    pl = PlaneShape(np.array([2.0, 2.0]))
    r = pl.closest_point(I, np.array([0.5, 0.5, -2.0]))
    np.testing.assert_allclose(r.point[0], [0.5, 0.5, 0.0])
    assert r.distance[0] == pytest.approx(2.0)
    np.testing.assert_allclose(r.normal[0], [0.0, 0.0, -1.0])
    r = pl.closest_point(I, np.array([3.0, 0.0, 0.0]))
    np.testing.assert_allclose(r.point[0], [1.0, 0.0, 0.0])


def test_triangles_against_sampling(rng):
    A, B, C = (rng.normal(size=(40, 3)) for _ in range(3))
    u, v = rng.uniform(size=(2, 20000))
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    for _ in range(10):
        q = rng.normal(scale=1.5, size=3)
        P, d2 = closest_on_triangles(q, A, B, C)
        for k in range(A.shape[0]):
            S = A[k] + u[:, None] * (B[k] - A[k]) + v[:, None] * (C[k] - A[k])
            brute = np.min(np.sum((S - q) ** 2, 1))
            assert d2[k] <= brute + 1e-12
            assert np.sqrt(d2[k]) == pytest.approx(np.sqrt(brute), abs=0.03)
        # a degenerate triangle (all points on a line) falls back to its edge
    P, d2 = closest_on_triangles(
        np.array([0.5, 1.0, 0.0]),
        np.array([[0.0, 0.0, 0.0]]),
        np.array([[1.0, 0.0, 0.0]]),
        np.array([[2.0, 0.0, 0.0]]),
    )
    np.testing.assert_allclose(P[0], [0.5, 0.0, 0.0], atol=1e-12)
    assert d2[0] == pytest.approx(1.0)


def test_box_mesh_equals_box_shape(rng):
    ext = np.array([1.2, 0.5, 0.3])
    mesh = _mesh_shape(trimesh.creation.box(ext))
    mg = MeshGeometry.from_shape(mesh)
    assert mg.closed
    for _ in range(60):
        T = _pose(rng)
        q = T[:3, 3] + rng.normal(scale=0.6, size=3)
        a = BoxShape(ext).closest_point(T, q)
        b = mesh.closest_point(T, q)
        assert b.distance[0] == pytest.approx(a.distance[0], abs=1e-12)
        if a.distance[0] > 0:
            np.testing.assert_allclose(b.point[0], a.point[0], atol=1e-12)
            np.testing.assert_allclose(b.normal[0], a.normal[0], atol=1e-9)


def test_icosphere_mesh_distance_and_sign(rng):
    tm = trimesh.creation.icosphere(subdivisions=4, radius=1.0)  # 5120 triangles
    mesh = _mesh_shape(tm)
    mg = MeshGeometry.from_shape(mesh)
    assert mg.n_triangles == 5120
    assert mg.closed
    V, F = np.asarray(tm.vertices), np.asarray(tm.faces)
    for _ in range(30):
        q = rng.normal(scale=1.0, size=3)
        _, d, n = mg.closest_local(q)
        # reference: every triangle, no culling
        _, d2 = closest_on_triangles(q, V[F[:, 0]], V[F[:, 1]], V[F[:, 2]])
        assert abs(d) == pytest.approx(np.sqrt(d2.min()), abs=1e-12)
        if abs(np.linalg.norm(q) - 1.0) > 0.01:  # the icosphere is within 0.2% of the sphere
            assert (d < 0) == (np.linalg.norm(q) < 1.0)
        assert np.linalg.norm(n) == pytest.approx(1.0)


def test_open_mesh_is_unsigned():
    V = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    mg = MeshGeometry.from_arrays(V, np.array([[0, 1, 2]]))
    assert not mg.closed
    p, d, n = mg.closest_local(np.array([0.2, 0.2, -0.5]))
    np.testing.assert_allclose(p, [0.2, 0.2, 0.0])
    assert d == pytest.approx(0.5)
    np.testing.assert_allclose(n, [0.0, 0.0, -1.0], atol=1e-12)
