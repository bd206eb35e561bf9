"""Dolly: the camera centre rides a rail (:class:`~shotkit.geometry.track.Track`).

With ``C`` the camera centre, ``s_c`` the arc length of the rail point nearest to it,
``p(s)`` the rail and ``t(s)`` its unit tangent:

- ``keys`` (positions at times, between which a monotone cubic eases: PCHIP's slopes
  at the inner keys, 0 at the first and the last, so the dolly starts and stops at
  rest): the centre is
  prescribed, ``dC/dt = t(s*) ds*/dt + k (p(s*) - C)`` (three equality rows, ``k`` the
  ``gain``), so only pan, tilt and roll are left to the image tasks. Under a braking
  (``StepContext.brake``: ``safety_first`` with an acceleration bound, the cinematic
  profile) the prescribed point is eased instead (:meth:`Dolly.eased`):
  ``C*(t) = (B_W * p(s*))(t)``, the keyed path smoothed in time by ``B_W``, three box
  filters of width ``W`` (s) in a row (a quadratic B-spline kernel, support ``3 W``),
  ``W`` the narrowest of ``EASE_WIDTHS`` whose ``C*`` keeps within ``EASE_SHARE`` of the
  braking's acceleration and jerk (the first key left and the last reached ``1.5 W``
  later and earlier, so that ``C*`` rests at their times);
  ``dC/dt = (C*(t + dt) - C*(t)) / dt + k (C* - C)`` (the mean velocity over the step,
  ``dt`` the last step's). A rail's kink turns
  the keyed velocity at once (an acceleration impulse ``|dv| / dt``: 19.7 m/s^2 at a
  14-degree kink crossed at 1.4 m/s), and the first key starts it with a step of
  acceleration: ``B_W`` spreads the turn over ``3 W`` (``|dv| 3 / (4 W)`` of
  acceleration, ``|dv| / W^2`` of jerk), cutting the kink's corner by about
  ``|dv| W / 8`` (m), and a smooth rail's keyed path moves by
  ``W^2 / 8 |d^2C/dt^2|`` (m; sub-millimetre at the first widths);
- otherwise the centre may only move along the rail: for two unit normals ``n_j`` of the
  rail at ``s_c``, ``n_j . dC/dt = k n_j . (p(s_c) - C)`` (two rows), and end stops
  ``-r s_c <= t . dC/dt <= r (length - s_c)`` (``r = END_RATE``, 1/s: at most 2 m/s^2
  of braking from 2 m/s; under a braking, the largest speeds from which the dolly still
  stops before the end within ``ENDS_SHARE`` of its acceleration and jerk, see
  :meth:`Dolly._viable_ends`: the rate stop asked for ``r v`` of deceleration at once,
  a jerk of ``r v / dt``); with ``auto`` a cost
  ``h = 1/2 (s_c - s_T)^2`` (``s_T``: the rail point nearest the target) draws the
  camera to the target's point, gradient ``(R_wc^T (s_c - s_T) t(s_c), 0)``, with the
  rate ``-(t(s_T) . V_T) t(s_c)`` of the target's own motion along the rail so that the
  camera keeps abreast instead of lagging.

``dC/dt = R_wc v_lin``. Metrics: ``rail_position`` (m along the rail), ``rail_offset``
(m off it).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from shotkit.constraints.common import check_refs, ref_point, ref_velocity
from shotkit.geometry.track import Track
from shotkit.geometry.types import Array, Pose, Vec3
from shotkit.rigs.common import equality_rows, world_linear_rows
from shotkit.scene.world import World
from shotkit.shotfile.rigs import DollySpec
from shotkit.tasks.braking import Braking
from shotkit.tasks.qp import BRAKING_SHARE, POLY_SCALE, RIG, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext

#: Rate (1/s) of the end stops: the dolly may approach an end of the rail at most at
#: this rate times its distance to it.
END_RATE = 1.0
#: Share of the braking's acceleration and jerk the end stops of a dolly without keys
#: count on (under a braking; the rest: the camera frame's turning, the time step).
ENDS_SHARE = 0.6
#: Time step (s) of the eased keyed path's samples (linear between them).
EASE_STEP = 1e-3
#: Candidate widths ``W`` (s) of the eased keyed path's box filters, narrowest first.
EASE_WIDTHS = tuple(0.04 * 1.25**i for i in range(15))
#: Share of the braking's acceleration and jerk the eased keyed path may use (the rest:
#: the camera frame's turning, the solver's tolerance, the image tasks' pan and tilt).
#: Under a jerk bound it is a share of ``POLY_SCALE`` of the control bounds (the inner
#: polytope's inradius), not of the dampers' own ``BRAKING_SHARE``: see
#: :func:`ease_limits`.
EASE_SHARE = 0.6


def ease_limits(brake: Braking) -> tuple[float, float]:
    """The acceleration (m/s^2) and jerk (m/s^3) the eased keyed path may use under
    ``brake``.

    ``EASE_SHARE`` of the control bounds' inner polytope (``POLY_SCALE`` of them), the
    easing's own share: under a jerk bound (``brake.dt`` given) the dampers brake at
    ``BRAKING_SHARE`` of the bounds (:func:`shotkit.sim.simulate.braking_of`), a share
    of their own the easing does not follow (at 0.75 the kinks' corners were cut by
    4.3 cm, not 3.2, and the rail left by 1.5 mm away from them); without one the
    braking is ``POLY_SCALE`` of the acceleration bound already.
    """
    if brake.dt is None:
        return EASE_SHARE * brake.accel, EASE_SHARE * brake.jerk
    share = EASE_SHARE * POLY_SCALE / BRAKING_SHARE
    return share * brake.accel, share * brake.jerk


class Dolly:
    """The dolly rig (cost and qp rows).

    Parameters
    ----------
    track : Track
    keys : ((k,) times, (k,) arc lengths) or None
        Prescribed positions on the rail (s, m).
    auto : str or None
        Target reference whose nearest rail point the camera is drawn to.
    world : World
    gain : float
        ``k`` (1/s), the pull back onto the rail or onto the prescribed point.
    name : str
    """

    def __init__(
        self,
        track: Track,
        keys: tuple[Array, Array] | None = None,
        auto: str | None = None,
        world: World | None = None,
        *,
        gain: float = 5.0,
        name: str = "dolly",
    ) -> None:
        if keys is not None and auto is not None:
            raise ValueError("a dolly takes keys or auto, not both")
        if auto is not None:
            if world is None:
                raise ValueError("auto needs the world")
            check_refs(world, [auto], name)
        self.track = track
        self.auto = auto
        self.gain = float(gain)
        self.name = name
        self._keys = keys
        self._interp = None
        #: It carries the last step's time and camera centre, ``(t1, C1)`` (the end stops
        #: under a braking need the speed along the rail, the eased keys the time step).
        self.stateful = True
        # the eased keyed paths by (accel, jerk): computed once, a pure function of them
        self._eased: dict[tuple[float, float], tuple[Array, Array, Array, float]] = {}
        if keys is not None and keys[0].size > 1:
            self._interp = _easing(*keys)

    def prescribed(self, t: float) -> tuple[float, float] | None:
        """``(s*, ds*/dt)`` (m, m/s) at ``t`` from the keys (held before the first and
        after the last); None without keys."""
        if self._keys is None:
            return None
        times, s = self._keys
        if self._interp is None or t <= times[0]:
            return float(s[0]), 0.0
        if t >= times[-1]:
            return float(s[-1]), 0.0
        return float(self._interp(t)), float(self._interp(t, 1))

    def eased(self, brake: Braking) -> tuple[Array, Array, Array, float]:
        """The keyed path eased under ``brake`` (see the module docstring).

        Parameters
        ----------
        brake : Braking
            Its ``accel`` (m/s^2) and ``jerk`` (m/s^3) bound the eased path's, see
            :func:`ease_limits`.

        Returns
        -------
        times : (n,)
            Sample times (s), ``EASE_STEP`` apart.
        C : (n, 3)
            The eased centre ``C*`` (m, world).
        V : (n, 3)
            Its velocity ``dC*/dt`` (m/s, world).
        width : float
            ``W`` (s): the narrowest of ``EASE_WIDTHS`` within the bounds, or, when none
            is, the one with the least excess (the keys ask more than the bounds give:
            the rig wins).
        """
        key = (float(brake.accel), float(brake.jerk))
        hit = self._eased.get(key)
        if hit is not None:
            return hit
        assert self._keys is not None
        times, at = self._keys
        h = EASE_STEP
        pad = 2.0 * EASE_WIDTHS[-1]
        n = math.ceil((times[-1] - times[0] + 2.0 * pad) / h) + 1
        ts = times[0] - pad + h * np.arange(n)
        best: tuple[Array, Array, Array, float] | None = None
        best_excess = math.inf
        a_lim, j_lim = ease_limits(brake)
        for width in EASE_WIDTHS:
            m = max(1, round(width / h))
            m += 1 - m % 2  # as _box3 makes it
            # the filter reaches 3 (m - 1) / 2 samples either way: the first key is left
            # and the last reached that much later and earlier, so that the eased path
            # rests at the first and the last key's times as the keyed one does
            shift = min(1.5 * m * h, 0.25 * float(np.min(np.diff(times), initial=np.inf)))
            s = np.full(n, float(at[0]))
            if times.size > 1:
                t_k = times.copy()
                t_k[0] += shift
                t_k[-1] -= shift
                inner = (ts > t_k[0]) & (ts < t_k[-1])
                s[inner] = _easing(t_k, at)(ts[inner])
                s[ts >= t_k[-1]] = float(at[-1])
            C = _box3(self.track.positions(s), m)
            V = np.gradient(C, h, axis=0)
            A = np.diff(V, axis=0) / h
            J = np.diff(A, axis=0) / h
            excess = max(
                float(np.linalg.norm(A, axis=1).max()) / a_lim,
                float(np.linalg.norm(J, axis=1).max()) / j_lim,
            )
            if excess < best_excess:
                best, best_excess = (ts, C, V, width), excess
            if excess <= 1.0:
                break
        assert best is not None
        self._eased[key] = best
        return best

    def _viable_ends(self, ctx: StepContext, s_c: float, brake: Braking) -> Array:
        """The end stops under ``brake``: the largest speeds (2,) (m/s) towards the far
        and the near end of the rail from which the dolly still stops before it with
        its acceleration and jerk within ``ENDS_SHARE`` of ``brake``'s.

        The speed ``v1`` along the rail over the last step comes from its camera centre
        (``ctx.state``: ``(t1, C1)``); the speed ``u`` of this step leaves the
        acceleration ``(u - v1) / dt``, and ``u`` is the largest (within the
        acceleration bound of ``v1``) for which the stop distance of
        :func:`stop_distance` from there fits in what is left of the rail after this
        step (bisection). Far from the end the bound is ``v1 + accel dt`` (no tighter
        than the acceleration rows); with no stop possible it is the least speed, or
        the rate stop ``END_RATE`` times the distance left if lower (the rail's end is
        physical: the jerk rows give way).
        """
        t1, C1 = ctx.state
        dt1 = ctx.t - t1
        C = ctx.T_wc[:3, 3]
        v1 = float(self.track.tangent(s_c) @ (C - C1)) / dt1
        acc, jerk = ENDS_SHARE * brake.accel, ENDS_SHARE * brake.jerk
        out = np.empty(2)
        for k, (sign, left) in enumerate(((1.0, self.track.length - s_c), (-1.0, s_c))):
            v = sign * v1
            # this step's speed within the acceleration bound
            lo, hi = v - brake.accel * dt1, v + brake.accel * dt1

            def fits(u: float, v: float = v, left: float = left) -> bool:
                return stop_distance(u, (u - v) / dt1, acc, jerk) <= left - max(u, 0.0) * dt1

            if fits(hi):  # far from the end: no bound beyond the acceleration rows'
                out[k] = hi
                continue
            if not fits(lo):  # the rail's end wins
                out[k] = min(lo, END_RATE * left)
                continue
            for _ in range(40):
                u = 0.5 * (lo + hi)
                if fits(u):
                    lo = u
                else:
                    hi = u
            out[k] = lo
        return out

    def offset(self, C: Vec3) -> tuple[float, Array]:
        """Arc length of the rail point nearest ``C`` and ``C``'s offset vector (3,) to it."""
        s_c = self.track.nearest(C)
        return s_c, C - self.track.position(s_c)

    def evaluate(self, ctx: StepContext) -> CostEval:
        C = ctx.T_wc[:3, 3]
        s_c, off = self.offset(C)
        metrics = {"rail_position": s_c, "rail_offset": float(np.linalg.norm(off))}
        g = np.zeros(6)
        h = 0.0
        state = (ctx.t, C.copy())  # see ``stateful``
        if self.auto is None:
            return CostEval(h, g, metrics, state=state)
        s_t = self.track.nearest(ref_point(ctx.world, self.auto, ctx.t))
        tan = self.track.tangent(s_c)
        h = 0.5 * (s_c - s_t) ** 2
        g[:3] = ctx.T_wc[:3, :3].T @ ((s_c - s_t) * tan)
        # the target's own motion along the rail, as a rate (no lag behind a walker)
        ds_t = float(self.track.tangent(s_t) @ ref_velocity(ctx.world, self.auto, ctx.t))
        rate = np.zeros(6)
        rate[:3] = ctx.T_wc[:3, :3].T @ (-ds_t * tan)
        return CostEval(h, g, metrics, rate, state)

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The rig's equality rows (see the module docstring)."""
        C = ctx.T_wc[:3, 3]
        R = ctx.T_wc[:3, :3]
        if self._keys is not None and ctx.brake is not None:
            ts, Cs, Vs, _ = self.eased(ctx.brake)

            def at(t: float, X: Array) -> Array:
                t = min(max(t, float(ts[0])), float(ts[-1]))
                return np.array([np.interp(t, ts, X[:, j]) for j in range(3)])

            target = at(ctx.t, Cs)
            if isinstance(ctx.state, tuple) and ctx.state:
                # the mean velocity over the step (of the last one's length), so that a
                # step lands on C*(t + dt) (d^2C*/dt^2 dt / 2 ahead of it otherwise,
                # millimetres while it brakes)
                dt = ctx.t - float(ctx.state[0])
                vel = (at(ctx.t + dt, Cs) - target) / dt
            else:
                vel = at(ctx.t, Vs)
            vel = vel + self.gain * (target - C)
            return equality_rows(world_linear_rows(R, np.eye(3)), vel)
        pres = self.prescribed(ctx.t)
        if pres is not None:
            s_star, ds = pres
            target = self.track.position(s_star)
            vel = self.track.tangent(s_star) * ds + self.gain * (target - C)
            return equality_rows(world_linear_rows(R, np.eye(3)), vel)
        s_c, off = self.offset(C)
        n1, n2 = self.track.normals(s_c)
        N = np.vstack([n1, n2])
        on = equality_rows(world_linear_rows(R, N), -self.gain * (N @ off))
        # end stops: ds/dt <= k (length - s) and -ds/dt <= k s, ds/dt = t . dC/dt
        tan = world_linear_rows(R, self.track.tangent(s_c)[None, :])
        ends = END_RATE * np.array([self.track.length - s_c, s_c])
        if ctx.brake is not None and isinstance(ctx.state, tuple):
            ends = self._viable_ends(ctx, s_c, ctx.brake)
        return Inequalities(np.vstack([on.G, tan, -tan]), np.concatenate([on.upper, ends]), RIG)


