"""Obstacle avoidance (Marchand & Courty 2000, eq. 10-11): keep the camera off the scene.

Cost
----
With ``C`` the camera centre (world) and ``d_i`` the signed distance from ``C`` to the
surface of obstacle ``i`` (``d_i = ||C - O_i||`` outside, ``O_i`` its closest point)::

    h = sum_i f(d_i),        f(d) = 1 / (2 d^2)                      (paper, no influence)

With an influence distance ``rho`` only obstacles nearer than ``rho`` count, and ``f`` is
shifted by its value and slope at ``rho`` so that ``h`` and its gradient are continuous
(C^1) when an obstacle enters or leaves the influence zone::

    f(d) = 1/(2 d^2) - 3/(2 rho^2) + d / rho^3     for d < rho,   0 for d >= rho

``f`` is positive, decreasing and convex on (0, rho). Near contact, below ``d_c``
(``contact``, default 1 cm) and inside an obstacle (``d <= 0``), ``f`` continues as its
tangent at ``d_c``: finite, still decreasing, so the gradient keeps pushing the camera
*out* along the surface normal instead of blowing up (or pulling it deeper, which the
raw ``1/(2||C - O||^2)`` would do once ``C`` is inside).

Gradient
--------
``dh/dC = sum_i f'(d_i) n_i`` with ``n_i`` the unit gradient of the signed distance
(``(C - O_i)/d_i`` outside); the camera centre moves as ``dC/dt = R_wc v_lin`` and does
not move under rotation, so ``g = (R_wc^T dh/dC, 0, 0, 0)`` in the camera frame.

Metric: ``clearance`` = the smallest signed distance (m) from the camera centre to any
obstacle surface (all obstacles, whatever the influence distance).

Velocity damper (solver ``qp``)
-------------------------------
For every obstacle nearer than the damper's reach ``d_i`` (``influence``, 1 m when not
given) the task-priority solver keeps the hard row (Faverjon & Tournassoud; Kanoun et
al. 2011)::

    d_dot >= -xi (d - d_s) / (d_i - d_s),     d_dot = n_w . (R_wc v_lin - O_dot)

with ``n_w`` the unit distance gradient at the closest point ``O`` (world), ``O_dot`` the
obstacle's velocity there, ``d_s`` the safety distance and ``xi`` the approach speed
allowed at ``d_i``: the camera may approach at most exponentially, and never closer than
``d_s``. Rotation does not move the centre, so the angular columns are 0.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from shotkit.constraints.closest import ShapeQuery, ShapeSet
from shotkit.constraints.common import select_objects
from shotkit.geometry.types import Array, Pose
from shotkit.scene.world import World
from shotkit.shotfile.constraints import AvoidObstaclesSpec
from shotkit.tasks.braking import brake_distance, damper_upper, stop_distance
from shotkit.tasks.qp import DAMPER, NO_ROWS, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext


def _cross(a: list[float], b: list[float]) -> Array:
    """``np.cross(a, b)`` of two 3-vectors, the same operations in Python floats (no
    array machinery: a few times faster on one pair)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def barrier(d: Array, influence: float | None, contact: float) -> tuple[Array, Array]:
    """``f(d)`` and ``f'(d)`` (n,) of the obstacle barrier (see the module docstring).

    Parameters
    ----------
    d : (n,)
        Signed distances (m).
    influence : float or None
        ``rho`` (m); None: no cut-off (the paper's ``1/(2 d^2)``).
    contact : float
        ``d_c`` (m), below which ``f`` continues linearly.
    """
    d = np.asarray(d, dtype=np.float64)
    if influence is None:
        a = b = 0.0
    else:
        a, b = -1.5 / influence**2, 1.0 / influence**3

    if float(d.min(initial=math.inf)) >= contact:  # the usual case: no contact
        inv = 1.0 / d
        inv2 = inv * inv
        f, s = 0.5 * inv2 + a + b * d, b - inv2 * inv
    else:
        x = np.maximum(d, contact)
        inv = 1.0 / x
        inv2 = inv * inv
        fc = 0.5 / contact**2 + a + b * contact
        sc = b - 1.0 / contact**3
        near = d < contact
        f = np.where(near, fc + sc * (d - contact), 0.5 * inv2 + a + b * x)
        s = np.where(near, sc, b - inv2 * inv)
    if influence is not None:
        far = d >= influence
        if far.any():
            f = np.where(far, 0.0, f)
            s = np.where(far, 0.0, s)
    return f, s


