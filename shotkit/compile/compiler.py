"""compile_shot(LoadedShot) -> Plan: turn what the shot says into a task stack.

Each entry of ``task`` and ``secondary`` is built by the function its file model names
(``shotkit.shotfile.registry``); this module only loops over them. Everything here is
deterministic numpy; problems that only show once the geometry is known (a feature
behind the camera at the start, a desired value of the wrong size) are reported as
located SpecErrors, all of them in one pass, together with the load phase's reference
problems when it was asked to keep going.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from shotkit.compile.plan import (
    Beat,
    BeatRegion,
    BeatTrigger,
    FeatureTask,
    Plan,
    StopSettings,
    TriggerKind,
)
from shotkit.compile.world import build_world, camera_of, lens_of, pose_of, shake_of
from shotkit.errors import EntryProblem, SpecError
from shotkit.features.base import Feature, why_unmeasurable
from shotkit.features.group import GroupFeature, GroupLimits
from shotkit.features.sources import FeatureBuild
from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.primitives import PointSet, Primitive
from shotkit.geometry.types import Array, Pose
from shotkit.moves.height import HeightBand
from shotkit.moves.horizon import HorizonBand
from shotkit.moves.side import KeepSide
from shotkit.moves.vantage import Vantage, line_problem
from shotkit.scene.shapes import PlaneShape
from shotkit.scene.world import World
from shotkit.shotfile import shot as sh
from shotkit.shotfile.beats import BeatSpec
from shotkit.shotfile.camera_moves import ViewMove
from shotkit.shotfile.features import GroupFeatureSpec, ZoneSpec, _FeatureBase
from shotkit.shotfile.load import LoadedShot, Located, in_file_order
from shotkit.shotfile.planning import MAX_BAND_TOLERANCE, FollowPlanSpec
from shotkit.shotfile.profiles import control_keys
from shotkit.shotfile.registry import SecondaryEntry, resolve
from shotkit.tasks.control import ALL_FREE, TRIPOD, ControlSettings
from shotkit.tasks.gain import AdaptiveGain, ConstantGain
from shotkit.tasks.qp import InequalitySource
from shotkit.tasks.secondary import SecondaryCost, WeightedCost
from shotkit.tasks.zones import Zones
from shotkit.tasks.zoom import ZoomSettings

__all__ = ["build_world", "camera_of", "compile_shot", "pose_of"]

_AXES = ("vx", "vy", "vz", "wx", "wy", "wz")

#: Desired image positions closer than this (normalized units, ~0.001 px at f = 1000 px)
#: count as one spot.
_DEGENERATE = 1e-6

# ----------------------------------------------------------------------------- features


def _desired(
    f: _FeatureBase, feat: Feature, prim: Primitive, camera: PinholeCamera
) -> tuple[Array, Array | None]:
    """``(s*, depth*)`` of a feature entry's ``desired`` (``EntryProblem``: wrong for it)."""
    d = f.desired
    if d.from_camera is not None:
        T_cw = se3.inv(pose_of(d.from_camera))
        if not feat.in_front(T_cw, prim):
            why = why_unmeasurable(feat, T_cw, prim)
            raise EntryProblem(
                ("desired", "from_camera"), f"{why} (seen from this reference camera)"
            )
        return feat.measure(T_cw, prim), feat.depth(T_cw, prim)
    if d.values is not None:
        vals = np.asarray(d.values, dtype=np.float64)
        if vals.size != feat.dim:
            raise EntryProblem(
                ("desired", "values"), f"expected {feat.dim} values for a {f.kind}, got {vals.size}"
            )
        for r in f.angle_rows():
            vals[r] = math.radians(vals[r])
        return vals, None
    # image positions
    form = f.image_form()
    if form is None:
        raise EntryProblem(("desired",), f"a {f.what()} takes desired 'from_camera' or 'values'")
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
    if form == "sphere":
        if pts.shape[0] != 1 or d.size is None:
            raise EntryProblem(("desired",), "a sphere takes one image position and a 'size'")
        return np.array([pts[0, 0], pts[0, 1], d.size]), None
    want = feat.image_points(np.zeros(feat.dim)).shape[0]
    if pts.shape[0] != want:
        raise EntryProblem(
            ("desired", key), f"expected {want} image position(s), got {pts.shape[0]}"
        )
    P = getattr(prim, "P", None)
    for j in range(1, pts.shape[0]):
        for i in range(j):
            same_spot = float(np.hypot(*(pts[j] - pts[i]))) < _DEGENERATE
            distinct = P is None or float(np.linalg.norm(P[j] - P[i])) > 1e-9
            if same_spot and distinct:
                raise EntryProblem(
                    ("desired", key, j),
                    f"image position {j} is the same as position {i}: two different"
                    " points cannot be seen at one spot (the camera would fly away"
                    " to shrink them together)",
                )
    depth = None if d.depth is None or P is None else np.full(P.shape[0], d.depth)
    return pts.reshape(-1), depth


