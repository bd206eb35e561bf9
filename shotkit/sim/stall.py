"""Reports of a camera that stops short: reactive stalls and sight lost while a view existed.

* A *reactive stall* (:func:`reactive_stalls`) is a span of at least
  :data:`STALL_TIME` s where the task error ``||e||`` does not decrease (it never falls
  more than :data:`STALL_DROP` of its value at the span's start), stays above
  :data:`STALL_FACTOR` times ``converged_below``, and the camera moves slower than
  :data:`STALL_SPEED` m/s: the camera is held (an obstacle, a framing row, a cost's
  balance) while its task is not done.
* *Lost sight* (:func:`lost_sight`) is a span where a target's visible fraction is under
  :data:`SIGHT_GATE`, measured on the frames or, without frames, estimated along the
  camera's actual path (:func:`sight_blocked`: the share of sight lines to the target's
  lattice that cross an obstacle or occluder box). Each span says whether a clear camera
  position existed then (the guide planner's candidate scan,
  :func:`shotkit.planning.guide.clear_position_exists`): a span with one is a miss of
  the camera, not of the scene.

Both are reported in ``summary.json``'s ``stall`` when ``control.plan: auto`` is on
(:func:`stall_extras`). Times in s, lengths in m, world frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from shotkit.geometry.types import Array
from shotkit.planning.build import auto_obstacles, seen_object
from shotkit.planning.guide import (
    GuideOptions,
    ObstacleBoxes,
    OneTarget,
    clear_position_exists,
    sight_and_clearance,
)
from shotkit.scene.world import World
from shotkit.trajectory.runs import run_spans, true_runs

__all__ = [
    "SIGHT_GATE",
    "STALL_DROP",
    "STALL_FACTOR",
    "STALL_SPEED",
    "STALL_TIME",
    "lost_sight",
    "reactive_stalls",
    "sight_blocked",
    "spans_below",
    "stall_extras",
]

#: Shortest reported stall (s).
STALL_TIME = 0.5
#: Camera speed (m/s) under which it counts as standing.
STALL_SPEED = 0.05
#: The error must stay above this multiple of ``converged_below``.
STALL_FACTOR = 10.0
#: Relative fall of ``||e||`` over a span that still counts as "not decreasing".
STALL_DROP = 0.01
#: Visible fraction under which sight counts as lost.
SIGHT_GATE = 0.95
#: Most times of a lost-sight span at which a clear position is looked for.
SCAN_TIMES = 8


def reactive_stalls(
    t: Array,
    error_norm: Array,
    speed: Array,
    converged_below: float,
    *,
    min_time: float = STALL_TIME,
    speed_below: float = STALL_SPEED,
    factor: float = STALL_FACTOR,
    drop: float = STALL_DROP,
) -> list[list[float]]:
    """Spans ``[t0, t1]`` (s) where the camera stands while its task error stays put.

    Parameters
    ----------
    t : (N,)
        Step times (s).
    error_norm : (N,)
        ``||e||`` per step.
    speed : (N,)
        Camera linear speed (m/s).
    converged_below : float
        The shot's convergence threshold on ``||e||``.

    Returns
    -------
    list of [t0, t1]
        Merged spans, each at least ``min_time`` long: every step in them stands
        (``speed < speed_below``, ``||e|| > factor * converged_below``) and, over every
        window of ``min_time`` inside, ``||e||`` never falls under ``(1 - drop)`` times
        its value at the window's start.
    """
    t = np.asarray(t, dtype=np.float64)
    e = np.asarray(error_norm, dtype=np.float64)
    v = np.asarray(speed, dtype=np.float64)
    stuck = np.isfinite(e) & (e > factor * converged_below) & (v < speed_below)
    n = t.size
    covered = np.zeros(n, dtype=bool)
    k = 0
    while k < n:
        if not stuck[k]:
            k += 1
            continue
        j = k
        while j + 1 < n and stuck[j + 1]:
            j += 1
        # the run k..j stands; windows of min_time inside it whose error does not fall
        for a in range(k, j + 1):
            b = int(np.searchsorted(t, t[a] + min_time - 1e-9, side="left"))
            if b > j:
                break
            if float(e[a : b + 1].min()) >= (1.0 - drop) * float(e[a]):
                covered[a : b + 1] = True
        k = j + 1
    return run_spans(t, covered)


def spans_below(t: Array, values: Array, gate: float) -> list[tuple[int, int]]:
    """Index ranges ``(i0, i1)`` (inclusive) of the runs of finite ``values`` (n,) under
    ``gate``; ``t`` (n,) their times (s), in increasing order."""
    v = np.asarray(values, dtype=np.float64)
    return true_runs(np.isfinite(v) & (v < gate))


def sight_blocked(
    world: World,
    target: str,
    obstacles: Sequence[str],
    positions: Array,
    ts: Array,
    frame: tuple[Array, Any] | None = None,
) -> Array:
    """Share (N,) of the sight lines from camera centres ``positions`` (N, 3) world m at
    ``ts`` (N,) s to the target's lattice (``planning.guide.target_lattice``) that cross
    a box of ``obstacles`` (world-axis bounds, not grown): a geometric estimate of the
    hidden share of the target, without frames (boxes bound the shapes, so it errs
    towards hidden).

    ``frame = (T_wc (N, 4, 4), PinholeCamera)`` counts only the lattice points inside
    the image (the framed part of the target: legs hidden under a table do not count in
    a close-up); a step with none inside counts as hidden (1).
    """

    ts = np.asarray(ts, dtype=np.float64)
    out = np.zeros(ts.size)
    if ts.size == 0 or (not obstacles and frame is None):
        return out
    lattice = OneTarget(world, target, np.zeros(3)).lattice(ts)
    boxes = ObstacleBoxes.of(world, obstacles)
    centres = boxes.centres(ts)
    for k in range(ts.size):
        pts = lattice[k]
        if frame is not None:
            T, cam = frame
            R, c = T[k, :3, :3], T[k, :3, 3]
            q = (pts - c) @ R  # camera frame (z forward)
            z = np.where(q[:, 2] > 1e-6, q[:, 2], np.inf)
            u = cam.fx * q[:, 0] / z + cam.cx
            v = cam.fy * q[:, 1] / z + cam.cy
            inside = np.isfinite(z) & (u >= 0) & (u <= cam.width) & (v >= 0) & (v <= cam.height)
            if not inside.any():
                out[k] = 1.0
                continue
            pts = pts[inside]
        if not obstacles:
            continue
        b, _ = sight_and_clearance(positions[k : k + 1], pts, centres[k], boxes.half, 0.0)
        out[k] = b[0]
    return out


def lost_sight(
    world: World,
    target: str,
    ts: Array,
    visibility: Array,
    positions: Array,
    blockers: tuple[Sequence[str], Sequence[str]],
    *,
    gate: float = SIGHT_GATE,
    source: str = "frames",
) -> list[dict[str, Any]]:
    """Spans where ``target`` was seen less than ``gate``, and whether a clear position
    existed then.

    Parameters
    ----------
    world : World
    target : str
        An object of the scene.
    ts : (F,)
        Times (s) of the visibility samples.
    visibility : (F,)
        Visible fraction at each (NaN: not measured).
    positions : (F, 3)
        The camera centre at each time (world, m): the rings of the scan are at its
        horizontal distance from the target and its height above it.
    blockers : (obstacles, occluders), each a sequence of str
        Boxes that must be kept clear of and block sight / that only block sight (as
        ``planning.build.auto_obstacles`` gives them).
    source : str
        Where the visibility came from (``frames`` or ``geometric``), reported.

    Returns
    -------
    list of dict
        ``target``, ``from``, ``to`` (s), ``min_visibility``, ``clear_position`` (a
        clear position existed at one of up to :data:`SCAN_TIMES` times of the span)
        and ``source``.
    """

    obstacles, occluders = blockers
    ts = np.asarray(ts, dtype=np.float64)
    one = OneTarget(world, target, np.zeros(3))
    out: list[dict[str, Any]] = []
    for i0, i1 in spans_below(ts, visibility, gate):
        idx = np.unique(np.linspace(i0, i1, min(SCAN_TIMES, i1 - i0 + 1)).round().astype(int))
        clear = False
        for i in idx:
            p = one.point(ts[i : i + 1])[0]
            c = positions[i]
            d = math.hypot(float(c[0] - p[0]), float(c[1] - p[1]))
            if d < 1e-6:
                continue
            opts = GuideOptions(
                distance=d, height=float(c[2]), horizon=1.0, height_offset=float(c[2] - p[2])
            )
            if clear_position_exists(world, one, obstacles, ts[i : i + 1], opts, occluders)[0]:
                clear = True
                break
        vis = np.asarray(visibility[i0 : i1 + 1], dtype=np.float64)
        out.append(
            {
                "target": target,
                "from": float(ts[i0]),
                "to": float(ts[i1]),
                "min_visibility": float(np.nanmin(vis)),
                "clear_position": clear,
                "source": source,
            }
        )
    return out


def stall_extras(
    plan: Any,
    traj: Any,
    frame_times: Array,
    visibility: Mapping[str, Array],
    gate: float = SIGHT_GATE,
) -> dict[str, Any]:
    """``reactive`` and ``lost_sight`` of ``summary.json``'s ``stall``.

    Parameters
    ----------
    plan : Plan
    traj : Trajectory
    frame_times : (F,)
        Times (s) of the measured frames.
    visibility : dict of str -> (F,)
        Measured visible fractions per target; without measurements the moving objects
        of the primary task are estimated geometrically at every step
        (:func:`sight_blocked`, over the part of their bound inside the image).
    gate : float
        Visible fraction under which sight counts as lost.
    """

    speed = np.linalg.norm(np.asarray(traj.v)[:, :3], axis=1)
    reactive = reactive_stalls(traj.t, traj.error_norm, speed, plan.stop.converged_below)
    world = plan.world
    task_objects = tuple(dict.fromkeys(o for t in plan.tasks for o in t.source.objects))
    # measured targets, else the moving task objects (an invisible framing object: the
    # visible body it is attached to)
    targets = [n for n in visibility if n in world.objects] or list(
        dict.fromkeys(seen_object(world, o) for o in task_objects if world.is_moving(o))
    )
    lost: list[dict[str, Any]] = []
    pos = np.asarray(traj.positions)
    for name in targets:
        # the task's objects and what is attached to them are no obstacles to each other
        # (an over-the-shoulder view looks past the other character on purpose)
        blockers = auto_obstacles(world, (name, *task_objects), task_objects)
        obstacles, occluders = blockers
        if name in visibility and np.asarray(frame_times).size:
            ft = np.asarray(frame_times, dtype=np.float64)
            at = np.clip(np.searchsorted(traj.t, ft - 1e-9), 0, traj.t.size - 1)
            lost += lost_sight(world, name, ft, visibility[name], pos[at], blockers, gate=gate)
        else:
            frame = (np.asarray(traj.T_wc), plan.camera)
            vis = 1.0 - sight_blocked(world, name, (*obstacles, *occluders), pos, traj.t, frame)
            lost += lost_sight(
                world,
                name,
                traj.t,
                vis,
                pos,
                blockers,
                gate=gate,
                source="geometric",
            )
    return {"reactive": reactive, "lost_sight": lost}