def _barrier_between(d: Array, influence: float) -> tuple[Array, Array]:
    """:func:`barrier` of distances known to lie in ``[contact, influence)``: its usual
    case, the same operations, without the two range checks."""
    a, b = -1.5 / influence**2, 1.0 / influence**3
    inv = 1.0 / d
    inv2 = inv * inv
    return 0.5 * inv2 + a + b * d, b - inv2 * inv


class ObstacleAvoidance:
    """Secondary cost that keeps the camera centre away from obstacle surfaces.

    Parameters
    ----------
    world : World
        The scene (shapes and static poses are read once; moving obstacles are placed at
        ``ctx.t`` from ``ctx.world`` at each step).
    obstacles : sequence of str, optional
        Object names. Default: every visible object except ``exclude`` and the ground
        (see :mod:`shotkit.constraints.common`).
    exclude : iterable of str
        Objects (or ``object.anchor`` refs) left out of the default, typically the
        objects of the primary task.
    influence : float, optional
        ``rho`` (m): obstacles farther than this are ignored (C^1 cut-off). None: all.
    contact : float
        ``d_c`` (m) under which the barrier continues linearly (default 0.01).
    safety : float
        ``d_s`` (m) of the velocity damper (solver ``qp``), default 0.1.
    damper_speed : float
        ``xi`` (m/s) of the velocity damper, default 1.
    name : str
        Label of the cost in the trajectory.
    """

    def __init__(
        self,
        world: World,
        obstacles: Sequence[str] | None = None,
        *,
        exclude: Iterable[str] = (),
        influence: float | None = None,
        contact: float = 0.01,
        safety: float = 0.1,
        damper_speed: float = 1.0,
        name: str = "avoid_obstacles",
    ) -> None:
        if contact <= 0.0:
            raise ValueError("contact distance must be positive")
        if influence is not None and influence <= contact:
            raise ValueError("influence distance must be larger than the contact distance")
        self.obstacles = select_objects(
            world, obstacles, exclude, "avoid_obstacles", role="obstacle"
        )
        self.shapes = ShapeSet(world, self.obstacles)
        self.influence = influence
        self.contact = contact
        self.reach = 1.0 if influence is None else influence
        if not 0.0 <= safety < self.reach:
            raise ValueError("safety distance must be in [0, influence)")
        self.safety = safety
        self.damper_speed = damper_speed
        self.name = name
        self._moving = [k for k, o in enumerate(self.obstacles) if world.is_moving(o)]
        self._is_moving = np.zeros(len(self.obstacles), dtype=bool)
        self._is_moving[self._moving] = True
        self._inf = np.full(len(self.obstacles), np.inf)
        # no meshes and the primitives in the objects' order: query rows are objects
        self._sorted = bool(np.array_equal(self.shapes._index, np.arange(len(self.obstacles))))

    def damper_reach(self, ctx: StepContext) -> float:
        """The reach (m) of the velocity dampers at this step: ``d_i``, raised under a
        braking curve (``ctx.brake``) to at least ``d_s + s_brake(max_speed + u_o)``
        (``u_o`` the fastest moving obstacle's speed), so that no row asks for more
        braking than the curve allows when it starts."""
        b = ctx.brake
        if b is None:
            return self.reach
        reach = self.reach
        # an obstacle coming at the camera closes the distance at its own speed too: the
        # fastest moving obstacle's speed, whatever its direction (a person walking at the
        # camera showed up inside the static reach, too late to brake for: 24 m/s^2)
        speeds = [
            np.linalg.norm(
                ctx.world.velocity(self.obstacles[k], ctx.t)
                if ctx.world.turns(self.obstacles[k])
                else ctx.world.twist(self.obstacles[k], ctx.t)[:3]
            )
            for k in self._moving
        ]
        closing = float(max(speeds, default=0.0))
        if b.max_speed is not None:
            reach = max(reach, self.safety + brake_distance(b.max_speed + closing, b.accel, b.jerk))
        if b.dt is not None and ctx.v_prev is not None:
            # under a jerk bound: where the camera, as fast as it goes and accelerating
            # toward the obstacle as much as it may, still stops (relative to the fastest
            # obstacle coming at it)
            u = float(np.linalg.norm(np.asarray(ctx.v_prev, dtype=np.float64)[:3])) + closing
            s = stop_distance(np.array([u + b.accel * b.dt]), np.array([b.accel]),
                              b.accel, b.jerk)  # fmt: skip
            reach = max(reach, self.safety + float(s[0]))
        return reach

    def query(self, ctx: StepContext) -> ShapeQuery:
        """The closest points of the obstacles to the camera centre at this step.

        Computed once per step context (``ctx.memoized``): :meth:`evaluate` and
        :meth:`inequalities` (the ``qp`` solver's dampers) read the same query.
        """
        reach = self.influence
        if reach is not None and ctx.brake is not None:
            reach = max(reach, self.damper_reach(ctx))
        return ctx.memoized(
            self,
            lambda: ShapeQuery(self.shapes, ctx.T_wc[:3, 3], ctx.t, ctx.world, reach=reach),
        )

    def distances(self, ctx: StepContext) -> tuple[Array, Array]:
        """Signed distances (n,) and unit distance gradients (n, 3), world, per obstacle.

        Meshes beyond the influence distance (and not the nearest obstacle) get the lower
        bound of their distance and a NaN gradient.
        """
        cull = math.inf if self.influence is None else self.influence
        res, _ = self.shapes.closest(ctx.T_wc[:3, 3], ctx.t, ctx.world, cull=cull)
        return res.distance, res.normal

    def distance_rates(self, ctx: StepContext) -> tuple[Array, Array, Array]:
        """Distances of the obstacles within reach and their rates along the twist.

        Returns
        -------
        d : (m,)
            Signed distances (m) of the obstacles nearer than the reach ``d_i``.
        J : (m, 6)
            ``d_dot = J @ v + c`` for a camera-frame twist ``v`` (1; rows
            ``(R_wc^T n_w, 0)``).
        c : (m,)
            The part of ``d_dot`` due to the obstacles' own motion (m/s).
        """
        if not self.obstacles:
            return np.zeros(0), np.zeros((0, 6)), np.zeros(0)
        reach = self.damper_reach(ctx)
        sq = self.query(ctx)
        ss = self.shapes
        if ss._meshes or sq.rows is not None:
            D = self._inf.copy()
            if ss.n_primitives:
                D[ss._index if sq.rows is None else ss._index[sq.rows]] = sq.dist
            for j, (i, *_) in enumerate(ss._meshes):
                if sq.mesh_lb[j] < reach:  # farther meshes are out of reach
                    D[i] = sq.mesh(j).distance[0]
            near = (D < reach).nonzero()[0]
            rows = ss.row_of[near]
        else:  # primitives only: row r of the query is object ss._index[r]
            D = sq.dist
            rows = (D < reach).nonzero()[0]
            if self._sorted:  # ss._index is the identity
                near = rows
            else:  # the objects' order, as the general branch gives
                near = np.sort(ss._index[rows])
                rows = ss.row_of[near]
                D = self._inf.copy()
                D[ss._index] = sq.dist
        if not near.size:
            return np.zeros(0), np.zeros((0, 6)), np.zeros(0)
        n_w = np.empty((near.size, 3))
        if not ss._meshes and sq.rows is None:
            n_w = np.einsum("nij,nj->ni", ss.R.take(rows, 0), sq.normals(rows))
        else:
            prim = rows >= 0
            if prim.any():
                r = rows[prim]
                at = r if sq.rows is None else np.searchsorted(sq.rows, r)
                n_w[prim] = np.einsum("nij,nj->ni", ss.R[r], sq.normals(at))
            for a in (~prim).nonzero()[0]:
                n_w[a] = sq.mesh(ss.mesh_of[int(near[a])]).normal[0]
        J = np.zeros((near.size, 6))
        J[:, :3] = n_w @ ctx.T_wc[:3, :3]
        c = np.zeros(near.size)
        for a in self._is_moving.take(near).nonzero()[0]:
            xi = ctx.world.twist(self.obstacles[int(near[a])], ctx.t)
            lin, ang = xi[:3], xi[3:]
            a3 = ang.tolist()
            # (np.any(ang), or a -0.0 in lin), in Python floats
            if any(a3) or any(x == 0.0 and math.copysign(1.0, x) < 0.0 for x in lin.tolist()):
                vel = lin + _cross(a3, sq.points(near[a : a + 1])[0].tolist())
            else:  # translating: lin + 0 x p adds signed zeros to lin, which keep its bits
                vel = lin
            c[a] = -float(n_w[a] @ vel)
        return D[near], J, c

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The velocity dampers ``G v <= upper`` (see the module docstring).

        Under a braking curve (``ctx.brake``: ``safety_first`` with acceleration
        bounds) the rows are ``-J v <= v_brake(d - d_s) + c`` instead, within the raised
        reach (:meth:`damper_reach`; :mod:`shotkit.tasks.braking`); under a jerk bound
        the acceleration-aware rows of :func:`~shotkit.tasks.braking.damper_upper`.

        Returns
        -------
        Inequalities
            One row (1,6) per obstacle within reach: ``-J v <= xi (d - d_s)/(d_i - d_s)
            + c`` (m/s).
        """
        d, J, c = self.distance_rates(ctx)
        if not d.size:
            return NO_ROWS
        b = ctx.brake
        if b is not None:
            return Inequalities(-J, damper_upper(-J, d - self.safety, c, b, ctx.v_prev), DAMPER)
        bound = self.damper_speed * (d - self.safety) / (self.reach - self.safety)
        return Inequalities(-J, bound + c, DAMPER)

    def evaluate(self, ctx: StepContext) -> CostEval:
        if not self.obstacles:
            return CostEval(0.0, np.zeros(6))
        sq = self.query(ctx)
        ss = self.shapes
        h = 0.0
        dh_dc = np.zeros(3)
        clearance = math.inf
        if ss.n_primitives:
            d = sq.dist
            clearance = float(d.min())
            if self.influence is not None:
                act = (d < self.influence).nonzero()[0]
                rows = act if sq.rows is None else sq.rows[act]
                d, n_loc, R = d.take(act), sq.normals(act), ss.R.take(rows, 0)
            else:
                n_loc, R = sq.normal_local, ss.R
            if d.size:
                if self.influence is not None and clearance >= self.contact:
                    f, s = _barrier_between(d, self.influence)  # contact <= d < influence
                else:
                    f, s = barrier(d, self.influence, self.contact)
                h += float(f.sum())
                dh_dc += np.einsum("nij,nj->i", R, s[:, None] * n_loc)
        if ss._meshes:
            cull = math.inf if self.influence is None else self.influence
            for j, lb in enumerate(sq.mesh_lb):
                if lb > cull and lb > clearance:
                    continue
                r = sq.mesh(j)
                dm = r.distance
                clearance = min(clearance, float(dm[0]))
                f, s = barrier(dm, self.influence, self.contact)
                h += float(f[0])
                dh_dc += s[0] * r.normal[0]
        g = np.zeros(6)
        g[:3] = ctx.T_wc[:3, :3].T @ dh_dc
        return CostEval(h, g, {"clearance": clearance})


# ----------------------------------------------------------------------------- shot file


def build(
    spec: AvoidObstaclesSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> ObstacleAvoidance:
    """The cost described by ``spec`` (its ``weight`` is left to the caller).

    ``task_objects`` (the primary task's objects) join ``spec.targets`` in the default
    exclusion; ``name`` overrides the label (default ``spec.name`` or the kind).

    Raises
    ------
    ValueError
        An obstacle name is not an object of ``world``.
    """
    obstacles = None if spec.obstacles is None else [r.object for r in spec.obstacles]
    return ObstacleAvoidance(
        world,
        obstacles,
        exclude=(*(str(r) for r in spec.targets), *task_objects),
        influence=spec.influence,
        contact=spec.contact,
        safety=spec.safety,
        damper_speed=spec.damper_speed,
        name=name or spec.name or spec.kind,
    )
