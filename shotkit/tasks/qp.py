"""Task-priority control with inequalities: a hierarchy of small QPs over the twist.

Kanoun, Lamiraux & Wieber (2011) and Escande, Mansard & Wieber (2014): the levels are
solved in order, each in the set of optimal solutions of the ones before it, under hard
inequalities that every level keeps::

    hard      lo <= G v <= hi               twist, acceleration, jerk bounds (always kept)
    level 0   G_s v <= h_s + w,  min ||w||^2    soft inequalities (obstacle velocity dampers)
    level 1   L_1 v = -lambda e_1 - alpha (ds/dt)_1      the primary image task
    level j   L_j v = -lambda e_j - alpha (ds/dt)_j      further image levels, if any
    last      v = v_sec = -sum_i w_i grad h_i            the secondary costs (least squares)

Only the free axes are variables (locked axes stay exactly 0). A level's least-squares
optimum ``L_j v`` is unique, so "keep the optimum of level j" is the linear equality
``L_j v = L_j v_j*``: each level is solved as ``v = v_prev_level + Z y`` with ``Z`` an
orthonormal basis of the null space of the levels above (the pseudo-inverse's rank
threshold), which keeps the QPs small and strictly convex. When the unconstrained
optimum of a level (the pseudo-inverse one, exactly the gradient-projection law of
:mod:`shotkit.tasks.control`) satisfies every inequality no QP is solved.

Infeasible inequalities degrade by priority: the soft rows take the least-squares slack
``w`` first (level 0, reported as sacrificed), then they are dropped, then the previous
twist is kept; the twist is never NaN. A level whose constrained optimum is worse than
its unconstrained one is reported as *sacrificed* (the highest-priority such level).

Under ``ControlSettings.safety_first`` every row counts by its category instead (the
cinematic order, issue 24): (a) all rows hard; when they conflict, (b) a lexicographic
slack cascade over the tiers (:func:`slack_cascade`): the physical rows (speed caps,
zoom, rigs) never give way, then the least slack of the safety rows (dampers), of the
acceleration bounds, of the jerk bounds, of the framing rows, each under the slacks of
the tiers above; (c) the hierarchy under the rows widened by those slacks; (d) the report
(``QPOutput.gave_way``: the categories that took slack, and the largest slack per tier).
When even the physical rows fail the previous twist, projected onto the speed caps, is
kept (``HELD``).

The smooth start term ``lambda e1(0) exp(-mu t)`` is a twist offset applied to the whole
twist: the levels are written for ``v - v_off`` and the inequalities shifted by it; the
feed-forward and the secondary level are ramped in by ``1 - exp(-mu t)``, as in
``control_law``, so that the whole twist starts from zero.

With zoom on (``ControlSettings.zoom``) the variables are the 7-vector ``(v, w, zeta)``:
the image levels' matrices have the zoom column, the secondary level and the soft rows
get 0 in it (no cost acts on the zoom), and ``zoom_bounds`` (the field-of-view range
and the rate limit of :func:`shotkit.tasks.zoom.rate_bounds`) is one more hard row.

Norm bounds (``||v_lin|| <= r``) are inner polyhedral approximations: the 26 planes with
normals along the nonzero vectors of ``{-1, 0, 1}^3``, pulled in by the circumradius of
that polytope (1.128...) so that the polytope lies inside the ball.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import TYPE_CHECKING, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from shotkit.geometry.so3 import so3_exp
from shotkit.geometry.types import Array, Interaction, Twist
from shotkit.tasks.control import (
    AT_START,
    ControlOutput,
    ControlSettings,
    LawState,
    control_law,
    gain_of,
)
from shotkit.tasks.linalg import pinv
from shotkit.tasks.shaping import shaped, shaped_blocks

#: Scale that puts the 26-plane polytope inside the unit ball (1 / its circumradius).
POLY_SCALE = 0.8864518862828913
#: Feasibility tolerance of a candidate twist (same units as the rows: m/s, rad/s).
FEAS_TOL = 1e-9
#: Proximal damping added to the Hessian of every QP (keeps it positive definite).
DAMPING = 1e-6
#: Share of a jerk bound that the viable speed rows count on for braking (below the
#: jerk polytope's inradius, POLY_SCALE: the camera frame's own rotation changes the
#: acceleration seen along its directions).
BRAKING_SHARE = 0.75
#: What a QP solution may break a row by (DAQP's default primal feasibility tolerance,
#: m/s or rad/s): the jerk rows, narrow (``J dt^2``), are built that much tighter.
SOLVER_TOL = 1e-6
#: The primal feasibility tolerance DAQP is run at (m/s or rad/s, as the rows): its default
#: (1e-6, ``SOLVER_TOL``) let a shaped twist, which sits close to its rows, through a
#: safety row by up to 1e-6 m/s (5e-8 m over a confiner's face in a run).
PRIMAL_TOL = 1e-9
#: Row categories, reported as the bits of the ``qp_active`` metric (and of what gave
#: way): the motion bounds, the safety rows (obstacle dampers, the 180-degree line, the
#: confiner, height bands), the zoom's range and rate, the jerk bound, the horizon band,
#: the distance band, the other framing rows (keep in frame, occlusion, zone and task
#: limits), and rig equalities.
VELOCITY, ACCELERATION, DAMPER, ZOOM = 1, 2, 4, 8
JERK, HORIZON, DISTANCE, FRAMING, RIG = 16, 32, 64, 128, 256
#: Bit of what gave way when even the physical rows could not hold: the previous twist.
HELD = 512
#: A group's members' line of sight to each other's targets (framing tier, a bit of its
#: own: the run says when the members hid each other despite the camera).
SIGHT = 1024
#: Names of the category bits (``summary.json``'s ``gave_way``, the CLI's warnings).
CATEGORY_NAMES = {
    VELOCITY: "velocity",
    ACCELERATION: "acceleration",
    DAMPER: "safety",
    ZOOM: "zoom",
    JERK: "jerk",
    HORIZON: "horizon",
    DISTANCE: "distance",
    FRAMING: "framing",
    RIG: "rig",
    HELD: "held",
    SIGHT: "sight",
}
#: The tiers of the ``safety_first`` order, highest first (never relaxed, then safety,
#: then comfort, then framing).
PHYSICAL_TIER = VELOCITY | ZOOM | RIG
SAFETY_TIER = DAMPER
COMFORT_TIERS = (ACCELERATION, JERK)
FRAMING_TIER = HORIZON | DISTANCE | FRAMING | SIGHT

if TYPE_CHECKING:
    from shotkit.tasks.secondary import StepContext

QPSolve = Callable[[Array, Array, Array, Array, Array], "Array | None"]


@dataclass(frozen=True)
class Inequalities:
    """Rows ``G v <= upper`` over the camera twist, from one constraint.

    Attributes
    ----------
    G : (m, 6)
        Rows over the camera-frame twist ``(v, w)`` (m/s, rad/s).
    upper : (m,)
        Right-hand sides (same units as ``G v``).
    category : int
        What the rows are for, one of the category bits (default ``DAMPER``: a safety
        row); it decides which rows give way first under ``safety_first``.
    """

    G: Array
    upper: Array
    category: int = DAMPER


def _read_only(a: Array) -> Array:
    a.flags.writeable = False
    return a


#: No rows: one shared, read-only value, for a constraint with none at a step (asked for
#: at every step: no allocation).
NO_ROWS = Inequalities(_read_only(np.zeros((0, 6))), _read_only(np.zeros(0)))


@runtime_checkable
class InequalitySource(Protocol):
    """A secondary cost that also gives the ``qp`` solver hard rows (velocity dampers)."""

    def inequalities(self, ctx: StepContext) -> Inequalities: ...


class Level(NamedTuple):
    """One equality level ``A v = b`` (least squares when it cannot hold exactly).

    Attributes
    ----------
    A : (k, 6)
        Rows over the camera twist (an interaction matrix).
    b : (k,)
        Desired value (``-lambda e - alpha ds_target``).
    """

    A: Interaction
    b: Array


class QPOutput(NamedTuple):
    """One evaluation of the task-priority law.

    Attributes
    ----------
    v : Twist (6,) or (7,)
        Camera twist (camera frame), locked axes exactly 0; with zoom, then ``zeta`` (1/s).
    e1 : (nfree,)
        ``L^+ e`` of the whole stacked primary task (adaptive gain, smooth start).
    lam : float
        Gain used.
    rank, cond : int, float
        Rank and condition number of the stacked primary task on the free axes.
    active : int
        Bits of the row categories active at the solution (1 velocity bound, 2
        acceleration bound, 4 obstacle damper, 8 zoom range or rate); 0 when none binds.
    sacrificed : int
        Highest-priority level that gave way to the inequalities: 0 the soft
        inequalities (slack taken), ``1..K`` the image levels, ``K + 1`` the secondary
        level; -1 none.
    slack : float
        Largest slack taken by a soft row (m/s); 0 when they all hold.
    gave_way : int
        ``safety_first`` only: bits of the row categories that gave way (slack above
        ``GAVE_WAY_TOL``), ``HELD`` when even the physical rows failed; 0 otherwise.
    slack_safety, slack_comfort, slack_framing : float
        ``safety_first`` only: largest slack (m/s or rad/s, as the rows) taken by the
        safety tier, the comfort tiers (acceleration and jerk) and the framing tier; 0
        when nothing gave way.
    desired : (nfree,) or None
        Under command shaping, the desired twist the shaped one follows (free axes, camera
        frame): the next step's ``desired_prev``; None without shaping.
    """

    v: Twist
    e1: Array
    lam: float
    rank: int
    cond: float
    active: int
    sacrificed: int
    slack: float
    gave_way: int = 0
    slack_safety: float = 0.0
    slack_comfort: float = 0.0
    slack_framing: float = 0.0
    desired: Array | None = None


# ----------------------------------------------------------------------------- backends


def solve_daqp(H: Array, f: Array, G: Array, lo: Array, hi: Array) -> Array | None:
    """``argmin 1/2 y'H y + f'y`` s.t. ``lo <= G y <= hi`` with DAQP; None if infeasible."""
    import daqp  # lazily: start-up does not load the solver

    y, _, flag, _ = daqp.solve(H, f, G, hi, lo, primal_tol=PRIMAL_TOL)
    return np.asarray(y, dtype=np.float64) if flag >= 1 else None


def solve_quadprog(H: Array, f: Array, G: Array, lo: Array, hi: Array) -> Array | None:
    """The same problem with quadprog (Goldfarb-Idnani; the rows are stacked both ways)."""
    import quadprog  # optional: another QP backend, not a dependency

    C = np.vstack([-G, G]).T
    b = np.concatenate([-hi, lo])
    fin = np.isfinite(b)
    try:
        y = quadprog.solve_qp(H, -f, np.ascontiguousarray(C[:, fin]), b[fin])[0]
    except ValueError:  # "constraints are inconsistent, no solution"
        return None
    return np.asarray(y, dtype=np.float64)


def solve_proxsuite(H: Array, f: Array, G: Array, lo: Array, hi: Array) -> Array | None:
    """The same problem with ProxSuite's dense ProxQP."""
    import proxsuite  # optional: another QP backend, not a dependency

    n, m = H.shape[0], G.shape[0]
    qp = proxsuite.proxqp.dense.QP(n, 0, m)
    qp.settings.eps_abs = 1e-9
    qp.settings.eps_rel = 0.0
    big = 1e9  # ProxQP wants finite sides: an open side is a far one
    qp.init(H, f, None, None, G, np.maximum(lo, -big), np.minimum(hi, big))
    qp.solve()
    if qp.results.info.status != proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED:
        return None
    return np.asarray(qp.results.x, dtype=np.float64)


