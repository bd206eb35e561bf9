"""The primary task stack evaluated at one camera pose and time.

``evaluate_tasks(plan, T_cw, t)`` measures every feature task of a Plan, builds its
interaction matrix as the control settings ask (current, desired or their mean) and its
error, keeps the task's rows, and stacks them. The closed loop (``sim.simulate``) calls
it at every step and ``api.describe`` at the start pose, so what ``shotkit compile``
reports is what the first control step sees.

With a zoom (``log_zoom``, the focal length's ``ln z`` from the start's) the features
are the zoomed ones, ``z**p s`` (``features.zoom``), and every ``L`` has the zoom's
seventh column.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.errors import SolveError
from shotkit.features.base import Feature, observe, why_unmeasurable
from shotkit.features.zoom import zoom_powers, zoom_scale, zoomed_interaction
from shotkit.geometry.primitives import Primitive
from shotkit.geometry.types import Array, Pose


@dataclass(frozen=True)
class TaskStack:
    """Every task of a Plan at one pose and time, rows selected, stacked in task order.

    Attributes
    ----------
    s, s_star, e : (k,)
        Features, desired features and errors (``k = plan.dim``).
    L : (k, 6) or (k, 7)
        Interaction matrix the control law uses (``plan.control.interaction``); with a
        zoom, 7 columns (the last ``d s / d ln z``).
    L_parts : tuple of (k_i, 6) or (k_i, 7)
        The same, one block per task (``L`` is their stack).
    L_current : tuple of (k_i, 6) or (k_i, 7)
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
    scales : tuple of (k_i,)
        With a zoom, per task ``z**p`` of its selected rows (zoomed = scale * unzoomed);
        empty without.
    primitives : tuple of Primitive
        Per task, its primitive in the world frame at this time (placed once per step:
        the feed-forward and the task's own rows read it too).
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
    scales: tuple[Array, ...] = ()
    primitives: tuple[Primitive, ...] = ()


def _zoomed(
    f: Feature, s1: Array, depth: Array, log_zoom: float
) -> tuple[Array, Array, Array, Array]:
    """``(s, L_cur, scale, powers)``: features ``s1`` (k,) zoomed to ``ln z``, their (k, 7)."""
    powers = zoom_powers(f)
    scale = zoom_scale(powers, log_zoom)
    s = scale * s1
    return s, zoomed_interaction(f.interaction(s1, depth), s, scale, powers), scale, powers


def evaluate_tasks(
    plan: Plan,
    T_cw: Pose,
    t: float,
    prims: Sequence[Primitive | None] | None = None,
    log_zoom: float | None = None,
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
    log_zoom : float or None
        ``ln z`` of the focal length (zoom on); None: the 6-column stack of a fixed lens.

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
    zoned = plan.has_zones
    placed: list[Primitive] = []
    raw_parts: list[Array] = []
    slope_parts: list[Array] = []
    scales: list[Array] = []
    for j, task in enumerate(plan.tasks):
        f = task.feature
        prim = prims[j] if prims is not None else None
        if prim is None:
            prim = task.source.at(world, t)
        placed.append(prim)
        s, depth, ok = observe(f, T_cw, prim)
        if not ok:
            why = why_unmeasurable(f, T_cw, prim)
            raise SolveError(
                f"{where}: at t={t:.3f}s the feature"
                f" '{task.name}' can no longer be measured: {why}; the task cannot be"
                " solved from here (try a smaller gain or another start)"
            )
        if log_zoom is None:
            L_cur = f.interaction(s, depth)
        else:
            s, L_cur, scale, powers = _zoomed(f, s, depth, log_zoom)
        if mode == "current":
            L = L_cur
        else:
            if task.depth_star is None:
                raise SolveError(f"{where}: feature '{task.name}' has no desired depth")
            if log_zoom is None:
                L_star = f.interaction(task.s_star, task.depth_star)
            else:  # at the desired features, seen through the current zoom
                L1 = f.interaction(task.s_star / scale, task.depth_star)
                L_star = zoomed_interaction(L1, task.s_star, scale, powers)
            L = L_star if mode == "desired" else 0.5 * (L_cur + L_star)
        if log_zoom is not None and task.limits is not None:
            mask = getattr(task.limits, "policy_rows", None)  # group framing's policy
            if mask is not None:
                L = mask(L, T_cw, prim)
        e = f.error(s, task.s_star)
        pts.append(f.image_points(s))
        if task.rows is not None:
            rows = list(task.rows)
            s, e, L, L_cur = s[rows], e[rows], L[rows], L_cur[rows]
            ss = task.s_star[rows]
            if log_zoom is not None:
                scale = scale[rows]
        else:
            ss = task.s_star
        if zoned:
            raw_parts.append(e)
            if task.zones is not None:
                e, sl = task.zones.shape(e)
            else:
                sl = np.ones(e.shape[0])
            slope_parts.append(sl)
        if log_zoom is not None:
            scales.append(scale)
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
            tuple(scales),
            tuple(placed),
        )
    return TaskStack(
        s_all,
        ss_all,
        e_all,
        L_all,
        tuple(L_parts),
        tuple(Lc_parts),
        img,
        scales=tuple(scales),
        primitives=tuple(placed),
    )
