"""``scene.facing.heading``: an object's facing (+x of its pose) and its travel."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry.rotations import euler_to_matrix
from shotkit.scene.facing import heading
from shotkit.scene.motion import Waypoints
from shotkit.scene.shapes import SphereShape
from shotkit.scene.world import SceneObject, World


def _pose(yaw_deg: float, at: tuple[float, float, float] = (0.0, 0.0, 1.0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = euler_to_matrix(np.radians([0.0, 0.0, yaw_deg]))
    T[:3, 3] = at
    return T


def _world(motion: Waypoints | None = None, yaw: float = 90.0) -> World:
    ball = SceneObject("ball", SphereShape(0.2), _pose(yaw), motion=motion)
    return World({"ball": ball})


def test_facing_is_the_local_x_axis_of_the_pose() -> None:
    w = _world(yaw=90.0)  # +x turned to world +y
    assert heading(w, "ball", 0.0, "facing") == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)
    assert heading(w, "ball", 0.0) == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)  # still: facing


def test_travel_is_the_direction_of_the_velocity() -> None:
    walk = Waypoints(np.array([0.0, 2.0]), np.array([[0.0, 0, 1], [-3.0, 4.0, 1]]))
    w = _world(walk, yaw=0.0)
    assert heading(w, "ball", 1.0, "travel") == pytest.approx([-0.6, 0.8, 0.0])
    assert heading(w, "ball", 1.0) == pytest.approx([-0.6, 0.8, 0.0])  # auto: moving
    assert heading(w, "ball", 1.0, "facing") == pytest.approx([1.0, 0.0, 0.0])


def test_auto_takes_the_facing_under_the_least_speed_and_travel_of_a_still_one_is_zero() -> None:
    creep = Waypoints(np.array([0.0, 10.0]), np.array([[0.0, 0, 1], [0.0, 0.3, 1]]))  # 3 cm/s
    w = _world(creep, yaw=180.0)
    assert heading(w, "ball", 1.0) == pytest.approx([-1.0, 0.0, 0.0], abs=1e-12)
    assert heading(w, "ball", 1.0, min_speed=0.01) == pytest.approx([0.0, 1.0, 0.0])
    assert np.array_equal(heading(_world(), "ball", 0.0, "travel"), np.zeros(3))
