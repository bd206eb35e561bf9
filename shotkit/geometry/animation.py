"""Keyframed node transforms (glTF's animation model), pure numpy.

A node's local transform is ``T(t) S(t)``-style TRS: ``M = Tr(translation) R(rotation)
Sc(scale)``; each of the three may be *animated* by a :class:`Channel` (key times and
values with ``LINEAR`` or ``STEP`` interpolation, glTF 2.0 section 3.11), else it keeps
the node's rest value. Rotations are unit quaternions x-y-z-w, interpolated by slerp
along the shorter arc. Before the first key a channel holds the first value, after the
last key the last one.

A :class:`Chain` is the nodes from a root down to one node: its world matrix at ``t`` is
the product of the local matrices, so a parent's animation moves its children. All of it
is evaluated for many times at once (``(n,)`` times give ``(n, 4, 4)``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from shotkit.geometry.types import Array

Path = Literal["translation", "rotation", "scale"]
Interpolation = Literal["LINEAR", "STEP"]


@dataclass(frozen=True)
class Channel:
    """One animated property of a node: ``times`` (k,) increasing, ``values`` (k, 3 or 4)."""

    path: Path
    times: Array
    values: Array
    interpolation: Interpolation = "LINEAR"

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=np.float64).reshape(-1)
        width = 4 if self.path == "rotation" else 3
        values = np.asarray(self.values, dtype=np.float64).reshape(times.size, width)
        if times.size == 0:
            raise ValueError("a channel needs at least one key")
        if np.any(np.diff(times) < 0.0):
            raise ValueError("key times must not decrease")
        if self.path == "rotation":
            norm = np.linalg.norm(values, axis=1, keepdims=True)
            if np.any(norm < 1e-12):
                raise ValueError("a rotation key has a zero quaternion")
            values = values / norm
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "values", values)

    @property
    def start(self) -> float:
        return float(self.times[0])

    @property
    def end(self) -> float:
        return float(self.times[-1])

    def sample(self, ts: Array) -> Array:
        """Values (n, 3 or 4) at times ``ts`` (n,)."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        k = self.times.size
        if k == 1:
            return np.repeat(self.values, ts.size, axis=0)
        # segment i holds times[i] <= t < times[i + 1]; clamped to the ends
        i = np.clip(np.searchsorted(self.times, ts, side="right") - 1, 0, k - 2)
        t0, t1 = self.times[i], self.times[i + 1]
        span = t1 - t0
        with np.errstate(invalid="ignore", divide="ignore"):
            u = np.where(span > 0.0, (ts - t0) / np.where(span > 0.0, span, 1.0), 1.0)
        u = np.clip(u, 0.0, 1.0)
        if self.interpolation == "STEP":
            u = np.where(ts >= t1, 1.0, 0.0)
        a, b = self.values[i], self.values[i + 1]
        if self.path != "rotation":
            return a + u[:, None] * (b - a)
        return slerp(a, b, u)


def slerp(a: Array, b: Array, u: Array) -> Array:
    """Spherical interpolation (n, 4) of unit quaternions ``a``, ``b`` (n, 4) at ``u`` (n,),
    along the shorter arc (``b`` is negated when ``a . b < 0``)."""
    d = np.sum(a * b, axis=1)
    b = np.where(d[:, None] < 0.0, -b, b)
    d = np.abs(d)
    theta = np.arccos(np.clip(d, -1.0, 1.0))
    s = np.sin(theta)
    small = s < 1e-9
    safe = np.where(small, 1.0, s)
    wa = np.where(small, 1.0 - u, np.sin((1.0 - u) * theta) / safe)
    wb = np.where(small, u, np.sin(u * theta) / safe)
    q = wa[:, None] * a + wb[:, None] * b
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def quats_to_matrices(q: Array) -> Array:
    """Rotation matrices (n, 3, 3) of unit quaternions x-y-z-w (n, 4)."""
    x, y, z, w = (q[:, k] for k in range(4))
    R = np.empty((q.shape[0], 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - z * w)
    R[:, 0, 2] = 2 * (x * z + y * w)
    R[:, 1, 0] = 2 * (x * y + z * w)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - x * w)
    R[:, 2, 0] = 2 * (x * z - y * w)
    R[:, 2, 1] = 2 * (y * z + x * w)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def trs_matrices(t: Array, q: Array, s: Array) -> Array:
    """``Tr(t) R(q) Sc(s)`` (n, 4, 4) of translations (n, 3), quaternions (n, 4), scales (n, 3)."""
    n = t.shape[0]
    M = np.zeros((n, 4, 4))
    M[:, :3, :3] = quats_to_matrices(q) * s[:, None, :]
    M[:, :3, 3] = t
    M[:, 3, 3] = 1.0
    return M