BACKENDS: dict[str, QPSolve] = {
    "daqp": solve_daqp,
    "quadprog": solve_quadprog,
    "proxsuite": solve_proxsuite,
}
#: The backend the loop uses (the fastest robust one in benchmarks/bench_qp.py).
DEFAULT_BACKEND = "daqp"


# ----------------------------------------------------------------------------- bounds


@lru_cache(maxsize=64)
def _block_rows(free: tuple[bool, bool, bool]) -> tuple[Array, Array]:
    """Polytope rows of one 3-D block restricted to its free axes.

    Returns ``(D, s)``: unit directions (q, nfree_block) and scales (q,): the inner
    approximation of ``||u|| <= r`` is ``|D u| <= s r``.
    """
    idx = [i for i in range(3) if free[i]]
    rows: dict[tuple[float, ...], tuple[Array, float]] = {}
    for d in itertools.product((-1.0, 0.0, 1.0), repeat=3):
        a = np.array(d) / math.sqrt(sum(x * x for x in d)) if any(d) else None
        if a is None or not (a[0] > 0 or (a[0] == 0 and (a[1] > 0 or (a[1] == 0 and a[2] > 0)))):
            continue  # one of each +-pair: rows are two-sided
        af = a[idx]
        nrm = float(np.linalg.norm(af))
        if nrm < 1e-12:
            continue
        u = af / nrm
        if u[np.flatnonzero(np.abs(u) > 1e-12)[0]] < 0:
            u = -u
        key = tuple(np.round(u, 12))
        scale = POLY_SCALE / nrm
        if key not in rows or scale < rows[key][1]:
            rows[key] = (u, scale)
    keys = sorted(rows)
    D = np.array([rows[k][0] for k in keys], dtype=np.float64).reshape(len(keys), len(idx))
    return D, np.array([rows[k][1] for k in keys], dtype=np.float64)


def _all_rows() -> Array:
    """The 13 unit directions (13, 3) of the 26-plane polytope, one of each +- pair."""
    D, _ = _block_rows((True, True, True))
    return D


def left_jacobian(phi: Array) -> Array:
    """``V(phi)`` (3, 3) of SO(3): ``exp((v, phi))`` translates by ``V(phi) v``."""
    th2 = float(phi @ phi)
    K = np.array([[0.0, -phi[2], phi[1]], [phi[2], 0.0, -phi[0]], [-phi[1], phi[0], 0.0]])
    if th2 < 1e-12:
        return np.eye(3) + 0.5 * K + K @ K / 6.0
    th = math.sqrt(th2)
    return np.eye(3) + (1.0 - math.cos(th)) / th2 * K + (th - math.sin(th)) / (th2 * th) * K @ K


class _RowParts:
    """Two-sided rows collected block by block (:func:`bound_rows`), stacked at the end."""

    def __init__(self) -> None:
        self.G: list[Array] = []
        self.lo: list[Array] = []
        self.hi: list[Array] = []
        self.cat_lo: list[NDArray[np.int64]] = []
        self.cat_hi: list[NDArray[np.int64]] = []

    def add(
        self, G: Array, lo: Array, hi: Array, cl: NDArray[np.int64], ch: NDArray[np.int64]
    ) -> None:
        """Rows ``lo <= G x <= hi`` (m, nfree) with each side's category."""
        self.G.append(G)
        self.lo.append(np.minimum(lo, hi))  # a previous twist just outside: still feasible
        self.hi.append(hi)
        self.cat_lo.append(cl)
        self.cat_hi.append(ch)

    def stacked(
        self, nfree: int
    ) -> tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]]:
        """Every row added, ``(G (m, nfree), lo, hi, cat_lo, cat_hi)`` (m = 0: none)."""
        if not self.G:
            z = np.zeros(0, dtype=np.int64)
            return np.zeros((0, nfree)), np.zeros(0), np.zeros(0), z, z
        return (
            np.vstack(self.G),
            np.concatenate(self.lo),
            np.concatenate(self.hi),
            np.concatenate(self.cat_lo),
            np.concatenate(self.cat_hi),
        )


def _linear_axes(settings: ControlSettings) -> tuple[int, int, list[int]]:
    """``(nfree, nlin, lin_idx)``: how many axes are free, how many of them are linear
    (the first ``nlin`` columns of a row over the free axes), and which linear axes
    (0..2) they are."""
    free = settings.free_axes
    return settings.free_index.size, int(sum(free[:3])), [i for i in range(3) if free[i]]


def _linear_speed_rows(settings: ControlSettings, vp: Array, dt: float, parts: _RowParts) -> None:
    """The linear speed rows, camera frame (viable under a linear jerk bound), into
    ``parts``; ``vp`` (6,) or (7,) is the previous twist."""
    free = settings.free_axes
    nfree, nlin, lin_idx = _linear_axes(settings)
    jerk_lin = settings.max_linear_jerk
    if nlin and settings.max_linear is not None:
        D, s = _block_rows(tuple(free[:3]))
        G = np.zeros((D.shape[0], nfree))
        G[:, :nlin] = D
        c = np.full(D.shape[0], VELOCITY, dtype=np.int64)
        if jerk_lin is None:
            parts.add(G, -s * settings.max_linear, s * settings.max_linear, c, c)
        else:
            brake = _braking_jerk(jerk_lin)
            lo, hi = _viable_speed(D @ vp[:3][lin_idx], s * settings.max_linear, brake, dt)
            parts.add(G, lo, hi, c, c)


def _linear_accel_rows(
    settings: ControlSettings, vp: Array, vp2: Array, dt: float, parts: _RowParts
) -> None:
    """The linear acceleration rows and, under a linear jerk bound, the jerk rows (one
    two-sided set), inertial, into ``parts``; ``vp``, ``vp2`` (6,) or (7,) are the twists
    one and two steps back."""
    nfree, nlin, lin_idx = _linear_axes(settings)
    jerk_lin = settings.max_linear_jerk
    if nlin and jerk_lin is not None:
        G, lo, hi, cl, ch = _linear_jerk_rows(settings, vp, vp2, dt)
        G_full = np.zeros((G.shape[0], nfree))
        G_full[:, :nlin] = G[:, lin_idx]
        keep = np.linalg.norm(G_full, axis=1) > 1e-12
        parts.add(G_full[keep], lo[keep], hi[keep], cl[keep], ch[keep])
    elif nlin and settings.max_linear_accel is not None:
        D = _all_rows()
        Vp = left_jacobian(vp[3:6] * dt)
        G = np.zeros((D.shape[0], nfree))
        G[:, :nlin] = (D @ Vp)[:, lin_idx]
        dp = D @ (Vp.T @ vp[:3])
        r = POLY_SCALE * settings.max_linear_accel * dt
        # V changes within the step with w: ||(V(w dt) - V_p) v|| <= ||w - w_p|| dt ||v|| / 2
        # (to first order); keep that much margin when the angular change is bounded
        dw = _angular_change(settings, dt)
        if dw is not None:
            vn = float(np.linalg.norm(vp[:3])) + settings.max_linear_accel * dt
            r = max(0.5 * r, r - 0.505 * dw * dt * vn)
        c = np.full(D.shape[0], ACCELERATION, dtype=np.int64)
        keep = np.linalg.norm(G, axis=1) > 1e-12
        parts.add(G[keep], (dp - r)[keep], (dp + r)[keep], c[keep], c[keep])