@dataclass(frozen=True)
class _TaskScene:
    """What every task of a shot is built against.

    Attributes
    ----------
    world : World
    camera : PinholeCamera
        The output camera (a builder may take it: frame fractions).
    T_cw0 : Pose (4, 4)
        The camera's start pose, world to camera.
    f_zoom : object
        The shot's ``control.zoom`` entry (None without a zoom).
    """

    world: World
    camera: PinholeCamera
    T_cw0: Pose
    f_zoom: object = None


def _tasks(shot: LoadedShot, scene: _TaskScene, problems: list[str]) -> list[FeatureTask | None]:
    """Every task of the shot's stack, in order (None: a broken entry, or one with a
    problem, told in ``problems``)."""
    return [
        None
        if shot.task_loc(i) in shot.broken
        else _feature_task(
            i,
            shot.task_loc(i),
            f,  # type: ignore[arg-type]
            scene,
            shot.shot_src,
            problems,
        )
        for i, f in enumerate(shot.spec.task)
    ]


def _feature_task(
    i: int,
    loc: tuple[str | int, ...],
    f: _FeatureBase,
    scene: _TaskScene,
    src: Located,
    problems: list[str],
    at_start: bool = True,
) -> FeatureTask | None:
    """Task ``i`` of the stack; ``loc`` is where it is written in the file, ``scene``
    what it is built against; its problems go to ``problems``. ``at_start``: the task
    is in force at the start, where it must be seen (a beat's new task is measured when
    the beat fires, in the loop)."""
    world, camera, T_cw0, f_zoom = scene.world, scene.camera, scene.T_cw0, scene.f_zoom
    builder = resolve(type(f))
    # a builder may take the output camera (keyword ``camera``: frame fractions)
    if "camera" in inspect.signature(builder).parameters:
        made: FeatureBuild = builder(f, world, camera=camera)
    else:
        made = builder(f, world)
    feat, source = made.feature, made.source
    prim = source.at(world, 0.0)
    try:
        if made.desired is not None:
            feat, s_star, depth_star = made.desired(prim)
        else:
            s_star, depth_star = _desired(f, feat, prim, camera)
    except EntryProblem as p:
        problems.append(src.problem((*loc, *p.loc), p.message))
        if made.desired is not None:
            return None
        s_star, depth_star = np.zeros(feat.dim), None
    if at_start and not feat.in_front(T_cw0, prim):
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
    zones = None
    if f.zone is not None:
        zones = _zones(f.zone, feat, rows, camera)
        if zones is None:
            problems.append(
                src.problem(
                    (*loc, "zone"),
                    f"a zone needs image positions (x/y rows); a {f.kind} feature"
                    + (" (rows selected)" if rows is not None else "")
                    + " has none",
                )
            )
    limits = None
    if isinstance(f, GroupFeatureSpec) and f.policy != "dolly" and f_zoom is None:
        problems.append(
            src.problem(
                (*loc, "policy"),
                f"policy '{f.policy}' needs the zoom: give control.zoom (a fov range)",
            )
        )
    if isinstance(f, GroupFeatureSpec) and f.policy == "dolly_then_zoom" and f.distance is None:
        problems.append(
            src.problem(
                (*loc, "distance"),
                "policy 'dolly_then_zoom' needs a distance range: the zoom takes over at its ends",
            )
        )
    if isinstance(f, GroupFeatureSpec) and isinstance(feat, GroupFeature):
        limits = GroupLimits(feat, camera, f.margin, f.distance, policy=f.policy, preview=f.preview)
    name = f.name or (f"{f.kind}{i}")
    return FeatureTask(name, feat, source, s_star, depth_star, rows, zones, limits, kind=f.kind)


