"""Vantage: hold the camera at an angle around where a subject faces (toric space).

The subject point ``o(t)`` (world, m) faces ``f(t)``, the unit horizontal vector of
:func:`shotkit.scene.world.facing_at` (the object's local +x axis); ``l = z_w x f`` is its
left. With the camera centre ``C`` and ``p = C - o``, ``p_h`` its horizontal part,
``rho = |p_h|`` and ``r = |p|``, the camera's vantage is (Lino & Christie's toric
parameters about one subject)::

    azimuth    alpha = atan2(p . l, p . f)      0 in front, pi/2 the subject's left
    elevation  beta  = atan2(p_z, rho)
    distance   r

A schedule gives the wanted ``alpha*(t)``, ``beta*(t)``, ``d*(t)`` (keys eased by a
quintic smoothstep: at rest at each key; the azimuth unwrapped so that the camera goes
round, never along a chord). The cost, in m^2 (arc lengths on the sphere of radius
``d*``)::

    h = 1/2 [ d*^2 cos^2(beta*) wrap(alpha - alpha*)^2 + d*^2 (beta - beta*)^2 + (r - d*)^2 ]

Its world gradient is ``G = A da a + B db b + (r - d*) p / r`` with ``A = d*^2
cos^2 beta*``, ``B = d*^2``, ``da``, ``db`` the angle errors, ``a = grad alpha = (z x
p_h) / rho^2`` (horizontal, round the subject), ``b = grad beta = (rho z - p_z p_h / rho)
/ r^2`` (up the meridian) and ``p / r`` radial: three orthogonal directions, so the
azimuth error moves the camera round the subject, the elevation error up or down its
meridian, the distance error along the line of sight; a framing task that holds the
subject in frame keeps the camera's rotation and leaves its position to this cost (the
control law projects it into the framing's null space). The gradient along a camera
twist is ``e2 = (R_wc^T G, 0, 0, 0)``.

The explicit time derivative (camera held still, eq. 7's ``de2/dt``) comes from the
subject's travel (``dp/dt = -do/dt``), its turning (``d alpha/dt = -d psi/dt``,
:func:`~shotkit.scene.world.facing_rate`: 0 until objects turn) and the schedule's own
rates; :meth:`Vantage.rate` is written out (tested against finite differences).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise
from typing import TYPE_CHECKING, Literal, NamedTuple

import numpy as np

from shotkit.errors import EntryProblem
from shotkit.geometry.types import Pose, Twist, Vec3
from shotkit.moves._common import ScenePoint, cost_eval
from shotkit.moves.side import KeepSide, side_normal
from shotkit.scene.world import World, facing_at, facing_rate
from shotkit.tasks.secondary import CostEval, StepContext

if TYPE_CHECKING:
    from shotkit.shotfile.vantage import VantageSpec

__all__ = [
    "Vantage",
    "VantageKey",
    "VantageSchedule",
    "build_vantage",
    "line_crossing",
    "line_problem",
    "smoothstep5",
    "unwrap_azimuths",
]

_Z = np.array([0.0, 0.0, 1.0])
#: Horizontal distance (m) of the camera to the subject's vertical under which the
#: azimuth (and the elevation's direction) is undefined: no gradient there.
_MIN_RHO = 1e-6
#: Distance (m) under which the camera is at the subject: no vantage.
_MIN_R = 1e-9
#: Most elevation (rad) the camera's start may give the first key (the file's bound).
_MAX_ELEVATION = math.radians(80.0)
#: Time step (s) of the compile-time check of a vantage against a keep_side line.
LINE_CHECK_STEP = 0.05


def smoothstep5(u: float) -> tuple[float, float]:
    """Quintic smoothstep ``s(u) = 10 u^3 - 15 u^4 + 6 u^5`` on [0, 1] (clamped) and
    ``ds/du``: zero speed and acceleration at both ends."""
    if u <= 0.0 or u >= 1.0:
        return (0.0 if u <= 0.0 else 1.0), 0.0
    u2 = u * u
    return u2 * u * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u2 * (1.0 - u) * (1.0 - u)


@dataclass(frozen=True)
class VantageKey:
    """A wanted vantage at a time.

    Attributes
    ----------
    t : float
        Time (s).
    azimuth : float
        Around the facing (rad), unwrapped: consecutive keys differ by the way round.
    elevation : float
        Above the subject point's horizontal plane (rad).
    distance : float
        From the subject point (m).
    """

    t: float
    azimuth: float
    elevation: float
    distance: float


class Wanted(NamedTuple):
    """The schedule at a time: values (rad, rad, m) and their rates (per s)."""

    azimuth: float
    elevation: float
    distance: float
    d_azimuth: float
    d_elevation: float
    d_distance: float


@dataclass(frozen=True)
class VantageSchedule:
    """Keys in time order; held before the first and after the last, eased between
    consecutive keys by :func:`smoothstep5`."""

    keys: tuple[VantageKey, ...]

    def __post_init__(self) -> None:
        if not self.keys:
            raise ValueError("a vantage schedule needs a key")
        if any(b.t <= a.t for a, b in pairwise(self.keys)):
            raise ValueError("vantage keys must be strictly increasing in time")

    def at(self, t: float) -> Wanted:
        """The wanted vantage at ``t`` (s) and its time derivative."""
        keys = self.keys
        if t <= keys[0].t or len(keys) == 1:
            k = keys[0]
            return Wanted(k.azimuth, k.elevation, k.distance, 0.0, 0.0, 0.0)
        if t >= keys[-1].t:
            k = keys[-1]
            return Wanted(k.azimuth, k.elevation, k.distance, 0.0, 0.0, 0.0)
        i = int(np.searchsorted([k.t for k in keys], t, side="right")) - 1
        a, b = keys[i], keys[i + 1]
        span = b.t - a.t
        s, ds = smoothstep5((t - a.t) / span)
        ds /= span
        da, de, dd = b.azimuth - a.azimuth, b.elevation - a.elevation, b.distance - a.distance
        return Wanted(
            a.azimuth + da * s,
            a.elevation + de * s,
            a.distance + dd * s,
            da * ds,
            de * ds,
            dd * ds,
        )


def unwrap_azimuths(azimuths_deg: list[float], way: str) -> list[float]:
    """Azimuths (degrees) as the schedule runs through them: each one placed after the
    previous by ``way``: ``shortest`` (within half a turn; exactly half a turn goes
    increasing), ``increasing`` (counter-clockwise seen from above, up to a turn short),
    ``decreasing``, ``as_written`` (the numbers themselves)."""
    out = [azimuths_deg[0]]
    for prev, cur in pairwise(azimuths_deg):
        diff = cur - prev
        if way == "shortest":
            step = math.remainder(diff, 360.0)
            step = 180.0 if step == -180.0 else step
        elif way == "increasing":
            step = diff % 360.0
        elif way == "decreasing":
            step = -((-diff) % 360.0)
        else:
            step = diff
        out.append(out[-1] + step)
    return out


class Seen(NamedTuple):
    """The subject at a time: point ``o`` (3,) m, its velocity (3,) m/s, facing ``f``
    (3,) unit horizontal, and the facing's turn rate ``d psi/dt`` (rad/s)."""

    o: Vec3
    o_dot: Vec3
    f: Vec3
    psi_dot: float