def stop_distance(v: float, a: float, accel: float, jerk: float) -> float:
    """Distance (m) a body at speed ``v`` (m/s) and acceleration ``a`` (m/s^2), both
    along its way, covers before it rests, braking with jerk at most ``jerk`` (m/s^3)
    and deceleration at most ``accel`` (m/s^2), with no acceleration left at the stop.

    The acceleration goes (at ``jerk``) to ``a_min = -sqrt(jerk v + a^2 / 2)`` (or to
    ``-accel``, held until the last ramp fits), then up to 0 as the speed reaches 0;
    braking already harder than that (``a^2 >= 2 jerk v``) only ramps up, and stops
    with deceleration left. Moving away, not coming back: 0.
    """
    if v <= 0.0 and a <= 0.0:
        return 0.0
    if a < 0.0 and a * a >= 2.0 * jerk * v:
        t = (-a - math.sqrt(a * a - 2.0 * jerk * v)) / jerk
        return max(0.0, v * t + 0.5 * a * t * t + jerk * t**3 / 6.0)
    q = jerk * v + 0.5 * a * a
    if q <= 0.0:
        return 0.0
    a_min = -math.sqrt(q)
    phases: list[tuple[float, float]]
    if a_min >= -accel:
        phases = [(-jerk, (a - a_min) / jerk), (jerk, -a_min / jerk)]
    else:
        j1 = -jerk if a > -accel else jerk
        t1 = abs(a + accel) / jerk
        v1 = v + a * t1 + 0.5 * j1 * t1 * t1
        t2 = max(0.0, (v1 - 0.5 * accel * accel / jerk) / accel)
        phases = [(j1, t1), (0.0, t2), (jerk, accel / jerk)]
    x = 0.0
    for j_k, t_k in phases:
        x += v * t_k + 0.5 * a * t_k * t_k + j_k * t_k**3 / 6.0
        v += a * t_k + 0.5 * j_k * t_k * t_k
        a += j_k * t_k
    return max(x, 0.0)


