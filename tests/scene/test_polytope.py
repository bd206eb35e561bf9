"""Convex polytopes: they contain the shapes they stand for, degenerate point sets included."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.scene.polytope import THIN, box_polytope, polytope_from_points
from shotkit.scene.world import BoxShape, CylinderShape, PlaneShape, SphereShape

SHAPES = [
    BoxShape(np.array([0.5, 0.3, 0.9])),
    CylinderShape(0.2, 1.0),
    SphereShape(0.3),
    PlaneShape(np.array([0.8, 0.5])),
]


def test_polytopes_contain_their_shapes():
    rng = np.random.default_rng(3)
    for shape in SHAPES[:4]:
        poly = shape.polytope()
        v = rng.normal(size=(5000, 3))
        if isinstance(shape, SphereShape):
            pts = shape.radius * v / np.linalg.norm(v, axis=1, keepdims=True)
        elif isinstance(shape, CylinderShape):
            a = rng.uniform(0, 2 * np.pi, 5000)
            pts = np.column_stack(
                [
                    shape.radius * np.cos(a),
                    shape.radius * np.sin(a),
                    rng.uniform(-0.5, 0.5, 5000) * shape.height,
                ]
            )
        elif isinstance(shape, BoxShape):
            pts = rng.uniform(-0.5, 0.5, (5000, 3)) * shape.extents
        else:
            pts = np.column_stack([rng.uniform(-0.5, 0.5, (5000, 2)) * shape.size, np.zeros(5000)])
        assert np.all(pts @ poly.normals.T <= poly.offsets + 1e-12)
        assert np.all(np.linalg.norm(poly.vertices - poly.centre, axis=1) <= poly.radius + 1e-12)
    box = SHAPES[0].polytope()
    assert box.vertices.shape == (8, 3) and box.edges.shape == (12, 2)
    sph = SphereShape(1.0).polytope()
    assert 1.0 <= np.linalg.norm(sph.vertices, axis=1).max() < 1.07


@pytest.mark.parametrize(
    "points",
    [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],  # on a line (a QhullError once)
        [[0.3, 0.2, 0.1], [0.3, 0.2, 0.1]],  # one point
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],  # flat
    ],
)
def test_degenerate_point_sets_still_give_a_polytope_that_contains_them(points):
    P = np.asarray(points)
    poly = polytope_from_points(P)
    # every input point is inside every face plane (N p <= e, up to rounding)
    assert np.all(P @ poly.normals.T <= poly.offsets + 1e-9)


def _planes(p) -> set:
    return {(*n.tolist(), o) for n, o in zip(p.normals + 0.0, p.offsets.tolist(), strict=True)}


def _edges(p) -> set:
    """Each edge by its two vertices and the normals of its two faces."""
    return {
        (tuple(sorted(e)), frozenset(map(tuple, (p.normals[f] + 0.0).tolist())))
        for e, f in zip(p.edges.tolist(), p.edge_faces.tolist(), strict=True)
    }


def test_a_box_polytope_is_the_hull_of_its_corners(rng):
    """box_polytope (no hull) gives what polytope_from_points gives on the 8 corners: the
    same vertices in the same order, the same face planes and the same edges with their
    faces (as sets, so another qhull's order would still pass), the same bound."""
    for k in range(200):
        half = rng.uniform(0.001, 20.0, 3) if k % 2 else np.round(rng.uniform(0.05, 2.0, 3), 3)
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half
        fast, hull = box_polytope(half), polytope_from_points(corners)
        assert fast.vertices.tobytes() == hull.vertices.tobytes()
        assert _planes(fast) == _planes(hull)
        assert _edges(fast) == _edges(hull)
        assert fast.centre.tobytes() == hull.centre.tobytes() and fast.radius == hull.radius


def test_a_flat_box_polytope_gets_the_hulls_thickness():
    flat = box_polytope(np.array([1.0, 0.5, 0.0]))
    assert flat.vertices[:, 2].max() == pytest.approx(THIN)