def _wrap(x: float) -> float:
    """``x`` (rad) into [-pi, pi]."""
    return math.remainder(x, 2.0 * math.pi)


class _Geometry(NamedTuple):
    """The camera about the subject: ``p``, ``p_h``, ``rho``, ``r``, the angles and their
    gradients ``a``, ``b`` (world, 1/m)."""

    p: Vec3
    ph: Vec3
    rho: float
    r: float
    alpha: float
    beta: float
    a: Vec3
    b: Vec3


def _geometry(p: Vec3, f: Vec3) -> _Geometry:
    ph = np.array([p[0], p[1], 0.0])
    rho = math.hypot(float(p[0]), float(p[1]))
    r = math.sqrt(rho * rho + float(p[2]) ** 2)
    left = np.array([-f[1], f[0], 0.0])
    alpha = math.atan2(float(p @ left), float(p @ f))
    beta = math.atan2(float(p[2]), rho)
    if rho < _MIN_RHO:
        return _Geometry(p, ph, rho, r, alpha, beta, np.zeros(3), np.zeros(3))
    a = np.array([-p[1], p[0], 0.0]) / (rho * rho)
    b = (rho * _Z - float(p[2]) * ph / rho) / (r * r)
    return _Geometry(p, ph, rho, r, alpha, beta, a, b)