def _angular_rows(
    settings: ControlSettings, vp: Array, vp2: Array, dt: float, parts: _RowParts
) -> None:
    """The angular speed, acceleration and jerk rows, which share their rows (the
    tighter side wins and names its category), into ``parts``; ``vp``, ``vp2`` (6,) or
    (7,) are the twists one and two steps back."""
    free = settings.free_axes
    nfree, nlin, _ = _linear_axes(settings)
    ang_idx = [i for i in range(3) if free[3 + i]]
    jerk_ang = settings.max_angular_jerk
    nang = len(ang_idx)
    vmax, amax = settings.max_angular, settings.max_angular_accel
    if nang and (vmax is not None or amax is not None or jerk_ang is not None):
        D, s = _block_rows(tuple(free[3:]))
        G = np.zeros((D.shape[0], nfree))
        G[:, nlin : nlin + nang] = D
        hi = np.full(D.shape[0], math.inf)
        lo = np.full(D.shape[0], -math.inf)
        ch = np.zeros(D.shape[0], dtype=np.int64)
        cl = np.zeros(D.shape[0], dtype=np.int64)
        if vmax is not None:
            if jerk_ang is None:
                hi, lo = s * vmax, -s * vmax
            else:
                brake = _braking_jerk(jerk_ang)
                lo, hi = _viable_speed(D @ vp[3:6][ang_idx], s * vmax, brake, dt)
            ch[:] = cl[:] = VELOCITY
        if amax is not None:
            dp = D @ vp[3:6][ang_idx]
            ah, al = dp + s * amax * dt, dp - s * amax * dt
            ch = np.where(ah < hi, ACCELERATION, ch)
            cl = np.where(al > lo, ACCELERATION, cl)
            hi, lo = np.minimum(hi, ah), np.maximum(lo, al)
        if jerk_ang is not None:
            w_1, w_2 = vp[3:6], vp2[3:6]
            dj = D @ (2.0 * w_1 - so3_exp(-w_1 * dt) @ w_2)[ang_idx]
            rj = s * (jerk_ang * dt * dt * (1.0 - 1e-6))
            rj = np.maximum(0.5 * rj, rj - SOLVER_TOL)
            jh, jl = dj + rj, dj - rj
            ch = np.where(jh < hi, JERK, ch)
            cl = np.where(jl > lo, JERK, cl)
            hi, lo = np.minimum(hi, jh), np.maximum(lo, jl)
        parts.add(G, lo, hi, cl, ch)


def bound_rows(
    settings: ControlSettings,
    v_prev: Twist | None,
    dt: float,
    zoom_bounds: tuple[float, float] | None = None,
    v_prev2: Twist | None = None,
) -> tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]]:
    """Twist, acceleration and jerk bounds as two-sided rows over the free axes.

    The velocity bounds hold on the camera-frame twist. The acceleration bounds hold on
    the *inertial* (world-frame) velocities, what a camera operator feels and what the
    centre's path shows: over a step the centre moves by ``R_wc V(w dt) v dt``, so with
    everything expressed in the current camera frame the linear bound is
    ``||V_p v - V_p^T v_p|| <= a_max dt`` (``V_p = V(w_p dt)`` of the previous angular
    velocity ``w_p``: exact but for the change of ``V`` within one step, O(dt^2), which
    is taken off the bound as a margin), and the angular one
    ``||w - w_p|| <= alpha_max dt`` (exact).

    The jerk bounds hold on the second difference of the same inertial velocities, with
    ``v1 = v_prev``, ``v2 = v_prev2`` and their angular parts ``w1``, ``w2``, all in
    the current camera frame (``E = exp(-w1 dt)`` takes the frame of two steps back to
    it): ``||w - w_hat|| <= j_ang dt^2`` around the constant-acceleration continuation
    ``w_hat = 2 w1 - E w2`` (exact; built at ``(1 - 1e-6)`` of the limit), and
    ``||V(w_hat dt) v - c_j|| <= j_lin dt^2`` with
    ``c_j = 2 V(w1 dt)^T v1 - E V(w2 dt)^T v2``, less the margin
    ``0.505 j_ang dt^3 (||v1|| + a_max dt)`` for the change of ``V`` the row cannot see.
    With a linear jerk bound the acceleration rows use the same ``V(w_hat dt)``, and both
    are one two-sided set (the tighter side wins, and names its category); so are the
    angular speed, acceleration and jerk rows. With a jerk bound the speed rows are
    *viable*: along each polytope direction ``d``, the speed may grow only as far as it
    can still be braked to the limit at that jerk, ``d v <= min(cap, d v1 + dt a)`` with
    ``a = -j dt + sqrt((j dt)^2 + 2 j max(0, cap - d v1))`` (and the same below).

    Parameters
    ----------
    settings : ControlSettings
        ``max_linear`` (m/s), ``max_angular`` (rad/s), ``max_linear_accel`` (m/s^2),
        ``max_angular_accel`` (rad/s^2), ``max_linear_jerk`` (m/s^3),
        ``max_angular_jerk`` (rad/s^3); None leaves that bound out.
    v_prev : Twist (6,) or (7,), or None
        Twist of the previous step, camera frame then (None: the camera starts at rest).
    dt : float
        Control step (s).
    zoom_bounds : (lo, hi) or None
        Bounds on the zoom rate (1/s), the last variable (zoom on only): one row, ZOOM.
    v_prev2 : Twist (6,) or (7,), or None
        Twist of the step before ``v_prev``, camera frame then (None: at rest), for the
        jerk bounds only.

    Returns
    -------
    G : (m, nfree)
    lo, hi : (m,)
        ``lo <= G v_free <= hi``.
    cat_lo, cat_hi : (m,) int
        Which bound (VELOCITY, ACCELERATION or JERK) each side comes from.
    """
    nfree = settings.free_index.size
    vp = np.zeros(6) if v_prev is None else np.asarray(v_prev, dtype=np.float64)
    vp2 = np.zeros(6) if v_prev2 is None else np.asarray(v_prev2, dtype=np.float64)
    parts = _RowParts()
    _linear_speed_rows(settings, vp, dt, parts)
    _linear_accel_rows(settings, vp, vp2, dt, parts)
    _angular_rows(settings, vp, vp2, dt, parts)
    if zoom_bounds is not None:
        G = np.zeros((1, nfree))
        G[0, -1] = 1.0
        c = np.full(1, ZOOM, dtype=np.int64)
        parts.add(G, np.array([zoom_bounds[0]]), np.array([zoom_bounds[1]]), c, c)
    return parts.stacked(nfree)


def _angular_change(settings: ControlSettings, dt: float) -> float | None:
    """A bound (rad/s) on ``||w - w_p||`` over one step, from the angular acceleration or
    speed bound (None: unbounded)."""
    if settings.max_angular_accel is not None:
        return settings.max_angular_accel * dt
    if settings.max_angular is not None:
        return 2.0 * settings.max_angular
    return None


def _braking_jerk(jerk: float) -> float:
    """The jerk (m/s^3 or rad/s^3) a viable speed row counts on for braking along one
    direction of the camera frame: ``BRAKING_SHARE`` of the bound, below what the jerk
    rows allow along any direction (their polytope's inradius, ``POLY_SCALE`` of it), for
    the camera frame turns: a constant inertial velocity has a changing acceleration
    there, which the braking cannot count on."""
    return BRAKING_SHARE * jerk


def _viable_speed(vd: Array, cap: Array, jerk: float, dt: float) -> tuple[Array, Array]:
    """Speed rows ``lo <= d v <= hi`` (q,) that stay brakeable at a jerk bound.

    ``vd`` (q,) is ``d v_prev`` along each direction, ``cap`` (q,) the speed bound there
    (m/s or rad/s), ``jerk`` the bound (m/s^3 or rad/s^3): from ``d v`` the speed can be
    held under ``cap`` with the acceleration brought back to 0 at that jerk (Del Prete
    2018, viability of bounds in discrete time).
    """
    jd = jerk * dt
    a_hi = -jd + np.sqrt(jd * jd + 2.0 * jerk * np.maximum(0.0, cap - vd))
    a_lo = -jd + np.sqrt(jd * jd + 2.0 * jerk * np.maximum(0.0, cap + vd))
    return np.maximum(-cap, vd - dt * a_lo), np.minimum(cap, vd + dt * a_hi)