def _zones(
    spec: ZoneSpec, feat: Feature, rows: tuple[int, ...] | None, camera: PinholeCamera
) -> Zones | None:
    """Per-row zones (normalized units) of a feature's image-position rows (labels ``x*``
    and ``y*``); None when it has no such row."""
    labels = feat.labels if rows is None else tuple(feat.labels[r] for r in rows)
    axis = [lb[0] if lb[:1] in ("x", "y") else None for lb in labels]
    if not any(axis):
        return None
    to_norm = {"x": camera.width / camera.fx, "y": camera.height / camera.fy}
    soft = spec.soft if spec.soft is not None else spec.dead
    k = len(labels)
    dead, sft = np.zeros(k), np.zeros(k)
    hard, reach, speed = np.full(k, np.inf), np.ones(k), np.ones(k)
    for j, a in enumerate(axis):
        if a is None:
            continue
        c, ia = to_norm[a], "xy".index(a)
        dead[j], sft[j] = spec.dead[ia] * c, soft[ia] * c
        if spec.hard is not None:
            hard[j] = spec.hard[ia] * c
        reach[j], speed[j] = spec.reach * c, spec.speed * c
    return Zones(dead, sft, hard, reach, speed)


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
        solver=spec.solver,
        max_linear_accel=spec.max_linear_accel,
        max_angular_accel=None
        if spec.max_angular_accel is None
        else math.radians(spec.max_angular_accel),
        max_linear_jerk=spec.max_linear_jerk,
        max_angular_jerk=None
        if spec.max_angular_jerk is None
        else math.radians(spec.max_angular_jerk),
        horizon=_horizon(spec.horizon),
        distance_band=spec.distance_band,
        plan_auto=spec.plan == "auto",
        safety_first=spec.profile == "cinematic" and spec.solver == "qp",
    )


def _foreground(spec: sh.ShotSpec) -> tuple[str, ...]:
    """The objects the shot frames at the edge by design: an ``external_view``'s
    ``other`` (the over-the-shoulder foreground), unless it is the subject too."""
    move = spec.move
    if not isinstance(move, ViewMove) or move.kind != "external_view":
        return ()
    other, subject = move.other.object, move.subject.object
    return () if other == subject else (other,)


def _hold_task(
    spec: sh.ShotSpec, tasks: list[FeatureTask | None], src: Located, problems: list[str]
) -> None:
    """``expect.hold`` names a task with a dead zone (its ``zone_inside`` metric)."""
    hold = spec.expect.hold if spec.expect is not None else None
    if hold is None:
        return
    found = [t for t in tasks if t is not None and t.name == hold.task]
    if not found:
        names = ", ".join(t.name for t in tasks if t is not None)
        problems.append(
            src.problem(
                ("expect", "hold", "task"), f"no task named {hold.task!r} (the tasks: {names})"
            )
        )
    elif found[0].zones is None or not bool((found[0].zones.dead > 0.0).any()):
        problems.append(
            src.problem(
                ("expect", "hold", "task"),
                f"task {hold.task!r} has no dead zone to hold in: give it zone.dead",
            )
        )


def _horizon(value: str | float) -> float | None:
    """``control.horizon`` as a roll target (rad), None for ``free``."""
    if value == "free":
        return None
    return 0.0 if value == "level" else math.radians(float(value))


