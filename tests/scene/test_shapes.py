"""Each shape kind's own geometry: closest point against the oracle, bounds, hulls, meshes."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from shotkit.geometry import se3
from shotkit.geometry.rotations import pose_from
from shotkit.scene.distance import MeshGeometry, RoundedBox
from shotkit.scene.world import BoxShape, CylinderShape, MeshShape, PlaneShape, SphereShape

PRIMITIVES = [
    SphereShape(0.7),
    BoxShape(np.array([1.2, 0.5, 0.3])),
    CylinderShape(0.4, 1.5),
    PlaneShape(np.array([2.0, 0.8])),
]
_ICO = trimesh.creation.icosphere(subdivisions=1, radius=0.6)
MESH = MeshShape("ico", np.asarray(_ICO.vertices, dtype=np.float64), np.asarray(_ICO.faces))
ALL = [*PRIMITIVES, MESH]


def _ids(s):
    return type(s).__name__


def _pose(rng):
    return pose_from(se3.so3_exp(rng.normal(size=3)), rng.normal(size=3))


@pytest.mark.parametrize("shape", PRIMITIVES, ids=_ids)
def test_closest_point_matches_the_oracle(rng, shape, oracle):
    """The rounded-box kernel against independent per-kind code, outside and inside."""
    inside = 0
    for k in range(200):
        T = _pose(rng)
        scale = 0.15 if k % 2 else 1.0  # every other point near the centre: mostly inside
        q = T[:3, :3] @ rng.normal(scale=scale, size=3) + T[:3, 3]
        got = shape.closest_point(T, q)
        ref = oracle.closest(shape, T, q)
        assert got.point.shape == got.normal.shape == (1, 3) and got.distance.shape == (1,)
        np.testing.assert_allclose(got.distance, ref.distance, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.point, ref.point, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got.normal, ref.normal, rtol=0, atol=1e-9)
        inside += float(got.distance[0]) < 0.0
    if not isinstance(shape, PlaneShape):
        assert inside >= 50  # the inside branch was exercised


def test_mesh_closest_point_is_its_geometry_query(rng):
    mg = MESH.distance_kernel()
    assert isinstance(mg, MeshGeometry) and mg.closed
    T = _pose(rng)
    for _ in range(20):
        q = T[:3, 3] + rng.normal(size=3)
        got = MESH.closest_point(T, q)
        p, d, n = mg.closest_local(T[:3, :3].T @ (q - T[:3, 3]))
        assert got.distance[0] == pytest.approx(d, abs=1e-12)
        np.testing.assert_allclose(got.point[0], T[:3, :3] @ p + T[:3, 3], atol=1e-12)
        np.testing.assert_allclose(got.normal[0], T[:3, :3] @ n, atol=1e-12)


def test_distance_kernels_by_kind():
    for shape in PRIMITIVES:
        rb = shape.distance_kernel()
        assert isinstance(rb, RoundedBox)
        assert rb.radial == isinstance(shape, CylinderShape)
        assert rb.radius == (shape.radius if isinstance(shape, SphereShape) else 0.0)
    assert isinstance(MESH.distance_kernel(), MeshGeometry)


def _inside_bounds(shape, P, tol=1e-12):
    b = shape.bounds()
    if b.sphere:
        return np.linalg.norm(P - b.centre, axis=1) <= b.half[0] + tol
    return np.all(np.abs(P - b.centre) <= b.half + tol, axis=1)


@pytest.mark.parametrize("shape", ALL, ids=_ids)
def test_bounds_contain_the_mesh_and_the_hull_points(shape):
    V = shape.mesh().vertices
    assert np.all(_inside_bounds(shape, V))
    assert np.all(_inside_bounds(shape, shape.hull_points()))
    b = shape.bounds()
    # tight: some mesh vertex reaches the bound along every axis (planes and meshes: THIN)
    if b.sphere:
        assert np.linalg.norm(V - b.centre, axis=1).max() == pytest.approx(b.half[0], rel=1e-9)
    else:
        reach = np.abs(V - b.centre).max(0)
        flat = reach < 1e-9
        np.testing.assert_allclose(reach[~flat], b.half[~flat], rtol=1e-9)


def test_bounds_of_a_point_outside_are_not_contained():
    """The containment check above can fail: a point just beyond each bound is outside."""
    for shape in ALL:
        b = shape.bounds()
        far = b.centre + np.array([b.half[0] * 1.01 + 1e-6, 0.0, 0.0])
        assert not _inside_bounds(shape, far[None])[0]


@pytest.mark.parametrize("shape", ALL, ids=_ids)
def test_polytope_contains_the_mesh(shape):
    poly = shape.polytope()
    V = shape.mesh().vertices
    assert np.all(V @ poly.normals.T <= poly.offsets + 1e-9)
    # and it is not much larger: its vertices stay near the shape's bounds
    assert np.all(_inside_bounds(shape, poly.vertices, tol=0.1 * float(shape.bounds().half.max())))


@pytest.mark.parametrize("shape", ALL, ids=_ids)
def test_footprint_is_the_outline_of_the_hull_points(rng, shape):
    """Any pose: the footprint's extent is the extent of the placed hull points (from above)."""
    for _ in range(5):
        T = _pose(rng)
        poly = shape.footprint(T)
        xy = (shape.hull_points() @ T[:3, :3].T + T[:3, 3])[:, :2]
        assert poly.ndim == 2 and poly.shape[1] == 2
        if isinstance(shape, SphereShape):  # a circle whatever the pose
            np.testing.assert_allclose(np.linalg.norm(poly - T[:2, 3], axis=1), shape.radius)
        else:
            np.testing.assert_allclose(poly.min(0), xy.min(0), atol=1e-12)
            np.testing.assert_allclose(poly.max(0), xy.max(0), atol=1e-12)


@pytest.mark.parametrize("shape", ALL, ids=_ids)
def test_mesh_faces_index_vertices_and_normals_are_unit(shape):
    m = shape.mesh()
    assert m.vertices.dtype == np.float64 and m.faces.dtype == np.int64
    assert m.faces.min() >= 0 and m.faces.max() < m.vertices.shape[0]
    if m.smooth:
        assert m.normals is not None
        np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0)
