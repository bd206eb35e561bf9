"""Bird's-eye footprints: closed forms for upright shapes agree with the convex hull."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from shotkit.geometry.rotations import euler_to_matrix, pose_from
from shotkit.scene.world import BoxShape, CylinderShape, SphereShape


def signed_area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def hull_area(shape, T) -> float:
    from shotkit.geometry.se3 import transform_points

    xy = transform_points(T, shape.hull_points())[:, :2]
    return float(ConvexHull(xy).volume)


def test_upright_box_is_its_four_corners_counter_clockwise() -> None:
    for yaw in np.linspace(-3.0, 3.0, 7):
        T = pose_from(euler_to_matrix(np.array([0.0, 0.0, yaw])), [1.0, -2.0, 0.5])
        shape = BoxShape(np.array([2.0, 0.5, 3.0]))
        poly = shape.footprint(T)
        assert poly.shape == (4, 2)
        assert signed_area(poly) > 0  # counter-clockwise
        assert np.isclose(signed_area(poly), hull_area(shape, T), rtol=1e-12)


def test_upside_down_box_stays_counter_clockwise() -> None:
    T = pose_from(euler_to_matrix(np.array([np.pi, 0.0, 0.3])), [0.0, 0.0, 1.0])
    poly = BoxShape(np.array([1.0, 2.0, 0.2])).footprint(T)
    assert np.isclose(signed_area(poly), 2.0)


def test_spheres_and_upright_cylinders_are_circles() -> None:
    T = pose_from(euler_to_matrix(np.array([0.4, -0.2, 1.0])), [3.0, 1.0, 2.0])
    poly = SphereShape(0.5).footprint(T)  # any orientation
    np.testing.assert_allclose(np.linalg.norm(poly - [3.0, 1.0], axis=1), 0.5)
    T_up = pose_from(np.eye(3), [3.0, 1.0, 2.0])
    cyl = CylinderShape(0.3, 2.0)
    np.testing.assert_allclose(np.linalg.norm(cyl.footprint(T_up) - [3.0, 1.0], axis=1), 0.3)
    assert np.isclose(signed_area(cyl.footprint(T_up)), hull_area(cyl, T_up), rtol=1e-12)


def test_a_tilted_cylinder_takes_the_hull() -> None:
    T = pose_from(euler_to_matrix(np.array([np.pi / 2, 0.0, 0.0])), [0.0, 0.0, 1.0])
    poly = CylinderShape(0.3, 2.0).footprint(T)  # lying down: a 2.0 x 0.6 rectangle
    assert np.isclose(abs(signed_area(poly)), 2.0 * 0.6, rtol=0.02)