def _zoom(
    spec: sh.ShotSpec, camera: PinholeCamera, src: Located, problems: list[str]
) -> ZoomSettings | None:
    """``control.zoom`` as settings; a start outside the fov range is a located problem."""
    z = spec.control.zoom
    if z is None:
        return None
    fov0 = math.degrees(camera.vfov)
    narrow, wide = z.fov
    if not narrow <= fov0 <= wide:
        problems.append(
            src.problem(
                ("control", "zoom", "fov"),
                f"the camera starts at a vertical fov of {fov0:.6g} degrees, outside the"
                f" zoom range [{narrow:g}, {wide:g}]",
            )
        )
        return None
    return ZoomSettings.from_fov(fov0, (narrow, wide), z.max_rate)


def _cost_names(spec: sh.ShotSpec) -> list[str]:
    """The name of each secondary entry's cost, in order: its ``name`` or its kind, with
    the entry's index after a name taken before."""
    names: list[str] = []
    for i, s in enumerate(spec.secondary):
        name = s.name or s.kind
        names.append(f"{name}{i}" if name in names else name)
    return names


def _line_problems(
    shot: LoadedShot, secondary: tuple[WeightedCost, ...], world: World, problems: list[str]
) -> None:
    """A ``vantage`` whose schedule puts the camera across a ``keep_side`` line (and that
    says ``across_line: refuse``): a located problem at the vantage entry."""
    sides = [w.cost for w in secondary if isinstance(w.cost, KeepSide)]
    if not sides:
        return
    locs = {n: shot.secondary_loc(i) for i, n in enumerate(_cost_names(shot.spec))}
    for w in secondary:
        if not isinstance(w.cost, Vantage):
            continue
        for side in sides:
            message = line_problem(w.cost, side, world, shot.spec.timing.duration)
            if message is not None:
                problems.append(shot.shot_src.problem(locs[w.cost.name], message))


def _secondary(
    shot: LoadedShot,
    world: World,
    src: Located,
    task_objects: tuple[str, ...],
    T_wc0: Pose,
    problems: list[str],
    control: ControlSettings,
) -> tuple[tuple[WeightedCost, ...], tuple[InequalitySource, ...]]:
    """The secondary costs, and the row sources of ``rows_only`` entries.

    ``control.distance_band`` is the default ``band`` of a built cost that has one
    (``keep_distance``, ``follow_plan``) and the default ``tolerance`` of a
    ``follow_plan``'s rings.
    """
    spec = shot.spec
    out: list[WeightedCost] = []
    rows: list[InequalitySource] = []
    band = control.distance_band
    for i, (s, name) in enumerate(zip(spec.secondary, _cost_names(spec), strict=True)):
        assert isinstance(s, SecondaryEntry)
        loc = shot.secondary_loc(i)
        if loc in shot.broken:
            continue
        if s.needs_qp and spec.control.solver != "qp":
            problems.append(
                src.problem(
                    loc,
                    f"a {s.kind} is a hard constraint on the camera's motion: it needs"
                    " control.solver: qp",
                )
            )
            continue
        if getattr(s, "band", None) is not None and spec.control.solver != "qp":
            problems.append(
                src.problem(
                    (*loc, "band"), "a distance band is hard rows: it needs control.solver: qp"
                )
            )
            continue
        if getattr(s, "rows_only", False) and getattr(s, "band", None) is None and band is None:
            continue  # rows only, and no band: nothing to build
        if band is not None and isinstance(s, FollowPlanSpec) and s.tolerance is None:
            # the rings inside the band
            s = s.model_copy(update={"tolerance": min(band, MAX_BAND_TOLERANCE)})
        try:
            cost: SecondaryCost = resolve(type(s))(
                s, world, name=name, task_objects=task_objects, start=T_wc0
            )
        except EntryProblem as p:
            problems.append(src.problem((*loc, *p.loc), p.message))
            continue
        except ValueError as exc:  # a builder's geometric check, located at the entry
            problems.append(src.problem(loc, str(exc)))
            continue
        if band is not None and getattr(cost, "band", False) is None:
            cost = replace(cost, band=band)  # type: ignore[type-var]
        if getattr(s, "rows_only", False):
            if isinstance(cost, InequalitySource) and getattr(cost, "band", None) is not None:
                rows.append(cost)
            continue
        out.append(WeightedCost(cost, s.weight))
    return tuple(out), tuple(rows)


