"""A rail: a fixed 3-D curve through points, parameterized by arc length.

The curve is a natural cubic spline through the points over their cumulated chord
length (``smooth``), or the polyline itself. It is sampled once, densely, so that the
position, the unit tangent and the nearest point at any arc length ``s`` (m) are cheap
and exact up to the sampling (``samples`` per segment, linear between samples; the
spline's tangents are interpolated too, so a smooth rail's tangent has no kinks).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import pairwise

import numpy as np

from shotkit.geometry.types import Array, Vec3


@dataclass(frozen=True)
class Track:
    """A fixed curve through ``points`` (n, 3) (m, world), by arc length.

    Attributes
    ----------
    points : (n, 3)
        The points it passes through, in order (n >= 2).
    smooth : bool
        True: a natural cubic spline through them; False: the polyline.
    samples : int
        Samples per segment between two points (512: with 64 the camera riding a
        curved rail felt the sampling as a ripple of 0.7 m/s^2 at 1 m/s).
    """

    points: Array
    smooth: bool = True
    samples: int = 512
    _P: Array = field(init=False, repr=False, compare=False)
    _s: Array = field(init=False, repr=False, compare=False)
    _T: Array | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        P = np.asarray(self.points, dtype=np.float64)
        if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 2:
            raise ValueError("a track needs at least two 3-D points")
        chord = np.linalg.norm(np.diff(P, axis=0), axis=1)
        if np.any(chord < 1e-9):
            raise ValueError("a track repeats a point")
        if self.smooth and P.shape[0] > 2:
            from scipy.interpolate import CubicSpline  # start-up: scipy.interpolate costs ~0.4 s

            u = np.concatenate([[0.0], np.cumsum(chord)])
            pieces = [np.linspace(a, b, self.samples, endpoint=False) for a, b in pairwise(u)]
            fine = np.concatenate([*pieces, u[-1:]])
            spline = CubicSpline(u, P, bc_type="natural")
            Q = spline(fine)
            D = spline(fine, 1)
            tangents: Array | None = D / np.linalg.norm(D, axis=1, keepdims=True)
        else:
            t = np.linspace(0.0, 1.0, self.samples, endpoint=False)
            Q = np.vstack(
                [P[i] + t[:, None] * (P[i + 1] - P[i]) for i in range(len(chord))] + [P[-1:]]
            )
            tangents = None  # a polyline's tangent is its segment's
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(Q, axis=0), axis=1))])
        object.__setattr__(self, "_P", Q)
        object.__setattr__(self, "_s", s)
        object.__setattr__(self, "_T", tangents)

    @property
    def length(self) -> float:
        """Arc length (m)."""
        return float(self._s[-1])

    def _locate(self, s: float) -> tuple[int, float]:
        s = min(max(s, 0.0), self.length)
        i = int(np.searchsorted(self._s, s, side="right")) - 1
        i = min(max(i, 0), self._s.size - 2)
        ds = self._s[i + 1] - self._s[i]
        return i, (s - self._s[i]) / ds if ds > 0 else 0.0

    def position(self, s: float) -> Vec3:
        """Point (3,) at arc length ``s`` (clamped to ``[0, length]``)."""
        i, a = self._locate(s)
        return (1.0 - a) * self._P[i] + a * self._P[i + 1]

    def positions(self, s: Array) -> Array:
        """Points (n, 3) at arc lengths ``s`` (n,) (m, clamped to ``[0, length]``): the
        vectorized :meth:`position`."""
        s = np.clip(np.asarray(s, dtype=np.float64), 0.0, self.length)
        return np.stack([np.interp(s, self._s, self._P[:, j]) for j in range(3)], axis=1)

    def tangent(self, s: float) -> Vec3:
        """Unit tangent (3,) at arc length ``s`` (a smooth rail: the spline's, interpolated
        between samples, so that it turns continuously)."""
        i, a = self._locate(s)
        if self._T is None:
            d = self._P[i + 1] - self._P[i]
        else:
            d = (1.0 - a) * self._T[i] + a * self._T[i + 1]
        return d / np.linalg.norm(d)

    def nearest(self, p: Vec3) -> float:
        """Arc length (m) of the point of the track nearest to ``p`` (3,)."""
        A, B = self._P[:-1], self._P[1:]
        d = B - A
        dd = (d * d).sum(1)
        u = np.clip(((p - A) * d).sum(1) / dd, 0.0, 1.0)
        q = A + u[:, None] * d
        k = int(np.argmin(((q - p) ** 2).sum(1)))
        return float(self._s[k] + u[k] * (self._s[k + 1] - self._s[k]))

    def normals(self, s: float) -> tuple[Vec3, Vec3]:
        """Two unit vectors (3,) orthogonal to the tangent and to each other."""
        t = self.tangent(s)
        ref = np.array([0.0, 0.0, 1.0]) if abs(t[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        n1 = np.cross(t, ref)
        n1 /= np.linalg.norm(n1)
        return n1, np.cross(t, n1)


def arc_length_of(track: Track, fraction: float) -> float:
    """Arc length (m) at ``fraction`` in [0, 1] of the track."""
    return track.length * min(max(fraction, 0.0), 1.0)


__all__ = ["Track", "arc_length_of"]
