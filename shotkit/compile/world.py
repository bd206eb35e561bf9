"""build_world(scene) -> World, and the camera of a shot: the file's scene made run-time."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from shotkit.camera.lens import FocusPull, Lens
from shotkit.camera.shake import Impulse, Shake
from shotkit.geometry.lens import pixel_pitch
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.rotations import euler_to_matrix, pose_from
from shotkit.geometry.so3 import quat_to_matrix
from shotkit.geometry.types import Array, Pose
from shotkit.scene.motion import CirclePath, LinePath, Motion, NodePath, Waypoints
from shotkit.scene.orientation import (
    DirectionTo,
    HeadingTrack,
    KeyedTurn,
    NodeTurn,
    Orientation,
    TravelDirection,
    WorldLink,
    heading_of,
)
from shotkit.scene.shapes import CapsuleShape, ProxiedShape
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
from shotkit.shotfile.camera import FocusPullSpec
from shotkit.shotfile.common import PoseSpec

__all__ = ["build_world", "camera_of", "lens_of", "pose_of", "shake_of"]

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
    """The run-time shape; an object of a glTF file with a mesh of its own (in ``meshes``)
    but another shape renders as its mesh (``ProxiedShape``)."""
    s = obj.shape
    if isinstance(s, sc.MeshSpec):
        v, f = meshes[obj.name]
        return MeshShape(s.path, v, f)
    proxy: BoxShape | SphereShape | CylinderShape | CapsuleShape | PlaneShape
    if isinstance(s, sc.BoxSpec):
        proxy = BoxShape(np.asarray(s.size, dtype=np.float64))
    elif isinstance(s, sc.SphereShapeSpec):
        proxy = SphereShape(s.radius)
    elif isinstance(s, sc.CylinderShapeSpec):
        proxy = CylinderShape(s.radius, s.height)
    elif isinstance(s, sc.CapsuleShapeSpec):
        proxy = CapsuleShape(s.radius, s.height)
    else:
        proxy = PlaneShape(np.asarray(s.size, dtype=np.float64))
    if obj.name in meshes:
        v, f = meshes[obj.name]
        return ProxiedShape(proxy, MeshShape(f"{obj.name} (glTF mesh)", v, f))
    return proxy


def _motion(obj: sc.ObjectSpec, tracks: dict[str, Any]) -> Motion | None:
    m, p0 = obj.motion, np.asarray(obj.pose.position, dtype=np.float64)
    if obj.name in tracks:  # a glTF node's animation
        tr = tracks[obj.name]
        return NodePath(tr.chain, tr.point, tr.base)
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


def _key_rotation(k: sc.TurnKeySpec) -> Array:
    """``R_key`` (3, 3) of a turn key: its quaternion, or ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    if k.quaternion is not None:
        return quat_to_matrix(np.asarray(k.quaternion, dtype=np.float64))
    yaw, pitch, roll = (math.radians(a) for a in (k.yaw, k.pitch, k.roll))
    return euler_to_matrix(np.array([roll, pitch, yaw]), "xyz")


def _turn(
    obj: sc.ObjectSpec, motion: Motion | None, T_wo: Pose, link: WorldLink
) -> Orientation | None:
    """The run-time turn of an object (``scene.orientation``), or None."""
    tn = obj.turn
    if tn is None:
        return None
    if isinstance(tn, sc.KeyedTurnSpec):
        times = np.array([k.t for k in tn.keys], dtype=np.float64)
        if tn.interp == "smooth" and all(k.quaternion is None for k in tn.keys):
            angles = np.radians([[k.yaw, k.pitch, k.roll] for k in tn.keys])
            return KeyedTurn.from_angles(times, angles, "smooth")
        return KeyedTurn(times, np.array([_key_rotation(k) for k in tn.keys]), tn.interp)
    h0 = heading_of(T_wo[:3, :3])
    if isinstance(tn, sc.FaceTravelSpec):
        assert motion is not None  # the file model refuses face_travel without a motion
        return HeadingTrack(TravelDirection(motion, tn.min_speed), h0, math.radians(tn.max_rate))
    if tn.point is not None:
        to = DirectionTo(link, obj.name, point=np.asarray(tn.point, dtype=np.float64))
    else:
        assert tn.target is not None
        anchor = None
        if tn.target.anchor is not None:
            anchor = np.asarray(link.anchors[tn.target.object][tn.target.anchor], float)
        to = DirectionTo(link, obj.name, target=tn.target.object, anchor=anchor)
    return HeadingTrack(to, h0, math.radians(tn.max_rate), tn.start)


