"""Convex polytopes: they contain the shapes they stand for, degenerate point sets included."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.scene.polytope import polytope_from_points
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