#: Height (m) above a ground plane the cinematic camera's centre never goes under.
GROUND_CLEARANCE = 0.1


#: Least distance (m) from the cinematic camera's centre to the surface of a group's
#: member: a group framed by its size draws the camera in, and people walk into it.
SUBJECT_CLEARANCE = 0.5


def _implicit_rows(
    control: ControlSettings,
    world: World,
    T_wc0: Pose,
    tasks: Sequence[FeatureTask] = (),
    *,
    hold_height: bool = True,
) -> tuple[InequalitySource, ...]:
    """The row sources the control settings imply (no entry of the shot names them):
    ``control.horizon``'s :class:`~shotkit.moves.horizon.HorizonBand`, and under
    ``safety_first`` a floor :data:`GROUND_CLEARANCE` above the ground (a static,
    horizontal plane under the camera's start): a camera never dives through the floor,
    where a planar target's mirror image can trap it. A framed group also gets the
    subjects' clearance and, per group, its members' sight rows (:func:`_member_sight`);
    ``hold_height`` (no secondary drives the camera's position) lets those keep the
    camera near its start's height when no head needs it higher."""
    if control.solver != "qp":
        return ()
    rows: list[InequalitySource] = []
    if control.horizon is not None:
        rows.append(HorizonBand(control.horizon, free_axes=control.free_axes))
    ground = _ground_height(world, float(T_wc0[2, 3]))
    if control.safety_first and ground is not None:
        rows.append(HeightBand(low=ground + GROUND_CLEARANCE, margin=0.0, name="ground"))
    members = tuple(
        dict.fromkeys(
            o for t in tasks if isinstance(t.feature, GroupFeature) for o in t.source.objects
        )
    )
    if control.safety_first and members:
        from shotkit.constraints.obstacles import ObstacleAvoidance  # start-up: safety_first only

        rows.append(ObstacleAvoidance(world, members, safety=SUBJECT_CLEARANCE, name="subjects"))
        start = float(T_wc0[2, 3]) if hold_height else None
        rows.extend(_member_sight(world, tasks, start, lift=any(control.free_axes[:3])))
    return tuple(rows)


def _member_sight(
    world: World, tasks: Sequence[FeatureTask], start: float | None, *, lift: bool = True
) -> list[InequalitySource]:
    """Per group whose targets lie on two or more objects (a member's body may then hide
    another's target) a :class:`~shotkit.constraints.member_sight.MemberSight` and, when
    the camera can move (``lift``), an :class:`~shotkit.constraints.over_heads.OverHeads`
    (with its height band about ``start``, m, when given)."""
    from shotkit.constraints.member_sight import MemberSight  # start-up: groups only
    from shotkit.constraints.over_heads import OverHeads  # start-up: groups only

    out: list[InequalitySource] = []
    for k, t in enumerate(tasks):
        if not isinstance(t.feature, GroupFeature):
            continue
        parts = [(o, p) for o, p in t.source.parts if isinstance(p, PointSet)]
        if (
            len(parts) != len(t.source.parts)
            or len({o for o, _ in parts}) < 2
            or any(p.P.shape[0] != 1 for _, p in parts)
        ):
            continue
        targets = [
            (o, np.asarray(p.P[0], dtype=np.float64), float(r))
            for (o, p), r in zip(parts, t.feature.radii, strict=True)
        ]
        suffix = f"{k}" if k else ""
        out.append(MemberSight(world, targets, name="member_sight" + suffix))
        if lift:
            out.append(OverHeads(world, targets, name="over_heads" + suffix, start=start))
    return out


def _ground_height(world: World, z0: float) -> float | None:
    """Height (m) of the highest static horizontal plane object below ``z0`` (the ground),
    None when the scene has none at least :data:`GROUND_CLEARANCE` under the camera."""
    best: float | None = None
    for name, obj in world.objects.items():
        if not isinstance(obj.shape, PlaneShape) or world.is_moving(name):
            continue
        T = world.pose(name, 0.0)
        if abs(float(T[2, 2])) < 1.0 - 1e-9:  # the plane's normal is its frame's z
            continue
        z = float(T[2, 3])
        if z + GROUND_CLEARANCE < z0 and (best is None or z > best):
            best = z
    return best


