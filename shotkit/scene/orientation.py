"""Object orientations over time: the turn ``R_turn(t)`` of a scene object.

An object with a turn has ``R_wo(t) = R_turn(t) @ R_pose`` (``R_pose`` the rotation of
its pose, in its parent's frame when attached): the turn is a rotation applied on the
world (parent) side, so its angular velocity ``w(t)`` (rad/s, world frame: ``dR/dt =
[w]x R``) is the object's. Its FACING is its local +x axis, ``R_wo(t) @ (1, 0, 0)``, and
its heading ``atan2`` of that in the world xy plane (``docs/guide/conventions.md``).

Kinds (each an :class:`Orientation`):

- :class:`KeyedTurn` keyed rotations: ``slerp`` (constant angular velocity between keys,
  the shorter arc) or ``smooth`` (a cubic spline on the yaw, pitch and roll angles,
  ``R = Rz(yaw) Ry(pitch) Rx(roll)``, continuous angular velocity and acceleration; a
  key repeated is a hold, left and reached at rest, as ``Waypoints``).
- :class:`NodeTurn` the rotation of an animated glTF node through its chain (the
  rotation of the polar decomposition of its world matrix), angular velocity by a
  central difference.
- :class:`HeadingTrack` a heading about world z that follows a target direction
  (:class:`TravelDirection`: the object's own horizontal motion; :class:`DirectionTo`:
  towards a point or another object) at most ``max_rate`` rad/s, on a fixed grid of
  ``step`` seconds from ``start`` (linear between grid times, so the angular velocity is
  piecewise constant); where the target gives no direction (standing still, on the
  target) the heading stays.

Before the first key (or ``start``) and after the last key a turn holds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np

from shotkit.geometry.animation import Chain
from shotkit.geometry.so3 import so3_exp, so3_log
from shotkit.geometry.types import Array, Rotation, Vec3
from shotkit.scene.motion import Motion, smooth_curve

__all__ = [
    "DirectionTo",
    "HeadingTrack",
    "KeyedTurn",
    "NodeTurn",
    "Orientation",
    "TravelDirection",
    "heading_of",
    "rz",
    "rz_many",
    "yaw_pitch_roll",
]


class Orientation(Protocol):
    """A rotation over time ``R_turn(t)`` (3, 3) and its world angular velocity (rad/s)."""

    def rotation(self, t: float) -> Rotation: ...

    def rotations_at(self, ts: Array) -> Array:
        """``rotation`` at many times ``ts`` (n,) at once: (n, 3, 3)."""
        ...

    def angular_velocity(self, t: float) -> Vec3: ...


def rz(psi: float) -> Rotation:
    """Rotation (3, 3) by ``psi`` radians about world z."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rz_many(psi: Array) -> Array:
    """Rotations (n, 3, 3) by ``psi`` (n,) radians about world z."""
    psi = np.asarray(psi, dtype=np.float64).reshape(-1)
    c, s = np.cos(psi), np.sin(psi)
    R = np.zeros((psi.size, 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


def heading_of(R: Rotation) -> float:
    """Heading (rad, from world +x towards +y) of the facing ``R @ (1, 0, 0)``."""
    return math.atan2(float(R[1, 0]), float(R[0, 0]))


def yaw_pitch_roll(R: Rotation) -> Vec3:
    """Angles (3,) radians with ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (pitch in [-pi/2, pi/2])."""
    yaw = math.atan2(float(R[1, 0]), float(R[0, 0]))
    pitch = math.asin(max(-1.0, min(1.0, -float(R[2, 0]))))
    roll = math.atan2(float(R[2, 1]), float(R[2, 2]))
    return np.array([yaw, pitch, roll])


def _ypr_matrices(a: Array) -> Array:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (n, 3, 3) of angles (n, 3)."""
    cy, sy = np.cos(a[:, 0]), np.sin(a[:, 0])
    cp, sp = np.cos(a[:, 1]), np.sin(a[:, 1])
    cr, sr = np.cos(a[:, 2]), np.sin(a[:, 2])
    R = np.empty((a.shape[0], 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    R[:, 1, 0], R[:, 1, 1], R[:, 1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    R[:, 2, 0], R[:, 2, 1], R[:, 2, 2] = -sp, cp * sr, cp * cr
    return R


@dataclass(frozen=True)
class KeyedTurn:
    """Keyed rotations: ``times`` (m,) strictly increasing, ``rotations`` (m, 3, 3).

    ``interp="slerp"``: between keys ``R_i exp(u [w_i]x)``, ``w_i = log(R_i^T R_i+1)``
    (the shorter arc), at the constant world angular velocity ``R_i w_i / dt_i``.
    ``"smooth"``: ``angles`` (m, 3) yaw, pitch, roll (rad) through a cubic spline
    (``scene.motion.smooth_curve``: natural, a key repeated a hold), ``R = Rz(yaw)
    Ry(pitch) Rx(roll)``; the angles are taken as given (yaw 0 then 270 degrees turns
    three quarters left: :meth:`from_angles`); without ``angles`` they are read from the
    rotations and unwrapped to the nearer turn.
    """

    times: Array
    rotations: Array
    interp: Literal["slerp", "smooth"] = "slerp"
    angles: Array | None = None
    _arcs: Array = field(default_factory=lambda: np.zeros((0, 3)), init=False, repr=False)
    _spline: object = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=np.float64).reshape(-1)
        Rs = np.asarray(self.rotations, dtype=np.float64).reshape(times.size, 3, 3)
        if times.size < 2 or np.any(np.diff(times) <= 0.0):
            raise ValueError("a keyed turn needs two or more strictly increasing times")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "rotations", Rs)
        arcs = np.array([so3_log(Rs[i].T @ Rs[i + 1]) for i in range(times.size - 1)])
        object.__setattr__(self, "_arcs", arcs)
        if self.interp == "smooth":
            a = self.angles
            if a is None:
                a = np.unwrap(np.array([yaw_pitch_roll(R) for R in Rs]), axis=0)
            a = np.asarray(a, dtype=np.float64).reshape(times.size, 3)
            object.__setattr__(self, "angles", a)
            object.__setattr__(self, "_spline", smooth_curve(times, a))

    @classmethod
    def from_angles(
        cls, times: Array, angles: Array, interp: Literal["slerp", "smooth"] = "slerp"
    ) -> KeyedTurn:
        """Keys of yaw, pitch, roll ``angles`` (m, 3) radians, ``Rz Ry Rx``."""
        a = np.asarray(angles, dtype=np.float64).reshape(-1, 3)
        return cls(times, _ypr_matrices(a), interp, a if interp == "smooth" else None)

    def _segment(self, tc: float) -> tuple[int, float]:
        i = int(np.searchsorted(self.times, tc, side="right")) - 1
        i = min(max(i, 0), self.times.size - 2)
        return i, (tc - self.times[i]) / (self.times[i + 1] - self.times[i])

    def rotation(self, t: float) -> Rotation:
        return self.rotations_at(np.array([t], dtype=np.float64))[0]

    def rotations_at(self, ts: Array) -> Array:
        tc = np.clip(np.asarray(ts, dtype=np.float64).reshape(-1), self.times[0], self.times[-1])
        if self._spline is not None:
            a = np.asarray(self._spline(tc), dtype=np.float64).reshape(-1, 3)  # type: ignore[operator]
            return _ypr_matrices(a)
        out = np.empty((tc.size, 3, 3))
        for k, t in enumerate(tc.tolist()):
            i, u = self._segment(t)
            out[k] = self.rotations[i] @ so3_exp(u * self._arcs[i])
        return out

    def angular_velocity(self, t: float) -> Vec3:
        if t < self.times[0] or t > self.times[-1]:
            return np.zeros(3)
        if self._spline is not None:
            a = np.asarray(self._spline(t), dtype=np.float64).reshape(3)  # type: ignore[operator]
            da = np.asarray(self._spline(t, 1), dtype=np.float64).reshape(3)  # type: ignore[operator]
            Rz = rz(float(a[0]))
            cp, sp = math.cos(float(a[1])), math.sin(float(a[1]))
            x_after_pitch = Rz @ np.array([cp, 0.0, -sp])
            return da[0] * np.array([0.0, 0.0, 1.0]) + da[1] * Rz[:, 1] + da[2] * x_after_pitch
        i, _ = self._segment(t)
        return self.rotations[i] @ self._arcs[i] / (self.times[i + 1] - self.times[i])


@dataclass(frozen=True)
class TravelDirection:
    """The horizontal direction of a motion's velocity, where its speed is at least
    ``min_speed`` m/s (the target of ``face_travel``)."""

    motion: Motion
    min_speed: float = 0.05

    def __call__(self, ts: Array) -> tuple[Array, Array]:
        """Directions (n, 2) (not normalized) and whether each is one (n,) bool."""
        v = np.array([self.motion.velocity(float(t))[:2] for t in ts]).reshape(-1, 2)
        return v, np.hypot(v[:, 0], v[:, 1]) >= self.min_speed


@dataclass
class WorldLink:
    """A place for the run-time World, set once it is built (an orientation that looks
    at another object reads that object's path through it), and the objects' anchors
    (object frame, m) by object and anchor name."""

    world: object = None
    anchors: dict[str, dict[str, tuple[float, float, float]]] = field(default_factory=dict)


@dataclass(frozen=True)
class DirectionTo:
    """The horizontal direction from object ``own``'s origin to a point: ``point`` (3,)
    fixed, or ``target``'s origin (its anchor ``anchor``) through ``link``'s World; none
    within ``min_distance`` m (the target of ``look_at``)."""

    link: WorldLink
    own: str
    point: Array | None = None
    target: str | None = None
    anchor: Array | None = None
    min_distance: float = 1e-6

    def __call__(self, ts: Array) -> tuple[Array, Array]:
        world = self.link.world
        ts = np.asarray(ts, dtype=np.float64)
        mine = world.path(self.own, ts)  # type: ignore[attr-defined]
        if self.target is None:
            goal = np.broadcast_to(np.asarray(self.point, dtype=np.float64), mine.shape)
        elif self.anchor is None:
            goal = world.path(self.target, ts)  # type: ignore[attr-defined]
        else:
            poses = world.poses(self.target, ts)  # type: ignore[attr-defined]
            goal = poses[:, :3, :3] @ self.anchor + poses[:, :3, 3]
        d = (goal - mine)[:, :2]
        return d, np.hypot(d[:, 0], d[:, 1]) >= self.min_distance


class DirectionSource(Protocol):
    def __call__(self, ts: Array) -> tuple[Array, Array]: ...


#: Grid steps of a heading track computed at once.
_CHUNK = 1024
#: Largest number of grid steps: beyond, the heading holds (an hour at 240 Hz).
MAX_TRACK_STEPS = 240 * 3600


@dataclass(frozen=True)
class HeadingTrack:
    """A heading about world z that turns towards ``direction``'s at ``max_rate`` rad/s.

    ``psi_0 = heading0`` up to ``start``; on the grid ``t_k = start + k step``,
    ``psi_k+1 = psi_k + clip(wrap(target_k - psi_k), +-max_rate step)`` where the
    direction source gives a direction at ``t_k``, else ``psi_k``; linear between grid
    times. The turn is ``Rz(psi(t) - heading0)``. The grid is computed on demand, in
    order, so a value never depends on which times were asked first.
    """

    direction: DirectionSource
    heading0: float
    max_rate: float
    start: float = 0.0
    step: float = 1.0 / 240.0
    _psi: list[Array] = field(default_factory=list, init=False, repr=False, compare=False)

    def _grid(self, t_max: float) -> Array:
        """The headings (k,) on the grid, computed at least up to ``t_max`` (bounded)."""
        need = min(math.ceil((t_max - self.start) / self.step) + 2, MAX_TRACK_STEPS)
        psi = self._psi[0] if self._psi else np.array([self.heading0])
        while psi.size < need:
            k0 = psi.size
            # the step from t_k to t_k+1 turns towards the direction at t_k
            ts = self.start + self.step * np.arange(k0 - 1, k0 - 1 + _CHUNK, dtype=np.float64)
            d, ok = self.direction(ts)
            goal = np.arctan2(d[:, 1], d[:, 0])
            cap = self.max_rate * self.step
            cur = float(psi[-1])
            out = np.empty(_CHUNK)
            for j in range(_CHUNK):
                if ok[j]:
                    delta = math.remainder(float(goal[j]) - cur, 2.0 * math.pi)
                    cur += min(max(delta, -cap), cap)
                out[j] = cur
            psi = np.concatenate([psi, out])
            self._psi[:] = [psi]
        return psi

    def headings_at(self, ts: Array) -> Array:
        """Headings (n,) rad at times ``ts`` (n,)."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        psi = self._grid(float(ts.max(initial=self.start)))
        grid = self.start + self.step * np.arange(psi.size, dtype=np.float64)
        return np.interp(ts, grid, psi)

    def rotation(self, t: float) -> Rotation:
        return rz(float(self.headings_at(np.array([t]))[0]) - self.heading0)

    def rotations_at(self, ts: Array) -> Array:
        return rz_many(self.headings_at(ts) - self.heading0)

    def angular_velocity(self, t: float) -> Vec3:
        out = np.zeros(3)
        if t < self.start:
            return out
        psi = self._grid(t)
        k = int((t - self.start) // self.step)
        if k + 1 < psi.size:
            out[2] = (psi[k + 1] - psi[k]) / self.step
        return out


def polar_rotations(L: Array) -> Array:
    """Rotations (n, 3, 3) of the polar decompositions of ``L`` (n, 3, 3); a mirroring
    ``L`` (det < 0) gives the rotation of ``L diag(1, 1, -1)`` (as ``shotfile.gltf``)."""
    U, _, Vt = np.linalg.svd(L)
    R = U @ Vt
    flip = np.linalg.det(R) < 0.0
    if flip.any():
        U = U.copy()
        U[flip, :, -1] *= -1.0
        R = U @ Vt
    return np.asarray(R)


@dataclass(frozen=True)
class NodeTurn:
    """The turn of an object on an animated glTF node.

    ``R_wo(t) = polar(base @ chain.matrices(t)[:3, :3]) @ axes`` (``base`` (3, 3): the
    y-up to z-up change), as a turn on the pose's ``R_pose`` (3, 3): ``R_turn(t) =
    R_wo(t) R_pose^T``. The angular velocity is the central difference
    over ``VELOCITY_STEP`` seconds (one-sided at the animation's ends, 0 outside it)."""

    chain: Chain
    base: Array
    axes: Array
    R_pose: Array

    #: Time step (s) of the angular velocity's finite difference.
    VELOCITY_STEP = 1e-6

    def rotations_at(self, ts: Array) -> Array:
        M = self.chain.matrices(np.asarray(ts, dtype=np.float64).reshape(-1))
        return np.asarray(polar_rotations(self.base @ M[:, :3, :3]) @ self.axes @ self.R_pose.T)

    def rotation(self, t: float) -> Rotation:
        return self.rotations_at(np.array([t]))[0]

    def angular_velocity(self, t: float) -> Vec3:
        t0, t1 = self.chain.start, self.chain.end
        if t < t0 or t > t1 or t1 <= t0:
            return np.zeros(3)
        h = self.VELOCITY_STEP
        lo, hi = max(t - h, t0), min(t + h, t1)
        R = self.rotations_at(np.array([lo, hi]))
        return np.asarray(so3_log(R[1] @ R[0].T) / (hi - lo))
