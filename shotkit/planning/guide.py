"""The planning pre-pass of ``follow_plan``: a guide path that keeps a target in sight.

Every motion of the scene is a known function of time, so the camera's whole path can
be chosen before it moves. The search is a dynamic programme (Viterbi) over time layers
``tau_k = k * step`` (s) and candidate camera positions on rings around the target point
``p(tau)``: ``rings`` distances ``distance * (1 + tolerance * u)``, ``u`` evenly in
[-1, 1], times ``angles`` directions, all at the camera ``height`` (world z, m). The
first layer is the camera's start, alone.

Node cost of a candidate ``c`` at ``tau`` (dimensionless)::

    W_SIGHT * blocked(c, tau) + W_DISTANCE * ((r - distance) / distance)^2
        + W_CLEAR * (1 + (clearance - clr) / clearance)   if clr < clearance

``blocked`` is the fraction of the sight lines from ``c`` to a 3 x 3 x 3 lattice of the
target's bound that cross an obstacle's world box grown by ``sight_margin``; ``clr`` is
the distance from ``c`` to the nearest obstacle box (boxes are the world-axis bounds of
the shapes: never smaller than the shape, so clearances are under-estimated and sight
lines over-blocked: the plan errs on the safe side). Moving obstacles are placed at
``tau``. With a preferred ``bearing`` (behind or ahead of the walking target) a
candidate pays ``W_BEARING * (1 - cos a) / 2`` for its angle ``a`` off that side. Edge
cost between consecutive layers: ``W_MOVE * |dO|^2 / dtau`` for the change ``dO`` of the
camera's offset from the target (m): it pays for orbiting and for changes of distance,
not for following; a world step faster than ``max_speed`` costs ``W_CLEAR``. All costs
are finite: the programme always returns a path, and the checks of the smoothed guide
say where it is not clear.

The chosen positions (world x-y) are smoothed by a penalized cubic spline
(``scipy.interpolate.make_smoothing_spline``, which minimizes
``sum w_k |c_k - g(tau_k)|^2 + lam * int |g''|^2``, the acceleration): ``lam`` is the
smallest of a fixed ladder whose guide stays under ``max_accel`` (else the one of least
acceleration among those still within ``tolerance * distance / 2`` of the search).
Where the smoothed guide loses a sight line or clearance that the search
had, the layers there are weighted up and the fit repeated. The guide leaves the start
at rest, blended in over ``ease_in`` seconds with a smootherstep (C2). The result is
sampled about every :data:`DENSE_STEP` s and interpolated by a C2 spline
(:class:`~shotkit.moves.curves.SplineCurve`).

The target is a :class:`GuideTarget`: :class:`OneTarget` (the above),
:class:`DialogueTarget` (rings round the subject, sight lines to both characters, only
candidates on the kept side of the line of interest) or :class:`GroupTarget` (rings round
the centroid at a distance that follows the group's spread). With
``GuideOptions.height_offset`` the rings follow the target's height plus that offset.
Occluders (``plan_guide_for(..., occluders=...)``) block sight lines but do not count
for the clearance. :func:`clear_position_exists` is the candidate scan alone, at given
times: whether a clear camera position existed.

Everything is deterministic numpy (no randomness).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from shotkit.geometry.types import Array, Vec3
from shotkit.moves.curves import SplineCurve
from shotkit.scene.motion import CirclePath, LinePath, NodePath, Waypoints
from shotkit.scene.world import World
from shotkit.shotfile.planning import DENSE_STEP

__all__ = [
    "DENSE_STEP",
    "DialogueTarget",
    "GroupTarget",
    "Guide",
    "GuideOptions",
    "GuideTarget",
    "ObstacleBoxes",
    "OneTarget",
    "clear_position_exists",
    "motion_end",
    "plan_guide",
    "plan_guide_for",
    "sight_and_clearance",
    "target_lattice",
]

#: Weights of the node and edge costs (see the module docstring).
W_SIGHT = 50.0
W_DISTANCE = 4.0
W_MOVE = 1.0
W_CLEAR = 1.0e4
W_BEARING = 2.0
#: The smoothing ladder: ``lam`` values tried, smallest first (s^3 scale of the penalty).
LAMBDAS = tuple(float(x) for x in 10.0 ** np.arange(-4.0, 3.01, 0.25))
#: Rounds of re-weighting where the smoothed guide is blocked or too close.
REFITS = 6


@dataclass(frozen=True)
class GuideOptions:
    """What the pre-pass searches (the fields of ``follow_plan``, resolved).

    Attributes
    ----------
    distance : float
        Set horizontal camera-target distance (m).
    height : float
        Camera height (world z, m).
    horizon : float
        Planned time (s) from t = 0.
    tolerance : float
        Rings span ``distance * (1 +- tolerance)``.
    clearance : float
        Distance to every obstacle box the plan keeps (m).
    sight_margin : float
        Growth of the obstacle boxes for the sight-line test (m).
    step : float
        Time between layers (s).
    angles, rings : int
        Candidate directions and distances.
    max_speed : float
        World speed bound of the search (m/s).
    max_accel : float
        Acceleration bound of the smoothed guide (m/s^2).
    ease_in : float
        Blend-in time from the resting start (s); 0: none.
    bearing : {"any", "behind", "ahead"}
        Preferred side of the target, along its walking direction.
    height_offset : float or None
        None: the rings are at ``height``; else at the target point's height plus this
        (m): the camera keeps its start's height above the target.
    """

    distance: float
    height: float
    horizon: float
    tolerance: float = 0.25
    clearance: float = 0.5
    sight_margin: float = 0.15
    step: float = 0.25
    angles: int = 72
    rings: int = 5
    max_speed: float = 2.0
    max_accel: float = 1.0
    ease_in: float = 1.5
    bearing: Literal["any", "behind", "ahead"] = "any"
    height_offset: float | None = None


@dataclass(frozen=True)
class ObstacleBoxes:
    """World-axis boxes bounding obstacles, placed at any time.

    Attributes
    ----------
    names : tuple of str
    offset : (m, 3)
        Box centre minus object origin (world axes, m; constant: motions translate).
    half : (m, 3)
        Half sides (m).
    """

    world: World
    names: tuple[str, ...]
    offset: Array
    half: Array

    @classmethod
    def of(cls, world: World, names: Sequence[str]) -> ObstacleBoxes:
        """The boxes of ``names`` (their shapes' bounds, turned into world axes)."""
        offs, halves = [], []
        for n in names:
            b = world.obj(n).shape.bounds()
            T = world.pose(n, 0.0)
            R = T[:3, :3]
            offs.append(R @ b.centre)
            halves.append(np.full(3, b.half[0]) if b.sphere else np.abs(R) @ b.half)
        m = len(names)
        return cls(
            world,
            tuple(names),
            np.array(offs, dtype=np.float64).reshape(m, 3),
            np.array(halves, dtype=np.float64).reshape(m, 3),
        )

    def centres(self, ts: Array) -> Array:
        """Box centres (k, m, 3) at the times ``ts`` (k,) s."""
        ts = np.asarray(ts, dtype=np.float64)
        out = np.empty((ts.size, len(self.names), 3))
        for j, n in enumerate(self.names):
            out[:, j] = self.world.path(n, ts) + self.offset[j]
        return out


def target_lattice(world: World, name: str) -> Array:
    """Points (27, 3) of the target's bound, object frame: a 3 x 3 x 3 lattice.

    The box bound's corners are pulled in to 80 % horizontally and 90 % vertically (a
    cylinder's bound box has its corners outside the cylinder).
    """
    b = world.obj(name).shape.bounds()
    half = np.full(3, b.half[0]) if b.sphere else np.asarray(b.half, dtype=np.float64)
    u = np.array([-1.0, 0.0, 1.0])
    g = np.stack(np.meshgrid(u, u, u, indexing="ij"), -1).reshape(-1, 3)
    return np.asarray(b.centre) + g * half * np.array([0.8, 0.8, 0.9])


def sight_and_clearance(
    cams: Array,
    points: Array,
    centres: Array,
    half: Array,
    margin: float,
    solid: NDArray[np.bool_] | None = None,
) -> tuple[Array, Array]:
    """Blocked fraction of the sight lines and the clearance of camera positions.

    Parameters
    ----------
    cams : (n, 3)
        Camera centres (world, m).
    points : (l, 3)
        Target points the sight lines end at (world, m).
    centres, half : (m, 3)
        Obstacle boxes (world axes, m).
    margin : float
        Growth of the boxes for the sight lines (m).
    solid : (m,) bool, optional
        The boxes the clearance is measured to (obstacles); the others (occluders) only
        block sight lines. None: every box.

    Returns
    -------
    blocked : (n,)
        Fraction of the ``l`` segments camera -> point that cross a grown box.
    clearance : (n,)
        Distance (m) from each camera to the nearest solid box, negative inside;
        ``inf`` without solid boxes.
    """
    n = cams.shape[0]
    if centres.shape[0] == 0:
        return np.zeros(n), np.full(n, np.inf)
    q = cams[:, None, :] - centres[None]  # (n, m, 3)
    if solid is None:
        out = np.abs(q) - half[None]
        outside = np.sqrt((np.maximum(out, 0.0) ** 2).sum(-1))
        clr = np.where(out.max(-1) > 0.0, outside, out.max(-1)).min(1)
    elif solid.any():
        out = np.abs(q[:, solid]) - half[solid][None]
        outside = np.sqrt((np.maximum(out, 0.0) ** 2).sum(-1))
        clr = np.where(out.max(-1) > 0.0, outside, out.max(-1)).min(1)
    else:
        clr = np.full(n, np.inf)
    d = points[None, :, None, :] - cams[:, None, None, :]  # (n, l, 1, 3)
    d = np.where(np.abs(d) < 1e-12, 1e-12, d)
    inv = 1.0 / d
    p0 = q[:, None, :, :]  # (n, 1, m, 3)
    h = half[None, None] + margin
    t1 = (-h - p0) * inv
    t2 = (h - p0) * inv
    t_in = np.minimum(t1, t2).max(-1)
    t_out = np.maximum(t1, t2).min(-1)
    hit = (t_in <= t_out) & (t_out > 0.0) & (t_in < 1.0)  # (n, l, m)
    return hit.any(-1).mean(-1), clr


def motion_end(world: World, name: str) -> float | None:
    """Time (s) after which object ``name`` (and every parent) is at rest; None: never.

    0 for an object that never moves.
    """
    end = 0.0
    obj: str | None = name
    while obj is not None:
        o = world.obj(obj)
        m = o.motion
        if isinstance(m, Waypoints):
            end = max(end, float(m.times[-1]))
        elif isinstance(m, LinePath):
            if m.duration is None and m.speed != 0.0:
                return None
            end = max(end, m.t_start + (m.duration or 0.0))
        elif isinstance(m, CirclePath):
            return None
        elif isinstance(m, NodePath):
            end = max(end, m.end)
        elif m is not None:  # pragma: no cover - every motion kind is listed above
            return None
        obj = o.attached_to
    return end


@dataclass(frozen=True)
class Guide:
    """The planned guide path and the facts of its planning.

    Attributes
    ----------
    curve : SplineCurve
        The guide ``g(t)`` in the world (m, s), at rest after the horizon.
    times : (K,)
        Plan layers (s).
    layer_points : (K, 3)
        The programme's chosen positions (world, m; the start first).
    dense_times : (D,)
        Samples of the smoothed guide (s), evenly from 0 to the horizon, about every
        :data:`DENSE_STEP`.
    dense_points : (D, 3)
        The guide at ``dense_times`` (world, m).
    arc : (D,)
        Arc length of the guide from its start to each sample (m).
    lam : float
        Smoothing weight chosen.
    max_accel : float
        Largest acceleration of the guide (m/s^2, finite differences of the samples).
    blocked_samples : int
        Dense samples whose sight lines are partly blocked.
    min_clearance : float
        Smallest planned clearance along the guide (m, to the obstacle boxes; ``inf``
        without one).
    """

    curve: SplineCurve
    times: Array
    layer_points: Array
    dense_times: Array
    dense_points: Array
    arc: Array
    lam: float
    max_accel: float
    blocked_samples: int
    min_clearance: float

    def report(self) -> dict[str, float | int | None]:
        """The facts of the plan, for ``summary.json`` (``min_clearance`` None where
        nothing was kept clear of: only occluders, which block no camera)."""
        return {
            "layers": int(self.times.size),
            "lam": self.lam,
            "max_accel": self.max_accel,
            "blocked_samples": self.blocked_samples,
            "min_clearance": self.min_clearance if math.isfinite(self.min_clearance) else None,
            "length": float(self.arc[-1]),
        }


class GuideTarget(Protocol):
    """What the pre-pass keeps in sight and at a distance (world frame, m; times s)."""

    def point(self, ts: Array) -> Array:
        """The point the rings are centred on (k, 3) at ``ts`` (k,)."""
        ...

    def origin(self, ts: Array) -> Array:
        """Centre (k, 3) of the region the obstacle boxes are looked for around."""
        ...

    def lattice(self, ts: Array) -> Array:
        """Points (k, l, 3) the sight lines end at."""
        ...

    def velocity(self, ts: Array) -> Array:
        """Velocity (k, 3) m/s of the point at ``ts``."""
        ...

    def distance(self, ts: Array, d0: float) -> Array:
        """Set horizontal camera distance (k,) m, from the set distance ``d0``."""
        ...

    def admissible(self, cams: Array, ts: Array) -> Array:
        """Which candidates (k, n, 3) may be chosen at ``ts`` (k,): (k, n) bool."""
        ...


class OneTarget:
    """One object's point: the rings centre on it, the sight lines end at its bound's
    lattice (:func:`target_lattice`), or at the lattice of ``seen`` (another object,
    e.g. the visible body an invisible framing sphere is attached to)."""

    def __init__(self, world: World, name: str, anchor: Vec3, seen: str | None = None) -> None:
        self.world, self.name = world, name
        R = world.pose(name, 0.0)[:3, :3]
        self.anchor = R @ np.asarray(anchor, dtype=np.float64)
        if seen is None or seen == name:
            self.lat = target_lattice(world, name) @ R.T
        else:  # the other object's lattice, relative to this one's origin (motions translate)
            Rs = world.pose(seen, 0.0)[:3, :3]
            shift = world.pose(seen, 0.0)[:3, 3] - world.pose(name, 0.0)[:3, 3]
            self.lat = target_lattice(world, seen) @ Rs.T + shift

    def point(self, ts: Array) -> Array:
        return self.world.path(self.name, ts) + self.anchor

    def origin(self, ts: Array) -> Array:
        return self.world.path(self.name, ts)

    def velocity(self, ts: Array) -> Array:
        return np.array([self.world.velocity(self.name, float(t)) for t in ts]).reshape(-1, 3)

    def lattice(self, ts: Array) -> Array:
        return self.world.path(self.name, ts)[:, None, :] + self.lat[None]

    def distance(self, ts: Array, d0: float) -> Array:
        return np.full(np.asarray(ts).shape[0], d0)

    def admissible(self, cams: Array, ts: Array) -> Array:
        return np.ones(cams.shape[:2], dtype=bool)


class _Union:
    """Sight-line lattice: the union of several targets' lattices."""

    members: tuple[OneTarget, ...]

    def lattice(self, ts: Array) -> Array:
        return np.concatenate([m.lattice(ts) for m in self.members], axis=1)


class DialogueTarget(_Union):
    """A dialogue across a line of interest (``keep_side``, external/internal views).

    The rings centre on the subject; the sight lines end at both characters' lattices;
    a candidate is admissible on the kept side of the line's vertical plane, at least
    ``margin`` from it, and no nearer than ``0.9 r0`` to the other character (``r0``:
    the given distance; an over-the-shoulder start passes the start's own horizontal
    distance to the other, so that the view it frames stays admissible).

    Parameters
    ----------
    subject, other : OneTarget
    side : {"left", "right"}
        Seen from above walking from the subject to the other: left is ``z x (B - A)``.
    margin : float
        Distance from the plane kept free (m).
    """

    def __init__(
        self, subject: OneTarget, other: OneTarget, side: str, margin: float, r0: float
    ) -> None:
        self.subject, self.other = subject, other
        self.members = (subject, other)
        self.sign = 1.0 if side == "left" else -1.0
        self.margin, self.r0 = margin, r0

    def point(self, ts: Array) -> Array:
        return self.subject.point(ts)

    def origin(self, ts: Array) -> Array:
        return self.subject.origin(ts)

    def velocity(self, ts: Array) -> Array:
        return self.subject.velocity(ts)

    def distance(self, ts: Array, d0: float) -> Array:
        return self.subject.distance(ts, d0)

    def side_distance(self, cams: Array, ts: Array) -> Array:
        """Signed horizontal distance (k, n) m of cameras (k, n, 3) from the line's
        vertical plane, positive on the kept side."""
        a, b = self.subject.point(ts), self.other.point(ts)
        d = b[:, :2] - a[:, :2]
        nrm = (
            np.stack([-d[:, 1], d[:, 0]], 1) / np.maximum(np.linalg.norm(d, axis=1), 1e-9)[:, None]
        )
        rel = cams[..., :2] - a[:, None, :2]
        return self.sign * np.einsum("knj,kj->kn", rel, nrm)

    def admissible(self, cams: Array, ts: Array) -> Array:
        b = self.other.point(ts)
        near = np.linalg.norm(cams[..., :2] - b[:, None, :2], axis=-1) < 0.9 * self.r0
        return (self.side_distance(cams, ts) >= self.margin) & ~near


class GroupTarget(_Union):
    """A group of targets: the rings centre on their centroid, the sight lines end at
    every member's lattice, and the set distance follows the group's horizontal spread
    (``d0 * spread(t) / spread(0)``, the RMS distance of the members from the centroid),
    clamped to ``limits`` (m) when given."""

    def __init__(
        self, members: Sequence[OneTarget], limits: tuple[float, float] | None = None
    ) -> None:
        self.members = tuple(members)
        self.limits = limits

    def point(self, ts: Array) -> Array:
        return np.mean([m.point(ts) for m in self.members], axis=0)

    def origin(self, ts: Array) -> Array:
        return self.point(ts)

    def velocity(self, ts: Array) -> Array:
        return np.mean([m.velocity(ts) for m in self.members], axis=0)

    def spread(self, ts: Array) -> Array:
        """RMS horizontal distance (k,) m of the members' points from their centroid."""
        pts = np.stack([m.point(ts) for m in self.members], 1)  # (k, g, 3)
        c = pts.mean(1, keepdims=True)
        return np.sqrt(((pts - c)[..., :2] ** 2).sum(-1).mean(1))

    def distance(self, ts: Array, d0: float) -> Array:
        s0 = float(self.spread(np.zeros(1))[0])
        if s0 < 1e-6:
            d = np.full(np.asarray(ts).shape[0], d0)
        else:
            d = d0 * self.spread(ts) / s0
        if self.limits is not None:
            d = np.clip(d, *self.limits)
        return np.asarray(d, dtype=np.float64)

    def admissible(self, cams: Array, ts: Array) -> Array:
        return np.ones(cams.shape[:2], dtype=bool)


class _Scene:
    """Target and obstacles sampled at given times."""

    def __init__(
        self,
        target: GuideTarget,
        boxes: ObstacleBoxes,
        margin: float,
        solid: NDArray[np.bool_] | None,
    ) -> None:
        self.target, self.boxes, self.margin = target, boxes, margin
        self.solid = solid

    def point(self, ts: Array) -> Array:
        """Target point (k, 3) at ``ts``."""
        return self.target.point(ts)

    def evaluate(self, cams: Array, ts: Array) -> tuple[Array, Array]:
        """Blocked fraction and clearance of cameras (k, n, 3) at ``ts`` (k,): (k, n) each."""
        origins = self.target.origin(ts)
        lattice = self.target.lattice(ts)
        centres = self.boxes.centres(ts)
        blocked = np.empty(cams.shape[:2])
        clr = np.empty(cams.shape[:2])
        reach = np.linalg.norm(cams - origins[:, None], axis=-1).max(1)  # (k,)
        reach = np.maximum(reach, np.linalg.norm(lattice - origins[:, None], axis=-1).max(1))
        for k in range(ts.size):
            # only boxes that a camera or a sight line of this layer can touch
            gap = np.abs(centres[k] - origins[k]) - self.boxes.half
            near = np.sqrt((np.maximum(gap, 0.0) ** 2).sum(-1)) < reach[k] + 2.0 * self.margin
            solid = None if self.solid is None else self.solid[near]
            blocked[k], c = sight_and_clearance(
                cams[k],
                lattice[k],
                centres[k][near],
                self.boxes.half[near],
                self.margin,
                solid,
            )
            any_solid = near.any() if self.solid is None else (near & self.solid).any()
            clr[k] = c if any_solid else np.full(cams.shape[1], np.inf)
        return blocked, clr


def _node_cost(
    blocked: Array, clr: Array, radius: Array, distance: Array | float, opts: GuideOptions
) -> Array:
    close = clr < opts.clearance
    cost = W_SIGHT * blocked + W_DISTANCE * ((radius - distance) / distance) ** 2
    return cost + np.where(
        close,
        W_CLEAR * (1.0 + (opts.clearance - np.minimum(clr, opts.clearance)) / opts.clearance),
        0.0,
    )


def _bearing_cost(scene: _Scene, ts: Array, dirs: Array, bearing: str) -> Array:
    """``W_BEARING * (1 - cos a) / 2`` (k, n): ``a`` the angle between each candidate's
    direction from the target ``dirs`` (n, 2) and the preferred one (behind: against the
    target's horizontal velocity; ahead: along it), scaled down below 0.2 m/s."""
    v = scene.target.velocity(ts)[:, :2]
    speed = np.linalg.norm(v, axis=1)
    u = v / np.maximum(speed, 1e-9)[:, None] * (-1.0 if bearing == "behind" else 1.0)
    cos = u @ dirs.T
    return W_BEARING * np.minimum(speed / 0.2, 1.0)[:, None] * (1.0 - cos) / 2.0


def _rings(opts: GuideOptions, d: Array) -> tuple[Array, Array]:
    """Candidate offsets from the target (k, n, 2) m and their radii (k, n), for the set
    distances ``d`` (k,) of the layers (``rings`` radii times ``angles`` directions)."""
    u = np.linspace(-1.0, 1.0, opts.rings) if opts.rings > 1 else np.zeros(1)
    a = 2.0 * math.pi * np.arange(opts.angles) / opts.angles
    ca, sa = np.tile(np.cos(a), opts.rings), np.tile(np.sin(a), opts.rings)
    k = d.shape[0]
    offs = np.empty((k, opts.rings * opts.angles, 2))
    rs = np.empty((k, opts.rings * opts.angles))
    for i in range(k):
        radii = float(d[i]) * (1.0 + opts.tolerance * u)
        r = np.repeat(radii, opts.angles)
        offs[i] = np.stack([r * ca, r * sa], 1)
        rs[i] = r
    return offs, rs


def _heights(scene: _Scene, ts: Array, opts: GuideOptions) -> Array:
    """Camera heights (k,) world z m of the rings at ``ts`` (k,)."""
    if opts.height_offset is None:
        return np.full(ts.shape[0], opts.height)
    return scene.point(ts)[:, 2] + opts.height_offset


def _search(scene: _Scene, start: Vec3, taus: Array, opts: GuideOptions) -> Array:
    """The programme's camera positions (K, 3), the start at ``taus[0] = 0``."""
    d = scene.target.distance(taus[1:], opts.distance)
    offs, rs = _rings(opts, d)
    constant = bool(np.all(d == d[0]))
    n = offs.shape[1]
    p = scene.point(taus)
    cams = np.empty((taus.size - 1, n, 3))
    cams[..., :2] = p[1:, None, :2] + offs
    cams[..., 2] = _heights(scene, taus[1:], opts)[:, None]
    blocked, clr = scene.evaluate(cams, taus[1:])
    node = _node_cost(blocked, clr, rs, d[:, None], opts)
    node = node + np.where(scene.target.admissible(cams, taus[1:]), 0.0, W_CLEAR)
    if opts.bearing != "any":
        # every layer has the same directions (only the radii follow the distance)
        node = node + _bearing_cost(scene, taus[1:], offs[0] / rs[0][:, None], opts.bearing)
    off = offs[0]
    d_off = off[None, :, :] - off[:, None, :]  # (n, n, 2): from i to j
    rel = (d_off**2).sum(-1)
    # layer 1 from the start
    dt = taus[1] - taus[0]
    o0 = start[:2] - p[0, :2]
    step0 = cams[0, :, :2] - start[:2]
    acc = W_MOVE * ((off - o0) ** 2).sum(-1) / dt + node[0]
    acc = acc + np.where(np.linalg.norm(step0, axis=1) > opts.max_speed * dt, W_CLEAR, 0.0)
    back = np.zeros((taus.size - 1, n), dtype=np.int64)
    for k in range(1, taus.size - 1):
        if not constant:
            d_off = offs[k][None, :, :] - offs[k - 1][:, None, :]
            rel = (d_off**2).sum(-1)
        dt = taus[k + 1] - taus[k]
        move = p[k + 1, :2] - p[k, :2]
        world_step = np.linalg.norm(d_off + move, axis=-1)
        edge = W_MOVE * rel / dt + np.where(world_step > opts.max_speed * dt, W_CLEAR, 0.0)
        total = acc[:, None] + edge
        back[k] = np.argmin(total, axis=0)
        acc = total[back[k], np.arange(n)] + node[k]
    path = np.empty(taus.size, dtype=np.int64)
    path[-1] = int(np.argmin(acc))
    for k in range(taus.size - 2, 0, -1):
        path[k] = back[k, path[k + 1]]
    out = np.empty((taus.size, 3))
    out[0] = start
    out[1:] = cams[np.arange(taus.size - 1), path[1:]]
    return out


def _smootherstep(x: Array) -> Array:
    """``6x^5 - 15x^4 + 10x^3`` on [0, 1], clamped: C2, flat (zero slope and curvature)
    at both ends, so the blend adds no acceleration step."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def _guide_points(
    taus: Array,
    points: Array,
    weights: Array,
    lam: float,
    start: Vec3,
    ts: Array,
    opts: GuideOptions,
    z: Array | float,
) -> Array:
    """The smoothed, eased-in guide (D, 3) at ``ts``, from the layer points (K, 3), at
    the heights ``z`` (D,) or one height."""
    from scipy.interpolate import make_smoothing_spline  # start-up: scipy.interpolate ~0.4 s

    g = np.empty((ts.size, 3))
    for c in range(2):
        g[:, c] = make_smoothing_spline(taus, points[:, c], w=weights, lam=lam)(ts)
    g[:, 2] = z
    if opts.ease_in > 0.0:
        b = _smootherstep(ts / opts.ease_in)[:, None]
        g = start + b * (g - start)
    return g


def _fit(
    taus: Array,
    points: Array,
    weights: Array,
    start: Vec3,
    ts: Array,
    opts: GuideOptions,
    z: Array | float,
) -> tuple[float, Array, float]:
    """``(lam, guide (D, 3), its largest acceleration m/s^2)``.

    The smallest ``lam`` of :data:`LAMBDAS` whose guide is under ``max_accel``. If none
    is, the one of least acceleration among those that stay within
    ``tolerance * distance / 2`` of every layer point after the ease-in (a stiff
    enough spline stops following the search at all: it is then no smoother a path,
    only a worse one).
    """
    best: tuple[float, Array, float] | None = None
    h = float(ts[1] - ts[0])
    k = np.rint(taus / h).astype(np.int64)  # the dense sample of each layer
    late = taus >= opts.ease_in
    max_dev = 0.5 * opts.tolerance * opts.distance
    for lam in LAMBDAS:
        g = _guide_points(taus, points, weights, lam, start, ts, opts, z)
        acc = float((np.linalg.norm(np.diff(g, 2, axis=0), axis=1) / h**2).max())
        if acc <= opts.max_accel:
            return lam, g, acc
        dev = np.linalg.norm(g[k[late], :2] - points[late, :2], axis=1)
        if best is None or (acc < best[2] and (dev.size == 0 or dev.max() <= max_dev)):
            best = (lam, g, acc)
    assert best is not None
    return best


def plan_guide(
    world: World,
    target: str,
    anchor: Vec3,
    obstacles: Sequence[str],
    start: Vec3,
    opts: GuideOptions,
) -> Guide:
    """Plan the guide path of ``follow_plan`` around one target (see the module docstring).

    Parameters
    ----------
    world : World
    target : str
        The object followed.
    anchor : (3,)
        The point followed, in the target's frame (m).
    obstacles : sequence of str
        Objects that block sight lines and must be kept clear of.
    start : (3,)
        Camera centre at t = 0 (world, m).
    opts : GuideOptions

    Returns
    -------
    Guide
    """
    gt = OneTarget(world, target, np.asarray(anchor, dtype=np.float64))
    return plan_guide_for(world, gt, obstacles, start, opts)


def _scene(
    world: World,
    target: GuideTarget,
    obstacles: Sequence[str],
    occluders: Sequence[str],
    margin: float,
) -> _Scene:
    """The pre-pass's scene: sight lines against obstacles and occluders, clearance
    against the obstacles only."""
    extra = [n for n in occluders if n not in obstacles]
    boxes = ObstacleBoxes.of(world, [*obstacles, *extra])
    solid = None if not extra else np.arange(len(boxes.names)) < len(obstacles)
    return _Scene(target, boxes, margin, solid)


def plan_guide_for(
    world: World,
    target: GuideTarget,
    obstacles: Sequence[str],
    start: Vec3,
    opts: GuideOptions,
    occluders: Sequence[str] = (),
) -> Guide:
    """Plan a guide path that keeps ``target`` in sight (see the module docstring).

    Parameters
    ----------
    world : World
    target : GuideTarget
        One target, a dialogue or a group.
    obstacles : sequence of str
        Objects that block sight lines and must be kept clear of.
    start : (3,)
        Camera centre at t = 0 (world, m).
    opts : GuideOptions
    occluders : sequence of str
        Objects that only block sight lines (those not among ``obstacles``).

    Returns
    -------
    Guide
    """
    start = np.asarray(start, dtype=np.float64)
    scene = _scene(world, target, obstacles, occluders, opts.sight_margin)
    n_layers = max(math.ceil(opts.horizon / opts.step - 1e-9), 1)
    taus = np.minimum(np.arange(n_layers + 1) * opts.step, opts.horizon)
    layer_points = _search(scene, start, taus, opts)
    n_dense = max(math.ceil(opts.horizon / DENSE_STEP - 1e-9), 2)
    ts = np.linspace(0.0, opts.horizon, n_dense + 1)
    z: Array | float = opts.height if opts.height_offset is None else _heights(scene, ts, opts)
    weights = np.ones(taus.size)
    weights[0] = 1e3  # the guide starts at the camera
    # what the search itself could not avoid, between layers: not the smoothing's fault
    b_layer, c_layer = scene.evaluate(layer_points[:, None, :], taus)
    b_allowed = np.interp(ts, taus, b_layer[:, 0])
    c_allowed = (
        np.minimum(np.interp(ts, taus, c_layer[:, 0]), opts.clearance) - 0.5 * opts.clearance
    )
    for _ in range(REFITS + 1):
        lam, g, acc = _fit(taus, layer_points, weights, start, ts, opts, z)
        blocked, clr = scene.evaluate(g[:, None, :], ts)
        bad = (blocked[:, 0] > b_allowed + 1e-9) | (clr[:, 0] < c_allowed)
        if not bad.any():
            break
        # weight up the layers near the bad samples: the fit keeps closer to the search
        near = np.abs(taus[:, None] - ts[bad][None, :]).min(1) <= opts.step
        weights = np.where(near, weights * 10.0, weights)
    curve = SplineCurve(ts, g, "natural")
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(g, axis=0), axis=1))])
    return Guide(
        curve=curve,
        times=taus,
        layer_points=layer_points,
        dense_times=ts,
        dense_points=g,
        arc=arc,
        lam=lam,
        max_accel=acc,
        blocked_samples=int(np.count_nonzero(blocked[:, 0] > 0.0)),
        min_clearance=float(clr[:, 0].min()),
    )


def clear_position_exists(
    world: World,
    target: GuideTarget,
    obstacles: Sequence[str],
    ts: Array,
    opts: GuideOptions,
    occluders: Sequence[str] = (),
) -> Array:
    """Whether a camera position with a clear sight line existed at each time.

    The pre-pass's candidate scan at ``ts`` (k,) s alone (no path, no speed bound): the
    rings of ``opts`` around the target, at least ``opts.clearance`` from every obstacle
    box, admissible, with none of the sight lines blocked.

    Returns
    -------
    (k,) bool
    """
    ts = np.asarray(ts, dtype=np.float64).reshape(-1)
    if ts.size == 0:
        return np.zeros(0, dtype=bool)
    scene = _scene(world, target, obstacles, occluders, opts.sight_margin)
    offs, _ = _rings(opts, target.distance(ts, opts.distance))
    cams = np.empty((ts.size, offs.shape[1], 3))
    cams[..., :2] = scene.point(ts)[:, None, :2] + offs
    cams[..., 2] = _heights(scene, ts, opts)[:, None]
    blocked, clr = scene.evaluate(cams, ts)
    ok = (blocked == 0.0) & (clr >= opts.clearance) & target.admissible(cams, ts)
    return np.asarray(ok.any(1), dtype=bool)