def _linear_jerk_rows(
    settings: ControlSettings, v1: Array, v2: Array, dt: float
) -> tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]]:
    """The linear acceleration and jerk rows over all three linear axes, merged.

    Returns ``G`` (13, 3) ``= D V(w_hat dt)`` and ``lo``, ``hi`` (13,) with their
    categories (ACCELERATION or JERK, the tighter side), for :func:`bound_rows` (which
    restricts them to the free axes); ``v1``, ``v2`` (6,) are the two previous twists.
    """
    jerk = settings.max_linear_jerk
    assert jerk is not None
    accel = settings.max_linear_accel
    D = _all_rows()
    w1, w2 = v1[3:6], v2[3:6]
    E = so3_exp(-w1 * dt)
    c_a = left_jacobian(w1 * dt).T @ v1[:3]  # the previous inertial velocity, this frame
    c_2 = E @ (left_jacobian(w2 * dt).T @ v2[:3])  # the one before
    c_j = 2.0 * c_a - c_2
    w_hat = 2.0 * w1 - E @ w2
    G = D @ left_jacobian(w_hat * dt)
    # ||(V(w dt) - V(w_hat dt)) v|| <= ||w - w_hat|| dt ||v|| / 2 (first order): a margin
    # from a bound on ||w - w_hat||, when the angular motion is bounded
    dw: float | None = None
    if settings.max_angular_jerk is not None:
        dw = settings.max_angular_jerk * dt * dt
    elif settings.max_angular_accel is not None:
        dw = settings.max_angular_accel * dt + float(np.linalg.norm(w1 - E @ w2))
    elif settings.max_angular is not None:
        dw = settings.max_angular + float(np.linalg.norm(w_hat))
    v1n = float(np.linalg.norm(v1[:3]))
    n = D.shape[0]
    lo, hi = np.full(n, -math.inf), np.full(n, math.inf)
    cl, ch = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
    if accel is not None:
        r = POLY_SCALE * accel * dt
        dw_a = _angular_change(settings, dt)  # today's margin, or more if w_hat needs it
        if dw is not None:
            dw_a = dw if dw_a is None else max(dw_a, dw)
        if dw_a is not None:
            r = max(0.5 * r, r - 0.505 * dw_a * dt * (v1n + accel * dt))
        dp = D @ c_a
        lo, hi = dp - r, dp + r
        cl[:] = ch[:] = ACCELERATION
    rj = POLY_SCALE * jerk * dt * dt
    if dw is not None:
        vn = v1n + accel * dt if accel is not None else float(np.linalg.norm(c_j)) + jerk * dt * dt
        rj = max(0.5 * rj, rj - 0.505 * dw * dt * vn)
    rj = max(0.5 * rj, rj - SOLVER_TOL)
    dj = D @ c_j
    jh, jl = dj + rj, dj - rj
    ch = np.where(jh < hi, JERK, ch)
    cl = np.where(jl > lo, JERK, cl)
    return G, np.maximum(lo, jl), np.minimum(hi, jh), cl, ch


@lru_cache(maxsize=16)
def _speed_rows(
    settings: ControlSettings, dt: float
) -> tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]]:
    """:func:`bound_rows` without acceleration or jerk bounds, which does not depend on
    the previous twists: built once per settings (read-only arrays)."""
    out = bound_rows(settings, None, dt)
    for a in out:
        a.flags.writeable = False
    return out


def _bounds(
    settings: ControlSettings, state: LawState, dt: float
) -> tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]]:
    """:func:`bound_rows` of the step ``state`` (its previous twists and zoom range),
    memoized when no acceleration or jerk bound and no zoom range (which moves every
    step) makes it vary."""
    if (
        state.zoom_bounds is None
        and settings.max_linear_accel is None
        and settings.max_angular_accel is None
        and settings.max_linear_jerk is None
        and settings.max_angular_jerk is None
    ):
        return _speed_rows(settings, dt)
    return bound_rows(settings, state.v_prev, dt, state.zoom_bounds, state.v_prev2)


# ----------------------------------------------------------------------------- hierarchy


def _feasible(g: Array, lo: Array, hi: Array) -> bool:
    return bool(((g <= hi + FEAS_TOL) & (g >= lo - FEAS_TOL)).all())


def _null_basis(AZ: Array, rtol: float) -> Array:
    """Orthonormal basis (p, p - rank) of the null space of ``AZ`` (k, p)."""
    p = AZ.shape[1]
    if AZ.shape[0] == 0 or p == 0:
        return np.eye(p)
    _, sv, Vt = np.linalg.svd(AZ, full_matrices=True)
    smax = float(sv[0]) if sv.size else 0.0
    rank = int(np.count_nonzero(sv > rtol * smax)) if smax > 0.0 else 0
    return np.ascontiguousarray(Vt[rank:].T)


class HierarchyResult(NamedTuple):
    """Solution ``x`` (n,) of :func:`solve_hierarchy` and the first level that gave way
    (index into its ``levels``, -1 none); None for ``x`` when the inequalities are
    infeasible."""

    x: Array | None
    sacrificed: int


def solve_hierarchy(
    levels: Sequence[Level],
    G: Array,
    lo: Array,
    hi: Array,
    rtol: float,
    solve: QPSolve,
) -> HierarchyResult:
    """Lexicographic least squares ``levels[0] >> levels[1] >> ...`` under ``lo <= G x <= hi``.

    Parameters
    ----------
    levels : sequence of Level
        ``A`` (k_j, n), ``b`` (k_j,), in priority order.
    G : (m, n)
    lo, hi : (m,)
    rtol : float
        Relative rank threshold of each level's null space.
    solve : callable
        QP backend, see :data:`BACKENDS`.
    """
    n = levels[0].A.shape[1] if levels else G.shape[1]
    x = np.zeros(n)
    Z = np.eye(n)
    sacrificed = -1
    has_rows = G.shape[0] > 0
    for j, (A, b) in enumerate(levels):
        if Z.shape[1] == 0:  # no freedom left: the levels below are what the above made them
            break
        AZ = A @ Z
        r = b - A @ x
        y = pinv(AZ, rtol).pinv @ r
        xc = x + Z @ y
        if not has_rows or _feasible(G @ xc, lo, hi):
            x_new = xc
        else:
            Hq = AZ.T @ AZ + DAMPING * np.eye(Z.shape[1])
            fq = -(AZ.T @ r)
            Gx = G @ x
            yq = solve(Hq, fq, G @ Z, lo - Gx, hi - Gx)
            if yq is None or not np.all(np.isfinite(yq)):
                return HierarchyResult(None, j)
            x_new = x + Z @ yq
            rc, ru = A @ x_new - b, A @ xc - b
            if sacrificed < 0 and float(rc @ rc) > float(ru @ ru) + 1e-10 * (1.0 + float(b @ b)):
                sacrificed = j
        Z = Z @ _null_basis(AZ, rtol)
        x = x_new
    return HierarchyResult(x, sacrificed)


def _slack(Gh: Array, lo: Array, hi: Array, Gs: Array, hs: Array, solve: QPSolve) -> Array | None:
    """Least slack ``w`` (ms,) >= 0 with ``Gs x <= hs + w`` and ``lo <= Gh x <= hi``."""
    n, ms = Gs.shape[1], Gs.shape[0]
    H = np.diag(np.concatenate([np.full(n, DAMPING), np.ones(ms)]))
    f = np.zeros(n + ms)
    G = np.block(
        [[Gh, np.zeros((Gh.shape[0], ms))], [Gs, -np.eye(ms)], [np.zeros((ms, n)), np.eye(ms)]]
    )
    lo_all = np.concatenate([lo, np.full(ms, -math.inf), np.zeros(ms)])
    hi_all = np.concatenate([hi, hs, np.full(ms, math.inf)])
    z = solve(H, f, G, lo_all, hi_all)
    if z is None or not np.all(np.isfinite(z)):
        return None
    return np.maximum(z[n:], 0.0)


#: Slack (m/s, rad/s) above which a row is reported as having given way.
GAVE_WAY_TOL = 1e-9
#: The tiers of the cascade, by index: 0 physical (never relaxed), 1 safety, 2 comfort
#: (acceleration), 3 comfort (jerk), 4 framing; relaxed in this order.
_N_TIERS = 6
#: Slacks (m/s) this small may be the slack QP's damping alone: checked without slack.
_SMALL_SLACK = 1e-5


def _tier_of(cat: NDArray[np.int64]) -> NDArray[np.int64]:
    """Tier index (m,) of rows of categories ``cat`` (m,): a row with a physical bit is
    physical, else safety (``DAMPER``), else acceleration, else jerk, else the horizon;
    anything else is framing (the distance band, keep-in-frame, occlusion, zone and task
    limits): a level horizon gives way to comfort only, never to the framing."""
    tier = np.full(cat.shape, 5, dtype=np.int64)
    tier[(cat & HORIZON) != 0] = 4
    tier[(cat & JERK) != 0] = 3
    tier[(cat & ACCELERATION) != 0] = 2
    tier[(cat & SAFETY_TIER) != 0] = 1
    tier[(cat & PHYSICAL_TIER) != 0] = 0
    return tier