def _levels(
    shot: LoadedShot,
    tasks: list[FeatureTask | None],
    control: ControlSettings,
    src: Located,
    problems: list[str],
) -> tuple[tuple[int, ...], ...]:
    """Priority levels (indices into the built tasks), highest first; () when every task
    has the same priority (one level)."""
    prio = [
        (f.priority if isinstance(f, _FeatureBase) else 1, i)
        for i, f in enumerate(shot.spec.task)
        if tasks[i] is not None
    ]
    if len({p for p, _ in prio}) < 2:
        return ()
    if control.solver != "qp":
        for p, i in prio:
            if p != 1:
                problems.append(
                    src.problem(
                        (*shot.task_loc(i), "priority"),
                        "priority levels need control.solver: qp (the projection law"
                        " stacks every task on one level)",
                    )
                )
        return ()
    index = {i: k for k, (_, i) in enumerate(sorted(prio, key=lambda pi: pi[1]))}
    return tuple(tuple(index[i] for q, i in prio if q == p) for p in sorted({p for p, _ in prio}))


#: Secondary kinds that already drive the camera's position: no automatic guide beside them.
_POSITION_DRIVERS = frozenset(
    {"dolly", "crane", "follow_curve", "follow_plan", "move_toward", "vantage"}
)


def _ref_point(world: World, ref: object) -> tuple[str, Array]:
    """``(object, anchor (3,) object frame m)`` of a file reference (``object.anchor``)."""
    name, anchor = ref.object, ref.anchor  # type: ignore[attr-defined]
    return name, (np.zeros(3) if anchor is None else np.asarray(world.obj(name).anchors[anchor]))


def _auto_plan(
    spec: sh.ShotSpec,
    world: World,
    tasks: list[FeatureTask],
    control: ControlSettings,
    secondary: tuple[WeightedCost, ...],
    T_wc0: Pose,
) -> WeightedCost | None:
    """The guide of ``control.plan: auto`` (``shotkit.planning.build.auto_guide``), or
    None: when the camera position is not free (a tripod, vx vy vz all locked, or a
    secondary that drives the position, or a group framed with ``policy: zoom``, the
    lens alone: a guide drew that camera 11.2 m back from the spreading group), when no
    target moves, or when nothing lies in the region the camera may sweep."""
    from shotkit.planning.build import AUTO_WEIGHT, AutoTargets, auto_guide  # start-up

    if spec.control.rig == "tripod" or not any(control.free_axes[:3]):
        return None
    if any(getattr(t, "policy", None) == "zoom" for t in spec.task):
        return None
    if any(s.kind in _POSITION_DRIVERS for s in spec.secondary):
        return None
    anchors: dict[str, list[Array]] = {}
    for t in tasks:
        for obj, prim in t.source.parts:
            P = getattr(prim, "P", None)
            anchors.setdefault(obj, []).append(
                np.zeros(3) if P is None else np.asarray(P, dtype=np.float64).mean(0)
            )
    members = [(o, np.mean(a, axis=0)) for o, a in anchors.items()]
    dialogue = None
    side = next((s for s in spec.secondary if s.kind == "keep_side"), None)
    if side is not None:
        members = [_ref_point(world, side.line[0])]  # type: ignore[attr-defined]
        other = _ref_point(world, side.line[1])  # type: ignore[attr-defined]
        dialogue = (other, str(side.side), float(side.margin))  # type: ignore[attr-defined]
    limits = next(
        (t.limits.distance for t in tasks if getattr(t.limits, "distance", None) is not None),
        None,
    )
    used = {w.cost.name for w in secondary}
    name = "guide" if "guide" not in used else "auto_guide"
    auto = auto_guide(
        world,
        AutoTargets(members, dialogue, limits),
        T_wc0,
        spec.timing.duration,
        task_objects=tuple(anchors),
        name=name,
        band=control.distance_band,
    )
    return None if auto is None else WeightedCost(auto.cost, AUTO_WEIGHT)


