"""Ground: floor planes (what the plots draw as a backdrop) and ground (what costs ignore)."""

from __future__ import annotations

import numpy as np

from shotkit.constraints.common import select_objects
from shotkit.geometry.rotations import euler_to_matrix, pose_from
from shotkit.scene.ground import GROUND_HEIGHT, is_floor_plane, is_ground
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, PlaneShape, SceneObject, SphereShape, World

FLOOR = PlaneShape(np.array([10.0, 10.0]))
I = np.eye(4)


def _world(**objs: tuple) -> World:
    return World(
        {n: SceneObject(n, s, T, motion=m) for n, (s, T, m) in objs.items()},
    )


def test_floor_plane_is_a_plane_with_a_vertical_normal() -> None:
    assert is_floor_plane(FLOOR, I)
    assert is_floor_plane(FLOOR, pose_from(euler_to_matrix(np.array([np.pi, 0.0, 0.0])), [0, 0, 3]))
    tilted = pose_from(euler_to_matrix(np.array([0.3, 0.0, 0.0])), [0.0, 0.0, 0.0])
    assert not is_floor_plane(FLOOR, tilted)
    assert not is_floor_plane(BoxShape(np.array([10.0, 10.0, 0.01])), I)  # flat, not a plane


def test_ground_is_static_floor_or_flat_on_the_floor() -> None:
    rug_h = GROUND_HEIGHT  # top exactly at GROUND_HEIGHT: still ground
    up = pose_from(np.eye(3), [0.0, 0.0, 0.5 * rug_h])
    world = _world(
        floor=(FLOOR, I, None),
        lifted_floor=(FLOOR, pose_from(np.eye(3), [0.0, 0.0, 2.0]), None),
        wall=(FLOOR, pose_from(euler_to_matrix(np.array([np.pi / 2, 0.0, 0.0])), [0, 0, 1]), None),
        rug=(BoxShape(np.array([2.0, 1.0, rug_h])), up, None),
        crate=(BoxShape(np.array([1.0, 1.0, 1.0])), pose_from(np.eye(3), [0, 0, 0.5]), None),
        ball=(SphereShape(0.01), I, None),
        raft=(FLOOR, I, LinePath(np.zeros(3), np.array([1.0, 0.0, 0.0]), 1.0)),
    )
    got = {n: is_ground(world, n) for n in world.objects}
    assert got == {
        "floor": True,
        "lifted_floor": True,  # a horizontal plane at any height
        "wall": False,
        "rug": True,
        "crate": False,
        "ball": True,  # its top is 1 cm above z = 0
        "raft": False,  # moving: never ground for the costs...
    }
    assert is_floor_plane(world.obj("raft").shape, world.pose("raft", 0.0))  # ...a floor for plots
    assert select_objects(world, None) == ("wall", "crate", "raft")