def _node_turn(obj: sc.ObjectSpec, tracks: dict[str, Any]) -> Orientation | None:
    """The turn of a glTF object whose node's animation rotates it, or None."""
    tr = tracks.get(obj.name)
    if tr is None or tr.axes is None:
        return None
    return NodeTurn(tr.chain, tr.base[:3, :3], tr.axes, pose_of(obj.pose)[:3, :3])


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
    link = WorldLink(anchors={o.name: o.anchors for o in scene.objects})
    for o in scene.objects:
        color = tuple(o.material.color) + ((1.0,) if len(o.material.color) == 3 else ())
        T_wo = pose_of(o.pose)
        motion = _motion(o, scene.tracks)
        objects[o.name] = SceneObject(
            name=o.name,
            shape=_shape(o, meshes),
            T_wo=T_wo,
            material=Material(color, o.material.metallic, o.material.roughness),  # type: ignore[arg-type]
            motion=motion,
            anchors={k: np.asarray(v, dtype=np.float64) for k, v in o.anchors.items()},
            visible=o.visible,
            attached_to=o.attached_to,
            obstacle=o.obstacle,
            occluder=o.occluder,
            turn=_turn(o, motion, T_wo, link) or _node_turn(o, scene.tracks),
        )
    world = World(objects, tuple(_light(lt) for lt in scene.lights), tuple(scene.ambient))  # type: ignore[arg-type]
    link.world = world
    return world


def camera_of(spec: sh.CameraSpec) -> PinholeCamera:
    """The pinhole camera of a camera spec: its intrinsics, the lens's focal length, or
    its vertical fov (60 degrees by default)."""
    w, h = spec.resolution
    if spec.intrinsics is not None:
        k = spec.intrinsics
        return PinholeCamera(k.fx, k.fy, k.cx, k.cy, w, h)
    if spec.fov is None and spec.lens is not None and spec.lens.focal_length is not None:
        lens = lens_of(spec, None)
        assert lens is not None
        return lens.camera(w, h)
    return PinholeCamera.from_fov(spec.fov if spec.fov is not None else 60.0, w, h)


def lens_of(spec: sh.CameraSpec, camera: PinholeCamera | None) -> Lens | None:
    """The run-time lens of a camera spec (None without ``lens``).

    Without a ``focal_length`` the lens has the one that gives ``camera`` on its sensor:
    ``fy`` pixels times the sensor's pixel pitch (``shotkit.geometry.lens``).
    """
    ls = spec.lens
    if ls is None:
        return None
    sensor = ls.sensor_mm()
    focal = ls.focal_length
    if focal is None:
        assert camera is not None, "a lens without focal_length takes it from the camera"
        focal = camera.fy * pixel_pitch(sensor, spec.resolution, ls.fit)
    focus = ls.focus
    return Lens(
        focal_mm=float(focal),
        sensor_mm=(float(sensor[0]), float(sensor[1])),
        fit=ls.fit,
        f_stop=ls.f_stop,
        focus_distance=None if focus is None else focus.distance,
        focus_target=None
        if focus is None or focus.target is None
        else (focus.target.object, focus.target.anchor),
        sensor_name=ls.sensor if isinstance(ls.sensor, str) else None,
        pull=None if focus is None or focus.pull is None else _pull(focus.pull),
    )


def _pull(spec: FocusPullSpec) -> FocusPull:
    """The run-time focus pull of a shot file's ``focus.pull``."""
    return FocusPull(
        at=spec.at,
        over=spec.over,
        distance=spec.distance,
        target=None if spec.to is None else (spec.to.object, spec.to.anchor),
    )


def shake_of(spec: sh.CameraSpec) -> Shake | None:
    """The run-time shake of a camera spec, in SI units (None without ``shake``)."""
    sk = spec.shake
    if sk is None:
        return None
    rms, hz = np.zeros(6), np.ones(6)
    for part, k, scale in ((sk.translation, 0, 1.0), (sk.rotation, 3, math.pi / 180.0)):
        if part is not None:
            amp, freq = part.per_axis()
            rms[k : k + 3] = np.asarray(amp) * scale
            hz[k : k + 3] = freq
    impulses = tuple(
        Impulse(
            t=imp.t,
            translation=np.asarray(imp.translation or (0.0, 0.0, 0.0), dtype=np.float64),
            rotation=np.radians(np.asarray(imp.rotation or (0.0, 0.0, 0.0), dtype=np.float64)),
            decay=imp.decay,
            frequency=imp.frequency,
        )
        for imp in sk.impulses
    )
    return Shake(sk.seed, rms, hz, impulses)
