"""Builder of ``follow_plan`` entries: resolve the entry, run the pre-pass, follow it.

Called by the compiler as ``build(entry, world, name=..., task_objects=..., start=...)``;
the entry's ``weight`` is the caller's to apply.
"""

from __future__ import annotations

import math

import numpy as np

from shotkit.constraints.common import select_objects
from shotkit.errors import EntryProblem
from shotkit.geometry.types import Pose
from shotkit.moves._common import ScenePoint
from shotkit.planning.follow import GuideFollowing
from shotkit.planning.guide import GuideOptions, motion_end, plan_guide
from shotkit.scene.world import World
from shotkit.shotfile.planning import DEFAULT_TOLERANCE, MIN_LAYERS, FollowPlanSpec

__all__ = ["follow_plan"]


def _attached(world: World, name: str) -> list[str]:
    """``name`` and every object attached to it, at any depth."""
    out = [name]
    for n, o in world.objects.items():
        p = o.attached_to
        while p is not None:
            if p == name:
                out.append(n)
                break
            p = world.obj(p).attached_to
    return out


def follow_plan(
    entry: FollowPlanSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> GuideFollowing:
    """Plan the entry's guide path (at compile time) and follow it.

    Parameters
    ----------
    entry : FollowPlanSpec
    world : World
    name : str
        Label of the cost.
    task_objects : tuple of str
        Objects of the primary task, left out of the default obstacles.
    start : Pose (4, 4)
        Camera pose ``T_wc`` at t = 0: the guide starts at its centre.

    Raises
    ------
    EntryProblem
        No horizon for a target that never stops; the start is the target point.
    ValueError
        An obstacle is not an object of the scene.
    """
    if start is None:
        raise ValueError("follow_plan needs the camera's start pose")
    target, anchor_name = entry.target.object, entry.target.anchor
    obj = world.obj(target)
    anchor = np.zeros(3) if anchor_name is None else np.asarray(obj.anchors[anchor_name])
    c0 = np.asarray(start[:3, 3], dtype=np.float64)
    p0 = world.pose(target, 0.0) @ np.append(anchor, 1.0)
    horizontal = math.hypot(float(c0[0] - p0[0]), float(c0[1] - p0[1]))
    distance = entry.distance
    if distance is None:
        if horizontal < 1e-6:
            raise EntryProblem(
                ("distance",), "follow_plan: the camera starts above the target (distance 0)"
            )
        distance = horizontal
    horizon = entry.horizon
    if horizon is None:
        end = motion_end(world, target)
        if end is None:
            raise EntryProblem(
                ("horizon",), f"follow_plan: {target} never stops moving: give a horizon (s)"
            )
        horizon = max(end, MIN_LAYERS * entry.step)
    names = None if entry.obstacles is None else [r.object for r in entry.obstacles]
    obstacles = select_objects(
        world,
        names,
        (*_attached(world, target), *task_objects),
        "follow_plan obstacles",
        role="obstacle",
    )
    opts = GuideOptions(
        distance=distance,
        height=float(c0[2]) if entry.height is None else entry.height,
        horizon=horizon,
        tolerance=DEFAULT_TOLERANCE if entry.tolerance is None else entry.tolerance,
        clearance=entry.clearance,
        sight_margin=entry.sight_margin,
        step=entry.step,
        angles=entry.angles,
        rings=entry.rings,
        max_speed=entry.max_speed,
        max_accel=entry.max_accel,
        ease_in=entry.ease_in,
        bearing=entry.bearing,
    )
    guide = plan_guide(world, target, anchor, obstacles, c0, opts)
    return GuideFollowing(
        guide.curve,
        name,
        entry.feedforward,
        guide=guide,
        stall_lag=entry.stall_lag,
        stall_time=entry.stall_time,
        target=ScenePoint(target, anchor_name),
        distance=distance,
    )
