"""Occlusion prediction with a turning occluder: a bar swinging into a line of sight
is seen posed at each step's rotation (boxes turn), and an anchor on a turning object
moves at ``v + w x r``."""

from __future__ import annotations

import math

import numpy as np

from shotkit.constraints.common import ref_velocity
from shotkit.constraints.sweep import OcclusionRisk
from shotkit.geometry.rotations import look_at
from shotkit.scene.motion import LinePath
from shotkit.scene.orientation import KeyedTurn
from shotkit.scene.world import BoxShape, SceneObject, SphereShape, World


def _pose(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _world() -> World:
    """A target 5 m ahead of the camera along +y; a 4 m bar centred 1.5 m to the side of
    the line of sight, turning from along y (clear of it) at t = 0 to along x (across
    it: x in [-0.5, 3.5]) at t = 2."""
    bar = SceneObject(
        "bar", BoxShape(np.array([4.0, 0.1, 1.0])), _pose([1.5, 0.0, 1.0]),
        turn=KeyedTurn.from_angles([0.0, 2.0], [[math.pi / 2, 0, 0], [0.0, 0, 0]]),
    )  # fmt: skip
    target = SceneObject(
        "target", SphereShape(0.1), _pose([0.0, 5.0, 1.0]),
        motion=LinePath(np.array([0.0, 5.0, 1.0]), np.array([1.0, 0, 0]), 0.0),
        anchors={"side": np.array([0.5, 0.0, 0.0])},
        turn=KeyedTurn.from_angles([0.0, 2.0], [[0.0, 0, 0], [math.pi, 0, 0]]),
    )  # fmt: skip
    return World({"bar": bar, "target": target})


def test_a_turning_bar_is_seen_at_its_rotation() -> None:
    world = _world()
    risk = OcclusionRisk(world, ["target"], horizon=1.0, samples=20)
    T_wc = look_at([0.0, -5.0, 1.0], [0.0, 5.0, 1.0])
    # along y it is clear of the line of sight x = 0; along x it crosses it
    assert math.isinf(risk.predict(T_wc, None, 0.0).t_occlusion[0])
    assert risk.predict(T_wc, None, 2.0).t_occlusion[0] == 0.0
    assert risk.predict(T_wc, None, 3.0).t_occlusion[0] == 0.0


def test_an_anchor_on_a_turning_object_moves_at_w_cross_r() -> None:
    world = _world()
    # turning pi/2 rad/s about z, the anchor 0.5 m out on x at t = 0: (0, pi/4, 0) m/s
    np.testing.assert_allclose(
        ref_velocity(world, "target.side", 0.0), [0.0, math.pi / 4, 0.0], atol=1e-12
    )
    np.testing.assert_allclose(ref_velocity(world, "target", 0.5), np.zeros(3), atol=1e-12)
