"""Secondary tasks: a cost ``h`` and its gradient ``dh/dr`` along camera motion.

The gradient ``g`` (6,) is defined by ``dh/dt = g @ v`` for a camera twist ``v``
expressed in the camera frame, i.e. ``g_i = d h(T_wc @ exp(eps * e_i)) / d eps`` at 0.
The control law moves the camera by ``-P @ (w * g)``: down the cost, inside the null
space of the primary task.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, NamedTuple, Protocol, TypeVar, cast

import numpy as np

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array, Pose, Twist, Vec3
from shotkit.scene.world import World
from shotkit.tasks.braking import Braking
from shotkit.tasks.qp import DISTANCE, NO_ROWS, Inequalities

if TYPE_CHECKING:
    from shotkit.shotfile.secondary import KeepDistanceSpec, MoveTowardSpec

_T = TypeVar("_T")

#: Gain (1/s) of the distance band's velocity damper.
DISTANCE_GAIN = 2.0


@dataclass(frozen=True)
class StepContext:
    """What a secondary cost may look at during one control step.

    Attributes
    ----------
    t : float
        Time (s).
    T_wc : Pose (4, 4)
        Camera pose in the world.
    world : World
        The scene (query object poses at ``t``).
    camera : PinholeCamera
        Intrinsics of the output camera.
    sensor : object or None
        Injected image sensor for image-in-the-loop costs (None when not provided).
    v_prev : Twist (6,) or None
        The twist applied over the previous step (after locks and saturation), camera
        frame; None at the first step. Prediction (risk of occlusion) extrapolates it.
    state : object or None
        What this cost returned as ``CostEval.state`` at the previous step (None at the
        first step, and for costs without ``stateful = True``). The loop threads it (a
        stateful cost's ``inequalities`` get the context its ``evaluate`` got, the same
        state); a cost never keeps state of its own, so a run never changes its inputs.
    brake : Braking or None
        The braking the velocity dampers assume (``safety_first`` runs with an
        acceleration bound: the dampers follow the braking curve of
        :mod:`shotkit.tasks.braking`); None: the dampers as they are.
    v_prev2 : Twist (6,) or None
        The twist applied over the step before ``v_prev`` (camera frame); None before
        the second step. ``(v_prev - v_prev2) / dt`` is the acceleration the camera has.
    memo : dict
        Results computed once in this step and shared between calls that need them
        (the obstacle cost's closest points serve its ``evaluate`` and, under the
        ``qp`` solver, its ``inequalities``): see :meth:`memoized`. Not an argument:
        every context, ``dataclasses.replace`` included, starts with an empty one.
    """

    t: float
    T_wc: Pose
    world: World
    camera: PinholeCamera
    sensor: Any = None
    v_prev: Twist | None = None
    state: Any = None
    brake: Braking | None = None
    v_prev2: Twist | None = None
    memo: dict[Hashable, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def with_state(self, state: Any) -> StepContext:
        """``dataclasses.replace(self, state=state)`` (a new context, with an empty memo),
        without ``replace``'s field-by-field walk: the loop hands every stateful cost
        its state this way at every step."""
        if type(self) is not StepContext:  # a subclass may add fields: the general way
            return replace(self, state=state)
        return StepContext(
            self.t,
            self.T_wc,
            self.world,
            self.camera,
            self.sensor,
            self.v_prev,
            state,
            self.brake,
            self.v_prev2,
        )

    def memoized(self, key: Hashable, compute: Callable[[], _T]) -> _T:
        """``compute()``, evaluated once per context and key (later calls reuse it).

        The entry also records the camera pose it was computed at: a context whose
        ``T_wc`` was changed in place recomputes instead of returning a stale result.
        """
        pose = self.T_wc.tobytes()
        hit = self.memo.get(key)
        if hit is not None and hit[0] == pose:
            return cast("_T", hit[1])
        value = compute()
        self.memo[key] = (pose, value)
        return value


class CostEval(NamedTuple):
    """Value ``h`` and gradient ``g`` (6,) of a secondary cost at one step.

    ``metrics`` optionally reports further per-step measurements (name -> value, e.g.
    ``clearance`` or ``curve_distance``); they become ``metric:<name>`` columns.
    ``rate`` is the explicit time derivative ``de2/dt`` of the gradient with the camera
    held still (a moving curve or line); the loop adds it unweighted, as in eq. 7:
    ``v = ... - P (w e2 + de2/dt)``.
    ``state`` is handed back to the cost at the next step as ``StepContext.state`` (costs
    with ``stateful = True`` only), e.g. amplitudes that are released gradually.
    """

    value: float
    gradient: Twist
    metrics: dict[str, float] | None = None
    rate: Twist | None = None
    state: Any = None


class SecondaryCost(Protocol):
    """A secondary task; ``name`` labels its column in the trajectory."""

    @property
    def name(self) -> str: ...

    def evaluate(self, ctx: StepContext) -> CostEval: ...


def _translation_gradient(T_wc: Pose, dh_dc: Vec3) -> Twist:
    """Gradient of a cost that depends only on the camera centre ``c`` (world).

    The centre moves as ``dc/dt = R_wc @ v_lin``, so ``g = (R_wc^T dh/dc, 0, 0, 0)``.
    """
    g = np.zeros(6)
    g[:3] = T_wc[:3, :3].T @ dh_dc
    return g


@dataclass(frozen=True)
class MoveToward:
    """``h = 1/2 ||c - goal||^2``: draw the camera centre toward a world position."""

    goal: Vec3
    name: str = "move_toward"

    def evaluate(self, ctx: StepContext) -> CostEval:
        d = ctx.T_wc[:3, 3] - self.goal
        return CostEval(0.5 * float(d @ d), _translation_gradient(ctx.T_wc, d))


def distance_band_rows(
    T_wc: Pose,
    target: tuple[Vec3, Vec3],
    distance: float,
    band: float,
    *,
    near_only: bool = False,
    horizontal: bool = False,
    gain: float = DISTANCE_GAIN,
    reach: BandReach | None = None,
) -> Inequalities:
    """Velocity-damper rows holding ``r = ||c - o||`` in ``[d (1 - band), d (1 + band)]``.

    With ``n = (c - o) / r`` (world) and the centre moving as ``dc/dt = R_wc v_lin``,
    ``dr/dt = (R_wc^T n) . v_lin - n . do/dt``, hence::

        -(R^T n) . v_lin <= k (r - d (1 - band)) - n . do/dt
         (R^T n) . v_lin <= k (d (1 + band) - r) + n . do/dt

    Parameters
    ----------
    T_wc : Pose (4, 4)
        Camera pose in the world.
    target : (o, o_dot), each (3,)
        The target point (world, m) and its velocity (m/s), exact (from the object's
        twist).
    distance : float
        The set distance ``d`` (m).
    band : float
        Share (0..1) of ``d`` the distance may move by.
    near_only : bool
        Only the floor ``r >= d (1 - band)`` (the camera may go farther).
    horizontal : bool
        On the horizontal distance (world x-y; the vertical parts of ``c - o`` and
        ``do/dt`` left out).
    gain : float
        ``k`` (1/s).
    reach : BandReach or None
        How fast the camera can turn back: a camera outside its band is brought back
        no faster than its jerk and acceleration allow (each side it is outside of at
        least :meth:`BandReach.bound`), not asked at once for what its bounds forbid
        (``internal_view`` started 0.7 m out and its band gave way by 1.7 m/s, a run
        that then depended on the QP solver's version).

    Returns
    -------
    Inequalities
        One or two rows (6 columns, m/s), category ``DISTANCE``; none when the camera
        is at the target.
    """
    o, o_dot = target
    diff = T_wc[:3, 3] - o
    vel = np.asarray(o_dot, dtype=np.float64)
    if horizontal:
        diff = np.array([diff[0], diff[1], 0.0])
        vel = np.array([vel[0], vel[1], 0.0])
    r = math.sqrt(float(diff @ diff))
    if r < 1e-9:
        return NO_ROWS
    n = diff / r
    a = T_wc[:3, :3].T @ n
    nv = float(n @ vel)
    G = np.zeros((1 if near_only else 2, 6))
    G[0, :3] = -a
    gaps = [r - distance * (1.0 - band)]
    upper = [gain * gaps[0] - nv]
    if not near_only:
        G[1, :3] = a
        gaps.append(distance * (1.0 + band) - r)
        upper.append(gain * gaps[1] + nv)
    up = np.array(upper)
    if reach is not None:  # only a side the camera is outside of: inside, the band holds
        out = np.array(gaps) < 0.0
        up = np.where(out, np.maximum(up, reach.bound(G)), up)
    return Inequalities(G, up, DISTANCE)


@dataclass(frozen=True)
class BandReach:
    """How fast a camera outside its distance band can turn back (a jerk bound).

    Attributes
    ----------
    v_prev : Twist (6,)
        The previous twist (camera frame; zeros at the first step, from rest).
    a_prev : Twist (6,)
        The acceleration the camera has: ``(v_prev - v_prev2) / dt`` (zeros until two
        twists are known).
    jerk, accel : float
        The jerk (m/s^3) and acceleration (m/s^2) the braking counts on.
    dt : float
        The control step (s).
    """

    v_prev: Twist
    a_prev: Twist
    jerk: float
    accel: float
    dt: float

    def bound(self, G: Array) -> Array:
        """The least each row's approach speed ``G v`` (m/s) can be asked to be at this
        step, from its previous one ``u = G v_prev``.

        Still drifting out (``u > 0``): ``u`` less the most the camera can slow it by,
        its acceleration along the row ``alpha = G a_prev`` changed by one step of jerk
        and capped by the acceleration, ``u + max(alpha - jerk dt, -accel) dt``: the
        drift is stopped along the jerk-limited curve, at the full braking once it has
        built up (``jerk dt^2`` a step alone let an over-the-shoulder walk drift to
        1.44 times its distance). Coming back (``u <= 0``): ``u - jerk dt^2``, a return
        that speeds up no faster than linearly from where it is (a faster one arrives
        at the band's other side too fast to stop: ``internal_view``'s band then gave
        way, and its run depended on the solver's version).
        """
        u = G @ self.v_prev[:6]
        alpha = G @ self.a_prev[:6]
        drift = u + np.maximum(alpha - self.jerk * self.dt, -self.accel) * self.dt
        back = u - self.jerk * self.dt * self.dt
        return np.asarray(np.where(u > 0.0, drift, back), dtype=np.float64)


def band_reach(ctx: StepContext) -> BandReach | None:
    """The :class:`BandReach` of this step under a braking budget with a jerk bound
    (``ctx.brake.dt``); None without one."""
    b = ctx.brake
    if b is None or b.dt is None or math.isinf(b.jerk):
        return None
    v_prev = np.zeros(6) if ctx.v_prev is None else np.asarray(ctx.v_prev, dtype=np.float64)
    a_prev = np.zeros(6)
    if ctx.v_prev is not None and ctx.v_prev2 is not None:
        a_prev = (v_prev[:6] - np.asarray(ctx.v_prev2, dtype=np.float64)[:6]) / b.dt
    return BandReach(v_prev, a_prev, b.jerk, b.accel, b.dt)


@dataclass(frozen=True)
class KeepDistance:
    """``h = 1/2 (||c - o(t)|| - distance)^2``: hold the camera at a distance from a point.

    ``target`` is an object name, ``anchor`` an optional anchor on it (default: the
    object's origin). With a ``band`` (a share of ``distance``) it also gives the ``qp``
    solver hard rows that hold the distance within ``distance * (1 +- band)``
    (:func:`distance_band_rows`; ``near_only``: only the floor). A plan may carry one in
    ``Plan.rows`` for its rows alone (no cost).

    Metrics
    -------
    target_distance
        ``||c - o(t)||`` (m).
    distance_error
        With a band: ``(r - distance) / distance``, signed.
    """

    target: str
    distance: float
    anchor: str | None = None
    name: str = "keep_distance"
    band: float | None = None
    near_only: bool = False

    def point(self, world: World, t: float) -> Vec3:
        if self.anchor is None:
            return world.pose(self.target, t)[:3, 3]
        return world.anchor(self.target, self.anchor, t)

    def metrics(self, ctx: StepContext) -> dict[str, float]:
        """The metrics of a rows-only band (``Plan.rows``): ``distance_error`` alone (a
        cost's ``target_distance`` keeps its column name), none without a band."""
        if self.band is None:
            return {}
        d = ctx.T_wc[:3, 3] - self.point(ctx.world, ctx.t)
        return {"distance_error": (math.sqrt(float(d @ d)) - self.distance) / self.distance}

    def _metrics(self, r: float) -> dict[str, float]:
        if self.band is None:
            return {"target_distance": r}
        return {"target_distance": r, "distance_error": (r - self.distance) / self.distance}

    def evaluate(self, ctx: StepContext) -> CostEval:
        d = ctx.T_wc[:3, 3] - self.point(ctx.world, ctx.t)
        r = math.sqrt(float(d @ d))
        if r < 1e-12:
            return CostEval(0.5 * self.distance**2, np.zeros(6), self._metrics(r))
        gap = r - self.distance
        return CostEval(
            0.5 * gap * gap,
            _translation_gradient(ctx.T_wc, gap * d / r),
            self._metrics(r),
        )

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The band's rows (none without a band)."""
        if self.band is None:
            return NO_ROWS
        o = self.point(ctx.world, ctx.t)
        xi = ctx.world.twist(self.target, ctx.t)
        o_dot = xi[:3] + np.cross(xi[3:], o)
        return distance_band_rows(
            ctx.T_wc,
            (o, o_dot),
            self.distance,
            self.band,
            near_only=self.near_only,
            reach=band_reach(ctx),
        )


@dataclass(frozen=True)
class WeightedCost:
    """A secondary cost with its weight ``w`` (the gain of its motion, 1/s)."""

    cost: SecondaryCost
    weight: float = 1.0


def build_move_toward(
    entry: MoveTowardSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> MoveToward:
    """A ``move_toward`` entry (its ``weight`` is the caller's to apply)."""
    return MoveToward(np.asarray(entry.position, dtype=np.float64), name)


def build_keep_distance(
    entry: KeepDistanceSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> KeepDistance:
    """A ``keep_distance`` entry (its ``weight`` is the caller's to apply); without a
    ``distance``, the camera's distance to the target at the start (``start``: T_wc at
    t = 0). The entry's ``band`` (None: the compiler fills in ``control.distance_band``)
    and ``near_only`` carry over."""
    cost = KeepDistance(
        entry.target.object, 1.0, entry.target.anchor, name, entry.band, entry.near_only
    )
    if entry.distance is not None:
        return replace(cost, distance=entry.distance)
    if start is None:
        raise ValueError("keep_distance without a distance needs the camera's start pose")
    d = float(np.linalg.norm(start[:3, 3] - cost.point(world, 0.0)))
    if d < 1e-6:
        raise ValueError("keep_distance: the camera starts at the target (distance 0)")
    return replace(cost, distance=d)
