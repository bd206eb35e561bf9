"""build_world(scene) -> World, and the camera of a shot: the file's scene made run-time."""

from __future__ import annotations

import math

import numpy as np

from shotkit.geometry.camera import PinholeCamera
from shotkit.geometry.rotations import pose_from
from shotkit.geometry.types import Array, Pose
from shotkit.scene.motion import CirclePath, LinePath, Motion, Waypoints
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    Light,
    Material,
    MeshShape,
    PlaneShape,
    SceneObject,
    Shape,
    SphereShape,
    World,
)
from shotkit.shotfile import scene as sc
from shotkit.shotfile import shot as sh
from shotkit.shotfile.common import PoseSpec

__all__ = ["build_world", "camera_of", "pose_of"]

_Z_UP = np.array([0.0, 0.0, 1.0])


def _frame_with_z(z: Array, up: Array = _Z_UP) -> Array:
    """A rotation (3, 3) whose third column is ``z`` (normalized)."""
    z = np.asarray(z, dtype=np.float64)
    z = z / np.linalg.norm(z)
    helper = up if abs(float(z @ up)) < 0.99 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def pose_of(p: PoseSpec) -> Pose:
    """``T`` (4, 4) of a pose spec (angles in the file are degrees unless degrees=false)."""
    return p.matrix()


# ----------------------------------------------------------------------------- scene


def _shape(obj: sc.ObjectSpec, meshes: dict[str, tuple[Array, Array]]) -> Shape:
    s = obj.shape
    if isinstance(s, sc.BoxSpec):
        return BoxShape(np.asarray(s.size, dtype=np.float64))
    if isinstance(s, sc.SphereShapeSpec):
        return SphereShape(s.radius)
    if isinstance(s, sc.CylinderShapeSpec):
        return CylinderShape(s.radius, s.height)
    if isinstance(s, sc.PlaneSpec):
        return PlaneShape(np.asarray(s.size, dtype=np.float64))
    v, f = meshes[obj.name]
    return MeshShape(s.path, v, f)


def _motion(obj: sc.ObjectSpec) -> Motion | None:
    m, p0 = obj.motion, np.asarray(obj.pose.position, dtype=np.float64)
    if m is None:
        return None
    if isinstance(m, sc.WaypointsMotion):
        return Waypoints(
            np.array([w.t for w in m.points]), np.array([w.position for w in m.points]), m.interp
        )
    if isinstance(m, sc.LineMotion):
        return LinePath(p0, np.asarray(m.direction), m.speed, m.start, m.duration)
    centre = np.array([m.centre[0], m.centre[1], p0[2]])
    d = p0 - centre
    return CirclePath(
        centre,
        float(np.hypot(d[0], d[1])),
        m.speed,
        float(math.atan2(d[1], d[0])),
        m.clockwise,
        m.start,
    )


def _light(light: sc.LightSpec) -> Light:
    if isinstance(light, sc.PointLightSpec):
        pos = np.asarray(light.position, dtype=np.float64)
        return Light("point", pose_from(np.eye(3), pos), light.color, light.intensity)
    if isinstance(light, sc.DirectionalLightSpec):
        R = _frame_with_z(-np.asarray(light.direction, dtype=np.float64))
        return Light("directional", pose_from(R, np.zeros(3)), light.color, light.intensity)
    pos = np.asarray(light.position, dtype=np.float64)
    R = _frame_with_z(pos - np.asarray(light.look_at, dtype=np.float64))
    return Light(
        "spot",
        pose_from(R, pos),
        light.color,
        light.intensity,
        math.radians(light.inner_cone),
        math.radians(light.outer_cone),
    )


def build_world(scene: sc.SceneSpec, meshes: dict[str, tuple[Array, Array]] | None = None) -> World:
    """The run-time World of a validated scene."""
    meshes = meshes or {}
    objects: dict[str, SceneObject] = {}
    for o in scene.objects:
        color = tuple(o.material.color) + ((1.0,) if len(o.material.color) == 3 else ())
        objects[o.name] = SceneObject(
            name=o.name,
            shape=_shape(o, meshes),
            T_wo=pose_of(o.pose),
            material=Material(color, o.material.metallic, o.material.roughness),  # type: ignore[arg-type]
            motion=_motion(o),
            anchors={k: np.asarray(v, dtype=np.float64) for k, v in o.anchors.items()},
            visible=o.visible,
            attached_to=o.attached_to,
        )
    return World(objects, tuple(_light(lt) for lt in scene.lights), tuple(scene.ambient))  # type: ignore[arg-type]


def camera_of(spec: sh.CameraSpec) -> PinholeCamera:
    w, h = spec.resolution
    if spec.intrinsics is not None:
        k = spec.intrinsics
        return PinholeCamera(k.fx, k.fy, k.cx, k.cy, w, h)
    return PinholeCamera.from_fov(spec.fov if spec.fov is not None else 60.0, w, h)
