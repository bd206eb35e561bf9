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
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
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
from shotkit.sim.beats import RowLayout, apply_beat, holds
from shotkit.sim.stack import TaskStack, evaluate_tasks
from shotkit.tasks.braking import Braking, ImageBraking
from shotkit.tasks.control import ControlSettings, LawState, control_law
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


@dataclass(frozen=True)
class _Setup:
    """What the loop knows of a plan before its first step (fixed for the run).

    Attributes
    ----------
    task_moving : list of bool
        Per task, whether an object of it moves.
    moving, use_ff : bool
        Whether any task moves; whether the feed-forward is on (and has a target).
    static_prim : list of Primitive or None
        Per task on static objects its primitive, placed once (None: a moving task).
    use_qp : bool
        The ``qp`` solver (else the projection law).
    level_rows : list
        The stacked rows of each image level (``Plan.level_rows``; qp only).
    one_level : bool
        Exactly one image level.
    ineq_costs : list
        The secondary costs that also give hard rows (``InequalitySource``).
    row_sources : sequence
        The row sources that are no cost (``Plan.rows``; qp only).
    stateful : list of bool
        Per secondary cost, whether it carries a state from step to step.
    limited : list of int
        The tasks with their own hard rows (``task.limits``).
    hard_zones : bool
        Whether a task has hard zone limits.
    zoned : list of (str, (r,) int)
        Per task with a dead or soft zone, its name and stacked rows.
    brake : Braking or None
        The braking the dampers assume (:func:`braking_of`).
    zone_brake : ImageBraking or None
        Its image part, for the zones' rows.
    where : str
        The shot, for messages.
    report_every : int
        Steps between two progress reports.
    """

    task_moving: list[bool]
    moving: bool
    use_ff: bool
    static_prim: list[Primitive | None]
    use_qp: bool
    level_rows: list[Any]
    one_level: bool
    ineq_costs: list[Any]
    row_sources: Sequence[InequalitySource]
    stateful: list[bool]
    limited: list[int]
    hard_zones: bool
    zoned: list[tuple[str, NDArray[np.intp]]]
    brake: Braking | None
    zone_brake: ImageBraking | None
    where: str
    report_every: int


