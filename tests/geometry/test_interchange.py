"""Frame conventions of other tools: explicit cases and round trips."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry import interchange as ic
from shotkit.geometry.rotations import look_at
from shotkit.geometry.se3 import exp


def _pose(R, c) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = c
    return T


def _random_poses(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.array([exp(rng.normal(size=6) * 2.0) for _ in range(n)])


def test_camera_looking_along_world_y_at_the_horizon_is_the_identity_gltf_node() -> None:
    # x right = world +x, y down = world -z, z forward = world +y
    R = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    T = _pose(R, [1.0, 2.0, 3.0])
    node = ic.camera_to_gltf(T)
    np.testing.assert_allclose(node[:3, :3], np.eye(3), atol=1e-15)
    # the centre (x, y, z) is the glTF point (x, z, -y)
    np.testing.assert_allclose(node[:3, 3], [1.0, 3.0, -2.0])


def test_gltf_camera_axes_are_the_optical_axis_and_the_image_up() -> None:
    T = look_at(np.array([0.0, -5.0, 2.0]), np.array([3.0, 1.0, 0.5]))
    node = ic.camera_to_gltf(T)
    A = ic.Z_UP_TO_Y_UP[:3, :3]
    # glTF -z = the optical axis (CV +z), glTF +y = the image's up (CV -y), x = x
    np.testing.assert_allclose(-node[:3, 2], A @ T[:3, 2], atol=1e-12)
    np.testing.assert_allclose(node[:3, 1], -(A @ T[:3, 1]), atol=1e-12)
    np.testing.assert_allclose(node[:3, 0], A @ T[:3, 0], atol=1e-12)
    assert np.linalg.det(node[:3, :3]) == pytest.approx(1.0)


def test_camera_looking_down_is_a_gltf_camera_looking_down() -> None:
    # straight down (world -z), image up = world +y
    R = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    node = ic.camera_to_gltf(_pose(R, [0.0, 0.0, 10.0]))
    np.testing.assert_allclose(-node[:3, 2], [0.0, -1.0, 0.0], atol=1e-15)  # glTF down is -y
    np.testing.assert_allclose(node[:3, 1], [0.0, 0.0, -1.0], atol=1e-15)  # world +y is -z
    np.testing.assert_allclose(node[:3, 3], [0.0, 10.0, 0.0])


def test_z_up_to_y_up_maps_the_axes() -> None:
    P = np.eye(3)
    np.testing.assert_allclose(ic.points_to_yup(P), [[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    assert np.linalg.det(ic.Z_UP_TO_Y_UP) == pytest.approx(1.0)


def test_an_unrotated_object_is_an_unrotated_node_and_its_points_agree() -> None:
    T = _pose(np.eye(3), [4.0, 5.0, 6.0])
    node = ic.world_to_yup(T)
    np.testing.assert_allclose(node[:3, :3], np.eye(3))
    np.testing.assert_allclose(node[:3, 3], [4.0, 6.0, -5.0])
    # a point of the object lands in the same place either way
    T = _random_poses(1, 3)[0]
    p = np.array([0.3, -0.2, 0.9])
    world = (T @ np.append(p, 1.0))[:3]
    via = (node_full := ic.world_to_yup(T)) @ np.append(ic.points_to_yup(p[None])[0], 1.0)
    assert node_full.shape == (4, 4)
    np.testing.assert_allclose(via[:3], ic.points_to_yup(world[None])[0], atol=1e-12)


def test_opengl_camera_flips_y_and_z() -> None:
    T = _random_poses(1, 5)[0]
    gl = ic.camera_to_gl(T)
    np.testing.assert_allclose(gl[:3, 3], T[:3, 3])
    np.testing.assert_allclose(gl[:3, 0], T[:3, 0])
    np.testing.assert_allclose(gl[:3, 1], -T[:3, 1])
    np.testing.assert_allclose(gl[:3, 2], -T[:3, 2])


def test_round_trips() -> None:
    T = _random_poses(20)
    np.testing.assert_allclose(ic.camera_from_gltf(ic.camera_to_gltf(T)), T, atol=1e-12)
    np.testing.assert_allclose(ic.camera_from_gl(ic.camera_to_gl(T)), T, atol=1e-12)
    np.testing.assert_allclose(ic.world_from_yup(ic.world_to_yup(T)), T, atol=1e-12)
    t, q = ic.pose_to_trs(T)
    assert t.shape == (20, 3) and q.shape == (20, 4)
    np.testing.assert_allclose(ic.pose_from_trs(t, q), T, atol=1e-12)
    t1, q1 = ic.pose_to_trs(T[0])
    np.testing.assert_allclose(ic.pose_from_trs(t1, q1), T[0], atol=1e-12)


def test_continuous_quats_keep_the_rotations_and_never_flip() -> None:
    T = _random_poses(30, 7)
    _, q = ic.pose_to_trs(T)
    q[::2] *= -1.0
    c = ic.continuous_quats(q)
    assert np.all(np.einsum("ij,ij->i", c[1:], c[:-1]) >= 0.0)
    np.testing.assert_allclose(np.abs(np.einsum("ij,ij->i", c, q)), 1.0, atol=1e-12)


def test_refuses_what_is_not_a_pose() -> None:
    with pytest.raises(ValueError, match="pose"):
        ic.camera_to_gltf(np.eye(3))
