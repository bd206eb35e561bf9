"""A keyed camera path in another tool's conventions, read in shotkit's (hand-made keys)."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.animation import Chain, Channel, NodeTransform
from shotkit.geometry.camerapath import CameraPath, ScalarKeys, orthonormal, step_twists
from shotkit.geometry.interchange import CV_TO_GL, Z_UP_TO_Y_UP


def test_scalar_keys_interpolate_hold_and_step() -> None:
    k = ScalarKeys(np.array([0.0, 1.0]), np.array([50.0, 30.0]))
    assert list(k.sample(np.array([-1.0, 0.5, 2.0]))) == [50.0, 40.0, 30.0]
    s = ScalarKeys(np.array([0.0, 1.0]), np.array([50.0, 30.0]), "STEP")
    assert list(s.sample(np.array([0.99, 1.0]))) == [50.0, 30.0]


def test_a_gltf_identity_node_is_a_camera_looking_along_y_at_the_horizon() -> None:
    # glTF: y up, camera down its -z; the identity node 1 m up (glTF y) looks along +y
    node = NodeTransform(translation=np.array([0.0, 1.0, 0.0]))
    path = CameraPath(Chain((node,)), Z_UP_TO_Y_UP.T, CV_TO_GL)
    T = path.poses(np.zeros(1))[0]
    assert np.allclose(T[:3, 3], [0.0, 0.0, 1.0])
    assert np.allclose(T[:3, :3], [[1, 0, 0], [0, 0, 1], [0, -1, 0]])  # x=+x, y=-z, z=+y


def test_a_parent_moves_its_child_and_the_offset_shifts_the_clock() -> None:
    parent = NodeTransform(
        channels=(Channel("translation", np.array([0.0, 2.0]), np.array([[0, 0, 0], [2, 0, 0.0]])),)
    )
    child = NodeTransform(translation=np.array([0.0, 0.0, 1.0]))
    path = CameraPath(Chain((parent, child)), time_offset=1.0, units=0.5)
    P = path.poses(np.array([0.0, 1.0, 2.0, 3.0, 9.0]))[:, :3, 3]
    assert np.allclose(P[:, 0], [0.0, 0.0, 0.5, 1.0, 1.0])  # keys at 1 .. 3 s, metres / 2
    assert np.allclose(P[:, 2], 0.5) and path.start == 1.0 and path.end == 3.0


def test_orthonormal_drops_a_scale_and_keeps_the_centre() -> None:
    T = np.eye(4)[None].copy()
    T[0, :3, :3] = np.diag([2.0, 3.0, 0.5]) @ se3.exp(np.array([0, 0, 0, 0.1, 0.2, 0.3]))[:3, :3]
    T[0, :3, 3] = [1.0, 2.0, 3.0]
    R = orthonormal(T)[0]
    assert np.allclose(R[:3, :3] @ R[:3, :3].T, np.eye(3)) and np.linalg.det(R[:3, :3]) > 0
    assert np.allclose(R[:3, 3], [1.0, 2.0, 3.0])


def test_step_twists_carry_each_pose_to_the_next() -> None:
    t = np.array([0.0, 0.1, 0.3])
    xi = np.array([0.5, 0.0, 0.2, 0.0, 0.3, -0.1])
    T = np.array([se3.exp(xi * s) for s in t])
    v = step_twists(t, T)
    assert np.allclose(v[0], xi) and np.allclose(v[1], xi) and np.allclose(v[2], v[1])
    for i in range(2):
        assert np.allclose(T[i] @ se3.exp(v[i] * (t[i + 1] - t[i])), T[i + 1])


def test_scalar_keys_refuse_times_that_go_back() -> None:
    with pytest.raises(ValueError, match="must not decrease"):
        ScalarKeys(np.array([1.0, 0.0]), np.array([1.0, 2.0]))