def _setup(plan: Plan) -> _Setup:
    """The run's constants of ``plan`` (:class:`_Setup`); primitives of tasks on static
    objects are placed here, once."""
    world, ctrl = plan.world, plan.control
    n_max = plan.n_steps + 1
    task_moving = [any(world.is_moving(o) for o in task.source.objects) for task in plan.tasks]
    moving = any(task_moving)
    use_ff = moving and ctrl.feedforward != 0.0
    report_every = max(1, n_max // 100)
    where = plan.metadata.get("shot", plan.name)  # the shot file, for messages

    # Primitives of tasks on static objects do not change: place them once.
    static_prim = [
        None if mov else task.source.at(world, 0.0)
        for task, mov in zip(plan.tasks, task_moving, strict=True)
    ]
    use_qp = ctrl.solver == "qp"
    level_rows = plan.level_rows() if use_qp else []
    one_level = len(level_rows) == 1
    # costs that also give hard rows to the qp solver (obstacle velocity dampers)
    ineq_costs = [wc.cost for wc in plan.secondary if isinstance(wc.cost, InequalitySource)]
    # row sources that are no cost (Plan.rows): rows and metrics, never a gradient
    row_sources = plan.rows if use_qp else ()
    # costs that carry a state from step to step (StepContext.state <- CostEval.state)
    stateful = [bool(getattr(wc.cost, "stateful", False)) for wc in plan.secondary]
    limited = [j for j, task in enumerate(plan.tasks) if task.limits is not None]
    hard_zones = any(t.zones is not None and t.zones.has_hard for t in plan.tasks)
    # per task with a zone: 1 while each of its zoned rows is inside the dead zone
    # (the shaping's slope is 0 there), for expect.hold
    zoned = _zone_slices(plan)
    brake = braking_of(ctrl, plan.dt)
    zone_brake = None if brake is None else brake.image
    return _Setup(
        task_moving,
        moving,
        use_ff,
        static_prim,
        use_qp,
        level_rows,
        one_level,
        ineq_costs,
        row_sources,
        stateful,
        limited,
        hard_zones,
        zoned,
        brake,
        zone_brake,
        where,
        report_every,
    )


@dataclass(frozen=True)
class _Columns:
    """The per-step records of a run, allocated once for every step (``n_max`` rows);
    step ``i`` writes row ``i``.

    Attributes
    ----------
    t, lam, cond : (n_max,)
        Time (s), gain (1/s), condition number.
    T : (n_max, 4, 4)
        Camera pose ``T_wc`` before the step.
    s, s_star, e : (n_max, k)
        Features, desired features, errors.
    v : (n_max, 6)
        Twist (camera frame; m/s, rad/s).
    rank : (n_max,) int
    costs : dict of str to (n_max,)
        Each secondary cost's value.
    by_cost : dict of (str, str) to (n_max,)
        Metrics by (cost or row source, metric), allocated at their first report.
    cost_columns, row_columns : list of dict of str to (n_max,)
        The same, per cost and per row source, by metric.
    qp_metrics : dict of str to (n_max,)
        The qp solver's per-step report.
    fov, rate : (n_max,) or None
        With a zoom, the vertical field of view (degrees) and the zoom rate (1/s).
    inside : dict of str to (n_max,)
        Per zoned task, 1 while its zoned rows are inside the dead zone.
    img_rows : list of (m, 2)
        The image points of each step.
    img_star_rows : list of (m, 2) or None
        With time-varying desired features (a ramp or a beat), the desired image points
        of each step; None: the plan's fixed ones, written once.
    active, img_active : (n_max, k), (n_max, m) bool or None
        With beats that change the stack, which rows and image points are in force at
        each step.
    """

    n_max: int
    t: Array
    T: Array
    s: Array
    s_star: Array
    e: Array
    v: Array
    lam: Array
    rank: NDArray[np.int64]
    cond: Array
    costs: dict[str, Array]
    by_cost: dict[tuple[str, str], Array]
    cost_columns: list[dict[str, Array]]
    row_columns: list[dict[str, Array]]
    qp_metrics: dict[str, Array]
    fov: Array | None
    rate: Array | None
    inside: dict[str, Array]
    img_rows: list[Array]
    img_star_rows: list[Array] | None = None
    active: NDArray[np.bool_] | None = None
    img_active: NDArray[np.bool_] | None = None


def _columns(plan: Plan, setup: _Setup, n_max: int, layout: RowLayout | None = None) -> _Columns:
    """The empty per-step records of ``n_max`` steps of ``plan`` (:class:`_Columns`);
    with beats that change the stack, the rows of ``layout``."""
    ctrl = plan.control
    k = plan.dim if layout is None else len(layout.labels)
    names = [wc.cost.name for wc in plan.secondary]
    qp_keys: tuple[str, ...] = ("qp_active", "qp_sacrificed", "qp_slack")
    if ctrl.safety_first:  # what gave way, and the largest slack of each tier
        qp_keys += GAVE_WAY_METRICS
    zoom = ctrl.zoom
    return _Columns(
        n_max=n_max,
        t=np.empty(n_max),
        T=np.empty((n_max, 4, 4)),
        s=np.empty((n_max, k)),
        s_star=np.empty((n_max, k)),
        e=np.empty((n_max, k)),
        v=np.empty((n_max, 6)),
        lam=np.empty(n_max),
        rank=np.empty(n_max, dtype=np.int64),
        cond=np.empty(n_max),
        costs={n: np.empty(n_max) for n in names},
        by_cost={},  # (cost name, metric) -> per-step values
        cost_columns=[{} for _ in plan.secondary],  # the same, per cost
        row_columns=[{} for _ in setup.row_sources],
        qp_metrics={key: np.full(n_max, np.nan) for key in qp_keys},
        fov=np.empty(n_max) if zoom is not None else None,
        rate=np.empty(n_max) if zoom is not None else None,
        inside=_inside_columns(plan, setup, n_max),
        img_rows=[],
        img_star_rows=[]
        if plan.beats or any(task.ramp is not None for task in plan.tasks)
        else None,
        active=None if layout is None else np.zeros((n_max, k), dtype=bool),
        img_active=None
        if layout is None
        else np.zeros((n_max, len(layout.image_labels)), dtype=bool),
    )


def _inside_columns(plan: Plan, setup: _Setup, n_max: int) -> dict[str, Array]:
    """The dead-zone flags' columns: of the plan's zoned tasks, and with beats of every
    stack's (0 while a task is not in force)."""
    if not plan.beats:
        return {f"zone_inside:{name}": np.empty(n_max) for name, _ in setup.zoned}
    names = [name for name, _ in setup.zoned]
    for beat in plan.beats:
        if beat.tasks is not None:
            names += [n for n, _ in _zone_slices(replace(plan, tasks=beat.tasks))]
    return {f"zone_inside:{name}": np.zeros(n_max) for name in dict.fromkeys(names)}


@dataclass(slots=True)
class _State:
    """What the loop carries from step to step, and the step under way.

    Attributes
    ----------
    T_wc : Pose (4, 4)
        The camera pose (world from camera) at this step.
    i : int
        The step's index.
    t : float
        Its time (s).
    T_cw : Pose (4, 4)
        The inverse of ``T_wc``.
    e1_initial : (nfree,) or None
        The first step's ``L^+ e`` (None before it).
    v_prev, v_prev2 : Twist (6,) or None
        The twists one and two steps back (None: at rest), for the acceleration and jerk
        bounds.
    desired_prev, desired_prev2 : (nfree,) or None
        The shaped law's previous desired twists (free axes).
    log_z : float
        ``ln z`` of the focal length (0 without a zoom).
    u_prev, u_prev2 : (7,) or None
        With a zoom, the whole control vectors (with ``zeta``) one and two steps back.
    states : list
        Per secondary cost, the state it handed back (``CostEval.state``).
    seen : dict of int to StepContext
        This step's context of each stateful cost (by ``id``), which its rows see.
    fired : int
        The beats fired so far (``Plan.beats``; the next one waits).
    memo : bool or None
        Whether the next beat's event condition held at the step before (None: not
        tested yet), for its edge.
    rows_idx, pts_idx : (k,), (m,) int or None
        With beats that change the stack, where the rows and image points of the stack
        in force go in the layout (:class:`~shotkit.sim.beats.RowLayout`); else None.
    held : ((K,), (K,), (M, 2), (M, 2)) or None
        With such beats, the last recorded features, desired features, image points and
        desired image points of every layout row (what a row not in force holds).
    """

    T_wc: Pose
    i: int = 0
    t: float = 0.0
    T_cw: Pose = field(default_factory=lambda: np.full((4, 4), np.nan))
    e1_initial: Array | None = None
    v_prev: Array | None = None
    v_prev2: Array | None = None  # the twist before v_prev, for the jerk bounds (rest: None)
    desired_prev: Array | None = None  # the shaped law's previous desired twist (free axes)
    desired_prev2: Array | None = None  # and the one before
    log_z: float = 0.0
    u_prev: Array | None = None  # the whole control vector of the last step (with zeta)
    u_prev2: Array | None = None  # and of the step before
    states: list[object] = field(default_factory=list)
    seen: dict[int, StepContext] = field(default_factory=dict)
    fired: int = 0
    memo: bool | None = None
    rows_idx: NDArray[np.intp] | None = None
    pts_idx: NDArray[np.intp] | None = None
    held: tuple[Array, Array, Array, Array] | None = None


def _record_zones(setup: _Setup, cols: _Columns, stack: TaskStack, i: int) -> None:
    """Step ``i``'s dead-zone flags: 1 while every zoned row of a task is inside."""
    if setup.zoned and stack.slope is not None:
        for name, zone_rows in setup.zoned:
            cols.inside[f"zone_inside:{name}"][i] = float(not stack.slope[zone_rows].any())


def _feedforward(
    plan: Plan, setup: _Setup, stack: TaskStack, state: _State
) -> tuple[Array | None, Array | None]:
    """The targets' image motion of this step: ``(ds_target, ds_raw)`` (k,) or None.

    ``ds_raw`` is the targets' motion the hard-limit rows need (with hard zones on a
    moving task); ``ds_target`` the feed-forward the law adds (None when off), scaled by
    the zones' slope (no feed-forward inside a dead zone).
    """
    ds_target = None
    if setup.use_ff or (setup.moving and setup.hard_zones):
        ff_parts = []
        for j, (task, L_cur) in enumerate(zip(plan.tasks, stack.L_current, strict=True)):
            if not setup.task_moving[j]:
                ff_parts.append(np.zeros(task.dim))
                continue
            ff_parts.append(
                _target_motion(
                    plan,
                    task,
                    stack.primitives[j],
                    state.T_cw,
                    state.t,
                    L_cur,
                    stack.scales[j] if stack.scales else None,
                )
            )
        ds_target = np.concatenate(ff_parts)
    ds_raw = ds_target  # the hard-limit rows need the targets' motion in any case
    if not setup.use_ff:
        ds_target = None
    elif ds_target is not None and stack.slope is not None:
        ds_target = ds_target * stack.slope  # no feed-forward inside a dead zone
    if stack.ds_star is not None:  # a desired ramp runs: d e / dt gains -ds*/dt
        return _ramp_feedforward(plan, stack, stack.ds_star, ds_target, ds_raw)
    return ds_target, ds_raw


def _ramp_feedforward(
    plan: Plan, stack: TaskStack, ds_star: Array, ds_target: Array | None, ds_raw: Array | None
) -> tuple[Array | None, Array | None]:
    """:func:`_feedforward`'s ``(ds_target, ds_raw)`` with a desired ramp's rate
    ``ds_star`` (k,): the error ``e = s - s*(t)`` drifts by ``-ds*/dt`` besides the
    targets' motion, which the law feeds forward with the same weight ``alpha`` (and,
    inside a dead zone, the same slope); the hard-limit rows see the raw drift."""
    raw = -ds_star if ds_raw is None else ds_raw - ds_star
    if plan.control.feedforward == 0.0:
        return ds_target, raw
    ramp = -ds_star if stack.slope is None else -ds_star * stack.slope
    return (ramp if ds_target is None else ds_target + ramp), raw


def _step_context(plan: Plan, setup: _Setup, state: _State, sensor: Any) -> StepContext | None:
    """One context for the costs and the row sources of this step (None: neither)."""
    if plan.secondary or setup.row_sources:
        return StepContext(
            state.t,
            state.T_wc,
            plan.world,
            _step_camera(plan, state.log_z),
            sensor,
            state.v_prev,
            brake=setup.brake,
            v_prev2=state.v_prev2,
        )
    return None


def _secondary_gradient(
    plan: Plan, setup: _Setup, cols: _Columns, state: _State, ctx: StepContext | None
) -> Array | None:
    """``sum_i w_i grad h_i`` (+ the costs' rates) of this step (6,) or, with a zoom, (7,)
    (0 on the zoom); None without secondary costs. Records each cost's value and metrics
    and hands a stateful cost its state."""
    if not plan.secondary:
        return None
    assert ctx is not None
    i = state.i
    grad = np.zeros(6)
    state.seen.clear()
    for j, wc in enumerate(plan.secondary):
        if setup.stateful[j]:
            # its rows see the state its evaluation saw (the previous step's)
            state.seen[id(wc.cost)] = sctx = ctx.with_state(state.states[j])
            ev = wc.cost.evaluate(sctx)
            state.states[j] = ev.state
        else:
            ev = wc.cost.evaluate(ctx)
        cols.costs[wc.cost.name][i] = ev.value
        grad += wc.weight * ev.gradient
        if ev.rate is not None:
            grad += ev.rate
        if ev.metrics:
            _record(cols.by_cost, cols.cost_columns[j], wc.cost.name, ev.metrics, i, cols.n_max)
    if plan.control.zoom is not None:  # no cost acts on the focal length
        grad = np.append(grad, 0.0)
    return grad


def _qp_rows(
    plan: Plan,
    setup: _Setup,
    cols: _Columns,
    state: _State,
    ctx: StepContext | None,
    stack: TaskStack,
    ds_raw: Array | None,
) -> list[Inequalities]:
    """This step's constraint rows for the qp solver, in order: the costs' dampers, the
    row sources' (whose metrics are recorded), the zones' hard limits, the tasks' own."""
    zoom = plan.control.zoom
    rows: list[Inequalities] = []
    if ctx is not None:
        for cost in setup.ineq_costs:
            q = cost.inequalities(state.seen.get(id(cost), ctx))
            if q is not None and q.G.shape[0]:
                rows.append(q)
    if setup.row_sources:
        assert ctx is not None
        rctx = ctx
        for j, source in enumerate(setup.row_sources):
            q = source.inequalities(rctx)
            if q is not None and q.G.shape[0]:
                rows.append(q)
            _record(
                cols.by_cost,
                cols.row_columns[j],
                _name_of(source),
                _metrics_of(source, rctx),
                state.i,
                cols.n_max,
            )
    if setup.hard_zones:
        q = _zone_rows(plan, stack, ds_raw, setup.zone_brake, state.v_prev)
        if q.G.shape[0]:
            rows.append(q)
    for j in setup.limited:
        rows.append(
            _limit_rows(
                plan,
                plan.tasks[j],
                stack.primitives[j],
                state.T_cw,
                state.t,
                None if zoom is None else state.log_z,
                setup.task_moving[j],
            )
        )
    return rows


LawResult = tuple[Array, Array, float, int, float]  # (e1, v, lam, rank, cond)


def _qp_control(
    plan: Plan,
    setup: _Setup,
    cols: _Columns,
    state: _State,
    stack: TaskStack,
    ds_target: Array | None,
    grad: Array | None,
    rows: list[Inequalities],
) -> LawResult:
    """The qp law's answer at this step, ``(e1, v, lam, rank, cond)``; keeps its desired
    twist in ``state`` and records its report."""
    ctrl = plan.control
    zoom = ctrl.zoom
    zb = None if zoom is None else rate_bounds(zoom, state.log_z, plan.dt)
    L_all, e_all = stack.L, stack.e
    if setup.one_level:
        levels = [(L_all, e_all, ds_target)]
    else:
        levels = [
            (L_all[r], e_all[r], None if ds_target is None else ds_target[r])
            for r in setup.level_rows
        ]
    if zoom is None:
        u_last, u_last2 = state.v_prev, state.v_prev2
    else:
        u_last, u_last2 = state.u_prev, state.u_prev2
    law_state = LawState(
        state.t, state.e1_initial, zb, u_last, u_last2, state.desired_prev, state.desired_prev2
    )
    qout = qp_law(levels, ctrl, plan.dt, law_state, grad, rows)
    state.desired_prev2, state.desired_prev = state.desired_prev, qout.desired
    i = state.i
    qp_metrics = cols.qp_metrics
    qp_metrics["qp_active"][i] = qout.active
    qp_metrics["qp_sacrificed"][i] = qout.sacrificed
    qp_metrics["qp_slack"][i] = qout.slack
    if ctrl.safety_first:
        qp_metrics["qp_gave_way"][i] = qout.gave_way
        qp_metrics["qp_slack_safety"][i] = qout.slack_safety
        qp_metrics["qp_slack_comfort"][i] = qout.slack_comfort
        qp_metrics["qp_slack_framing"][i] = qout.slack_framing
    return qout.e1, qout.v, qout.lam, qout.rank, qout.cond


def _projection_control(
    plan: Plan, state: _State, stack: TaskStack, ds_target: Array | None, grad: Array | None
) -> LawResult:
    """The projection law's answer at this step, ``(e1, v, lam, rank, cond)``."""
    ctrl = plan.control
    zoom = ctrl.zoom
    zb = None if zoom is None else rate_bounds(zoom, state.log_z, plan.dt)
    out = control_law(
        stack.L, stack.e, ctrl, LawState(state.t, state.e1_initial, zb), grad, ds_target
    )
    return out.e1, out.v, out.lam, out.rank, out.cond


def _accept(plan: Plan, setup: _Setup, cols: _Columns, state: _State, e1: Array, v: Array) -> Array:
    """Take the law's answer ``v`` (6,) or (7,): keep the first ``e1``, refuse a
    non-finite twist, record the zoom (fov, rate) and shift the twist history; returns
    the twist (6,).

    Raises
    ------
    SolveError
        The twist is not finite.
    """
    if state.e1_initial is None:
        state.e1_initial = e1
    if not math.isfinite(float(v @ v)):
        raise SolveError(
            f"{setup.where}: the control law gave a non-finite twist at t={state.t:.3f}s"
        )
    zoom = plan.control.zoom
    if zoom is not None:
        assert cols.fov is not None and cols.rate is not None
        state.u_prev2, state.u_prev, v = state.u_prev, v, v[:6]
        cols.fov[state.i] = zoomed_vfov(zoom.vfov0, state.log_z)
        cols.rate[state.i] = state.u_prev[6]
    state.v_prev2, state.v_prev = state.v_prev, v
    return v


def _record_step(
    plan: Plan, cols: _Columns, state: _State, stack: TaskStack, v: Array, law: LawResult
) -> None:
    """Row ``state.i`` of the records: time, pose, features, errors, twist ``v`` (6,) and
    the law's gain, rank and condition (``law``)."""
    i = state.i
    _, _, lam, rank, cond = law
    cols.t[i] = state.t
    cols.T[i] = state.T_wc
    if state.rows_idx is None:
        cols.s[i] = stack.s
        cols.s_star[i] = stack.s_star
        cols.e[i] = stack.e
        cols.img_rows.append(stack.image_points)
    else:
        _record_layout(plan, cols, state, stack)
    cols.v[i] = v
    cols.lam[i] = lam
    cols.rank[i] = rank
    cols.cond[i] = cond
    if cols.img_star_rows is not None and state.rows_idx is None:
        cols.img_star_rows.append(_star_points(plan.tasks, state.t))


def _record_layout(plan: Plan, cols: _Columns, state: _State, stack: TaskStack) -> None:
    """Row ``state.i`` of the features, desired features, errors and image points of a
    run whose beats change the stack: the stack in force in its layout rows, every other
    row held (its error 0)."""
    i = state.i
    idx, pts = state.rows_idx, state.pts_idx
    assert idx is not None and pts is not None and state.held is not None
    assert cols.active is not None and cols.img_star_rows is not None
    s_row, ss_row, img, img_star = (a.copy() for a in state.held)
    s_row[idx] = stack.s
    ss_row[idx] = stack.s_star
    img[pts] = stack.image_points
    img_star[pts] = _star_points(plan.tasks, state.t)
    cols.s[i] = s_row
    cols.s_star[i] = ss_row
    cols.e[i] = 0.0
    cols.e[i, idx] = stack.e
    cols.active[i, idx] = True
    assert cols.img_active is not None
    cols.img_active[i, pts] = True
    cols.img_rows.append(img)
    cols.img_star_rows.append(img_star)
    state.held = (s_row, ss_row, img, img_star)


def _star_points(tasks: Sequence[FeatureTask], t: float) -> Array:
    """The desired image points (m, 2) of ``tasks`` at time ``t`` (their ramps placed)."""
    pts = [task.feature.image_points(task.desired_at(t)[0]) for task in tasks]
    return np.vstack(pts) if pts else np.zeros((0, 2))


def _integrate(plan: Plan, state: _State, v: Array) -> None:
    """Move the camera by ``v`` (6,) over one step, ``T_wc <- T_wc exp(v dt)``, and the
    focal length by the last zoom rate."""
    state.T_wc = state.T_wc @ se3.exp(v * plan.dt)
    if state.u_prev is not None:
        state.log_z += float(state.u_prev[6]) * plan.dt


def object_tracks(plan: Plan, t_out: Array) -> dict[str, ObjectTrack]:
    """Every object's track over the times ``t_out`` (n,): footprint, path (or fixed
    position), whether it moves, colour, whether it is a floor."""
    world = plan.world
    return {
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


def _image_labels(plan: Plan) -> list[str]:
    """One label per image point of the tasks: the task's name, ``name[j]`` for several."""
    image_labels: list[str] = []
    for task in plan.tasks:
        m = task.feature.image_points(task.s_star).shape[0]
        image_labels.extend([task.name] if m == 1 else [f"{task.name}[{j}]" for j in range(m)])
    return image_labels


def _back_filled(a: Array, active: NDArray[np.bool_]) -> Array:
    """``a`` (n, K, ...) with each row's steps before it first comes into force
    (``active`` (n, K)) set to its first value in force (0 if never)."""
    out = a.copy()
    for c in range(active.shape[1]):
        on = np.flatnonzero(active[:, c])
        if on.size and on[0] > 0:
            out[: on[0], c] = out[on[0], c]
        elif not on.size:
            out[:, c] = 0.0
    return out


def _beat_columns(
    plan: Plan, cols: _Columns, n: int, layout: RowLayout | None, beat_count: Array
) -> dict[str, Array]:
    """The metrics of a run with beats: ``beat`` (the beats fired, per step) and, when
    they change the stack, ``task_active:<task>`` (1 while the task is in force)."""
    out: dict[str, Array] = {"beat": beat_count[:n].copy()}
    if layout is not None:
        assert cols.active is not None
        for name in layout.task_names:
            mine = [j for j, lab in enumerate(layout.labels) if lab.startswith(f"{name}.")]
            on = cols.active[:n, mine].any(axis=1)
            out[f"task_active:{name}"] = np.asarray(on, dtype=np.float64)
    return out


def _finish(
    plan: Plan, setup: _Setup, cols: _Columns, n: int, stopped: bool, extra: _FinishExtra
) -> Trajectory:
    """The Trajectory of the ``n`` steps recorded in ``cols`` (``stopped``: the stop test
    passed; ``extra``: the layout and beat record of a run with beats)."""
    world = plan.world
    layout = extra.layout
    t_out = cols.t[:n].copy()
    final_err = math.sqrt(float(cols.e[n - 1] @ cols.e[n - 1]))
    objects = object_tracks(plan, t_out)
    image_labels = _image_labels(plan) if layout is None else list(layout.image_labels)
    s_arr, ss_arr = cols.s[:n], cols.s_star[:n]
    if layout is not None:
        assert cols.active is not None
        s_arr = _back_filled(s_arr, cols.active[:n])
        ss_arr = _back_filled(ss_arr, cols.active[:n])
    star_points = [task.feature.image_points(task.s_star) for task in plan.tasks]
    img_star_row = np.vstack(star_points) if star_points else np.zeros((0, 2))
    img_pts = np.array(cols.img_rows[:n])
    if cols.img_star_rows is None:
        img_star = np.broadcast_to(img_star_row, (n, *img_star_row.shape)).copy()
    else:
        img_star = np.array(cols.img_star_rows[:n]).reshape(n, -1, 2)
    if layout is not None:
        assert cols.active is not None
        assert cols.img_active is not None
        img_on = cols.img_active[:n]
        img_pts, img_star = _back_filled(img_pts, img_on), _back_filled(img_star, img_on)
    cam = plan.camera
    rate_arr, fov_arr = cols.rate, cols.fov
    return Trajectory(
        name=plan.name,
        dt=plan.dt,
        t=t_out,
        T_wc=cols.T[:n].copy(),
        s=s_arr.copy(),
        s_star=ss_arr.copy(),
        e=cols.e[:n].copy(),
        v=cols.v[:n].copy(),
        lam=cols.lam[:n].copy(),
        rank=cols.rank[:n].copy(),
        cond=cols.cond[:n].copy(),
        labels=tuple(plan.labels()) if layout is None else layout.labels,
        costs={k2: a[:n].copy() for k2, a in cols.costs.items()},
        metrics=_metric_columns(cols.by_cost, n)
        | ({k2: a[:n].copy() for k2, a in cols.qp_metrics.items()} if setup.use_qp else {})
        | ({} if rate_arr is None else {"zoom_rate": rate_arr[:n].copy()})
        | {k2: a[:n].copy() for k2, a in cols.inside.items()}
        | (
            {}
            if extra.beat_count is None
            else _beat_columns(plan, cols, n, layout, extra.beat_count)
        ),
        image_points=img_pts,
        image_points_star=img_star,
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


@dataclass(frozen=True)
class _FinishExtra:
    """What :func:`_finish` adds for a run with beats: the layout of a run whose beats
    change the stack (None: the plan's rows), the beats fired per step (None: no beats)."""

    layout: RowLayout | None = None
    beat_count: Array | None = None


@dataclass(frozen=True)
class SimState:
    """Where a run is between two steps: what :func:`simulate_run` starts from and
    returns, so that a run can be resumed, or a camera continued into another plan.

    Attributes
    ----------
    step : int
        The index of the next step: its time is ``step * plan.dt`` (s), the plan's clock.
    T_wc : Pose (4, 4)
        The camera pose then (world from camera).
    v_prev, v_prev2 : Twist (6,) or None
        The twists (camera frame) of the two steps before (None: at rest).
    desired_prev, desired_prev2 : (nfree,) or None
        The shaped law's previous desired twists (free axes; None: none yet).
    u_prev, u_prev2 : (7,) or None
        With a zoom, the whole control vectors (with ``zeta``) of the two steps before.
    log_z : float
        ``ln z`` of the focal length from the start's (0 without a zoom).
    e1_initial : (nfree,) or None
        The first step's ``L^+ e`` (the smooth start; None: the next step is the first).
    cost_states : tuple
        Per secondary cost, the state it handed back (``CostEval.state``).
    fired : int
        The beats fired (``Plan.beats``).
    tasks : tuple of FeatureTask or None
        The task stack in force, its ramps included (None: the plan's own).
    levels : tuple of tuple of int
        Its priority levels (with ``tasks``).
    memo : bool or None
        Whether the next beat's event held at the step before (None: not tested).
    held : tuple of arrays or None
        With beats that change the stack, the last recorded layout rows (features,
        desired features, image points, desired image points) that rows not in force hold.
    """

    step: int
    T_wc: Pose
    v_prev: Array | None = None
    v_prev2: Array | None = None
    desired_prev: Array | None = None
    desired_prev2: Array | None = None
    u_prev: Array | None = None
    u_prev2: Array | None = None
    log_z: float = 0.0
    e1_initial: Array | None = None
    cost_states: tuple[object, ...] = ()
    fired: int = 0
    tasks: tuple[FeatureTask, ...] | None = None
    levels: tuple[tuple[int, ...], ...] = ()
    memo: bool | None = None
    held: tuple[Array, Array, Array, Array] | None = None

    @classmethod
    def at_rest(cls, plan: Plan) -> SimState:
        """The start of ``plan``: step 0, the camera at rest at ``plan.T_wc0``."""
        return cls(0, np.array(plan.T_wc0, dtype=np.float64, copy=True))


@dataclass(frozen=True)
class SimRun:
    """A run of :func:`simulate_run`: its Trajectory and the state after its last step
    (the camera moved by the last twist, ready for step ``end.step``)."""

    trajectory: Trajectory
    end: SimState


def _stage_of(plan: Plan, start: SimState) -> Plan:
    """The plan with the stack in force at ``start`` (the plan itself when it is its own)."""
    if start.tasks is None:
        return plan
    return replace(plan, tasks=start.tasks, levels=start.levels)


def _state_from(plan: Plan, start: SimState, stage: Plan, layout: RowLayout | None) -> _State:
    """The loop's state at ``start`` (copies: the caller's arrays are never written)."""
    state = _State(np.array(start.T_wc, dtype=np.float64, copy=True))
    state.v_prev, state.v_prev2 = start.v_prev, start.v_prev2
    state.desired_prev, state.desired_prev2 = start.desired_prev, start.desired_prev2
    state.u_prev, state.u_prev2 = start.u_prev, start.u_prev2
    state.log_z, state.e1_initial = start.log_z, start.e1_initial
    state.states = list(start.cost_states) if start.cost_states else [None] * len(plan.secondary)
    state.fired, state.memo = start.fired, start.memo
    if layout is not None:
        _place_stack(stage, state, layout)
        k, m = len(layout.labels), len(layout.image_labels)
        state.held = start.held or (np.zeros(k), np.zeros(k), np.zeros((m, 2)), np.zeros((m, 2)))
    return state


def _place_stack(stage: Plan, state: _State, layout: RowLayout) -> None:
    """The layout rows of the stack in force (``state.rows_idx``, ``pts_idx``)."""
    state.rows_idx = layout.rows(stage.tasks)
    state.pts_idx = layout.points(stage.tasks)


def _end_state(plan: Plan, stage: Plan, state: _State, step: int) -> SimState:
    """The :class:`SimState` of ``state``, ready for step ``step``."""
    return SimState(
        step,
        state.T_wc.copy(),
        state.v_prev,
        state.v_prev2,
        state.desired_prev,
        state.desired_prev2,
        state.u_prev,
        state.u_prev2,
        state.log_z,
        state.e1_initial,
        tuple(state.states),
        state.fired,
        None if stage is plan else stage.tasks,
        () if stage is plan else stage.levels,
        state.memo,
        state.held,
    )


def _beats_at(
    plan: Plan, stage: Plan, setup: _Setup, state: _State, layout: RowLayout | None
) -> tuple[Plan, _Setup]:
    """Fire the beats due at this step (``state.t``, the camera at ``state.T_wc``), in
    order; returns the plan with the stack then in force and its setup. The twists and
    the shaped law's state are the run's: a beat does not touch them."""
    while state.fired < len(plan.beats):
        beat = plan.beats[state.fired]
        now = holds(plan, beat.trigger, state.T_wc, state.t, _step_camera(plan, state.log_z))
        if beat.trigger.kind == "at":
            due = now
        else:  # an edge: false at the step before (or when its turn came), true now
            due = now and state.memo is False
            state.memo = now
        if not due:
            break
        log_z = None if plan.control.zoom is None else state.log_z
        tasks = apply_beat(beat, plan, stage.tasks, state.T_wc, state.t, log_z)
        levels = beat.levels if beat.tasks is not None else stage.levels
        stage = replace(plan, tasks=tasks, levels=levels)
        setup = replace(_setup(stage), report_every=setup.report_every)
        state.fired += 1
        state.memo = None
        if layout is not None:
            _place_stack(stage, state, layout)
    if state.fired < len(plan.beats) and state.memo is None:
        trig = plan.beats[state.fired].trigger
        if trig.kind != "at":  # its turn came: the condition now is the edge's start
            state.memo = holds(plan, trig, state.T_wc, state.t, _step_camera(plan, state.log_z))
    return stage, setup


def _step_law(
    stage: Plan, setup: _Setup, cols: _Columns, state: _State, sensor: Any
) -> tuple[TaskStack, Array, LawResult]:
    """One step of the loop at ``state``: evaluate the stack, the feed-forward, the
    costs, the law (with the rows under ``qp``); record and return the stack, the twist
    (6,) and the law's answer."""
    zoom = stage.control.zoom
    state.T_cw = T_cw = se3.inv(state.T_wc)
    stack = evaluate_tasks(
        stage, T_cw, state.t, setup.static_prim, None if zoom is None else state.log_z
    )
    _record_zones(setup, cols, stack, state.i)
    ds_target, ds_raw = _feedforward(stage, setup, stack, state)
    ctx = _step_context(stage, setup, state, sensor)
    grad = _secondary_gradient(stage, setup, cols, state, ctx)
    if setup.use_qp:
        rows = _qp_rows(stage, setup, cols, state, ctx, stack, ds_raw)
        law = _qp_control(stage, setup, cols, state, stack, ds_target, grad, rows)
    else:
        law = _projection_control(stage, state, stack, ds_target, grad)
    v = _accept(stage, setup, cols, state, law[0], law[1])
    _record_step(stage, cols, state, stack, v, law)
    return stack, v, law


def _last_step(plan: Plan, until: float | None) -> int:
    """One past the last step index a run to ``until`` (s; None: the duration) takes."""
    n_total = plan.n_steps + 1
    if until is None:
        return n_total
    return min(n_total, math.ceil(until / plan.dt - 1e-9))


def _refuse_camera_path(plan: Plan) -> None:
    """A plan that measures a camera made elsewhere has no closed loop to run."""
    if plan.camera_path is not None:
        raise ValueError("a camera_path plan has no closed loop: shotkit.api.simulate samples it")


def simulate_run(
    plan: Plan,
    sensor: Any = None,
    progress: ProgressFn | None = None,
    *,
    start: SimState | None = None,
    until: float | None = None,
) -> SimRun:
    """Run the closed loop of ``plan`` from ``start`` to ``until``; the Trajectory and the
    end state (:class:`SimRun`).

    Per step: fire the beats due (``Plan.beats``), evaluate the tasks in force, the
    feed-forward and the secondary costs, apply the control law (with the constraint
    rows under ``qp``), record, stop or integrate; then finish the Trajectory.

    Parameters
    ----------
    plan : Plan
    sensor : object, optional
        Image sensor injected into the step context, for image-in-the-loop costs.
    progress : callable(done, total), optional
        Called every few steps (for a progress bar).
    start : SimState, optional
        Where to start: a previous run's ``end`` (the same plan: the run goes on bit for
        bit as if never stopped), or another plan's (a camera continued into this
        plan's task; its step is this plan's clock). None: step 0, at rest.
    until : float, optional
        Simulate the steps before this time (s), every one integrated: the end state is
        at ``until`` (rounded up to a step). None: to the end of the shot (the last step
        at the duration, not integrated in the Trajectory).

    Returns
    -------
    SimRun

    Raises
    ------
    SolveError
        A feature left the front of the camera, or the control produced NaN.
    ValueError
        ``start`` is at or after the end of the run; a ``camera_path`` plan (no loop).
    """
    _refuse_camera_path(plan)
    start = SimState.at_rest(plan) if start is None else start
    i0, i_end = start.step, _last_step(plan, until)
    if i_end <= i0:
        raise ValueError(f"the run starts at step {i0} and ends before it ({i_end})")
    n_max = i_end - i0
    full = i_end == plan.n_steps + 1  # the shot's last step is not integrated
    layout = RowLayout.of(plan) if any(b.tasks is not None for b in plan.beats) else None
    stage = _stage_of(plan, start)
    setup = replace(_setup(stage), report_every=max(1, n_max // 100))
    cols = _columns(plan, setup, n_max, layout)
    state = _state_from(plan, start, stage, layout)
    beat_count = np.zeros(n_max) if plan.beats else None
    n_done, stopped, integrated = 0, False, False
    for j in range(n_max):
        integrated = False
        state.i = j
        state.t = (i0 + j) * plan.dt
        if plan.beats:
            assert beat_count is not None
            stage, setup = _beats_at(plan, stage, setup, state, layout)
            beat_count[j] = state.fired
        stack, v, _ = _step_law(stage, setup, cols, state, sensor)
        n_done = j + 1
        if progress is not None and (j % setup.report_every == 0 or j == n_max - 1):
            progress(n_done, n_max)
        e_all = stack.e
        err = math.sqrt(float(e_all @ e_all))
        if plan.stop.error_below is not None and err < plan.stop.error_below:
            stopped = True  # the stop test passed: the task converged
            break
        integrated = j + 1 < n_max or not full
        if integrated:
            _integrate(stage, state, v)
    traj = _finish(stage, setup, cols, n_done, stopped, _FinishExtra(layout, beat_count))
    if not integrated:  # the end state is after the last twist, even at the shot's end
        _integrate(stage, state, state.v_prev if state.v_prev is not None else np.zeros(6))
    return SimRun(traj, _end_state(plan, stage, state, i0 + n_done))


def simulate(plan: Plan, sensor: Any = None, progress: ProgressFn | None = None) -> Trajectory:
    """Run the closed loop of ``plan`` from rest to its end: :func:`simulate_run`'s
    Trajectory, with its ``plan``, ``sensor`` and ``progress`` (it also starts from a
    state and stops at a time).

    Raises
    ------
    SolveError
        A feature left the front of the camera, or the control produced NaN.
    """
    return simulate_run(plan, sensor, progress).trajectory
