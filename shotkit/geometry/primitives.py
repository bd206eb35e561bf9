"""Geometric primitives that visual features are measured on.

Each primitive is a small frozen dataclass of arrays, expressed in some frame (the
object's frame in a scene file, the world frame once placed, the camera frame for
measurement). ``transformed(T_ab)`` maps a primitive given in frame b into frame a.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.geometry.se3 import transform_points, transform_vectors
from shotkit.geometry.types import Array, Pose


def _unit(v: Array) -> Array:
    n = float(np.linalg.norm(v))
    if n < 1e-12:
        raise ValueError("direction vector has zero length")
    return np.asarray(v, dtype=np.float64) / n


@dataclass(frozen=True)
class PointSet:
    """One or more 3-D points, ``P`` (n, 3). A segment is a PointSet of two points."""

    P: Array

    def transformed(self, T: Pose) -> PointSet:
        return PointSet(transform_points(T, self.P))


@dataclass(frozen=True)
class Line:
    """Infinite straight line through ``p`` (3,) with unit direction ``d`` (3,)."""

    p: Array
    d: Array

    def __post_init__(self) -> None:
        object.__setattr__(self, "d", _unit(self.d))

    def transformed(self, T: Pose) -> Line:
        return Line(transform_points(T, self.p), transform_vectors(T, self.d))


@dataclass(frozen=True)
class Sphere:
    """Sphere of centre ``c`` (3,) and radius ``r`` (metres)."""

    c: Array
    r: float

    def transformed(self, T: Pose) -> Sphere:
        return Sphere(transform_points(T, self.c), self.r)


@dataclass(frozen=True)
class Circle:
    """Circle of centre ``c`` (3,), unit normal ``n`` (3,) and radius ``r``."""

    c: Array
    n: Array
    r: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "n", _unit(self.n))

    def transformed(self, T: Pose) -> Circle:
        return Circle(transform_points(T, self.c), transform_vectors(T, self.n), self.r)


@dataclass(frozen=True)
class Cylinder:
    """Infinite cylinder of axis through ``p`` (3,), unit direction ``d`` (3,), radius ``r``."""

    p: Array
    d: Array
    r: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "d", _unit(self.d))

    def transformed(self, T: Pose) -> Cylinder:
        return Cylinder(transform_points(T, self.p), transform_vectors(T, self.d), self.r)


Primitive = PointSet | Line | Sphere | Circle | Cylinder
