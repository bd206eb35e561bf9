"""Scenes iterate their nodes in the order they were added (so frames are a function of
the shot, not of a process's memory addresses)."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.render.gl import build_scene, ensure_platform
from shotkit.scene.world import BoxShape, Light, SceneObject, World

pytestmark = pytest.mark.render


def _world(n: int) -> World:
    objs = {}
    for k in range(n):  # every box at the same distance from the origin: ties in draw order
        a = 2.0 * np.pi * k / n
        T = np.eye(4)
        T[:3, 3] = (3.0 * np.cos(a), 3.0 * np.sin(a), 0.5)
        objs[f"b{k:02d}"] = SceneObject(f"b{k:02d}", BoxShape(np.full(3, 0.5)), T)
    lights = []
    for k in range(6):
        T = np.eye(4)
        T[:3, 3] = (k - 2.5, 1.0, 4.0)
        lights.append(Light("point" if k % 2 else "spot", T, intensity=float(k + 1)))
    return World(objs, tuple(lights))


def test_mesh_and_light_nodes_come_in_insertion_order() -> None:
    ensure_platform()
    world = _world(24)
    gl = build_scene(
        world,
        PinholeCamera.from_fov(60.0, 64, 48),
        background=(0.0, 0.0, 0.0),
        znear=0.05,
        zfar=100.0,
    )
    scene = gl.scene
    assert [n.name for n in scene.mesh_nodes] == list(world.objects)
    assert [n.name for n in scene.light_nodes] == [f"light{k}" for k in range(6)]
    assert [n.name for n in scene.point_light_nodes] == ["light1", "light3", "light5"]
    assert [n.name for n in scene.spot_light_nodes] == ["light0", "light2", "light4"]
    assert [n.name for n in scene.camera_nodes] == ["camera"]