@dataclass(frozen=True)
class NodeTransform:
    """A node's local transform: a fixed ``matrix`` (4, 4), or TRS rest values with
    optional channels (a glTF node with a ``matrix`` cannot be animated)."""

    matrix: Array | None = None
    translation: Array | None = None
    rotation: Array | None = None
    scale: Array | None = None
    channels: tuple[Channel, ...] = ()

    @property
    def animated(self) -> bool:
        return bool(self.channels)

    def rest(self) -> Array:
        """The local matrix (4, 4) without animation."""
        if self.matrix is not None:
            return np.asarray(self.matrix, dtype=np.float64)
        t = np.zeros(3) if self.translation is None else np.asarray(self.translation, float)
        q = np.array([0.0, 0.0, 0.0, 1.0]) if self.rotation is None else np.asarray(self.rotation)
        s = np.ones(3) if self.scale is None else np.asarray(self.scale, dtype=np.float64)
        q = q / np.linalg.norm(q)
        return trs_matrices(t[None], q[None], s[None])[0]

    def at(self, ts: Array) -> Array:
        """Local matrices (n, 4, 4) at times ``ts`` (n,)."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        if not self.channels:
            return np.broadcast_to(self.rest(), (ts.size, 4, 4))
        n = ts.size
        t = np.zeros(3) if self.translation is None else np.asarray(self.translation, float)
        q = np.array([0.0, 0.0, 0.0, 1.0]) if self.rotation is None else np.asarray(self.rotation)
        s = np.ones(3) if self.scale is None else np.asarray(self.scale, dtype=np.float64)
        T = np.broadcast_to(t, (n, 3))
        Q = np.broadcast_to(q / np.linalg.norm(q), (n, 4))
        S = np.broadcast_to(s, (n, 3))
        for ch in self.channels:
            v = ch.sample(ts)
            if ch.path == "translation":
                T = v
            elif ch.path == "rotation":
                Q = v
            else:
                S = v
        return trs_matrices(np.asarray(T), np.asarray(Q), np.asarray(S))

    def key_times(self) -> Array:
        """Every key time (k,) of the channels, sorted."""
        if not self.channels:
            return np.zeros(0)
        return np.unique(np.concatenate([c.times for c in self.channels]))


@dataclass(frozen=True)
class Chain:
    """The local transforms from a root node down to one node (root first)."""

    nodes: tuple[NodeTransform, ...]

    @property
    def animated(self) -> bool:
        return any(n.animated for n in self.nodes)

    @property
    def end(self) -> float:
        """Time (s) of the last key of any channel (0 without animation)."""
        ends = [c.end for n in self.nodes for c in n.channels]
        return max(ends, default=0.0)

    @property
    def start(self) -> float:
        """Time (s) of the first key of any channel (0 without animation)."""
        starts = [c.start for n in self.nodes for c in n.channels]
        return min(starts, default=0.0)

    def matrices(self, ts: Array) -> Array:
        """World matrices (n, 4, 4) of the last node at times ``ts`` (n,)."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        M = np.broadcast_to(np.eye(4), (ts.size, 4, 4))
        for node in self.nodes:
            M = M @ node.at(ts)
        return np.asarray(M)

    def key_times(self) -> Array:
        """Every key time of every channel of the chain, sorted (k,)."""
        parts = [n.key_times() for n in self.nodes]
        return np.unique(np.concatenate(parts)) if parts else np.zeros(0)

    def probe_times(self) -> Array:
        """The key times and the midpoints between them: where a check that the chain's
        matrix is constant in time looks (at least the time 0)."""
        k = self.key_times()
        mids = 0.5 * (k[1:] + k[:-1]) if k.size > 1 else np.zeros(0)
        return np.unique(np.concatenate([[0.0], k, mids]))