@dataclass(frozen=True)
class Vantage:
    """Secondary cost: the camera at the schedule's vantage about the subject.

    Attributes
    ----------
    subject : ScenePoint
        The subject point (an object's origin or anchor).
    facing : str
        The object whose facing counts (the subject's object, or the top of what it is
        attached to): read through :func:`~shotkit.scene.world.facing_at`.
    schedule : VantageSchedule
        The wanted vantage over time.
    name : str
    feedforward : float
        Factor of the explicit time derivative (:meth:`rate`).
    across_line : {"refuse", "stop"}
        What the compiler does with a schedule that crosses a ``keep_side`` line
        (:func:`line_crossing`).

    Metrics
    -------
    vantage_azimuth_deg, vantage_elevation_deg, vantage_distance
        The camera's vantage (degrees, degrees, m); the azimuth in [-180, 180].
    vantage_target_azimuth_deg
        The schedule's azimuth, in [-180, 180].
    vantage_error_deg
        The angle (degrees) at the subject between the camera's direction and the
        wanted one.
    """

    subject: ScenePoint
    facing: str
    schedule: VantageSchedule
    name: str = "vantage"
    feedforward: float = 1.0
    across_line: Literal["refuse", "stop"] = "refuse"

    def seen(self, world: World, t: float) -> Seen:
        """The subject at ``t``: point, velocity, facing and turn rate."""
        o, o_dot = self.subject.motion(world, t)
        obj = world.obj(self.facing)
        return Seen(o, o_dot, facing_at(obj, t), facing_rate(obj, t))

    def desired_position(self, world: World, t: float) -> Vec3:
        """Where the schedule puts the camera centre at ``t`` (3,) world, m."""
        s = self.seen(world, t)
        w = self.schedule.at(t)
        return s.o + w.distance * _direction(s.f, w.azimuth, w.elevation)

    def measure(self, C: Vec3, world: World, t: float) -> dict[str, float]:
        """The metrics of a camera centre ``C`` (3,) at ``t``."""
        s = self.seen(world, t)
        w = self.schedule.at(t)
        return self._metrics(_geometry(C - s.o, s.f), s.f, w)

    @staticmethod
    def _metrics(g: _Geometry, f: Vec3, w: Wanted) -> dict[str, float]:
        want = _direction(f, w.azimuth, w.elevation)
        cos = float(np.clip(want @ g.p / g.r, -1.0, 1.0)) if g.r > _MIN_R else 1.0
        return {
            "vantage_azimuth_deg": math.degrees(g.alpha),
            "vantage_elevation_deg": math.degrees(g.beta),
            "vantage_distance": g.r,
            "vantage_target_azimuth_deg": math.degrees(_wrap(w.azimuth)),
            "vantage_error_deg": math.degrees(math.acos(cos)),
        }

    def _terms(self, ctx: StepContext) -> tuple[float, Twist, dict[str, float], Twist]:
        s = self.seen(ctx.world, ctx.t)
        w = self.schedule.at(ctx.t)
        g = _geometry(ctx.T_wc[:3, 3] - s.o, s.f)
        metrics = self._metrics(g, s.f, w)
        R = ctx.T_wc[:3, :3]
        grad, rate = np.zeros(6), np.zeros(6)
        if g.r < _MIN_R:
            return 0.5 * w.distance**2, grad, metrics, rate
        cb = math.cos(w.elevation)
        A, B = (w.distance * cb) ** 2, w.distance**2
        da = _wrap(g.alpha - w.azimuth) if g.rho >= _MIN_RHO else 0.0
        db = g.beta - w.elevation
        dr = g.r - w.distance
        n = g.p / g.r
        h = 0.5 * (A * da * da + B * db * db + dr * dr)
        grad[:3] = R.T @ (A * da * g.a + B * db * g.b + dr * n)
        if self.feedforward != 0.0:
            rate[:3] = self.feedforward * (R.T @ _gradient_rate(g, s, w, (A, B, da, db, dr)))
        return h, grad, metrics, rate

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value (m^2), gradient (6,) camera frame (m), the metrics, and the rate."""
        h, g, metrics, rate = self._terms(ctx)
        return cost_eval(h, g, metrics, rate)

    def rate(self, ctx: StepContext) -> Twist:
        """Explicit time derivative (6,) of the gradient, camera held still: the
        subject's travel and turning and the schedule's motion, times ``feedforward``."""
        return self._terms(ctx)[3]


def _direction(f: Vec3, azimuth: float, elevation: float) -> Vec3:
    """Unit vector (3,) from the subject toward a vantage (world)."""
    left = np.array([-f[1], f[0], 0.0])
    ce = math.cos(elevation)
    return ce * (math.cos(azimuth) * f + math.sin(azimuth) * left) + math.sin(elevation) * _Z


def _gradient_rate(
    g: _Geometry, s: Seen, w: Wanted, terms: tuple[float, float, float, float, float]
) -> Vec3:
    """``dG/dt`` (3,) world with the camera held still (see the module docstring)."""
    A, B, da, db, dr = terms
    u = -s.o_dot  # dp/dt
    r_dot = float(g.p @ u) / g.r
    n = g.p / g.r
    n_dot = u / g.r - g.p * (r_dot / (g.r * g.r))
    d, cb, sb = w.distance, math.cos(w.elevation), math.sin(w.elevation)
    A_dot = 2.0 * d * w.d_distance * cb * cb - 2.0 * d * d * cb * sb * w.d_elevation
    B_dot = 2.0 * d * w.d_distance
    out = (r_dot - w.d_distance) * n + dr * n_dot
    if g.rho < _MIN_RHO:
        return out
    da_dot = float(g.a @ u) - s.psi_dot - w.d_azimuth
    db_dot = float(g.b @ u) - w.d_elevation
    uh = np.array([u[0], u[1], 0.0])
    rho2 = g.rho * g.rho
    ph_u = float(g.ph @ uh)
    a_dot = np.array([-uh[1], uh[0], 0.0]) / rho2 - 2.0 * g.a * (ph_u / rho2)
    rho_dot = ph_u / g.rho
    pz = float(g.p[2])
    N = g.rho * _Z - pz * g.ph / g.rho
    N_dot = rho_dot * _Z - (u[2] * g.ph + pz * uh) / g.rho + pz * g.ph * (rho_dot / rho2)
    r2 = g.r * g.r
    b_dot = N_dot / r2 - 2.0 * N * (r_dot / (r2 * g.r))
    out = out + (A_dot * da + A * da_dot) * g.a + A * da * a_dot
    return out + (B_dot * db + B * db_dot) * g.b + B * db * b_dot


def _top(world: World, name: str) -> str:
    """The object ``name`` is attached to at the top (itself when free)."""
    while (parent := world.obj(name).attached_to) is not None:
        name = parent
    return name


def build_vantage(
    entry: VantageSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> Vantage:
    """A ``vantage`` entry (its ``weight`` is the caller's to apply): its values become
    keys, an elevation or distance not given is the previous key's, at first the
    camera's at the start (``start``: T_wc at t = 0), the azimuths unwrapped by ``way``.

    Raises
    ------
    EntryProblem
        The subject faces no horizontal direction (its +x axis vertical), or the camera
        starts at the subject.
    """
    subject = ScenePoint(entry.subject.object, entry.subject.anchor)
    facing = _top(world, subject.object)
    try:
        f = facing_at(world.obj(facing), 0.0)
    except ValueError as exc:
        raise EntryProblem(("subject",), f"vantage: {exc}") from None
    if start is None:
        raise ValueError("vantage needs the camera's start pose")
    g = _geometry(start[:3, 3] - subject.position(world, 0.0), f)
    if g.r < 1e-6:
        raise EntryProblem(("subject",), "vantage: the camera starts at the subject (distance 0)")
    values = entry.timed_values()
    azimuths = unwrap_azimuths([v.azimuth() for _, v in values], entry.way)
    elevation = min(max(g.beta, -_MAX_ELEVATION), _MAX_ELEVATION)
    distance = g.r
    keys = []
    for (t, v), az in zip(values, azimuths, strict=True):
        if v.elevation_deg is not None:
            elevation = math.radians(v.elevation_deg)
        if v.distance is not None:
            distance = v.distance
        keys.append(VantageKey(t, math.radians(az), elevation, distance))
    return Vantage(
        subject, facing, VantageSchedule(tuple(keys)), name, entry.feedforward, entry.across_line
    )


def line_crossing(
    vantage: Vantage, side: KeepSide, world: World, duration: float
) -> tuple[float, float] | None:
    """The first time (s) the vantage's wanted camera centre lies across ``side``'s
    line (on the wrong side of its vertical plane) within ``[0, duration]``, and how far
    across (m); None when it never does. Sampled every :data:`LINE_CHECK_STEP` s and at
    the end, the points placed by the world at each time."""
    n_steps = max(1, math.ceil(duration / LINE_CHECK_STEP))
    for k in range(n_steps + 1):
        t = min(k * LINE_CHECK_STEP, duration)
        a = side.a.position(world, t)
        n = side_normal(a, side.b.position(world, t), side.side)
        if n is None:  # a vertical line: no side at this time
            continue
        from_side = float(n @ (vantage.desired_position(world, t) - a))
        if from_side < 0.0:
            return t, -from_side
    return None


def line_problem(vantage: Vantage, side: KeepSide, world: World, duration: float) -> str | None:
    """The message of a vantage refused by ``side``'s line (None: no crossing, or the
    vantage lets the line win)."""
    if vantage.across_line != "refuse":
        return None
    got = line_crossing(vantage, side, world, duration)
    if got is None:
        return None
    t, depth = got
    return (
        f"vantage: at t = {t:.2f} s it puts the camera {depth:.2f} m across the line of"
        f" {side.name} ({side.a.object}-{side.b.object}, side {side.side}): choose a"
        " vantage on that side (or the other way round: way), or across_line: stop to let"
        " the line hold the camera"
    )
