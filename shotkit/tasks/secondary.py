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

from shotkit.geometry.camera import PinholeCamera
from shotkit.geometry.types import Pose, Twist, Vec3
from shotkit.scene.world import World
from shotkit.tasks.braking import Braking

if TYPE_CHECKING:
    from shotkit.shotfile.secondary import KeepDistanceSpec, MoveTowardSpec

_T = TypeVar("_T")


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
        first step, and for costs without ``stateful = True``). The loop threads it; a
        cost never keeps state of its own, so a run never changes its inputs.
    brake : Braking or None
        The braking the velocity dampers assume (``safety_first`` runs with an
        acceleration bound: the dampers follow the braking curve of
        :mod:`shotkit.tasks.braking`); None: the dampers as they are.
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
    memo: dict[Hashable, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def with_state(self, state: Any) -> StepContext:
        """``dataclasses.replace(self, state=state)`` (a new context, with an empty memo),
        without ``replace``'s field-by-field walk: the loop hands every stateful cost
        its state this way at every step."""
        if type(self) is not StepContext:  # a subclass may add fields: the general way
            return replace(self, state=state)
        return StepContext(
            self.t, self.T_wc, self.world, self.camera, self.sensor, self.v_prev, state, self.brake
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


@dataclass(frozen=True)
class KeepDistance:
    """``h = 1/2 (||c - o(t)|| - distance)^2``: hold the camera at a distance from a point.

    ``target`` is an object name, ``anchor`` an optional anchor on it (default: the
    object's origin). Reports the metric ``target_distance`` = ``||c - o(t)||``.
    """

    target: str
    distance: float
    anchor: str | None = None
    name: str = "keep_distance"

    def point(self, world: World, t: float) -> Vec3:
        if self.anchor is None:
            return world.pose(self.target, t)[:3, 3]
        return world.anchor(self.target, self.anchor, t)

    def evaluate(self, ctx: StepContext) -> CostEval:
        d = ctx.T_wc[:3, 3] - self.point(ctx.world, ctx.t)
        r = math.sqrt(float(d @ d))
        if r < 1e-12:
            return CostEval(0.5 * self.distance**2, np.zeros(6), {"target_distance": r})
        gap = r - self.distance
        return CostEval(
            0.5 * gap * gap,
            _translation_gradient(ctx.T_wc, gap * d / r),
            {"target_distance": r},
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
    t = 0)."""
    cost = KeepDistance(entry.target.object, 1.0, entry.target.anchor, name)
    if entry.distance is not None:
        return replace(cost, distance=entry.distance)
    if start is None:
        raise ValueError("keep_distance without a distance needs the camera's start pose")
    d = float(np.linalg.norm(start[:3, 3] - cost.point(world, 0.0)))
    if d < 1e-6:
        raise ValueError("keep_distance: the camera starts at the target (distance 0)")
    return replace(cost, distance=d)
