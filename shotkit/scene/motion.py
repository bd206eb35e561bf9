"""Object motions over time: the object's position ``p(t)`` and velocity ``dp/dt``.

Motions translate an object; its orientation is the one of its pose unless the object
also has a turn (``shotkit.scene.orientation``). Without one the object's spatial twist
in the world is ``(dp/dt, 0)``. :class:`NodePath` is the path
of a point of an animated glTF node (``shotkit.shotfile.gltf``). Before the first time and after
the last one an object rests where the motion puts it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, Protocol

import numpy as np

from shotkit.geometry.animation import Chain
from shotkit.geometry.types import Array, Vec3

if TYPE_CHECKING:  # scipy.interpolate is imported when a spline is made (~0.4 s)
    from scipy.interpolate import CubicSpline, PPoly


class Motion(Protocol):
    """A translation over time, world frame, metres and seconds."""

    def position(self, t: float) -> Vec3: ...

    def velocity(self, t: float) -> Vec3: ...

    def positions_at(self, ts: Array) -> Array:
        """``position`` at many times ``ts`` (n,) at once: (n, 3)."""
        ...


@dataclass(frozen=True)
class Waypoints:
    """Timed waypoints ``times`` (m,) strictly increasing, ``positions`` (m, 3).

    ``interp="linear"`` moves at constant speed between waypoints; ``"smooth"`` follows a
    natural cubic spline through them (continuous velocity and acceleration). A position
    repeated at consecutive times is a hold under both: the object stands still between
    the two times, and under ``"smooth"`` the spline pieces on either side come to and
    leave it at rest (velocity 0; the acceleration may jump there). One spline through
    a hold would swing the object out and back while it should stand (0.3 m for a
    1.5 s hold before a 3 m walk).
    """

    times: Array
    positions: Array
    interp: Literal["linear", "smooth"] = "linear"
    _spline: PPoly | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=np.float64)
        pos = np.asarray(self.positions, dtype=np.float64)
        if times.ndim != 1 or pos.shape != (times.size, 3) or times.size < 2:
            raise ValueError("waypoints need at least two times and as many 3-D positions")
        if np.any(np.diff(times) <= 0.0):
            raise ValueError("waypoint times must be strictly increasing")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "positions", pos)
        if self.interp == "smooth":
            object.__setattr__(self, "_spline", _smooth_path(times, pos))

    def position(self, t: float) -> Vec3:
        tc = min(max(t, self.times[0]), self.times[-1])
        if self._spline is not None:
            return np.asarray(self._spline(tc), dtype=np.float64)
        i = int(np.searchsorted(self.times, tc, side="right")) - 1
        i = min(max(i, 0), self.times.size - 2)
        u = (tc - self.times[i]) / (self.times[i + 1] - self.times[i])
        return (1.0 - u) * self.positions[i] + u * self.positions[i + 1]

    def positions_at(self, ts: Array) -> Array:
        tc = np.clip(np.asarray(ts, dtype=np.float64), self.times[0], self.times[-1])
        if self._spline is not None:
            return np.asarray(self._spline(tc), dtype=np.float64).reshape(-1, 3)
        return np.stack([np.interp(tc, self.times, self.positions[:, k]) for k in range(3)], 1)

    def velocity(self, t: float) -> Vec3:
        if t < self.times[0] or t > self.times[-1]:
            return np.zeros(3)
        if self._spline is not None:
            return np.asarray(self._spline(t, 1), dtype=np.float64)
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        i = min(max(i, 0), self.times.size - 2)
        return (self.positions[i + 1] - self.positions[i]) / (self.times[i + 1] - self.times[i])


@dataclass(frozen=True)
class LinePath:
    """Straight line from ``start`` along unit ``direction`` at ``speed`` m/s.

    Moves from ``t_start`` for ``duration`` seconds (None: for ever).
    """

    start: Array
    direction: Array
    speed: float
    t_start: float = 0.0
    duration: float | None = None

    def __post_init__(self) -> None:
        d = np.asarray(self.direction, dtype=np.float64)
        n = float(np.linalg.norm(d))
        if n < 1e-12:
            raise ValueError("line path direction has zero length")
        object.__setattr__(self, "direction", d / n)
        object.__setattr__(self, "start", np.asarray(self.start, dtype=np.float64))

    def _elapsed(self, t: float) -> float:
        tau = max(t - self.t_start, 0.0)
        return tau if self.duration is None else min(tau, self.duration)

    def position(self, t: float) -> Vec3:
        return self.start + self.speed * self._elapsed(t) * self.direction

    def positions_at(self, ts: Array) -> Array:
        tau = np.maximum(np.asarray(ts, dtype=np.float64) - self.t_start, 0.0)
        if self.duration is not None:
            tau = np.minimum(tau, self.duration)
        return self.start + (self.speed * tau)[:, None] * self.direction

    def velocity(self, t: float) -> Vec3:
        moving = t >= self.t_start and (self.duration is None or t <= self.t_start + self.duration)
        return self.speed * self.direction if moving else np.zeros(3)


@dataclass(frozen=True)
class CirclePath:
    """Horizontal circle (world z up) of ``centre`` and ``radius`` at ``speed`` m/s.

    Starts at angle ``phase`` (radians from +x), counter-clockwise seen from above
    unless ``clockwise``.
    """

    centre: Array
    radius: float
    speed: float
    phase: float = 0.0
    clockwise: bool = False
    t_start: float = 0.0

    def _angle(self, t: float) -> float:
        sign = -1.0 if self.clockwise else 1.0
        return self.phase + sign * self.speed / self.radius * max(t - self.t_start, 0.0)

    def position(self, t: float) -> Vec3:
        a = self._angle(t)
        c = np.asarray(self.centre, dtype=np.float64)
        return c + self.radius * np.array([math.cos(a), math.sin(a), 0.0])

    def positions_at(self, ts: Array) -> Array:
        sign = -1.0 if self.clockwise else 1.0
        tau = np.maximum(np.asarray(ts, dtype=np.float64) - self.t_start, 0.0)
        a = self.phase + sign * self.speed / self.radius * tau
        ring = np.stack([np.cos(a), np.sin(a), np.zeros_like(a)], 1)
        return np.asarray(self.centre, dtype=np.float64) + self.radius * ring

    def velocity(self, t: float) -> Vec3:
        if t < self.t_start:
            return np.zeros(3)
        a = self._angle(t)
        sign = -1.0 if self.clockwise else 1.0
        return sign * self.speed * np.array([-math.sin(a), math.cos(a), 0.0])


def _cubic_spline() -> type[CubicSpline]:
    from scipy.interpolate import CubicSpline  # start-up: scipy.interpolate costs ~0.4 s

    return CubicSpline


def _smooth_path(times: Array, pos: Array) -> PPoly:
    """The piecewise cubic of ``interp: smooth`` through ``pos`` (m, 3) at ``times`` (m,):
    one natural spline when no position repeats (exactly ``CubicSpline(...,
    bc_type="natural")``), else constant over each hold and, between holds, a spline
    whose ends at a hold have velocity 0 (natural at the first and last waypoint)."""
    spline = _cubic_spline()
    hold = np.all(pos[1:] == pos[:-1], axis=1)  # (m-1,): interval i is a hold
    if not hold.any():
        return spline(times, pos, bc_type="natural")
    from scipy.interpolate import PPoly  # start-up: scipy.interpolate costs ~0.4 s

    m = times.size
    c = np.zeros((4, m - 1, 3))
    zero = np.zeros(3)
    i = 0
    while i < m - 1:
        if hold[i]:
            c[3, i] = pos[i]
            i += 1
            continue
        j = i
        while j < m - 1 and not hold[j]:
            j += 1
        ends = ((1, zero) if i > 0 else (2, zero), (1, zero) if j < m - 1 else (2, zero))
        c[:, i:j] = spline(times[i : j + 1], pos[i : j + 1], bc_type=ends).c
        i = j
    return PPoly(c, times)


#: The piecewise cubic of ``interp: smooth`` through values (m, 3) at times (m,) (holds
#: kept at rest): also the angles of a smoothly keyed turn (``scene.orientation``).
smooth_curve = _smooth_path


@dataclass(frozen=True)
class NodePath:
    """The path of a point fixed in an animated node (a glTF scene's node animation).

    ``position(t) = (base @ chain.matrices(t) @ [point, 1])[:3]``: ``chain`` the local
    transforms from the root node down (``shotkit.geometry.animation``), so that every
    ancestor's animation moves the point; ``point`` (3,) in the last node's frame;
    ``base`` (4, 4) a fixed transform on the left (the y-up to z-up change of a glTF
    world). Before the first key and after the last the point rests. The velocity is
    the central difference over ``VELOCITY_STEP`` seconds (one-sided at the ends of the
    animation, 0 outside it).
    """

    chain: Chain
    point: Array
    base: Array = field(default_factory=lambda: np.eye(4))

    #: Time step (s) of the velocity's finite difference.
    VELOCITY_STEP = 1e-6

    @property
    def start(self) -> float:
        return self.chain.start

    @property
    def end(self) -> float:
        """Time (s) after which the point is at rest."""
        return self.chain.end

    def positions_at(self, ts: Array) -> Array:
        M = self.base @ self.chain.matrices(np.asarray(ts, dtype=np.float64).reshape(-1))
        p = np.asarray(self.point, dtype=np.float64)
        return np.asarray(M[:, :3, :3] @ p + M[:, :3, 3], dtype=np.float64)

    def position(self, t: float) -> Vec3:
        return self.positions_at(np.array([t]))[0]

    def velocity(self, t: float) -> Vec3:
        t0, t1 = self.start, self.end
        if t < t0 or t > t1 or t1 <= t0:
            return np.zeros(3)
        h = self.VELOCITY_STEP
        lo, hi = max(t - h, t0), min(t + h, t1)
        p = self.positions_at(np.array([lo, hi]))
        return (p[1] - p[0]) / (hi - lo)
