"""Swept lines of sight (Marchand & Courty 2000, section 3.2): when will an object occlude?

Camera, target points and objects move at constant velocity over a horizon ``H`` (s). An
object occludes at ``tau`` when it meets the line of sight ``[C(tau), T(tau)]`` at that
same instant; :class:`OcclusionRisk` tests ``samples + 1`` instants with every object's
bound (its shape's ``bounds()``: a sphere or an oriented box) inflated so that nothing is
missed between samples, and predicts collisions of the camera sphere exactly in ``tau``.
The construction, its relation to the paper's volume test and the culls are derived in
``docs/risk.md``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from shotkit.constraints.common import (
    Index,
    MotionBatch,
    check_refs,
    point_of,
    select_objects,
    smoothstep,
    split_ref,
)
from shotkit.geometry.broadphase import SphereIndex
from shotkit.geometry.types import Array, Pose, Twist
from shotkit.scene.world import World

_CULL_PIECES = 10  # sub-intervals of the horizon in the second occlusion cull
#: Up to this many candidates the second cull runs object by object in Python floats.
_SCALAR_CULL = 4
#: From this many static objects on, a k-d tree over their bounds picks the candidates of
#: both culls (below it one vectorized pass over all objects is cheaper; measured in
#: benchmarks/bench_scale.py). Either way the same objects pass the same tests.
INDEX_FROM = 1000


def _pick(a: Array, rows: Index | None) -> Array:
    """``a`` itself (every object) or its ``rows``."""
    return a if rows is None else a[rows]


def segment_distances(P0: Array, P1: Array, Q0: Array, Q1: Array) -> Array:
    """Distances (n,) between segments ``[P0, P1]`` and ``[Q0, Q1]`` (n, 3), row by row.

    Closed form (Ericson 5.1.9), degenerate segments (points) included.
    """
    d1, d2, r = P1 - P0, Q1 - Q0, P0 - Q0
    a = (d1 * d1).sum(-1)
    e = (d2 * d2).sum(-1)
    f = (d2 * r).sum(-1)
    c = (d1 * r).sum(-1)
    b = (d1 * d2).sum(-1)
    tiny = 1e-18
    denom = a * e - b * b
    s = np.where(denom > tiny, (b * f - c * e) / np.where(denom > tiny, denom, 1.0), 0.0)
    s = np.where(a > tiny, np.minimum(np.maximum(s, 0.0), 1.0), 0.0)
    # Q a point: the closest point of P to it
    s = np.where(
        (e <= tiny) & (a > tiny),
        np.minimum(np.maximum(-c / np.where(a > tiny, a, 1.0), 0.0), 1.0),
        s,
    )
    t = np.where(e > tiny, (b * s + f) / np.where(e > tiny, e, 1.0), 0.0)
    # t out of [0, 1]: clamp it and recompute s
    t_c = np.minimum(np.maximum(t, 0.0), 1.0)
    s = np.where(
        (t != t_c) & (a > tiny),
        np.minimum(np.maximum((t_c * b - c) / np.where(a > tiny, a, 1.0), 0.0), 1.0),
        s,
    )
    D = (P0 + s[..., None] * d1) - (Q0 + t_c[..., None] * d2)
    return np.sqrt((D * D).sum(-1))


def _slab(p0: Array, d: Array, half: Array) -> tuple[Array, Array]:
    """Parameter interval ``[t_in, t_out]`` of lines ``p0 + t d`` inside boxes ``|x| <= half``.

    All (..., 3) in the box frames; empty when ``t_in > t_out``.
    """
    small = np.abs(d) < 1e-15
    if not small.any():  # the usual case: no ray parallel to a slab
        inv = 1.0 / d
        t1 = (-half - p0) * inv
        t2 = (half - p0) * inv
        return np.minimum(t1, t2).max(-1), np.maximum(t1, t2).min(-1)
    inv = 1.0 / np.where(small, 1.0, d)
    t1 = (-half - p0) * inv
    t2 = (half - p0) * inv
    lo = np.where(small, np.where(np.abs(p0) <= half, -np.inf, np.inf), np.minimum(t1, t2))
    hi = np.where(small, np.where(np.abs(p0) <= half, np.inf, -np.inf), np.maximum(t1, t2))
    return lo.max(-1), hi.min(-1)


def smoothstep_amplitude(t_occ: Array, horizon: float, alpha_max: float) -> Array:
    """``alpha_max * smoothstep(1 - t_occ / horizon)`` (n,): the amplitude law."""
    t = np.asarray(t_occ, dtype=np.float64)
    if not np.isfinite(t).any():  # nothing predicted: smoothstep(-inf) = 0 everywhere
        return np.full(t.shape, alpha_max * 0.0)
    return alpha_max * smoothstep(1.0 - np.where(np.isfinite(t), t, np.inf) / horizon)


@dataclass(frozen=True)
class RiskReport:
    """Predicted times (s) per object, ``inf`` when nothing happens within the horizon.

    Attributes
    ----------
    names : tuple of str
    t_occlusion : (n,)
        First time the object meets a line of sight camera -> target (any target).
    t_collision : (n,)
        First time the camera sphere meets the object.
    """

    names: tuple[str, ...]
    t_occlusion: Array
    t_collision: Array

    @property
    def time_to_occlusion(self) -> float:
        return float(self.t_occlusion.min(initial=math.inf))

    @property
    def time_to_collision(self) -> float:
        return float(self.t_collision.min(initial=math.inf))

    def steps_to_occlusion(self, dt: float) -> Array:
        """``n`` (n,) control steps of ``dt`` to each occlusion (``-1`` for none)."""
        t = self.t_occlusion
        return np.where(np.isfinite(t), np.ceil(np.where(np.isfinite(t), t, 0.0) / dt - 1e-9), -1)


class Sweep(NamedTuple):
    """Straight motions over the horizon (world frame, m and m/s): the camera centre
    ``C0 + tau Vc`` (3,), the target ``T0 + tau Vt`` (3,), the objects ``O0 + tau Vo`` (n, 3)."""

    C0: Array
    Vc: Array
    T0: Array
    Vt: Array
    O0: Array
    Vo: Array


def _turning_rows(world: World, names: Sequence[str]) -> Index:
    """Indices (k,) of the objects ``names`` that turn (``World.turns``): their bounds are
    posed at each step's rotation, held over the horizon as their velocity is."""
    return np.array([k for k, nm in enumerate(names) if world.turns(nm)], dtype=np.int64)


