"""The primary task stack evaluated at one camera pose and time.

``evaluate_tasks(plan, T_cw, t)`` measures every feature task of a Plan, builds its
interaction matrix as the control settings ask (current, desired or their mean) and its
error, keeps the task's rows, and stacks them. The closed loop (``sim.simulate``) calls
it at every step and ``api.describe`` at the start pose, so what ``shotkit compile``
reports is what the first control step sees.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.errors import SolveError
from shotkit.features.base import observe, why_unmeasurable
from shotkit.geometry.primitives import Primitive
from shotkit.geometry.types import Array, Pose


@dataclass(frozen=True)
class TaskStack:
    """Every task of a Plan at one pose and time, rows selected, stacked in task order.

    Attributes
    ----------
    s, s_star, e : (k,)
        Features, desired features and errors (``k = plan.dim``).
    L : (k, 6)
        Interaction matrix the control law uses (``plan.control.interaction``).
    L_parts : tuple of (k_i, 6)
        The same, one block per task (``L`` is their stack).
    L_current : tuple of (k_i, 6)
        Per task, the interaction matrix at the current features (for the moving-target
        feed-forward), rows selected.
    image_points : (m, 2)
        Representative image points of the current features (normalized coordinates).
    e_raw : (k,) or None
        The errors before the screen-space zones shaped them (``e`` is what the control
        law sees); None when no task has zones (then ``e`` is the raw error).
    slope : (k,) or None
        ``phi'(e_raw)`` per row, the scale of each row's feed-forward (1 for rows
        without a zone); None when no task has zones.
    """

    s: Array
    s_star: Array
    e: Array
    L: Array
    L_parts: tuple[Array, ...]
    L_current: tuple[Array, ...]
    image_points: Array
    e_raw: Array | None = None
    slope: Array | None = None


def evaluate_tasks(
    plan: Plan,
    T_cw: Pose,
    t: float,
    prims: Sequence[Primitive | None] | None = None,
) -> TaskStack:
    """Evaluate and stack the primary tasks of ``plan`` seen from ``T_cw`` at time ``t``.

    Parameters
    ----------
    plan : Plan
    T_cw : (4, 4)
        World-to-camera pose.
    t : float
        Time (s): where the moving objects are.
    prims : sequence of Primitive or None, optional
        Per task, its primitive in the world frame when it does not move (placed once by
        the caller); None entries (or no sequence) are placed at ``t`` here.

    Returns
    -------
    TaskStack

    Raises
    ------
    SolveError
        A feature cannot be measured from ``T_cw`` (behind the camera...), or the
        desired interaction matrix is asked for a feature without a desired depth.
    """
    world, mode = plan.world, plan.control.interaction
    where = plan.metadata.get("shot", plan.name)  # the shot file, for messages
    s_parts, ss_parts, e_parts, L_parts, Lc_parts = [], [], [], [], []
    pts = []
    zoned = any(task.zones is not None for task in plan.tasks)
    raw_parts: list[Array] = []
    slope_parts: list[Array] = []
    for j, task in enumerate(plan.tasks):
        f = task.feature
        prim = prims[j] if prims is not None else None
        if prim is None:
            prim = task.source.at(world, t)
        s, depth, ok = observe(f, T_cw, prim)
        if not ok:
            why = why_unmeasurable(f, T_cw, prim)
            raise SolveError(
                f"{where}: at t={t:.3f}s the feature"
                f" '{task.name}' can no longer be measured: {why}; the task cannot be"
                " solved from here (try a smaller gain or another start)"
            )
        L_cur = f.interaction(s, depth)
        if mode == "current":
            L = L_cur
        else:
            if task.depth_star is None:
                raise SolveError(f"{where}: feature '{task.name}' has no desired depth")
            L_star = f.interaction(task.s_star, task.depth_star)
            L = L_star if mode == "desired" else 0.5 * (L_cur + L_star)
        e = f.error(s, task.s_star)
        pts.append(f.image_points(s))
        if task.rows is not None:
            rows = list(task.rows)
            s, e, L, L_cur = s[rows], e[rows], L[rows], L_cur[rows]
            ss = task.s_star[rows]
        else:
            ss = task.s_star
        if zoned:
            raw_parts.append(e)
            if task.zones is not None:
                e, sl = task.zones.shape(e)
            else:
                sl = np.ones(e.shape[0])
            slope_parts.append(sl)
        s_parts.append(s)
        ss_parts.append(ss)
        e_parts.append(e)
        L_parts.append(L)
        Lc_parts.append(L_cur)
    if len(plan.tasks) == 1:
        s_all, ss_all, e_all, L_all = s_parts[0], ss_parts[0], e_parts[0], L_parts[0]
        img = pts[0]
    else:
        s_all = np.concatenate(s_parts)
        ss_all = np.concatenate(ss_parts)
        e_all = np.concatenate(e_parts)
        L_all = np.vstack(L_parts)
        img = np.vstack(pts)
    if zoned:
        return TaskStack(
            s_all,
            ss_all,
            e_all,
            L_all,
            tuple(L_parts),
            tuple(Lc_parts),
            img,
            np.concatenate(raw_parts),
            np.concatenate(slope_parts),
        )
    return TaskStack(s_all, ss_all, e_all, L_all, tuple(L_parts), tuple(Lc_parts), img)