def _zoom_problems(
    shot: LoadedShot, tasks: Sequence[FeatureTask | None], problems: list[str]
) -> None:
    """Under ``control.zoom``: the features that do not say how they scale with the
    focal length, and the lighting costs (which render through the start's lens)."""
    src = shot.shot_src
    for i, t in enumerate(tasks):
        if t is not None and getattr(t.feature, "zoom_powers", None) is None:
            problems.append(
                src.problem(
                    shot.task_loc(i),
                    f"a {t.feature.kind} feature does not say how it scales with the"
                    " focal length (zoom_powers): it cannot be used with control.zoom",
                )
            )
    for i, s in enumerate(shot.spec.secondary):
        if s.kind in ("maximize_intensity", "maximize_contrast"):
            problems.append(
                src.problem(
                    shot.secondary_loc(i),
                    "the lighting costs render through the start's lens: they cannot"
                    " be used with control.zoom yet",
                )
            )


def _task_problems(
    shot: LoadedShot,
    tasks: Sequence[FeatureTask | None],
    control: ControlSettings,
    problems: list[str],
) -> None:
    """The tasks without the desired depth a desired or mean interaction needs, and the
    duplicate task names."""
    src = shot.shot_src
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


def _hard_zone_problems(
    shot: LoadedShot,
    tasks: Sequence[FeatureTask | None],
    control: ControlSettings,
    problems: list[str],
) -> None:
    """The hard zone limits of a shot that does not use the qp solver."""
    src = shot.shot_src
    if control.solver != "qp":
        for i, t in enumerate(tasks):
            if t is not None and t.zones is not None and t.zones.has_hard:
                problems.append(
                    src.problem(
                        (*shot.task_loc(i), "zone", "hard"),
                        "hard limits need control.solver: qp (they are inequality rows)",
                    )
                )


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
    problems: list[str] = list(shot.problems)
    tasks = _tasks(shot, _TaskScene(world, camera, T_cw0, spec.control.zoom), problems)
    control = _control(spec.control)
    zoom = _zoom(spec, camera, src, problems)
    if zoom is not None:
        control = replace(control, zoom=zoom)
        _zoom_problems(shot, tasks, problems)
    _task_problems(shot, tasks, control, problems)
    levels = _levels(shot, tasks, control, src, problems)
    _hold_task(spec, tasks, src, problems)
    _hard_zone_problems(shot, tasks, control, problems)
    task_objects = tuple(dict.fromkeys(o for t in tasks if t for o in t.source.objects))
    # the secondary entries are checked too, so that every problem is told at once
    secondary, entry_rows = _secondary(shot, world, src, task_objects, T_wc0, problems, control)
    _line_problems(shot, secondary, world, problems)
    beats = _beats(shot, _TaskScene(world, camera, T_cw0, spec.control.zoom), tasks, problems)
    if problems:
        raise SpecError(in_file_order(problems))
    metadata = {
        "shot": str(shot.path),
        "scene": str(shot.scene_path) if shot.scene_path else "inline",
    }
    if control.plan_auto:
        built = [t for t in tasks if t is not None]
        auto = _auto_plan(spec, world, built, control, secondary, T_wc0)
        if auto is not None:
            secondary = (*secondary, auto)
            metadata["guide"] = "auto"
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
        rows=(
            *_implicit_rows(
                control,
                world,
                T_wc0,
                [t for t in tasks if t is not None],
                hold_height=not any(s.kind in _POSITION_DRIVERS for s in spec.secondary),
            ),
            *entry_rows,
        ),
        levels=levels,
        metadata=metadata,
        lens=lens_of(spec.camera, camera),
        shake=shake_of(spec.camera),
        control_keys=control_keys(spec.control, shot.control_sources),
        foreground=_foreground(spec),
        beats=beats,
    )


# ----------------------------------------------------------------------------- beats