def _easing(times: Array, at: Array) -> Any:
    """The keyed arc length ``s*(t)`` (m) between the first and the last key (``times``,
    ``at``, (k,), k >= 2): a monotone cubic, PCHIP's slopes at the inner keys and 0 at the
    ends (from rest, to rest)."""
    from scipy.interpolate import (  # start-up: scipy.interpolate costs ~0.4 s
        CubicHermiteSpline,
        PchipInterpolator,
    )

    slopes = PchipInterpolator(times, at)(times, 1)
    slopes[0] = slopes[-1] = 0.0  # from rest, to rest (still monotone)
    return CubicHermiteSpline(times, at, slopes, extrapolate=False)


def _box3(x: Array, m: int) -> Array:
    """``x`` (n, 3) (samples in time) filtered three times by a centred box of ``m``
    samples (made odd, so that it is centred), its ends held (the keyed path rests
    there)."""
    m += 1 - m % 2
    half = m // 2
    for _ in range(3):
        xp = np.concatenate(
            [np.repeat(x[:1], half + 1, axis=0), x, np.repeat(x[-1:], half, axis=0)]
        )
        c = np.cumsum(xp, axis=0)
        x = (c[m:] - c[:-m]) / m
    return x


def build(
    spec: DollySpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> Dolly:
    """The dolly of ``spec``.

    Raises
    ------
    ValueError
        The rail is degenerate, or the camera does not start on it (or at the first key).
    """
    track = Track(np.asarray(spec.rail, dtype=np.float64), smooth=spec.smooth)
    keys = None
    if spec.keys is not None:
        scale = track.length if spec.by == "fraction" else 1.0
        at = np.array([k.at * scale for k in spec.keys])
        if at.max() > track.length + 1e-9:
            raise ValueError(
                f"a key is beyond the end of the rail ({at.max():.3g} m > {track.length:.3g} m)"
            )
        keys = (np.array([k.t for k in spec.keys]), at)
    rig = Dolly(
        track, keys, None if spec.auto is None else str(spec.auto), world,
        gain=spec.gain, name=name or spec.name or spec.kind,
    )  # fmt: skip
    if start is not None:
        C = start[:3, 3]
        _, off = rig.offset(C)
        gap = float(np.linalg.norm(off))
        if gap > 1e-3:
            raise ValueError(f"the camera starts {gap:.3g} m off the rail: put it on the rail")
        pres = rig.prescribed(0.0)
        if pres is not None:
            d = float(np.linalg.norm(track.position(pres[0]) - C))
            if d > 1e-3:
                raise ValueError(
                    f"the camera starts {d:.3g} m from the rail position of the keys at t = 0"
                )
    return rig
