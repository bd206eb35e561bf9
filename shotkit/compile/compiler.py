"""compile_shot(LoadedShot) -> Plan: turn what the shot says into a task stack.

Everything here is deterministic numpy; problems that only show once the geometry is
known (a feature behind the camera at the start, a desired value of the wrong size)
are reported as located SpecErrors, all of them in one pass.
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from shotkit.compile.plan import FeatureTask, Plan, StopSettings
from shotkit.constraints.obstacles import build as build_obstacles
from shotkit.constraints.occlusion import build as build_occlusions
from shotkit.constraints.risk import build as build_prediction
from shotkit.errors import SpecError
from shotkit.features.base import Feature, feature_class, why_unmeasurable
from shotkit.geometry import se3
from shotkit.geometry.camera import PinholeCamera
from shotkit.geometry.primitives import Circle, Cylinder, Line, PointSet, Primitive, Sphere
from shotkit.geometry.rotations import euler_to_matrix, look_at, pose_from, quat_to_matrix
from shotkit.geometry.se3 import so3_exp
from shotkit.geometry.types import Array, Pose
from shotkit.lighting.spec import LIGHTING_SPECS
from shotkit.lighting.spec import build as build_lighting
from shotkit.moves.spec import MOVE_SPECS
from shotkit.moves.spec import build as build_move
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
    Source,
    SphereShape,
    World,
)
from shotkit.shotfile import scene as sc
from shotkit.shotfile import shot as sh
from shotkit.shotfile.common import PoseSpec
from shotkit.shotfile.load import LoadedShot, Located
from shotkit.tasks.control import ALL_FREE, TRIPOD, ControlSettings
from shotkit.tasks.gain import AdaptiveGain, ConstantGain
from shotkit.tasks.secondary import KeepDistance, MoveToward, SecondaryCost, WeightedCost

_AXES = ("vx", "vy", "vz", "wx", "wy", "wz")
_CONSTRAINT_BUILDERS: dict[str, Any] = {
    "avoid_obstacles": build_obstacles,
    "avoid_occlusions": build_occlusions,
    "predict_occlusions": build_prediction,
}
# Feature kinds whose desired value may be given as image positions, and how many.
_POINT_LIKE = {"point", "points", "centroid", "segment"}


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
    pos = np.asarray(p.position, dtype=np.float64)
    k = math.pi / 180.0 if p.degrees else 1.0
    if p.look_at is not None:
        return look_at(
            pos, np.asarray(p.look_at, dtype=np.float64), np.asarray(p.up, dtype=np.float64)
        )
    if p.quaternion is not None:
        R = quat_to_matrix(np.asarray(p.quaternion))
    elif p.theta_u is not None:
        R = so3_exp(np.asarray(p.theta_u) * k)
    elif p.euler is not None:
        R = euler_to_matrix(np.asarray(p.euler) * k, p.euler_seq)
    else:
        R = np.eye(3)
    return pose_from(R, pos)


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


# ----------------------------------------------------------------------------- features


def _point_of(world: World, ref: str) -> tuple[str, Array]:
    name, _, anchor = ref.partition(".")
    obj = world.obj(name)
    return name, (obj.anchors[anchor] if anchor else np.zeros(3))


def _points_source(world: World, refs: list[str] | tuple[str, ...]) -> Source:
    parts = [_point_of(world, r) for r in refs]
    names = {n for n, _ in parts}
    if len(names) == 1:
        return Source(((parts[0][0], PointSet(np.array([p for _, p in parts]))),))
    return Source(tuple((n, PointSet(p[None, :])) for n, p in parts))


def _feature_and_source(f: sh.FeatureSpec, world: World) -> tuple[Feature, Source]:
    if isinstance(f, sh.PointFeatureSpec):
        return feature_class("point")(n=1), _points_source(world, [f.point])
    if isinstance(f, sh.PointsFeatureSpec):
        return feature_class("point")(n=len(f.points)), _points_source(world, f.points)
    if isinstance(f, sh.CentroidFeatureSpec):
        return feature_class("centroid")(n=len(f.points)), _points_source(world, f.points)
    if isinstance(f, sh.SegmentFeatureSpec):
        return feature_class("segment")(representation=f.representation), _points_source(
            world, f.ends
        )
    if isinstance(f, sh.LineFeatureSpec):
        (name, a), (_, b) = _point_of(world, f.through[0]), _point_of(world, f.through[1])
        return feature_class("line")(), Source(((name, Line(a, b - a)),))
    if isinstance(f, sh.SphereFeatureSpec):
        shape = world.obj(f.object).shape
        assert isinstance(shape, SphereShape)
        return feature_class("sphere")(), Source(((f.object, Sphere(np.zeros(3), shape.radius)),))
    if isinstance(f, sh.CylinderFeatureSpec):
        shape = world.obj(f.object).shape
        assert isinstance(shape, CylinderShape)
        prim: Primitive = Cylinder(np.zeros(3), np.array([0.0, 0.0, 1.0]), shape.radius)
        return feature_class("cylinder")(), Source(((f.object, prim),))
    if isinstance(f, sh.CircleFeatureSpec):
        name, c = _point_of(world, f.centre)
        return feature_class("circle")(), Source(
            ((name, Circle(c, np.asarray(f.normal), f.radius)),)
        )
    assert isinstance(f, sh.DepthFeatureSpec)
    return feature_class("point")(n=1), _points_source(world, [f.point])  # replaced below


def _angle_rows(f: sh.FeatureSpec, feat: Feature) -> tuple[int, ...]:
    """Rows of ``desired.values`` given in degrees in the file (converted to radians)."""
    if f.kind == "line":
        return (1,)
    if f.kind == "cylinder":
        return (1, 3)
    if f.kind == "segment" and getattr(feat, "representation", "") == "polar":
        return (3,)
    return ()


#: Desired image positions closer than this (normalized units, ~0.001 px at f = 1000 px)
#: count as one spot.
_DEGENERATE = 1e-6


def _desired(
    f: sh.FeatureSpec,
    feat: Feature,
    prim: Primitive,
    camera: PinholeCamera,
    src: Located,
    loc: tuple[str | int, ...],
    problems: list[str],
) -> tuple[Array, Array | None]:
    d = f.desired
    dloc = (*loc, "desired")
    if d.from_camera is not None:
        T_cw = se3.inv(pose_of(d.from_camera))
        if not feat.in_front(T_cw, prim):
            why = why_unmeasurable(feat, T_cw, prim)
            problems.append(
                src.problem((*dloc, "from_camera"), f"{why} (seen from this reference camera)")
            )
            return np.zeros(feat.dim), None
        return feat.measure(T_cw, prim), feat.depth(T_cw, prim)
    if d.values is not None:
        vals = np.asarray(d.values, dtype=np.float64)
        if vals.size != feat.dim:
            problems.append(
                src.problem(
                    (*dloc, "values"), f"expected {feat.dim} values for a {f.kind}, got {vals.size}"
                )
            )
            return np.zeros(feat.dim), None
        rows = _angle_rows(f, feat)
        for r in rows:
            vals[r] = math.radians(vals[r])
        return vals, None
    # image positions
    if f.kind not in _POINT_LIKE and f.kind != "sphere":
        problems.append(
            src.problem(dloc, f"a {f.kind} feature takes desired 'from_camera' or 'values'")
        )
        return np.zeros(feat.dim), None
    key = (
        "normalized"
        if d.normalized is not None
        else "pixels"
        if d.pixels is not None
        else "fraction"
    )
    pts = np.asarray(getattr(d, key), dtype=np.float64).reshape(-1, 2)
    if key == "pixels":
        pts = camera.to_normalized(pts)
    elif key == "fraction":
        pts = camera.fraction_to_normalized(pts)
    if f.kind == "sphere":
        if pts.shape[0] != 1 or d.size is None:
            problems.append(src.problem(dloc, "a sphere takes one image position and a 'size'"))
            return np.zeros(feat.dim), None
        return np.array([pts[0, 0], pts[0, 1], d.size]), None
    want = feat.image_points(np.zeros(feat.dim)).shape[0] if f.kind != "segment" else 2
    if f.kind == "segment" and getattr(feat, "representation", "endpoints") != "endpoints":
        problems.append(
            src.problem(dloc, "a polar segment takes desired 'from_camera' or 'values'")
        )
        return np.zeros(feat.dim), None
    if pts.shape[0] != want:
        problems.append(
            src.problem((*dloc, key), f"expected {want} image position(s), got {pts.shape[0]}")
        )
        return np.zeros(feat.dim), None
    if f.kind in ("point", "points", "segment") and pts.shape[0] > 1:
        P = getattr(prim, "P", None)
        for j in range(1, pts.shape[0]):
            for i in range(j):
                same_spot = float(np.hypot(*(pts[j] - pts[i]))) < _DEGENERATE
                distinct = P is None or float(np.linalg.norm(P[j] - P[i])) > 1e-9
                if same_spot and distinct:
                    problems.append(
                        src.problem(
                            (*dloc, key, j),
                            f"image position {j} is the same as position {i}: two different"
                            " points cannot be seen at one spot (the camera would fly away"
                            " to shrink them together)",
                        )
                    )
                    return np.zeros(feat.dim), None
    depth = None if d.depth is None else np.full(want if f.kind != "centroid" else feat.n, d.depth)  # type: ignore[attr-defined]
    return pts.reshape(-1), depth


def _feature_task(
    i: int,
    loc: tuple[str | int, ...],
    f: sh.FeatureSpec,
    world: World,
    camera: PinholeCamera,
    T_cw0: Pose,
    src: Located,
    problems: list[str],
) -> FeatureTask | None:
    """Task ``i`` of the stack; ``loc`` is where it is written in the file."""
    feat, source = _feature_and_source(f, world)
    prim = source.at(world, 0.0)
    if isinstance(f, sh.DepthFeatureSpec):
        d = f.desired
        if d.from_camera is not None:
            z_star = float(se3.transform_points(se3.inv(pose_of(d.from_camera)), prim.P)[0, 2])  # type: ignore[union-attr]
        elif d.values is not None and len(d.values) == 1:
            z_star = float(d.values[0])
        else:
            problems.append(
                src.problem(
                    (*loc, "desired"),
                    "a depth feature takes desired 'values: [Z*]' (m) or 'from_camera'",
                )
            )
            return None
        if z_star <= 0:
            problems.append(src.problem((*loc, "desired"), "the desired depth must be positive"))
            return None
        feat = feature_class("depth")(z_star=z_star)
        s_star = np.zeros(1)
        depth_star = (
            feat.depth(se3.inv(pose_of(d.from_camera)), prim) if d.from_camera is not None else None
        )
    else:
        s_star, depth_star = _desired(f, feat, prim, camera, src, loc, problems)
    if not feat.in_front(T_cw0, prim):
        why = why_unmeasurable(feat, T_cw0, prim)
        problems.append(src.problem(loc, f"{why} (at the start)"))
        return None
    rows = None
    if f.rows is not None:
        bad = [r for r in f.rows if r >= feat.dim]
        if bad:
            problems.append(
                src.problem((*loc, "rows"), f"a {f.kind} has rows 0..{feat.dim - 1}; got {bad}")
            )
            return None
        rows = tuple(f.rows)
    name = f.name or (f"{f.kind}{i}")
    return FeatureTask(name, feat, source, s_star, depth_star, rows)


# ----------------------------------------------------------------------------- control


def _control(spec: sh.ControlSpec) -> ControlSettings:
    g = spec.gain
    gain = (
        ConstantGain(float(g))
        if isinstance(g, float | int)
        else AdaptiveGain(g.l0, g.linf, g.slope)
    )
    free = list(TRIPOD if spec.rig == "tripod" else ALL_FREE)
    for ax in spec.lock:
        free[_AXES.index(ax)] = False
    return ControlSettings(
        gain=gain,
        interaction=spec.interaction,
        free_axes=tuple(free),
        max_linear=spec.max_linear,
        max_angular=None if spec.max_angular is None else math.radians(spec.max_angular),
        smooth_start=spec.smooth_start,
        feedforward=spec.feedforward,
    )


def _build_cost(
    s: sh.SecondarySpec, world: World, name: str, task_objects: tuple[str, ...]
) -> SecondaryCost:
    """The cost of one validated ``secondary`` entry (``ValueError``: geometry problem)."""
    if isinstance(s, sh.MoveTowardSpec):
        return MoveToward(np.asarray(s.position, dtype=np.float64), name)
    if isinstance(s, sh.KeepDistanceSpec):
        obj, _, anchor = s.target.partition(".")
        return KeepDistance(obj, s.distance, anchor or None, name)
    if s.kind in _CONSTRAINT_BUILDERS:
        return _CONSTRAINT_BUILDERS[s.kind](s, world, task_objects=task_objects, name=name)
    if isinstance(s, LIGHTING_SPECS):
        return build_lighting(s, world, name)
    assert isinstance(s, MOVE_SPECS)
    return build_move(s, world, name)


def _secondary(
    shot: LoadedShot, world: World, src: Located, task_objects: tuple[str, ...] = ()
) -> tuple[WeightedCost, ...]:
    spec = shot.spec
    out: list[WeightedCost] = []
    problems: list[str] = []
    used: set[str] = set()
    for i, s in enumerate(spec.secondary):
        name = s.name or s.kind
        if name in used:
            name = f"{name}{i}"
        used.add(name)
        try:
            cost = _build_cost(s, world, name, task_objects)
        except ValueError as exc:  # a builder's geometric check, located at the entry
            problems.append(src.problem(shot.secondary_loc(i), str(exc)))
            continue
        out.append(WeightedCost(cost, s.weight))
    if problems:
        raise SpecError(problems)
    return tuple(out)


def _in_file_order(problems: list[str]) -> list[str]:
    """Located lines sorted by file, line and column (the order a user reads them)."""

    def key(line: str) -> tuple[str, int, int]:
        m = re.match(r"^(.*?):(\d+):(\d+): ", line)
        return (m[1], int(m[2]), int(m[3])) if m else (line, 0, 0)

    return sorted(problems, key=key)


def camera_of(spec: sh.CameraSpec) -> PinholeCamera:
    w, h = spec.resolution
    if spec.intrinsics is not None:
        k = spec.intrinsics
        return PinholeCamera(k.fx, k.fy, k.cx, k.cy, w, h)
    return PinholeCamera.from_fov(spec.fov if spec.fov is not None else 60.0, w, h)


def compile_shot(shot: LoadedShot) -> Plan:
    """Compile phase: a validated shot becomes a Plan.

    Raises
    ------
    SpecError
        Located problems that need the geometry (behind the camera, sizes...).
    """
    spec, src = shot.spec, shot.shot_src
    world = build_world(shot.scene, shot.meshes)
    camera = camera_of(spec.camera)
    T_wc0 = pose_of(spec.camera)
    T_cw0 = se3.inv(T_wc0)
    problems: list[str] = []
    tasks = [
        _feature_task(i, shot.task_loc(i), f, world, camera, T_cw0, src, problems)
        for i, f in enumerate(spec.task)
    ]
    control = _control(spec.control)
    if control.interaction != "current":
        for i, t in enumerate(tasks):
            if t is not None and t.depth_star is None and t.feature.kind != "depth":
                problems.append(
                    src.problem(
                        (*shot.task_loc(i), "desired"),
                        f"interaction '{control.interaction}' needs the desired depth:"
                        " give desired.depth or desired.from_camera",
                    )
                )
    names = [t.name for t in tasks if t is not None]
    for i, t in enumerate(tasks):
        if t is not None and names.count(t.name) > 1:
            problems.append(
                src.problem((*shot.task_loc(i), "name"), f"duplicate task name '{t.name}'")
            )
    task_objects = tuple(dict.fromkeys(o for t in tasks if t for o in t.source.objects))
    try:  # the secondary entries are checked too, so that every problem is told at once
        secondary = _secondary(shot, world, src, task_objects)
    except SpecError as exc:
        problems += exc.problems
    if problems:
        raise SpecError(_in_file_order(problems))
    return Plan(
        name=shot.name,
        camera=camera,
        T_wc0=T_wc0,
        dt=spec.timing.dt,
        world=world,
        tasks=tuple(t for t in tasks if t is not None),
        control=control,
        stop=StopSettings(spec.timing.duration, spec.stop.error_below, spec.stop.converged_below),
        fps=spec.timing.fps,
        secondary=secondary,
        metadata={
            "shot": str(shot.path),
            "scene": str(shot.scene_path) if shot.scene_path else "inline",
        },
    )