class OcclusionRisk:
    """Predicts occlusions of target points and collisions with the camera.

    Parameters
    ----------
    world : World
    targets : sequence of str
        Target points, ``object`` or ``object.anchor``.
    objects : sequence of str, optional
        Objects that may occlude or be hit. Default: all visible objects except the
        targets' objects, ``exclude`` and the ground.
    exclude : iterable of str
    horizon : float
        ``H`` (s).
    samples : int
        Sample intervals over the horizon.
    camera_radius : float
        Radius (m) of the camera body for collisions.
    index_from : int, optional
        Number of static objects from which a :class:`SphereIndex` (k-d tree) picks the
        candidates of the culls (the same objects pass; only fewer are looked at).
    """

    def __init__(
        self,
        world: World,
        targets: Sequence[str],
        objects: Sequence[str] | None = None,
        *,
        exclude: Iterable[str] = (),
        horizon: float = 2.0,
        samples: int = 40,
        camera_radius: float = 0.1,
        index_from: int | None = None,
    ) -> None:
        if isinstance(targets, str):
            targets = (targets,)
        check_refs(world, targets, "risk")
        if horizon <= 0.0 or samples < 1 or camera_radius < 0.0:
            raise ValueError("horizon and samples must be positive, camera_radius >= 0")
        self.world = world
        self.targets = tuple(targets)
        skip = [split_ref(r)[0] for r in self.targets]
        self.names = tuple(
            n
            for n in select_objects(world, objects, (*skip, *exclude), "risk", role="occluder")
            if n not in skip
        )
        self.horizon = float(horizon)
        self.samples = int(samples)
        self.camera_radius = float(camera_radius)
        n = len(self.names)
        T0 = [world.pose(nm, 0.0) for nm in self.names]
        self._R = np.array([T[:3, :3] for T in T0], dtype=np.float64).reshape(n, 3, 3)
        bounds = [world.obj(nm).shape.bounds() for nm in self.names]
        self._off = np.array([b[0] for b in bounds], dtype=np.float64).reshape(n, 3)
        self._half = np.array([b[1] for b in bounds], dtype=np.float64).reshape(n, 3)
        self._sphere = np.array([b[2] for b in bounds], dtype=bool).reshape(n)
        self._radius = np.where(
            self._sphere, self._half[:, 0], np.sqrt((self._half**2).sum(1))
        ).reshape(n)
        self._c0 = np.array([T[:3, 3] for T in T0], dtype=np.float64).reshape(n, 3)
        self._offw = np.einsum("nij,nj->ni", self._R, self._off)
        self._moving = np.array([k for k, nm in enumerate(self.names) if world.is_moving(nm)])
        self._turning = _turning_rows(world, self.names)  # posed at each step's rotation
        self._motions = MotionBatch(world, [self.names[k] for k in self._moving])
        self._tau = np.linspace(0.0, self.horizon, self.samples + 1)
        # static parts, computed once: bound centres at rest, zero velocities, and whether
        # every object frame is the world's (rotations by the identity are then skipped)
        self._c0w = self._c0 + self._offw
        self._v0 = np.zeros((n, 3))
        self._offw_mov = self._offw[self._moving] if self._moving.size else self._offw[:0]
        self._identity = bool(np.all(self._R == np.eye(3)))
        # per-step constants, computed once (the same operations as in predict, so the
        # same bits): collision reach, the all-inf report rows, the split target refs
        self._reach_col = self._radius + self.camera_radius
        self._inf = np.full(n, math.inf)
        self._refs = tuple(split_ref(r) for r in self.targets)
        # velocities while every moving object is on its line (MotionBatch.steady), and
        # their norms
        v_st = self._v0.copy()
        if self._moving.size and self._motions.steady(self._motions._on_from):
            v_st[self._moving] = self._motions.velocities(self._motions._on_from)
        self._v_steady = v_st
        self._sp_steady = np.sqrt((v_st * v_st).sum(1))
        self._sp_zero = np.sqrt((self._v0 * self._v0).sum(1))
        for a in (self._v_steady, self._sp_steady, self._sp_zero, self._inf):
            a.flags.writeable = False  # shared from step to step
        # sub-intervals of the horizon for the second cull: sample ranges [k_j, k_j+1]
        nj = min(_CULL_PIECES, self.samples)
        kj = np.unique(np.round(np.linspace(0, self.samples, nj + 1)).astype(np.int64))
        lo, hi = self._tau[kj[:-1]], self._tau[kj[1:]]
        self._piece_mid = 0.5 * (lo + hi)
        self._piece_tm = self._piece_mid[:, None]
        self._piece_half = 0.5 * (hi - lo)
        self._pieces = tuple(zip(self._piece_mid.tolist(), self._piece_half.tolist(), strict=True))
        # broad phase over the static objects (the moving ones are always candidates)
        static = np.setdiff1d(np.arange(n), self._moving).astype(np.int64)
        self._static = static
        self._moving_idx = np.asarray(self._moving, dtype=np.int64)
        self._broad: SphereIndex | None = None
        if static.size >= (INDEX_FROM if index_from is None else index_from):
            self._broad = SphereIndex(self._c0w[static], self._radius[static])

    def _objects(self, t: float, world: World | None) -> tuple[Array, Array, Array]:
        """Bound centres (n, 3), velocities (n, 3) and speeds (n,) at ``t`` (world).

        Read only: the rest arrays when nothing moves, the steady velocities and speeds
        while every moving object is on its line.
        """
        if not self._moving.size:
            return self._c0w, self._v0, self._sp_zero
        if world is not None and world is not self.world:
            c = self._c0.copy()
            v = np.zeros_like(c)
            for k in self._moving:
                c[k] = world.pose(self.names[k], t)[:3, 3]
                v[k] = world.twist(self.names[k], t)[:3]
            return c + self._offw, v, np.sqrt((v * v).sum(1))
        c = self._c0w.copy()
        c[self._moving] = self._motions.positions(t) + self._offw_mov
        if self._motions.steady(t):
            return c, self._v_steady, self._sp_steady
        v = self._v0.copy()
        v[self._moving] = self._motions.velocities(t)
        return c, v, np.sqrt((v * v).sum(1))

    def _turned(self, t: float, world: World) -> tuple[Array, Array, Array, Array] | None:
        """With turning objects: the rotations (n, 3, 3) at ``t``, and the bound centres
        (n, 3), velocities (n, 3) (``v + w x c`` of each object's twist) and speeds (n,)
        with theirs posed at ``t``; None without."""
        if not self._turning.size:
            return None
        O, V, _ = self._objects(t, world)
        R, O, V = self._R.copy(), O.copy(), V.copy()
        for k in self._turning.tolist():
            T = world.pose(self.names[k], t)
            R[k] = T[:3, :3]
            O[k] = T[:3, 3] + R[k] @ self._off[k]
            V[k] = world.point_velocity(self.names[k], O[k], t)
        return R, O, V, np.sqrt((V * V).sum(1))

    def predict(
        self, T_wc: Pose, v_cam: Twist | None, t: float, world: World | None = None
    ) -> RiskReport:
        """Times to occlusion and to collision of every object, from time ``t``.

        Parameters
        ----------
        T_wc : (4, 4)
            Camera pose.
        v_cam : (6,) or None
            Camera twist (camera frame) held over the horizon; None: the camera rests.
        t : float
            Time (s).
        world : World, optional
            Where to read targets and moving objects (default: the own world).
        """
        world = self.world if world is None else world
        n = len(self.names)
        t_occ = self._inf.copy()
        t_col = self._inf.copy()
        if n == 0:
            return RiskReport(self.names, t_occ, t_col)
        C0 = T_wc[:3, 3]
        Vc = np.zeros(3) if v_cam is None else T_wc[:3, :3] @ np.asarray(v_cam[:3], dtype=float)
        turned = self._turned(t, world)
        if turned is None:
            R = None
            O0, Vo, sp_o = self._objects(t, world)
        else:
            R, O0, Vo, sp_o = turned
        H = self.horizon
        # --- collision: relative motion against the bounds inflated by the camera radius
        # the candidates of each cull: every object, or the tree's (static ones within
        # reach, as static objects have w = Vc and V_O = 0) and every moving one
        index = self._broad
        rows = None
        if index is not None:  # within camera_radius + H |Vc| (plus r) of C0
            vc0 = math.sqrt(float(Vc.dot(Vc)))
            rows = self._candidates(index.near_point(C0, self.camera_radius + H * vc0))
        r0, w = C0 - _pick(O0, rows), Vc - _pick(Vo, rows)
        reach = _pick(self._reach_col, rows)
        near = ((r0 * r0).sum(1) <= (reach + H * np.sqrt((w * w).sum(1))) ** 2).nonzero()[0]
        if near.size:
            hit = near if rows is None else rows[near]
            t_col[hit] = self._first_contact(hit, r0[near], w[near], R)
        # --- occlusion of each target
        dtau = H / self.samples
        vc = math.sqrt(float(Vc.dot(Vc)))  # = np.linalg.norm(Vc)
        for obj, anchor in self._refs:
            T0 = point_of(world, obj, anchor, t)
            Vt = world.point_velocity(obj, T0, t) if world.turns(obj) else world.twist(obj, t)[:3]
            vt = math.sqrt(float(Vt.dot(Vt)))
            sweep = Sweep(C0, Vc, T0, Vt, O0, Vo)
            v_los = max(vc, vt)
            vv = v_los + sp_o
            m = 0.5 * dtau * vv  # (n,) inflation
            # cull: the lines of sight stay within H v_los / 2 of the mid-horizon one, the
            # object within r + H |V_O| / 2 of its mid-horizon centre
            Cm, Tm = C0 + 0.5 * H * Vc, T0 + 0.5 * H * Vt
            bm = Tm - Cm
            rows = None
            if index is not None:  # within (H/2 + dtau) v_los + r of [Cm, Tm]
                rows = self._candidates(index.near_segment(Cm, Tm, (0.5 * H + dtau) * v_los))
            am = _pick(O0, rows) + 0.5 * H * _pick(Vo, rows) - Cm
            sm = np.minimum(np.maximum(am @ bm / max(float(bm @ bm), 1e-300), 0.0), 1.0)
            Dm = am - sm[:, None] * bm
            reach = 0.5 * H * _pick(vv, rows) + _pick(self._radius, rows) + 2.0 * _pick(m, rows)
            cand = ((Dm * Dm).sum(1) <= reach * reach).nonzero()[0]
            if rows is not None:
                cand = rows[cand]
            if cand.size:
                cand = self._cull_pieces(cand, sweep, v_los, sp_o, m)
            if cand.size == 0:
                continue
            hit = self._may_hit(cand, sweep, self._tau, 0.5 * dtau, sp_o, vc, vt, R)
            found = hit.any(1)
            times = np.where(found, self._tau[np.argmax(hit, axis=1)], math.inf)
            t_occ[cand] = np.minimum(t_occ[cand], times)
        return RiskReport(self.names, t_occ, t_col)

    @property
    def indexed(self) -> bool:
        """True when a k-d tree picks the candidates of the culls."""
        return self._broad is not None

    def _candidates(self, static_rows: Index) -> Index:
        """Object indices: the static ones the index returned (rows of ``self._static``)
        and every moving one. Unordered: every later step is per object."""
        found = self._static[static_rows]
        if not self._moving_idx.size:
            return found
        return np.concatenate([found, self._moving_idx])

    def _cull_pieces(
        self,
        cand: Index,
        sweep: Sweep,
        v_los: float,
        sp_o: Array,
        m: Array,
    ) -> Index:
        """The candidates ``cand`` that may meet a line of sight at some sample: the cull
        of :meth:`_cull_pieces_array`, object by object in Python floats for a few
        candidates (:meth:`_piece_passes`: a handful of array operations on one object
        cost more than the loop), at once for more.
        """
        if cand.size > _SCALAR_CULL:
            return self._cull_pieces_array(cand, sweep, v_los, sp_o, m)
        C0, Vc, T0, Vt, O0, Vo = sweep
        camera = (*C0.tolist(), *Vc.tolist(), *T0.tolist(), *Vt.tolist())
        keep = [
            self._piece_passes(
                camera,
                O0[k].tolist(),
                Vo[k].tolist(),
                v_los + float(sp_o[k]),
                float(self._radius[k]) + 2.0 * float(m[k]),
            )
            for k in cand.tolist()
        ]
        return cand[np.array(keep, dtype=bool)]

    def _piece_passes(
        self,
        camera: tuple[float, ...],
        O: list[float],
        V: list[float],
        vv: float,
        base: float,
    ) -> bool:
        """Does one object pass the cull of :meth:`_cull_pieces_array` on some piece?

        ``camera`` is ``(C0, Vc, T0, Vt)`` as 12 floats, ``O`` and ``V`` the object's
        centre and velocity, ``vv = v_los + |V_O|`` and ``base = r + 2 m``. The same
        test in coordinates relative to the camera centre (``O - C`` and ``T - C`` at the
        piece's mid-time): the two forms differ by rounding only, far inside the cull's
        margin.
        """
        cx, cy, cz, vcx, vcy, vcz, tx, ty, tz, vtx, vty, vtz = camera
        a0x, a0y, a0z = O[0] - cx, O[1] - cy, O[2] - cz
        dax, day, daz = V[0] - vcx, V[1] - vcy, V[2] - vcz
        b0x, b0y, b0z = tx - cx, ty - cy, tz - cz
        dbx, dby, dbz = vtx - vcx, vty - vcy, vtz - vcz
        for tau, hw in self._pieces:
            ax, ay, az = a0x + tau * dax, a0y + tau * day, a0z + tau * daz
            bx, by, bz = b0x + tau * dbx, b0y + tau * dby, b0z + tau * dbz
            bb = bx * bx + by * by + bz * bz
            sm = (ax * bx + ay * by + az * bz) / (bb if bb > 1e-300 else 1e-300)
            sm = 0.0 if sm < 0.0 else (1.0 if sm > 1.0 else sm)
            dx, dy, dz = ax - sm * bx, ay - sm * by, az - sm * bz
            reach = (hw * vv + base) * (1.0 + 1e-9) + 1e-9
            if dx * dx + dy * dy + dz * dz <= reach * reach:
                return True
        return False

    def _cull_pieces_array(
        self,
        cand: Index,
        sweep: Sweep,
        v_los: float,
        sp_o: Array,
        m: Array,
    ) -> Index:
        """The candidates ``cand`` that may meet a line of sight at some sample (exact cull).

        The mid-horizon cull of :meth:`predict` applied to each sub-interval ``[tau_a,
        tau_b]`` of the samples, with mid-time ``tau_m`` and half width ``w``: over it the
        line of sight stays within ``w v_los`` of ``L(tau_m)`` (point by point along the
        segment) and the object's centre within ``w |V_O|`` of ``O(tau_m)``, and a hit at a
        sample needs the centre within ``r + 2 m`` of the line of sight (a sphere: ``r +
        grow``; a box inflated by ``grow`` per axis lies within ``r + sqrt(3) grow`` of
        its centre; ``grow <= m``). An object that fails on every sub-interval has no hit
        at any sample: :meth:`_may_hit` would return a row of False.
        """
        C0, Vc, T0, Vt, O0, Vo = sweep
        tm, hw = self._piece_tm, self._piece_half  # (J, 1), (J,)
        Cm = C0 + tm * Vc  # (J, 3)
        bm = T0 + tm * Vt - Cm
        am = O0.take(cand, 0)[:, None] + tm * Vo.take(cand, 0)[:, None] - Cm  # (K, J, 3)
        bb = np.maximum((bm * bm).sum(-1), 1e-300)
        sm = np.minimum(np.maximum((am * bm).sum(-1) / bb, 0.0), 1.0)
        D = am - sm[..., None] * bm
        reach = (
            hw * (v_los + sp_o.take(cand))[:, None]
            + (self._radius.take(cand) + 2.0 * m.take(cand))[:, None]
        )
        reach = reach * (1.0 + 1e-9) + 1e-9  # rounding: never cull a borderline object
        return cand[((D * D).sum(-1) <= reach * reach).any(1)]

    def _may_hit(
        self,
        cand: Index,
        sweep: Sweep,
        tau: Array,
        half_dt: float,
        sp_o: Array | None = None,
        vc: float | None = None,
        vt: float | None = None,
        R: Array | None = None,
    ) -> Index:
        """May objects ``cand`` (K,) meet the line of sight within ``half_dt`` of ``tau`` (S,)?

        Each object is inflated by ``half_dt (v_los + |V_O|)``, ``v_los`` the fastest the
        line-of-sight points next to it move: ``(1 - s)|V_c| + s |V_T|`` over the range of
        segment parameters ``s`` the object spans. ``sp_o`` (n,) ``|V_O|``, ``vc = |V_c|``
        and ``vt = |V_T|`` may be given (computed otherwise); ``R`` (n, 3, 3) the objects'
        rotations now (None: those at t = 0, nothing turns). Returns (K, S) bool.
        """
        C0, Vc, T0, Vt, O0, Vo = sweep
        identity = self._identity if R is None else False
        R = self._R if R is None else R
        if tau.ndim > 1:  # the same instants for every object
            tau = tau[0]
        Ct = C0 + tau[:, None] * Vc  # (S, 3), shared by the objects
        b = T0 - C0 + tau[:, None] * (Vt - Vc)  # (S, 3) segment vectors C -> T
        Ot = O0[cand, None, :] + tau[:, None] * Vo[cand, None, :]  # (K, S, 3)
        a = Ot - Ct
        bb = np.maximum((b * b).sum(-1), 1e-300)
        s_c = (a * b).sum(-1) / bb
        ds = self._radius[cand, None] / np.sqrt(bb)
        s_lo = np.minimum(np.maximum(s_c - ds, 0.0), 1.0)
        s_hi = np.minimum(np.maximum(s_c + ds, 0.0), 1.0)
        if vc is None:
            vc = math.sqrt(float(Vc.dot(Vc)))
        if vt is None:
            vt = math.sqrt(float(Vt.dot(Vt)))
        v_los = np.maximum((1.0 - s_lo) * vc + s_lo * vt, (1.0 - s_hi) * vc + s_hi * vt)
        sp = np.sqrt((Vo[cand] ** 2).sum(1)) if sp_o is None else sp_o[cand]
        grow = half_dt * (v_los + sp[:, None])  # (K, S)
        sph = self._sphere[cand]
        if not sph.any():  # boxes only: no masked gather / scatter
            if identity:
                p0, dd = -a, b
            else:
                Rt = R[cand].transpose(0, 2, 1)
                p0 = np.einsum("kij,ksj->ksi", Rt, -a)
                dd = np.einsum("kij,ksj->ksi", Rt, np.broadcast_to(b, a.shape))
            lo, hi = _slab(p0, dd, self._half[cand][:, None, :] + grow[..., None])
            return np.maximum(lo, 0.0) <= np.minimum(hi, 1.0)
        out = np.zeros(s_c.shape, dtype=bool)
        if sph.any():
            sp = np.minimum(np.maximum(s_c[sph], 0.0), 1.0)
            D = a[sph] - sp[..., None] * b
            rr = self._half[cand[sph], 0][:, None] + grow[sph]
            out[sph] = (D * D).sum(-1) <= rr * rr
        box = ~sph
        if box.any():
            kb = cand[box]
            if identity:  # object frames = world frame: nothing to rotate
                p0 = -a[box]
                dd = b  # (S, 3), broadcast over the objects
            else:
                Rt = R[kb].transpose(0, 2, 1)  # world -> object
                p0 = np.einsum("kij,ksj->ksi", Rt, -a[box])
                dd = np.einsum("kij,ksj->ksi", Rt, np.broadcast_to(b, a[box].shape))
            half = self._half[kb][:, None, :] + grow[box][..., None]
            lo, hi = _slab(p0, dd, half)
            out[box] = np.maximum(lo, 0.0) <= np.minimum(hi, 1.0)
        return out

    def _first_contact(self, idx: Index, r0: Array, w: Array, R: Array | None = None) -> Array:
        """First ``tau`` in [0, H] with ``r0 + tau w`` (k, 3) inside the bounds of ``idx`` (k,).

        Bounds are inflated by the camera radius (a box per axis: conservative), posed at
        the rotations ``R`` (n, 3, 3) (None: those at t = 0).
        """
        R = self._R if R is None else R
        H = self.horizon
        rc = self.camera_radius
        out = np.full(idx.size, math.inf)
        sph = self._sphere[idx]
        if sph.any():
            ws, rs = w[sph], r0[sph]
            a = (ws * ws).sum(1)
            b = 2.0 * (rs * ws).sum(1)
            c = (rs * rs).sum(1) - (self._half[idx[sph], 0] + rc) ** 2
            disc = b * b - 4.0 * a * c
            ok = (disc >= 0.0) & (a > 1e-18)
            root = (-b - np.sqrt(np.maximum(disc, 0.0))) / np.where(a > 1e-18, 2.0 * a, 1.0)
            tt = np.where(c <= 0.0, 0.0, np.where(ok & (root >= 0.0), root, math.inf))
            out[sph] = np.where(tt <= H, tt, math.inf)
        box = ~sph
        if box.any():
            ib = idx[box]
            Rt = R[ib].transpose(0, 2, 1)
            p0 = np.einsum("nij,nj->ni", Rt, r0[box])
            d = np.einsum("nij,nj->ni", Rt, w[box])
            lo, hi = _slab(p0, d, self._half[ib] + rc)
            ok = (lo <= hi) & (hi >= 0.0) & (lo <= H)
            out[box] = np.where(ok, np.maximum(lo, 0.0), math.inf)
        return out

    def amplitudes(self, report: RiskReport, alpha_max: float) -> Array:
        """Per-object amplitudes (n,) from the amplitude law (docs/risk.md)."""
        return smoothstep_amplitude(report.t_occlusion, self.horizon, alpha_max)