def _trigger(
    b: BeatSpec, loc: tuple[str | int, ...], src: Located, duration: float, last: float | None
) -> tuple[BeatTrigger, list[str]]:
    """A beat's trigger, and its problems: a time after the shot's end, or before the
    time of the beat before it (``last``)."""
    problems: list[str] = []
    if b.at is not None:
        if b.at > duration:
            problems.append(
                src.problem(
                    (*loc, "at"),
                    f"the beat at {b.at:g} s is after the end of the shot"
                    f" (timing.duration: {duration:g} s)",
                )
            )
        if last is not None and b.at < last:
            problems.append(
                src.problem(
                    (*loc, "at"),
                    f"the beat at {b.at:g} s comes before the beat before it ({last:g} s):"
                    " beats fire in order, list them in time order",
                )
            )
        return BeatTrigger("at", time=float(b.at)), problems
    w = b.when
    assert w is not None  # BeatSpec: at or when
    r = w.enters if w.enters is not None else w.leaves
    if r is not None:
        assert w.subject is not None  # WhenSpec
        if r.size is not None:
            region = BeatRegion("box", np.array(r.center), 0.5 * np.array(r.size))
        else:
            region = BeatRegion("sphere", np.array(r.center), np.full(3, float(r.radius or 0.0)))
        edge: TriggerKind = "enters" if w.enters is not None else "leaves"
        subject, anchor = w.subject.object, w.subject.anchor
        return BeatTrigger(edge, subject=subject, anchor=anchor, region=region), problems
    kind: TriggerKind = "visible" if w.visible is not None else "hidden"
    ref = w.visible if w.visible is not None else w.hidden
    assert ref is not None
    return BeatTrigger(kind, subject=ref.object, anchor=ref.anchor), problems


def _new_desired(
    b: BeatSpec,
    loc: tuple[str | int, ...],
    scene: _TaskScene,
    in_force: dict[str, tuple[_FeatureBase, FeatureTask]],
    src: Located,
    problems: list[str],
) -> tuple[tuple[str, Array], ...]:
    """A beat's new desired features of the tasks in force (``in_force``: by name, the
    entry and the task), each read as the task's own ``desired``."""
    out = []
    for name, d in b.desired.items():
        if name not in in_force:
            known = ", ".join(in_force) or "none"
            problems.append(
                src.problem(
                    (*loc, "desired", name), f"no task '{name}' in force here (tasks: {known})"
                )
            )
            continue
        f, task = in_force[name]
        prim = task.source.at(scene.world, 0.0)
        try:
            s_to, _ = _desired(
                f.model_copy(update={"desired": d}), task.feature, prim, scene.camera
            )
        except EntryProblem as p:
            problems.append(src.problem((*loc, "desired", name, *p.loc[1:]), p.message))
            continue
        out.append((name, s_to))
    return tuple(out)


def _beats(
    shot: LoadedShot, scene: _TaskScene, tasks: list[FeatureTask | None], problems: list[str]
) -> tuple[Beat, ...]:
    """The shot's beats, in order, with their problems told in ``problems``: a time
    after the end or out of order, a task name not in force, a new task that cannot be
    built."""
    spec, src = shot.spec, shot.shot_src
    in_force = {
        t.name: (f, t)
        for f, t in zip(spec.task, tasks, strict=True)
        if t is not None and isinstance(f, _FeatureBase)
    }
    out: list[Beat] = []
    last: float | None = None
    for j, b in enumerate(spec.beats):
        loc: tuple[str | int, ...] = ("beats", j)
        if loc in shot.broken:
            continue
        trigger, told = _trigger(b, loc, src, spec.timing.duration, last)
        problems.extend(told)
        last = b.at if b.at is not None else last
        name = b.name or f"beat{j}"
        if b.task is None:
            desired = _new_desired(b, loc, scene, in_force, src, problems)
            out.append(Beat(name, trigger, b.over, desired=desired))
            continue
        made = [
            _feature_task(k, (*loc, "task", k), f, scene, src, problems, at_start=False)  # type: ignore[arg-type]
            for k, f in enumerate(b.task)
        ]
        new = tuple(t for t in made if t is not None)
        in_force = {t.name: (f, t) for f, t in zip(b.task, made, strict=True) if t is not None}  # type: ignore[misc]
        out.append(Beat(name, trigger, b.over, tasks=new))
    return tuple(out)