@lru_cache(maxsize=16)
def _velocity_rows(settings: ControlSettings, dt: float) -> tuple[Array, Array, Array]:
    """The speed bounds alone (``bound_rows`` without acceleration or jerk bounds):
    ``(G (m, nfree), lo, hi)``, read-only. The physical tier keeps them even where a
    shared angular row's tighter side (acceleration) gives way."""
    bare = replace(
        settings,
        max_linear_accel=None,
        max_angular_accel=None,
        max_linear_jerk=None,
        max_angular_jerk=None,
    )
    G, lo, hi, _, _ = bound_rows(bare, None, dt)
    for a in (G, lo, hi):
        a.flags.writeable = False
    return G, lo, hi


@lru_cache(maxsize=16)
def _without_jerk(settings: ControlSettings) -> ControlSettings:
    """``settings`` without its jerk bounds."""
    return replace(settings, max_linear_jerk=None, max_angular_jerk=None)


def _plain_rows(
    settings: ControlSettings, v_prev: Twist | None, dt: float
) -> tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]]:
    """The rows the cascade adds to the motion bounds, so that each bound holds in its
    own tier: the plain speed caps (physical, also where a shared angular row's tighter
    side gives way) and, under a jerk bound, the acceleration bounds alone (the jerk
    rows merge them into one row whose side is named by the tighter bound: when that
    side gives way with the jerk, the acceleration must still hold at its own tier)."""
    G, lo, hi = _velocity_rows(settings, dt)
    c = np.full(G.shape[0], VELOCITY, dtype=np.int64)
    if settings.max_linear_jerk is None and settings.max_angular_jerk is None:
        return G, lo, hi, c, c
    Ga, lo_a, hi_a, cl_a, ch_a = bound_rows(_without_jerk(settings), v_prev, dt)
    return (
        np.vstack([G, Ga]),
        np.concatenate([lo, lo_a]),
        np.concatenate([hi, hi_a]),
        np.concatenate([c, cl_a]),
        np.concatenate([c, ch_a]),
    )


def tier_slack_metric(category: int) -> str | None:
    """The per-step metric of the largest slack of the tier of ``category`` (one bit):
    ``qp_slack_safety``, ``qp_slack_comfort`` or ``qp_slack_framing``; None for the
    physical categories and ``HELD``, which take no slack."""
    if category & (PHYSICAL_TIER | HELD):
        return None
    if category & SAFETY_TIER:
        return "qp_slack_safety"
    if category & (ACCELERATION | JERK):
        return "qp_slack_comfort"
    return "qp_slack_framing"


def _one_sided(
    Gh: Array,
    lo: Array,
    hi: Array,
    cat_lo: NDArray[np.int64],
    cat_hi: NDArray[np.int64],
    Gs: Array,
    hs: Array,
    cat_s: NDArray[np.int64],
) -> tuple[Array, Array, NDArray[np.int64]]:
    """Every row as ``G x <= h`` (m, n), (m,), with its category (m,): the finite sides
    of the two-sided bounds, then the soft rows."""
    up, dn = np.isfinite(hi), np.isfinite(lo)
    return (
        np.vstack([Gh[up], -Gh[dn], Gs]),
        np.concatenate([hi[up], -lo[dn], hs]),
        np.concatenate([cat_hi[up], cat_lo[dn], cat_s]),
    )


class CascadeResult(NamedTuple):
    """What :func:`slack_cascade` found.

    Attributes
    ----------
    upper : (m,)
        The right-hand sides widened by the slacks (``inf``: a tier that could not be
        solved for, dropped); the physical rows' are unchanged.
    slack : (m,)
        The slack of every row (0 for the physical rows and the dropped ones).
    dropped : (6,) bool
        Which tiers were dropped.
    """

    upper: Array
    slack: Array
    dropped: NDArray[np.bool_]


def slack_cascade(G: Array, h: Array, tier: NDArray[np.int64], solve: QPSolve) -> CascadeResult:
    """Lexicographic least slack over the tiers of the rows ``G x <= h`` (m, n).

    For each tier ``t = 1..5`` in turn: ``min ||w_t||^2`` subject to the physical rows
    (tier 0, never relaxed), the tiers above at their slack (+ ``GAVE_WAY_TOL``), tier
    ``t`` with slack ``w_t >= 0``, the tiers below dropped (the generalised
    :func:`_slack`; Kanoun et al. 2011, the slack variables of a hierarchy of
    inequalities). A tier whose QP fails is dropped (its rows do not bind the later
    tiers nor the final solve).

    Parameters
    ----------
    G : (m, n)
    h : (m,)
    tier : (m,) int
        Tier index of each row (see :func:`_tier_of`).
    solve : callable
        QP backend.
    """
    upper = h.copy()
    slack = np.zeros(h.shape)
    dropped = np.zeros(_N_TIERS, dtype=bool)
    fixed = tier == 0
    for k in range(1, _N_TIERS):
        rows = tier == k
        if not rows.any():
            continue
        w = _slack(
            G[fixed],
            np.full(int(fixed.sum()), -math.inf),
            upper[fixed],
            G[rows],
            h[rows],
            solve,
        )
        if w is not None and 0.0 < float(w.max(initial=0.0)) <= _SMALL_SLACK:
            # the proximal damping of the slack QP trades a little slack for a smaller
            # twist (~ DAMPING |x|): when the rows hold without any, say so exactly
            Gk = np.vstack([G[fixed], G[rows]])
            hk = np.concatenate([upper[fixed], h[rows]])
            n = G.shape[1]
            if (
                solve(DAMPING * np.eye(n), np.zeros(n), Gk, np.full(hk.size, -math.inf), hk)
                is not None
            ):
                w = np.zeros(int(rows.sum()))
        if w is None:
            upper[rows] = math.inf
            dropped[k] = True
        else:
            slack[rows] = w
            upper[rows] = h[rows] + w + GAVE_WAY_TOL
            fixed = fixed | rows
    return CascadeResult(upper, slack, dropped)


def _project(x: Array, G: Array, lo: Array, hi: Array, solve: QPSolve) -> Array:
    """The point of ``lo <= G y <= hi`` nearest to ``x`` (n,); 0 when that fails."""
    if not G.shape[0] or _feasible(G @ x, lo, hi):
        return x
    y = solve(np.eye(x.size), -x, G.copy(), lo.copy(), hi.copy())  # G may be read-only
    if y is None or not np.all(np.isfinite(y)):
        return np.zeros(x.size)
    return y


def _unbounded(settings: ControlSettings) -> bool:
    """No speed, acceleration or jerk bound: the hard rows are empty."""
    return (
        settings.max_linear is None
        and settings.max_angular is None
        and settings.max_linear_accel is None
        and settings.max_angular_accel is None
        and settings.max_linear_jerk is None
        and settings.max_angular_jerk is None
    )


def _soft_rows(
    inequalities: Sequence[Inequalities], settings: ControlSettings
) -> tuple[Array, Array]:
    """The soft rows stacked over the free axes (rows over the twist alone get 0 on the
    zoom; image rows may bring its column)."""
    free = settings.free_index
    if not inequalities:
        return np.zeros((0, free.size)), np.zeros(0)
    n_axes = settings.n_axes
    Gs = np.vstack(
        [
            q.G
            if q.G.shape[1] == n_axes
            else np.hstack([q.G, np.zeros((q.G.shape[0], n_axes - q.G.shape[1]))])
            for q in inequalities
        ]
    )
    return (Gs if settings.all_free else Gs[:, free]), np.concatenate(
        [q.upper for q in inequalities]
    )


def _holds(inequalities: Sequence[Inequalities], x: Array, settings: ControlSettings) -> bool:
    """Does the twist ``x`` (free axes) satisfy every soft row (within ``FEAS_TOL``)?

    Row by row, without stacking them: a row's columns beyond its own are the zoom's, 0.
    """
    free, all_free = settings.free_index, settings.all_free
    for q in inequalities:
        G = q.G
        if not G.shape[0]:
            continue
        if all_free:
            g = G @ x[: G.shape[1]]
        else:
            cols = free[free < G.shape[1]]
            g = G[:, cols] @ x[: cols.size]
        if not bool((g <= q.upper + FEAS_TOL).all()):
            return False
    return True


@dataclass(frozen=True)
class _StepRows:
    """The rows of one qp step over the free axes, as given and shifted for the levels'
    variable ``x = v - x_off``.

    Attributes
    ----------
    Gh : (m, nfree)
        The motion bounds (speed, acceleration, jerk, zoom), ``lo <= Gh v <= hi``.
    lo, hi : (m,)
    cat_lo, cat_hi : (m,) int
        The category of each side.
    Gs : (p, nfree)
        The soft (constraint) rows, ``Gs v <= hs``.
    x_off : (nfree,)
        The smooth start's offset.
    lo_h, hi_h : (m,)
        ``lo``, ``hi`` shifted by ``Gh x_off``.
    hs_x : (p,)
        ``hs`` shifted by ``gs_off = Gs x_off``.
    gs_off : (p,)
    """

    Gh: Array
    lo: Array
    hi: Array
    cat_lo: NDArray[np.int64]
    cat_hi: NDArray[np.int64]
    Gs: Array
    x_off: Array
    lo_h: Array
    hi_h: Array
    hs_x: Array
    gs_off: Array


