"""simulate(plan) -> Trajectory: the closed loop, step by step, deterministic.

Each step: place the scene at ``t``, measure every feature from the current camera
pose, stack ``s``, ``e`` and ``L`` (current / desired / mean), evaluate the secondary
costs, add the moving-target feed-forward, apply the control law and integrate with the
exact SE(3) exponential ``T_wc <- T_wc @ exp(v dt)``. No I/O, no randomness; the plan
is never modified.

With zoom on (``plan.control.zoom``) the loop also carries ``ln z`` of the focal length:
the features are measured through it, the law returns ``(v, zeta)`` and
``ln z <- ln z + zeta dt``; the field of view of every step is ``Trajectory.fov``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from shotkit.compile.plan import FeatureTask, Plan
from shotkit.errors import SolveError
from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera, zoomed_vfov
from shotkit.geometry.primitives import PointSet, Primitive
from shotkit.geometry.types import Array, Pose
from shotkit.scene.ground import is_floor_plane
from shotkit.sim.stack import TaskStack, evaluate_tasks
from shotkit.tasks.braking import Braking, ImageBraking
from shotkit.tasks.control import ControlSettings, control_law
from shotkit.tasks.qp import (
    BRAKING_SHARE,
    FRAMING,
    POLY_SCALE,
    Inequalities,
    InequalitySource,
    qp_law,
)
from shotkit.tasks.secondary import StepContext
from shotkit.tasks.zoom import rate_bounds
from shotkit.trajectory import ObjectTrack, Trajectory

ProgressFn = Callable[[int, int], None]
_FD_STEP = 1e-5  # s, central-difference step for multi-object feed-forward
#: The per-step metrics of a ``safety_first`` run: the bits of the row categories that
#: gave way (``QPOutput.gave_way``) and the largest slack of each tier (m/s or rad/s).
GAVE_WAY_METRICS = ("qp_gave_way", "qp_slack_safety", "qp_slack_comfort", "qp_slack_framing")


def braking_of(ctrl: ControlSettings, dt: float) -> Braking | None:
    """The braking the dampers assume (``StepContext.brake``): ``safety_first`` with a
    linear acceleration bound only, else None.

    Without a jerk bound the deceleration is ``POLY_SCALE max_linear_accel``, what the
    inner polytope of the acceleration bound allows in every direction (its faces sit at
    that radius), and the jerk ``A / (2 dt)``, the steepest braking curve one step
    resolves (its slope at the stop, ``2 J / A``, is ``1 / dt``).

    Under a jerk bound both are ``BRAKING_SHARE`` of the bounds (what the viable speed
    rows count on too), and the step ``dt`` is given: the dampers then count on the
    approach acceleration (:func:`shotkit.tasks.braking.damper_upper`). Braking at the
    polytope's inradius would leave nothing for the camera's other axes: a damper that
    binds there asks any lateral acceleration to vanish at once, which the jerk bound
    forbids (walking_dialogue_0 at 6.76 s: 27 m/s^3); and the camera frame turns.
    """
    if not ctrl.safety_first or ctrl.max_linear_accel is None:
        return None
    if ctrl.max_linear_jerk is None:
        a = POLY_SCALE * ctrl.max_linear_accel
        return Braking(a, a / (2.0 * dt), ctrl.max_linear)
    image = None
    if ctrl.max_angular_accel is not None and ctrl.max_angular_jerk is not None:
        image = ImageBraking(
            BRAKING_SHARE * ctrl.max_linear_accel,
            BRAKING_SHARE * ctrl.max_angular_accel,
            BRAKING_SHARE * ctrl.max_linear_jerk,
            BRAKING_SHARE * ctrl.max_angular_jerk,
            dt,
        )
    return Braking(
        BRAKING_SHARE * ctrl.max_linear_accel,
        BRAKING_SHARE * ctrl.max_linear_jerk,
        ctrl.max_linear,
        dt,
        image,
    )


def _task_rows(task: FeatureTask, a: Array) -> Array:
    return a if task.rows is None else a[list(task.rows)]


def _zone_rows(
    plan: Plan,
    stack: TaskStack,
    ds: Array | None,
    brake: ImageBraking | None = None,
    v_prev: Array | None = None,
) -> Inequalities:
    """The hard-limit rows (m, 6) of every task with zones, from the raw errors (braking
    curves with ``brake`` and a previous twist ``v_prev``)."""
    assert stack.e_raw is not None
    if brake is not None and v_prev is None:
        v_prev = np.zeros(6)  # the first step: the camera at rest
    G_parts, up_parts = [], []
    start = 0
    for task, L in zip(plan.tasks, stack.L_parts, strict=True):
        k = task.dim
        if task.zones is not None and task.zones.has_hard:
            sl = slice(start, start + k)
            q = task.zones.rows(stack.e_raw[sl], L, None if ds is None else ds[sl], brake, v_prev)
            G_parts.append(q.G)
            up_parts.append(q.upper)
        start += k
    if not G_parts:
        return Inequalities(np.zeros((0, 6)), np.zeros(0))
    return Inequalities(np.vstack(G_parts), np.concatenate(up_parts), FRAMING)


def _zone_slices(plan: Plan) -> list[tuple[str, NDArray[np.intp]]]:
    """Per task with a dead or soft zone: its name and the stacked rows (indices) the
    zone shapes (rows of zero width are not zoned)."""
    out: list[tuple[str, NDArray[np.intp]]] = []
    start = 0
    for task in plan.tasks:
        z = task.zones
        if z is not None:
            rows = np.flatnonzero((z.dead > 0.0) | (z.soft > 0.0))
            if rows.size:
                out.append((task.name, start + rows))
        start += task.dim
    return out


def _point_velocities(plan: Plan, task: FeatureTask, prim: PointSet, t: float) -> Array:
    """World velocities (n, 3) of the points of a task's point set: each point moves
    with its own object, ``v + w x p`` (exact, from the objects' twists)."""
    parts = task.source.parts
    if len(parts) == 1:
        xi = plan.world.twist(parts[0][0], t)
        return xi[:3] + np.cross(xi[3:], prim.P)
    vel = np.empty_like(prim.P)
    for j, (name, _) in enumerate(parts):
        xi = plan.world.twist(name, t)
        vel[j] = xi[:3] + np.cross(xi[3:], prim.P[j])
    return vel


def _limit_rows(
    plan: Plan,
    task: FeatureTask,
    prim: Primitive,
    T_cw: Pose,
    t: float,
    log_z: float | None = None,
    moving: bool = True,
) -> Inequalities:
    """A task's own hard rows (``task.limits``) at its primitive ``prim`` of this step,
    with its points' own velocities (camera frame, the camera still); with a zoom
    (``log_z``: ``ln z``) the rows have the zoom's column too. ``moving``: whether an
    object of the task moves (False: no drift)."""
    assert isinstance(prim, PointSet)
    drift = None
    ahead: list[tuple[float, PointSet]] = []
    if moving:
        drift = _point_velocities(plan, task, prim, t) @ T_cw[:3, :3].T
        end = plan.stop.duration
        for tau in task.limits.preview_times():
            t_f = min(t + tau, end)  # the targets hold their last pose after the shot
            if t_f - t > 1e-9:
                prim_f = task.source.at(plan.world, t_f)
                assert isinstance(prim_f, PointSet)
                ahead.append((t_f - t, prim_f))
    G, upper = task.limits.rows(T_cw, prim, drift, log_z, ahead)
    return Inequalities(G, upper, FRAMING)


def _target_motion(
    plan: Plan,
    task: FeatureTask,
    prim: Primitive,
    T_cw: Pose,
    t: float,
    L_cur: Array,
    scale: Array | None = None,
) -> Array:
    """Image motion ``(ds/dt)_target`` (rows of the task) caused by the objects' motion
    (the caller asks only for a task on a moving object).

    A primitive on one rigid object moving with spatial twist ``xi_w`` is seen as if the
    camera moved with ``-Ad(T_cw) xi_w``: exactly ``L @ (-Ad(T_cw) xi_w)``. A point set
    spread over several objects moves each point with its own object's velocity
    ``v + w x p``; the feature's derivative along those velocities is taken by a central
    difference in space (exact velocities, so no lag at the start or at a kink).
    With a zoom, ``L_cur`` (k, 7) is the zoomed one and ``scale`` (k,) the rows' ``z**p``.
    """
    objs = task.source.objects
    if len(objs) == 1:
        xi = plan.world.twist(objs[0], t)
        return L_cur[:, :6] @ (-(se3.adjoint(T_cw) @ xi))
    assert isinstance(prim, PointSet)  # the task's primitive at t (evaluate_tasks placed it)
    vel = _point_velocities(plan, task, prim, t)
    f = task.feature
    sp = f.measure(T_cw, PointSet(prim.P + _FD_STEP * vel))
    sm = f.measure(T_cw, PointSet(prim.P - _FD_STEP * vel))
    ds = _task_rows(task, f.error(sp, sm) / (2.0 * _FD_STEP))
    return ds if scale is None else scale * ds


def _metric_columns(by_cost: dict[tuple[str, str], Array], n: int) -> dict[str, Array]:
    """Metrics by name: ``key`` when one cost reports it, ``<cost>.<key>`` when several do
    (two occlusion costs both report ``occluded``: neither may hide the other)."""
    count: dict[str, int] = {}
    for _, key in by_cost:
        count[key] = count.get(key, 0) + 1
    return {
        (key if count[key] == 1 else f"{cost}.{key}"): a[:n].copy()
        for (cost, key), a in by_cost.items()
    }


def _step_camera(plan: Plan, log_z: float) -> PinholeCamera:
    """The output camera of a step: with a zoom, at its focal length ``ln z``."""
    zoom = plan.control.zoom
    if zoom is None:
        return plan.camera
    return plan.camera.with_vfov(float(zoomed_vfov(zoom.vfov0, log_z)))


def _record(
    by_cost: dict[tuple[str, str], Array],
    columns: dict[str, Array],
    name: str,
    metrics: dict[str, float] | None,
    i: int,
    n_max: int,
) -> None:
    """Step ``i``'s ``metrics`` of the cost or row source ``name`` into its columns."""
    if not metrics:
        return
    for key, val in metrics.items():
        column = columns.get(key)
        if column is None:  # first report: allocate once, not every step
            column = by_cost.get((name, key))
            if column is None:
                column = by_cost[name, key] = np.full(n_max, np.nan)
            columns[key] = column
        column[i] = val


def _name_of(source: InequalitySource) -> str:
    return str(getattr(source, "name", type(source).__name__))


def _metrics_of(source: InequalitySource, ctx: StepContext) -> dict[str, float] | None:
    """A row source's per-step metrics (None: it reports none)."""
    metrics = getattr(source, "metrics", None)
    return None if metrics is None else metrics(ctx)


def simulate(plan: Plan, sensor: Any = None, progress: ProgressFn | None = None) -> Trajectory:
    """Run the closed loop of ``plan``.

    Parameters
    ----------
    plan : Plan
    sensor : object, optional
        Image sensor injected into the step context, for image-in-the-loop costs.
    progress : callable(done, total), optional
        Called every few steps (for a progress bar).

    Returns
    -------
    Trajectory

    Raises
    ------
    SolveError
        A feature left the front of the camera, or the control produced NaN.
    """
    world, ctrl = plan.world, plan.control
    n_max = plan.n_steps + 1
    k = plan.dim
    names = [wc.cost.name for wc in plan.secondary]

    t_arr = np.empty(n_max)
    T_arr = np.empty((n_max, 4, 4))
    s_arr = np.empty((n_max, k))
    ss_arr = np.empty((n_max, k))
    e_arr = np.empty((n_max, k))
    v_arr = np.empty((n_max, 6))
    lam_arr = np.empty(n_max)
    rank_arr = np.empty(n_max, dtype=np.int64)
    cond_arr = np.empty(n_max)
    cost_arr = {n: np.empty(n_max) for n in names}
    by_cost: dict[tuple[str, str], Array] = {}  # (cost name, metric) -> per-step values
    cost_columns: list[dict[str, Array]] = [{} for _ in plan.secondary]  # the same, per cost
    img_rows: list[Array] = []

    T_wc = np.array(plan.T_wc0, dtype=np.float64, copy=True)
    e1_initial: Array | None = None
    v_prev: Array | None = None
    v_prev2: Array | None = None  # the twist before v_prev, for the jerk bounds (rest: None)
    desired_prev: Array | None = None  # the shaped law's previous desired twist (free axes)
    desired_prev2: Array | None = None  # and the one before
    task_moving = [any(world.is_moving(o) for o in task.source.objects) for task in plan.tasks]
    moving = any(task_moving)
    use_ff = moving and ctrl.feedforward != 0.0
    ctx: StepContext | None = None
    n_done = 0
    report_every = max(1, n_max // 100)
    where = plan.metadata.get("shot", plan.name)  # the shot file, for messages

    # Primitives of tasks on static objects do not change: place them once.
    static_prim = [
        None if mov else task.source.at(world, 0.0)
        for task, mov in zip(plan.tasks, task_moving, strict=True)
    ]
    star_points = [task.feature.image_points(task.s_star) for task in plan.tasks]
    img_star_row = np.vstack(star_points) if star_points else np.zeros((0, 2))
    use_qp = ctrl.solver == "qp"
    level_rows = plan.level_rows() if use_qp else []
    one_level = len(level_rows) == 1
    # costs that also give hard rows to the qp solver (obstacle velocity dampers)
    ineq_costs = [wc.cost for wc in plan.secondary if isinstance(wc.cost, InequalitySource)]
    # row sources that are no cost (Plan.rows): rows and metrics, never a gradient
    row_sources = plan.rows if use_qp else ()
    row_columns: list[dict[str, Array]] = [{} for _ in row_sources]
    # costs that carry a state from step to step (StepContext.state <- CostEval.state)
    stateful = [bool(getattr(wc.cost, "stateful", False)) for wc in plan.secondary]
    states: list[object] = [None] * len(plan.secondary)
    seen: dict[int, StepContext] = {}  # this step's context of each stateful cost
    limited = [j for j, task in enumerate(plan.tasks) if task.limits is not None]
    hard_zones = any(t.zones is not None and t.zones.has_hard for t in plan.tasks)
    qp_keys: tuple[str, ...] = ("qp_active", "qp_sacrificed", "qp_slack")
    if ctrl.safety_first:  # what gave way, and the largest slack of each tier
        qp_keys += GAVE_WAY_METRICS
    qp_metrics = {key: np.full(n_max, np.nan) for key in qp_keys}
    zoom = ctrl.zoom  # the focal length as a seventh axis: its ln z, fov and rate per step
    log_z = 0.0
    u_prev: Array | None = None  # the whole control vector of the last step (with zeta)
    u_prev2: Array | None = None  # and of the step before
    fov_arr = np.empty(n_max) if zoom is not None else None
    rate_arr = np.empty(n_max) if zoom is not None else None
    # per task with a zone: 1 while each of its zoned rows is inside the dead zone
    # (the shaping's slope is 0 there), for expect.hold
    zoned = _zone_slices(plan)
    inside_arr = {f"zone_inside:{name}": np.empty(n_max) for name, _ in zoned}

    brake = braking_of(ctrl, plan.dt)
    zone_brake = None if brake is None else brake.image
    stopped = False
    for i in range(n_max):
        t = i * plan.dt
        T_cw = se3.inv(T_wc)
        stack = evaluate_tasks(plan, T_cw, t, static_prim, None if zoom is None else log_z)
        s_all, ss_all, e_all, L_all = stack.s, stack.s_star, stack.e, stack.L
        if zoned and stack.slope is not None:
            for name, zone_rows in zoned:
                inside_arr[f"zone_inside:{name}"][i] = float(not stack.slope[zone_rows].any())
        ds_target = None
        if use_ff or (moving and hard_zones):
            ff_parts = []
            for j, (task, L_cur) in enumerate(zip(plan.tasks, stack.L_current, strict=True)):
                if not task_moving[j]:
                    ff_parts.append(np.zeros(task.dim))
                    continue
                ff_parts.append(
                    _target_motion(
                        plan,
                        task,
                        stack.primitives[j],
                        T_cw,
                        t,
                        L_cur,
                        stack.scales[j] if stack.scales else None,
                    )
                )
            ds_target = np.concatenate(ff_parts)
        ds_raw = ds_target  # the hard-limit rows need the targets' motion in any case
        if not use_ff:
            ds_target = None
        elif ds_target is not None and stack.slope is not None:
            ds_target = ds_target * stack.slope  # no feed-forward inside a dead zone

        grad = None
        ctx = None
        if plan.secondary or row_sources:  # one context for the costs and the row sources
            ctx = StepContext(
                t,
                T_wc,
                world,
                _step_camera(plan, log_z),
                sensor,
                v_prev,
                brake=brake,
                v_prev2=v_prev2,
            )
        if plan.secondary:
            assert ctx is not None
            grad = np.zeros(6)
            seen.clear()
            for j, wc in enumerate(plan.secondary):
                if stateful[j]:
                    # its rows see the state its evaluation saw (the previous step's)
                    seen[id(wc.cost)] = sctx = ctx.with_state(states[j])
                    ev = wc.cost.evaluate(sctx)
                    states[j] = ev.state
                else:
                    ev = wc.cost.evaluate(ctx)
                cost_arr[wc.cost.name][i] = ev.value
                grad += wc.weight * ev.gradient
                if ev.rate is not None:
                    grad += ev.rate
                if ev.metrics:
                    _record(by_cost, cost_columns[j], wc.cost.name, ev.metrics, i, n_max)
            if zoom is not None:  # no cost acts on the focal length
                grad = np.append(grad, 0.0)

        zb = None if zoom is None else rate_bounds(zoom, log_z, plan.dt)
        if use_qp:
            rows: list[Inequalities] = []
            if ctx is not None:
                for cost in ineq_costs:
                    q = cost.inequalities(seen.get(id(cost), ctx))
                    if q is not None and q.G.shape[0]:
                        rows.append(q)
            if row_sources:
                assert ctx is not None
                rctx = ctx
                for j, source in enumerate(row_sources):
                    q = source.inequalities(rctx)
                    if q is not None and q.G.shape[0]:
                        rows.append(q)
                    _record(
                        by_cost,
                        row_columns[j],
                        _name_of(source),
                        _metrics_of(source, rctx),
                        i,
                        n_max,
                    )
            if hard_zones:
                q = _zone_rows(plan, stack, ds_raw, zone_brake, v_prev)
                if q.G.shape[0]:
                    rows.append(q)
            for j in limited:
                rows.append(
                    _limit_rows(
                        plan,
                        plan.tasks[j],
                        stack.primitives[j],
                        T_cw,
                        t,
                        None if zoom is None else log_z,
                        task_moving[j],
                    )
                )
            if one_level:
                levels = [(L_all, e_all, ds_target)]
            else:
                levels = [
                    (L_all[r], e_all[r], None if ds_target is None else ds_target[r])
                    for r in level_rows
                ]
            u_last, u_last2 = (v_prev, v_prev2) if zoom is None else (u_prev, u_prev2)
            qout = qp_law(
                levels,
                ctrl,
                plan.dt,
                t,
                e1_initial,
                grad,
                u_last,
                rows,
                zoom_bounds=zb,
                v_prev2=u_last2,
                desired_prev=desired_prev,
                desired_prev2=desired_prev2,
            )
            desired_prev2, desired_prev = desired_prev, qout.desired
            qp_metrics["qp_active"][i] = qout.active
            qp_metrics["qp_sacrificed"][i] = qout.sacrificed
            qp_metrics["qp_slack"][i] = qout.slack
            if ctrl.safety_first:
                qp_metrics["qp_gave_way"][i] = qout.gave_way
                qp_metrics["qp_slack_safety"][i] = qout.slack_safety
                qp_metrics["qp_slack_comfort"][i] = qout.slack_comfort
                qp_metrics["qp_slack_framing"][i] = qout.slack_framing
            e1, v, lam, rank, cond = qout.e1, qout.v, qout.lam, qout.rank, qout.cond
        else:
            out = control_law(L_all, e_all, ctrl, t, e1_initial, grad, ds_target, zoom_bounds=zb)
            e1, v, lam, rank, cond = out.e1, out.v, out.lam, out.rank, out.cond
        if e1_initial is None:
            e1_initial = e1
        if not math.isfinite(float(v @ v)):
            raise SolveError(f"{where}: the control law gave a non-finite twist at t={t:.3f}s")
        if zoom is not None:
            assert fov_arr is not None and rate_arr is not None
            u_prev2, u_prev, v = u_prev, v, v[:6]
            fov_arr[i] = zoomed_vfov(zoom.vfov0, log_z)
            rate_arr[i] = u_prev[6]
        v_prev2, v_prev = v_prev, v

        t_arr[i] = t
        T_arr[i] = T_wc
        s_arr[i] = s_all
        ss_arr[i] = ss_all
        e_arr[i] = e_all
        v_arr[i] = v
        lam_arr[i] = lam
        rank_arr[i] = rank
        cond_arr[i] = cond
        img_rows.append(stack.image_points)
        n_done = i + 1
        if progress is not None and (i % report_every == 0 or i == n_max - 1):
            progress(n_done, n_max)

        err = math.sqrt(float(e_all @ e_all))
        if plan.stop.error_below is not None and err < plan.stop.error_below:
            stopped = True  # the stop test passed: the task converged
            break
        if i + 1 < n_max:
            T_wc = T_wc @ se3.exp(v * plan.dt)
            if u_prev is not None:
                log_z += float(u_prev[6]) * plan.dt

    n = n_done
    t_out = t_arr[:n].copy()
    final_err = math.sqrt(float(e_arr[n - 1] @ e_arr[n - 1]))
    objects = {
        name: ObjectTrack(
            obj.shape.footprint(world.pose(name, 0.0)),
            world.path(name, t_out)
            if world.is_moving(name)
            else world.pose(name, 0.0)[:3, 3][None].copy(),
            world.is_moving(name),
            obj.material.color,
            is_floor_plane(obj.shape, world.pose(name, 0.0)),
        )
        for name, obj in world.objects.items()
    }
    image_labels: list[str] = []
    for task in plan.tasks:
        m = task.feature.image_points(task.s_star).shape[0]
        image_labels.extend([task.name] if m == 1 else [f"{task.name}[{j}]" for j in range(m)])
    cam = plan.camera
    return Trajectory(
        name=plan.name,
        dt=plan.dt,
        t=t_out,
        T_wc=T_arr[:n].copy(),
        s=s_arr[:n].copy(),
        s_star=ss_arr[:n].copy(),
        e=e_arr[:n].copy(),
        v=v_arr[:n].copy(),
        lam=lam_arr[:n].copy(),
        rank=rank_arr[:n].copy(),
        cond=cond_arr[:n].copy(),
        labels=tuple(plan.labels()),
        costs={k2: a[:n].copy() for k2, a in cost_arr.items()},
        metrics=_metric_columns(by_cost, n)
        | ({k2: a[:n].copy() for k2, a in qp_metrics.items()} if use_qp else {})
        | ({} if rate_arr is None else {"zoom_rate": rate_arr[:n].copy()})
        | {k2: a[:n].copy() for k2, a in inside_arr.items()},
        image_points=np.array(img_rows[:n]),
        image_points_star=np.broadcast_to(img_star_row, (n, *img_star_row.shape)).copy(),
        image_labels=tuple(image_labels),
        intrinsics=np.array(
            [cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height], dtype=np.float64
        ),
        objects=objects,
        lights=np.array([lt.position for lt in world.lights if lt.kind != "directional"]).reshape(
            -1, 3
        ),
        converged=stopped or bool(final_err < plan.stop.converged_below),
        fov=None if fov_arr is None else fov_arr[:n].copy(),
    )
