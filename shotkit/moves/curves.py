"""3-D curves parameterized by time, for trajectory following.

A curve gives a point ``V(t)`` (3,) in metres and its velocity ``dV/dt`` (3,) in m/s,
``t`` in seconds. Curves have the same two methods as the object motions of
``shotkit.scene.motion`` (``position``, ``velocity``), expressed in a *local* frame:
the world, or the frame of a scene object. :class:`PlacedCurve` puts a curve in the
world, optionally attached to a (moving) object::

    V_world(t) = T_wo(t) @ V_local(t)

Every curve is at rest before its first time (at its first point) and after its last
time (at its last point): velocity zero there. At a breakpoint of a polyline the
velocity of the segment that starts there is returned.

Curves
------
PolylineCurve
    Straight segments through points, timed (``times``) or at constant speed over a
    duration (:meth:`PolylineCurve.uniform`).
SplineCurve
    A C2 cubic spline through the points (``scipy.interpolate.CubicSpline``), with
    natural, clamped (zero end velocity: ease in and out) or periodic end conditions.
CircleCurve
    A circle or arc around the local z axis, at constant angular speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, Protocol

import numpy as np

from shotkit.geometry.types import Array, Vec3
from shotkit.moves._common import point_velocity
from shotkit.scene.world import World

SplineEnds = Literal["natural", "clamped", "periodic"]


if TYPE_CHECKING:  # scipy.interpolate is imported when a spline is made (~0.4 s)
    from scipy.interpolate import CubicSpline


class Curve(Protocol):
    """A point moving along a curve in some local frame (metres, seconds)."""

    def position(self, t: float) -> Vec3:
        """``V(t)`` (3,) m."""
        ...

    def velocity(self, t: float) -> Vec3:
        """``dV/dt`` (3,) m/s."""
        ...


def _points(points: Array) -> Array:
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 2:
        raise ValueError(f"a curve needs at least two 3-D points, got shape {pts.shape}")
    return pts


def _times(times: Array, n: int) -> Array:
    ts = np.asarray(times, dtype=np.float64)
    if ts.shape != (n,):
        raise ValueError(f"need one time per point ({n}), got shape {ts.shape}")
    if np.any(np.diff(ts) <= 0.0):
        raise ValueError("curve times must be strictly increasing")
    return ts


def arc_length_times(points: Array, duration: float, start: float = 0.0) -> Array:
    """Times (m,) that run through ``points`` (m, 3) at constant speed.

    The first point is reached at ``start``, the last at ``start + duration`` (s); each
    point's time is proportional to the arc length of the polyline up to it.

    Raises
    ------
    ValueError
        If ``duration <= 0`` or two consecutive points coincide.
    """
    pts = _points(points)
    if not duration > 0.0:
        raise ValueError("duration must be positive")
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if np.any(seg <= 1e-12):
        raise ValueError("consecutive curve points coincide: cannot move at constant speed")
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    return start + duration * cum / cum[-1]


@dataclass(frozen=True)
class PolylineCurve:
    """Straight segments through ``points`` (m, 3), reached at ``times`` (m,) s.

    Constant velocity on each segment; at rest before ``times[0]`` and after
    ``times[-1]``.
    """

    times: Array
    points: Array

    def __post_init__(self) -> None:
        pts = _points(self.points)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "times", _times(self.times, pts.shape[0]))

    @classmethod
    def uniform(cls, points: Array, duration: float, start: float = 0.0) -> PolylineCurve:
        """Through ``points`` (m, 3) at constant speed, from ``start`` for ``duration`` s."""
        return cls(arc_length_times(points, duration, start), points)

    def _segment(self, t: float) -> int:
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        return min(max(i, 0), self.times.size - 2)

    def position(self, t: float) -> Vec3:
        tc = min(max(t, float(self.times[0])), float(self.times[-1]))
        i = self._segment(tc)
        u = (tc - self.times[i]) / (self.times[i + 1] - self.times[i])
        return (1.0 - u) * self.points[i] + u * self.points[i + 1]

    def velocity(self, t: float) -> Vec3:
        if t < self.times[0] or t > self.times[-1]:
            return np.zeros(3)
        i = self._segment(t)
        return (self.points[i + 1] - self.points[i]) / (self.times[i + 1] - self.times[i])


@dataclass(frozen=True)
class SplineCurve:
    """Cubic spline through ``points`` (m, 3) at ``times`` (m,) s.

    Attributes
    ----------
    times, points
        Knots; the spline passes through every point at its time.
    ends : {"natural", "clamped", "periodic"}
        End conditions: ``natural`` (zero second derivative), ``clamped`` (zero
        velocity: the move eases in and out), ``periodic`` (the last point must equal the
        first; the curve then loops for ever after ``times[0]``).
    """

    times: Array
    points: Array
    ends: SplineEnds = "natural"
    _spline: CubicSpline = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pts = _points(self.points)
        ts = _times(self.times, pts.shape[0])
        if self.ends not in ("natural", "clamped", "periodic"):
            raise ValueError(f"unknown spline ends {self.ends!r}")
        if self.ends == "periodic" and not np.allclose(pts[0], pts[-1], rtol=0.0, atol=1e-9):
            raise ValueError("a periodic spline must end at its first point")
        if self.ends == "periodic":
            pts = pts.copy()
            pts[-1] = pts[0]  # CubicSpline wants them exactly equal
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "times", ts)
        object.__setattr__(self, "_spline", _cubic_spline()(ts, pts, bc_type=self.ends))

    @classmethod
    def uniform(
        cls, points: Array, duration: float, start: float = 0.0, ends: SplineEnds = "natural"
    ) -> SplineCurve:
        """Through ``points`` from ``start`` for ``duration`` s, knots timed by chord length.

        The speed is only roughly constant (exactly so on the polyline of the points).
        """
        return cls(arc_length_times(points, duration, start), points, ends)

    def _local_time(self, t: float) -> float | None:
        """Time at which to evaluate the spline, None when at rest before the start."""
        t0, t1 = float(self.times[0]), float(self.times[-1])
        if t < t0:
            return None
        if self.ends == "periodic":
            return t0 + math.fmod(t - t0, t1 - t0)
        return t if t <= t1 else None

    def position(self, t: float) -> Vec3:
        tl = self._local_time(t)
        if tl is None:
            tl = float(self.times[0]) if t < self.times[0] else float(self.times[-1])
        return np.asarray(self._spline(tl), dtype=np.float64)

    def velocity(self, t: float) -> Vec3:
        tl = self._local_time(t)
        if tl is None:
            return np.zeros(3)
        return np.asarray(self._spline(tl, 1), dtype=np.float64)


@dataclass(frozen=True)
class CircleCurve:
    """Circle (or arc) around the local z axis through ``centre``.

    ``V(t) = centre + (r cos a(t), r sin a(t), height)`` with
    ``a(t) = start_angle + angular_speed * clamp(t - start, 0, duration)``.

    Attributes
    ----------
    centre : (3,)
        Centre of the circle (m).
    radius : float
        Radius (m), > 0.
    angular_speed : float
        rad/s; positive: counter-clockwise seen from above (from local +z).
    start_angle : float
        Angle at ``start`` (rad, from local +x toward +y).
    height : float
        Offset of the circle's plane along local z (m): a circle around an object can be
        given with centre (0, 0, 0) and the camera's height.
    start : float
        Time the motion starts (s); at rest at ``start_angle`` before.
    duration : float or None
        How long it moves (s); None: for ever. After it, at rest at the end of the arc.
    """

    centre: Array
    radius: float
    angular_speed: float
    start_angle: float = 0.0
    height: float = 0.0
    start: float = 0.0
    duration: float | None = None

    def __post_init__(self) -> None:
        c = np.asarray(self.centre, dtype=np.float64)
        if c.shape != (3,):
            raise ValueError(f"circle centre must be a 3-vector, got shape {c.shape}")
        if not self.radius > 0.0:
            raise ValueError("circle radius must be positive")
        if self.duration is not None and not self.duration > 0.0:
            raise ValueError("circle duration must be positive")
        object.__setattr__(self, "centre", c)

    @classmethod
    def arc(
        cls,
        centre: Array,
        radius: float,
        sweep: float,
        duration: float,
        start_angle: float = 0.0,
        height: float = 0.0,
        start: float = 0.0,
    ) -> CircleCurve:
        """An arc of signed angle ``sweep`` (rad) travelled in ``duration`` (s)."""
        return cls(centre, radius, sweep / duration, start_angle, height, start, duration)

    def _moving(self, t: float) -> bool:
        return t >= self.start and (self.duration is None or t <= self.start + self.duration)

    def angle(self, t: float) -> float:
        """``a(t)`` (rad)."""
        tau = max(t - self.start, 0.0)
        if self.duration is not None:
            tau = min(tau, self.duration)
        return self.start_angle + self.angular_speed * tau

    def position(self, t: float) -> Vec3:
        a = self.angle(t)
        r = self.radius
        return self.centre + np.array([r * math.cos(a), r * math.sin(a), self.height])

    def velocity(self, t: float) -> Vec3:
        if not self._moving(t):
            return np.zeros(3)
        a = self.angle(t)
        rw = self.radius * self.angular_speed
        return np.array([-rw * math.sin(a), rw * math.cos(a), 0.0])


@dataclass(frozen=True)
class PlacedCurve:
    """A curve in the world, optionally attached to a scene object.

    Attributes
    ----------
    curve : Curve
        The curve in its local frame.
    relative_to : str or None
        Object whose frame is the local frame (None: the world frame).
    axes : {"object", "world"}
        ``object``: the curve moves and turns with the object,
        ``V_w = R_wo V_l + p_wo``; ``world``: it follows only the object's origin and
        keeps the world axes, ``V_w = p_wo + V_l``.
    """

    curve: Curve
    relative_to: str | None = None
    axes: Literal["object", "world"] = "object"

    def __post_init__(self) -> None:
        if self.axes not in ("object", "world"):
            raise ValueError(f"axes must be 'object' or 'world', got {self.axes!r}")

    def at(self, world: World, t: float) -> tuple[Vec3, Vec3]:
        """``(V(t), dV/dt)`` in the world, (3,) m and (3,) m/s.

        With a moving object of spatial twist ``xi = (v, w)`` (``World.twist``):
        ``dV_w/dt = v + w x V_w + R_wo dV_l/dt`` (axes ``object``) or
        ``v + w x p_wo + dV_l/dt`` (axes ``world``).
        """
        V_l = self.curve.position(t)
        dV_l = self.curve.velocity(t)
        if self.relative_to is None:
            return V_l, dV_l
        T_wo = world.pose(self.relative_to, t)
        xi = world.twist(self.relative_to, t)
        p = T_wo[:3, 3]
        if self.axes == "object":
            R = T_wo[:3, :3]
            V = R @ V_l + p
            return V, point_velocity(xi, V) + R @ dV_l
        return p + V_l, point_velocity(xi, p) + dV_l


def _cubic_spline() -> type[CubicSpline]:
    from scipy.interpolate import CubicSpline  # start-up: scipy.interpolate costs ~0.4 s

    return CubicSpline