def _shifted(
    bounds: tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]],
    Gs: Array,
    hs: Array,
    x_off: Array,
) -> _StepRows:
    """The step's rows (:class:`_StepRows`) from the motion ``bounds`` (Gh, lo, hi,
    cat_lo, cat_hi) and the soft rows ``Gs v <= hs``, shifted by the offset ``x_off``."""
    Gh, lo, hi, cat_lo, cat_hi = bounds
    # the levels are written for x = v - x_off: shift the rows by the offset
    gh_off, gs_off = Gh @ x_off, Gs @ x_off
    lo_h, hi_h, hs_x = lo - gh_off, hi - gh_off, hs - gs_off
    return _StepRows(Gh, lo, hi, cat_lo, cat_hi, Gs, x_off, lo_h, hi_h, hs_x, gs_off)


def _primary(
    Ls: Sequence[Array],
    levels: Sequence[tuple[Interaction, Array, Array | None]],
    settings: ControlSettings,
    ref: ControlOutput | None,
) -> tuple[Array, float, int, float]:
    """``(e1, lam, rank, cond)`` of the stacked image levels (``Ls``: their matrices over
    the free axes): ``e1 = L^+ e`` (nfree,), the gain (1/s), the rank and condition of
    ``L``; those of the reference ``ref`` when there is one (one level)."""
    if ref is not None:
        return ref.e1, ref.lam, ref.rank, ref.cond
    L_all = np.vstack(Ls)
    e_all = np.concatenate([e for _, e, _ in levels])
    Lp, rank, cond = pinv(L_all, settings.rtol)
    e1 = Lp @ e_all
    lam = gain_of(settings.gain, e1)
    return e1, lam, rank, cond


def _smooth_offset(
    settings: ControlSettings, state: LawState, e1: Array, lam: float
) -> tuple[Array, float]:
    """The smooth start's twist offset ``x_off`` (nfree,) and the ramp (in [0, 1]) of the
    feed-forward and secondary terms, as ``control_law`` has them."""
    nfree = settings.free_index.size
    x_off = np.zeros(nfree)
    ramp = 1.0  # the smooth start ramps feed-forward and secondary in, as control_law does
    if settings.smooth_start is not None:
        e1_initial = state.e1_initial
        e1_0 = e1 if e1_initial is None else e1_initial
        fade = math.exp(-settings.smooth_start * state.t)
        x_off = lam * e1_0 * fade
        ramp = 1.0 - fade
    return x_off, ramp


def _task_levels(
    Ls: Sequence[Array],
    levels: Sequence[tuple[Interaction, Array, Array | None]],
    settings: ControlSettings,
    secondary: Twist | None,
    lam: float,
    ramp: float,
) -> list[Level]:
    """The hierarchy's levels over ``x = v - x_off``: each image level
    ``L_j x = -lam e_j - ramp alpha (ds/dt)_j`` (``Ls``: the matrices over the free
    axes), then the secondary one ``x = -ramp v_sec``."""
    free = settings.free_index
    eq: list[Level] = []  # built once the reference twist is known to bind a row
    for Lf, (_, e, ds) in zip(Ls, levels, strict=True):
        b = e * (-lam)
        if ds is not None and settings.feedforward != 0.0:
            b = b - (ramp * settings.feedforward) * ds
        eq.append(Level(Lf, b))
    if secondary is not None:
        sec = secondary if settings.all_free else secondary[free]
        eq.append(Level(np.eye(free.size), -(sec if ramp == 1.0 else ramp * sec)))
    return eq


def _attempt(
    eq: Sequence[Level],
    rows: _StepRows,
    Gs: Array,
    hs: Array,
    settings: ControlSettings,
    solve: QPSolve,
) -> HierarchyResult:
    """The hierarchy under the shifted motion bounds and the soft rows ``Gs x <= hs``
    (all hard)."""
    G = np.vstack([rows.Gh, Gs])
    return solve_hierarchy(
        eq,
        G,
        np.concatenate([rows.lo_h, np.full(Gs.shape[0], -math.inf)]),
        np.concatenate([rows.hi_h, hs]),
        settings.rtol,
        solve,
    )


def _relaxed(
    eq: Sequence[Level],
    rows: _StepRows,
    res: HierarchyResult,
    settings: ControlSettings,
    v_prev: Twist | None,
    solve: QPSolve,
) -> tuple[Array, int, float, Array]:
    """The older order's answer after the first attempt ``res``: when it failed, the
    soft rows widened by their least-squares slack, then dropped; when even the bounds
    fail, the previous twist held.

    Returns
    -------
    (vf, sacrificed, slack, hs_used)
        The twist over the free axes (nfree,), the sacrificed level (``QPOutput``), the
        largest slack (m/s, rad/s; inf: dropped) and the soft rows' shifted right-hand
        sides it was solved under (p,).
    """
    free = settings.free_index
    nfree = free.size
    Gh, lo_h, hi_h, Gs, hs_x = rows.Gh, rows.lo_h, rows.hi_h, rows.Gs, rows.hs_x
    sacrificed = -1 if res.sacrificed < 0 else res.sacrificed + 1
    slack = 0.0
    hs_used = hs_x
    if res.x is None and Gs.shape[0]:
        w = _slack(Gh, lo_h, hi_h, Gs, hs_x, solve)
        if w is not None:
            hs_used = hs_x + w + 1e-9
            res = _attempt(eq, rows, Gs, hs_used, settings, solve)
            slack = float(w.max(initial=0.0))
        if res.x is None:  # the soft rows cannot be honoured: drop them
            hs_used = np.full(hs_x.shape, math.inf)
            res = _attempt(eq, rows, np.zeros((0, nfree)), np.zeros(0), settings, solve)
            slack = math.inf
        sacrificed = 0
    if res.x is None:  # the hard bounds alone failed (round-off): hold the previous twist
        vf = np.zeros(nfree) if v_prev is None else np.asarray(v_prev, dtype=np.float64)[free]
        sacrificed = 0
    else:
        vf = res.x + rows.x_off
        if sacrificed != 0:
            sacrificed = -1 if res.sacrificed < 0 else res.sacrificed + 1
    return vf, sacrificed, slack, hs_used


def _active_bits(rows: _StepRows, vf: Array, hs_used: Array) -> int:
    """The categories of the rows the twist ``vf`` (nfree,) binds (``QPOutput.active``):
    each side of a motion bound within 1e-7, ``DAMPER`` for any soft row."""
    Gh, lo, hi, Gs = rows.Gh, rows.lo, rows.hi, rows.Gs
    active = 0
    if Gh.shape[0]:
        g = Gh @ vf
        tol = 1e-7
        if np.any(g >= hi - tol):
            active |= int(np.bitwise_or.reduce(rows.cat_hi[g >= hi - tol]))
        if np.any(g <= lo + tol):
            active |= int(np.bitwise_or.reduce(rows.cat_lo[g <= lo + tol]))
    if Gs.shape[0] and np.any(Gs @ vf >= hs_used + rows.gs_off - 1e-7):
        active |= DAMPER
    return active


def _on_axes(settings: ControlSettings, vf: Array) -> Array:
    """The twist over every control axis (6,) or (7,) from its free axes ``vf`` (locked
    axes 0)."""
    if settings.all_free:
        return vf
    v = np.zeros(settings.n_axes)
    v[settings.free_index] = vf
    return v


def _reference(
    levels: Sequence[tuple[Interaction, Array, Array | None]],
    settings: ControlSettings,
    dt: float,
    state: LawState,
    secondary: Twist | None,
    inequalities: Sequence[Inequalities],
    shape: bool,
) -> tuple[
    QPOutput | None,
    ControlOutput | None,
    tuple[Array, Array, Array, NDArray[np.int64], NDArray[np.int64]] | None,
]:
    """The projection law's twist of one image level (``control_law`` unsaturated), and
    whether it is the answer: with no row at all, or (unshaped: ``shape`` False) when
    it satisfies the motion bounds and every soft row.

    Returns
    -------
    (kept, ref, bounds)
        The reference as the law's output when it is kept (else None), the reference
        itself (None for several levels) and the motion bounds of the step
        (:func:`bound_rows`; None when the reference is kept before they are built).
    """
    ref = None
    if len(levels) == 1:  # one image level: the projection law's twist, kept if it binds no row
        L0, e0, ds0 = levels[0]
        ref = control_law(L0, e0, settings, state, secondary, ds0, saturated=False)
        if not inequalities and _unbounded(settings) and state.zoom_bounds is None:
            return QPOutput(ref.v, ref.e1, ref.lam, ref.rank, ref.cond, 0, -1, 0.0), ref, None
    bounds = _bounds(settings, state, dt)
    Gh, lo, hi = bounds[0], bounds[1], bounds[2]
    if ref is not None:
        x_ref = ref.v if settings.all_free else ref.v[settings.free_index]
        if not shape and _feasible(Gh @ x_ref, lo, hi) and _holds(inequalities, x_ref, settings):
            return QPOutput(ref.v, ref.e1, ref.lam, ref.rank, ref.cond, 0, -1, 0.0), ref, bounds
    return None, ref, bounds


def qp_law(
    levels: Sequence[tuple[Interaction, Array, Array | None]],
    settings: ControlSettings,
    dt: float,
    state: LawState = AT_START,
    secondary: Twist | None = None,
    inequalities: Sequence[Inequalities] = (),
    *,
    backend: str | QPSolve = DEFAULT_BACKEND,
) -> QPOutput:
    """Evaluate the task-priority law once.

    The reference (one image level: the projection law's twist, kept when it binds no
    row), else the levels over ``x = v - x_off`` (shaped under jerk and acceleration
    bounds), solved under every row; when the rows conflict, the tiers decide
    (``safety_first``) or the soft rows give way (:func:`_relaxed`).

    Parameters
    ----------
    levels : sequence of (L, e, ds_target)
        The image levels in priority order: interaction matrix (k_j, 6) (with zoom on
        (k_j, 7), the zoom column last), error (k_j,) and the image motion of the moving
        targets (k_j,) or None.
    settings : ControlSettings
        Gain, locks, bounds (``max_linear``, ``max_angular``, ``max_linear_accel``,
        ``max_angular_accel``, ``max_linear_jerk``, ``max_angular_jerk``), smooth start,
        feed-forward, rank threshold.
    dt : float
        Control step (s), for the acceleration and jerk bounds.
    state : LawState
        The step's time and the first step's ``L^+ e`` (the smooth start; ``e1_initial``
        (nfree,)), with zoom on the bounds on ``zeta`` (1/s) this step (a hard row), the
        twists (6,) or (7,) of the two steps before (None: at rest; the acceleration and
        jerk bounds) and the previous two ``QPOutput.desired`` (nfree,) (None: not yet),
        whose change the shaped law feeds forward.
    secondary : Twist (6,) or (7,), or None
        ``sum_i w_i grad h_i`` (camera frame): the last level is ``v = -secondary``
        (one entry per control axis: with zoom on, 7).
    inequalities : sequence of Inequalities
        Soft rows (obstacle dampers...), kept with least slack at level 0.
    backend : str or callable
        QP solver: a key of :data:`BACKENDS` or a function of the same form.

    Returns
    -------
    QPOutput
    """
    solve = BACKENDS[backend] if isinstance(backend, str) else backend
    free = settings.free_index
    shape = _shapes(settings)
    kept, ref, bounds = _reference(levels, settings, dt, state, secondary, inequalities, shape)
    if kept is not None:
        return kept
    assert bounds is not None  # built whenever the reference is not kept
    Ls = [L if settings.all_free else L[:, free] for L, _, _ in levels]
    primary = _primary(Ls, levels, settings, ref)
    e1, lam, rank, cond = primary
    x_off, ramp = _smooth_offset(settings, state, e1, lam)
    Gs, hs = _soft_rows(inequalities, settings)
    eq = _task_levels(Ls, levels, settings, secondary, lam, ramp)
    rows = _shifted(bounds, Gs, hs, x_off)
    desired, shaped_sacrificed = None, -1
    if shape:
        eq, desired, shaped_sacrificed = _shaped_levels(
            eq, len(levels), settings, dt, (Gs, rows.hs_x), x_off, state, solve
        )
    res = _attempt(eq, rows, Gs, rows.hs_x, settings, solve)
    if settings.safety_first and res.x is None:  # the rows conflict: the tiers decide
        out = _safety_first(
            eq, settings, dt, rows, _row_categories(inequalities), state.v_prev, solve, primary
        )
        if shape and out.sacrificed != 0:
            out = out._replace(sacrificed=shaped_sacrificed)
        return out._replace(desired=desired)
    vf, sacrificed, slack, hs_used = _relaxed(eq, rows, res, settings, state.v_prev, solve)
    active = _active_bits(rows, vf, hs_used)
    v = _on_axes(settings, vf)
    if shape and sacrificed != 0:  # the shaped levels are the law's own: report the tasks'
        sacrificed = shaped_sacrificed
    return QPOutput(v, e1, lam, rank, cond, active, sacrificed, slack, desired=desired)


def _shapes(settings: ControlSettings) -> bool:
    """Whether the law shapes its target (:mod:`shotkit.tasks.shaping`): a block under
    its jerk and acceleration bounds."""
    return any(shaped_blocks(settings))


def _shaped_levels(
    eq: Sequence[Level],
    n_image: int,
    settings: ControlSettings,
    dt: float,
    soft: tuple[Array, Array],
    x_off: Array,
    state: LawState,
    solve: QPSolve,
) -> tuple[list[Level], Array, int]:
    """The levels of the shaped law over ``x = v - x_off``, and the desired twist.

    In two passes, as an operator dollies and pans: the translation follows the levels'
    answer (the first ``n_image`` of ``eq`` are image levels, the rest the secondary)
    through :func:`~shotkit.tasks.shaping.shaped`; then the levels are solved again with
    the translation held at that shaped one, so that the rotation keeps the framing from
    where the camera will really be, and the rotation of that answer is shaped in turn.
    The levels returned ask, in order: the shaped translation; the image motion of each
    image level that the shaped twist gives (so that where a hard row stops the
    translation short of it, at a rail's end, the rotation makes up for it in the
    image); the shaped twist.

    Returns
    -------
    (levels, desired, sacrificed)
        The levels, the desired twist (nfree,) (its translation from the first pass, its
        rotation from the second): the next step's ``desired_prev``, and the level of
        ``eq`` that gave way to the constraint rows in the first pass (as
        ``QPOutput.sacrificed``): what the run reports, the final levels being the
        shaped law's own.
    """
    Gs, hs = soft
    dp1, dp2 = state.desired_prev, state.desired_prev2
    free = settings.free_index
    nfree = free.size
    v1 = None if state.v_prev is None else np.asarray(state.v_prev, dtype=np.float64)[free]
    v2 = None if state.v_prev2 is None else np.asarray(state.v_prev2, dtype=np.float64)[free]
    x_des, sacrificed = _desired(eq, settings, dt, Gs, hs, x_off, solve)
    desired = x_des + x_off
    target = shaped(desired, v1, v2, settings, dt, dp1, dp2)
    nlin = int(sum(settings.free_axes[:3]))
    if 0 < nlin < nfree and shaped_blocks(settings)[0]:
        S = np.eye(nfree)[:nlin]
        held = [Level(S, (target - x_off)[:nlin]), *eq]
        # the rotation (and the zoom rate, with zoom on) from the second pass: the lens of
        # a dolly zoom makes up for the translation's lag too (the subject's size held
        # within 0.2 %)
        second = _desired(held, settings, dt, Gs, hs, x_off, solve)[0] + x_off
        desired = np.concatenate([desired[:nlin], second[nlin:]])
        target = np.concatenate(
            [target[:nlin], shaped(desired, v1, v2, settings, dt, dp1, dp2)[nlin:]]
        )
        x_t = target - x_off
        image = [Level(lv.A, lv.A @ x_t) for lv in eq[:n_image]]
        return [Level(S, x_t[:nlin]), *image, Level(np.eye(nfree), x_t)], desired, sacrificed
    return [Level(np.eye(nfree), target - x_off)], desired, sacrificed


def _desired(
    eq: Sequence[Level],
    settings: ControlSettings,
    dt: float,
    Gs: Array,
    hs: Array,
    x_off: Array,
    solve: QPSolve,
) -> tuple[Array, int]:
    """The levels' answer ``x`` (nfree,) (over ``x = v - x_off``) under the speed caps and
    the constraint rows ``Gs x <= hs``, without the acceleration and jerk bounds: what the
    shaped law follows. When the constraint rows conflict, the speed caps alone; when
    those fail too (round-off), no row. Also the level that gave way to the rows, as
    ``QPOutput.sacrificed`` counts it (-1 none, 0 the constraint rows, ``j + 1`` level
    ``j``)."""
    Gv, lo_v, hi_v = _velocity_rows(settings, dt)
    gv = Gv @ x_off
    G = np.vstack([Gv, Gs])
    lo = np.concatenate([lo_v - gv, np.full(Gs.shape[0], -math.inf)])
    hi = np.concatenate([hi_v - gv, hs])
    res = solve_hierarchy(eq, G, lo, hi, settings.rtol, solve)
    if res.x is not None:
        return res.x, (-1 if res.sacrificed < 0 else res.sacrificed + 1)
    res = solve_hierarchy(eq, Gv, lo_v - gv, hi_v - gv, settings.rtol, solve)
    if res.x is None:
        res = solve_hierarchy(
            eq, np.zeros((0, x_off.size)), np.zeros(0), np.zeros(0), settings.rtol, solve
        )
    assert res.x is not None  # no row: a least-squares solution always exists
    return res.x, 0


#: Widenings (m/s, rad/s) of the non-physical rows tried, in turn, when the hierarchy
#: fails under the slack cascade's rows: the cascade's slack QP meets its rows only to the
#: solver's tolerance (``SOLVER_TOL``), so the set it leaves, held at ``GAVE_WAY_TOL``
#: above its slacks, can be empty by that much (a tier that took slack pins it thin).
CASCADE_MARGINS = (SOLVER_TOL, 10.0 * SOLVER_TOL, 100.0 * SOLVER_TOL)


def _after_cascade(
    eq: Sequence[Level],
    G: Array,
    h: Array,
    tier: NDArray[np.int64],
    upper: Array,
    dropped: NDArray[np.bool_],
    settings: ControlSettings,
    solve: QPSolve,
) -> tuple[HierarchyResult, Array, NDArray[np.bool_], float]:
    """Step (c) of ``safety_first``: the hierarchy under the slack cascade's rows.

    When it fails, the cascade's rows are retried widened by each of
    :data:`CASCADE_MARGINS` (the physical rows never), then the tiers are dropped one at
    a time from the lowest (the framing first, the safety last), the physical rows alone
    last of all: a round-off between the cascade and the hierarchy costs the least tier
    it can, not every tier at once (which, without speed caps, left the twist free).

    Parameters
    ----------
    eq : sequence of Level
    G : (m, n)
        Every row, ``G x <= h``.
    h : (m,)
    tier : (m,) int
    upper : (m,)
        The cascade's right-hand sides (widened by its slacks).
    dropped : (6,) bool
        The tiers the cascade dropped.
    settings : ControlSettings
    solve : callable

    Returns
    -------
    (HierarchyResult, upper (m,), dropped (6,), margin)
        The result (``x`` None when even the physical rows failed), the right-hand sides
        and dropped tiers it was solved under, and the widening used (m/s, rad/s; 0 none).
    """
    lo = np.full(h.size, -math.inf)
    res = solve_hierarchy(eq, G, lo, upper, settings.rtol, solve)
    if res.x is not None:
        return res, upper, dropped, 0.0
    phys = tier == 0
    for m in CASCADE_MARGINS:
        wide = np.where(phys, upper, upper + m)
        res = solve_hierarchy(eq, G, lo, wide, settings.rtol, solve)
        if res.x is not None:
            return res, wide, dropped, m
    m = CASCADE_MARGINS[-1]
    wide = np.where(phys, upper, upper + m)
    drop = dropped.copy()
    for k in range(_N_TIERS - 1, 0, -1):
        drop[k] = True
        keep = ~drop[tier]
        res = solve_hierarchy(eq, G[keep], lo[keep], wide[keep], settings.rtol, solve)
        if res.x is not None:
            return res, np.where(keep, wide, math.inf), drop, m
    return res, np.where(phys, h, math.inf), drop, m


def _row_categories(inequalities: Sequence[Inequalities]) -> NDArray[np.int64]:
    """The category (m,) of every soft row, stacked as :func:`_soft_rows` stacks them."""
    if not inequalities:
        return np.zeros(0, dtype=np.int64)
    return np.concatenate([np.full(q.G.shape[0], q.category, dtype=np.int64) for q in inequalities])


def _cascade_rows(
    settings: ControlSettings,
    dt: float,
    rows: _StepRows,
    cat_s: NDArray[np.int64],
    v_prev: Twist | None,
) -> tuple[Array, Array, NDArray[np.int64]]:
    """Every row of step (b) one-sided, ``G x <= h`` with its category: the motion bounds
    (under a jerk bound, viable speed rows count as jerk), the plain speed and
    acceleration rows (the physical caps), the soft rows (``cat_s``)."""
    cat_lo, cat_hi = rows.cat_lo, rows.cat_hi
    if settings.max_linear_jerk is not None or settings.max_angular_jerk is not None:
        # under a jerk bound the speed rows are viable ones (brakeable at that jerk):
        # tighter than the speed caps by a jerk comfort, which gives way with the jerk;
        # the caps themselves stay physical (the plain speed rows below)
        cat_lo = np.where(cat_lo == VELOCITY, JERK, cat_lo)
        cat_hi = np.where(cat_hi == VELOCITY, JERK, cat_hi)
    Ge, lo_e, hi_e, cl_e, ch_e = _plain_rows(settings, v_prev, dt)
    ge_off = Ge @ rows.x_off
    return _one_sided(
        np.vstack([rows.Gh, Ge]),
        np.concatenate([rows.lo_h, lo_e - ge_off]),
        np.concatenate([rows.hi_h, hi_e - ge_off]),
        np.concatenate([cat_lo, cl_e]),
        np.concatenate([cat_hi, ch_e]),
        rows.Gs,
        rows.hs_x,
        cat_s,
    )


def _safety_first(
    eq: Sequence[Level],
    settings: ControlSettings,
    dt: float,
    rows: _StepRows,
    cat_s: NDArray[np.int64],
    v_prev: Twist | None,
    solve: QPSolve,
    primary: tuple[Array, float, int, float],
) -> QPOutput:
    """Steps (b)-(d) of the ``safety_first`` order, once the rows all hard are infeasible.

    (b) the slack cascade over the tiers (:func:`slack_cascade`), (c) the hierarchy under
    the rows widened by the slacks, (d) the report: which categories gave way and the
    largest slack of each tier. When (c) fails (round-off: the cascade's rows meet only to
    the solver's tolerance) the rows are retried a little wider, then with the tiers
    dropped from the lowest up (:func:`_after_cascade`); when even the physical rows fail
    the previous twist, projected onto the speed bounds, is kept (bit ``HELD``). Never NaN.

    Parameters
    ----------
    eq : sequence of Level
        The levels over ``x = v - x_off`` (free axes).
    rows : _StepRows
        The motion bounds and the other rows, shifted by the smooth start's offset
        ``x_off`` (nfree,), and the category of each side of a bound.
    cat_s : (p,) int
        The soft rows' categories.
    v_prev : Twist (6,) or (7,), or None
        The previous twist (None: at rest).
    primary : (e1, lam, rank, cond)
        Reported as they are.
    """
    free = settings.free_index
    x_off = rows.x_off
    G, h, cat = _cascade_rows(settings, dt, rows, cat_s, v_prev)
    tier = _tier_of(cat)
    cas = slack_cascade(G, h, tier, solve)
    upper, dropped = cas.upper, cas.dropped
    res, upper, dropped, margin = _after_cascade(eq, G, h, tier, upper, dropped, settings, solve)
    gave_way = 0
    if res.x is None:  # even the physical rows fail: the previous twist, within the speeds
        Gv, lo_v, hi_v = _velocity_rows(settings, dt)
        vp = np.zeros(free.size) if v_prev is None else np.asarray(v_prev, np.float64)[free]
        vf = _project(vp, Gv, lo_v, hi_v, solve)
        gave_way = HELD
        dropped = np.ones(_N_TIERS, dtype=bool)
        sacrificed = 0
    else:
        vf = res.x + x_off
        sacrificed = -1 if res.sacrificed < 0 else res.sacrificed + 1
    g = G @ (vf - x_off)
    row_slack = _gave_way_slack(g, h, tier, cas.slack, dropped, margin)
    gave = row_slack > GAVE_WAY_TOL
    if gave.any():
        gave_way |= int(np.bitwise_or.reduce(cat[gave]))
        sacrificed = 0
    tier_slack = np.zeros(_N_TIERS)
    np.maximum.at(tier_slack, tier, row_slack)
    fin = np.isfinite(upper)
    hit = fin & (g >= np.where(fin, upper, 0.0) - 1e-7)
    active = int(np.bitwise_or.reduce(cat[hit])) if hit.any() else 0
    v = _on_axes(settings, vf)
    e1, lam, rank, cond = primary
    return QPOutput(
        v,
        e1,
        lam,
        rank,
        cond,
        active,
        sacrificed,
        float(row_slack.max(initial=0.0)),
        gave_way,
        float(tier_slack[1]),
        float(max(tier_slack[2], tier_slack[3])),
        float(max(tier_slack[4], tier_slack[5])),
    )


def _gave_way_slack(
    g: Array,
    h: Array,
    tier: NDArray[np.int64],
    slack: Array,
    dropped: NDArray[np.bool_],
    margin: float,
) -> Array:
    """How far each row (m,) gave way at the answer, ``g = G x`` (m,) against ``G x <= h``:
    a dropped tier's violation, a kept tier's cascade slack (and, when the rows were
    widened by ``margin``, what exceeds the solver's tolerance); 0 for the physical rows."""
    over = np.maximum(g - h, 0.0)  # how far each row is violated at the twist
    kept = np.maximum(slack, 0.0)
    if margin > 0.0:  # the kept tiers were widened: what exceeds the solver's tolerance
        kept = np.maximum(kept, over - slack - (GAVE_WAY_TOL + SOLVER_TOL))
    row_slack = np.where(dropped[tier], over, kept)
    row_slack[tier == 0] = 0.0
    return row_slack
