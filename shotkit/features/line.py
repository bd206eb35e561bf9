"""Straight line ``s = (rho, theta)``: the image line ``x cos(theta) + y sin(theta) = rho``.

Normalized image coordinates; ``rho`` is unitless (normalized), ``theta`` in radians,
measured in (-pi, pi]. The image line is the trace of the *interpretation plane* (the
plane through the camera centre and the 3-D line) of normal ``n = p x d`` (camera
frame): ``n . (x, y, 1) = 0``, so ``theta = atan2(n_y, n_x)`` and
``rho = -n_z / hypot(n_x, n_y)``. Measured this way, ``s`` is continuous in the camera
pose (up to the 2 pi wrap of ``theta``).

Interaction (Chaumette), for a plane ``A X + B Y + C Z + D = 0`` (camera frame) that
contains the 3-D line and does not pass through the camera centre (``D != 0``), with
``l_rho = (A rho cos + B rho sin + C) / D`` and ``l_theta = (A sin - B cos) / D``::

    L_rho   = [l_rho cos,   l_rho sin,   -l_rho rho,   (1+rho^2) sin, -(1+rho^2) cos,  0]
    L_theta = [l_theta cos, l_theta sin, -l_theta rho, -rho cos,      -rho sin,       -1]

``depth`` returns the plane that contains the line and is perpendicular to its
interpretation plane: normal ``h / |h|`` with ``h`` the foot of the perpendicular from the
camera centre to the line, ``D = -|h|``. It is the plane farthest from the camera centre
among those containing the line (the best conditioned choice).

The same image line is also ``(-rho, theta + pi)``. ``error`` expresses ``s_star`` in the
representation closest to ``s`` (smaller error norm), so that the error does not jump by
``2 rho`` or ``pi`` when the two lines are close; ``theta`` differences are wrapped to
(-pi, pi]. Since ``L`` is the same for both representations up to the sign of the
``rho`` row, ``e = s - s_star'`` (not ``s' - s_star``) keeps ``de/dt = L v``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.features.base import wrap_angle
from shotkit.features.sources import FeatureBuild, point_of
from shotkit.geometry.primitives import Line
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose
from shotkit.scene.world import Source

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import LineFeatureSpec


_TOL = 1e-6  # metres (distance of the line to the camera centre), and unitless ratios


def camera_line(T_cw: Pose, prim: Line) -> tuple[Array, Array]:
    """Point ``p`` (3,) and unit direction ``d`` (3,) of ``prim`` in the camera frame."""
    R = T_cw[:3, :3]
    return R @ prim.p + T_cw[:3, 3], R @ prim.d


def line_from_normal(n: Array) -> FeatureVec:
    """``(rho, theta)`` (2,) of the image line ``n . (x, y, 1) = 0``.

    Parameters
    ----------
    n : (3,)
        Normal of an interpretation plane (through the camera centre), camera frame,
        any scale; ``hypot(n_x, n_y)`` must not vanish.

    Raises
    ------
    ValueError
        When the plane is the focal plane ``Z = 0`` (no image line) or ``n`` is zero.
    """
    nxy = float(np.hypot(n[0], n[1]))
    if nxy <= 1e-12 * max(float(np.linalg.norm(n)), 1e-300):
        raise ValueError("the line has no image: its interpretation plane is degenerate")
    theta = float(wrap_angle(np.arctan2(n[1], n[0])))
    return np.array([-n[2] / nxy, theta])


def line_interaction(rho: float, theta: float, plane: Array) -> Interaction:
    """Interaction rows (2, 6) of the image line ``(rho, theta)``.

    Parameters
    ----------
    rho, theta : float
        The image line (normalized units, radians).
    plane : (4,)
        ``(A, B, C, D)`` of a plane ``A X + B Y + C Z + D = 0`` containing the 3-D line,
        camera frame (metres), ``D != 0``.
    """
    A, B, C, D = (float(v) for v in plane)
    co, si = np.cos(theta), np.sin(theta)
    l_rho = (A * rho * co + B * rho * si + C) / D
    l_theta = (A * si - B * co) / D
    r2 = 1.0 + rho * rho
    return np.array(
        [
            [l_rho * co, l_rho * si, -l_rho * rho, r2 * si, -r2 * co, 0.0],
            [l_theta * co, l_theta * si, -l_theta * rho, -rho * co, -rho * si, -1.0],
        ]
    )


def line_error(s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
    """Error of stacked lines ``(rho_0, theta_0, rho_1, ...)`` (2m,), ambiguity resolved.

    For each line, ``s_star`` is taken as ``(rho*, theta*)`` or ``(-rho*, theta* + pi)``,
    whichever gives the smaller error norm (ties: the first); theta wrapped to (-pi, pi].
    """
    a = np.asarray(s, dtype=np.float64).reshape(-1, 2)
    b = np.asarray(s_star, dtype=np.float64).reshape(-1, 2)
    direct = np.stack([a[:, 0] - b[:, 0], wrap_angle(a[:, 1] - b[:, 1])], axis=1)
    flipped = np.stack([a[:, 0] + b[:, 0], wrap_angle(a[:, 1] - b[:, 1] - np.pi)], axis=1)
    flip = np.sum(flipped**2, axis=1) < np.sum(direct**2, axis=1)
    return np.where(flip[:, None], flipped, direct).reshape(-1)


def line_feet(s: FeatureVec) -> Array:
    """Feet of the perpendiculars from the image origin, ``(rho cos, rho sin)`` (m, 2)."""
    a = np.asarray(s, dtype=np.float64).reshape(-1, 2)
    return np.stack([a[:, 0] * np.cos(a[:, 1]), a[:, 0] * np.sin(a[:, 1])], axis=1)


@dataclass(frozen=True)
class LineFeature:
    """Image line ``(rho, theta)`` of an infinite 3-D line (``geometry.primitives.Line``)."""

    kind: ClassVar[str] = "line"

    @property
    def dim(self) -> int:
        return 2

    @property
    def labels(self) -> tuple[str, ...]:
        return ("rho", "theta")

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        Rho scales, theta does not.
        """
        return (1, 0)

    def measure(self, T_cw: Pose, prim: Line) -> FeatureVec:
        """``(rho, theta)`` (2,) of ``prim`` (world frame) seen from ``T_cw``.

        Raises
        ------
        ValueError
            When the line passes through the camera centre or lies in the focal plane.
        """
        p, d = camera_line(T_cw, prim)
        n = np.cross(p, d)
        if float(np.linalg.norm(n)) < 1e-12:
            raise ValueError("the line passes through the camera centre: it has no image line")
        return line_from_normal(n)

    def depth(self, T_cw: Pose, prim: Line) -> Array:
        """Plane ``(A, B, C, D)`` (4,) containing the line, camera frame, ``(A, B, C)`` unit.

        Raises
        ------
        ValueError
            When the line passes through the camera centre (every plane containing it
            does too, so ``D = 0``).
        """
        p, d = camera_line(T_cw, prim)
        h = p - (p @ d) * d
        dist = float(np.linalg.norm(h))
        if dist < 1e-12:
            raise ValueError("the line passes through the camera centre: no plane with D != 0")
        return np.concatenate([h / dist, [-dist]])

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (2, 6) at ``s = (rho, theta)``, ``depth`` the plane (4,)."""
        return line_interaction(float(s[0]), float(s[1]), depth)

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return line_error(s, s_star)

    def in_front(self, T_cw: Pose, prim: Line) -> bool:
        """False when the line passes (within 1e-6 m) through the camera centre, lies in
        the focal plane, or lies entirely behind the camera (parallel to the image plane)."""
        return self.why_not(T_cw, prim) is None

    def why_not(self, T_cw: Pose, prim: Line) -> str | None:
        """What makes ``in_front`` False, in words (None: the line is measurable)."""
        p, d = camera_line(T_cw, prim)
        n = np.cross(p, d)
        dist = float(np.linalg.norm(n))  # distance of the line to the camera centre
        if dist < _TOL:
            return "the line passes through the camera centre: seen end-on, it is a point"
        if float(np.hypot(n[0], n[1])) < _TOL * dist:
            return "the line lies in the camera's focal plane (its image is at infinity)"
        if not (abs(d[2]) > _TOL or p[2] > _TOL):
            return "the line is behind the camera"
        return None

    def image_points(self, s: FeatureVec) -> Array:
        """Foot of the perpendicular from the image origin, (1, 2)."""
        return line_feet(s)


def build(entry: LineFeatureSpec, world: World) -> FeatureBuild:
    """A ``line`` entry: the straight line through two points of one object."""
    (name, a), (_, b) = point_of(world, entry.through[0]), point_of(world, entry.through[1])
    return FeatureBuild(LineFeature(), Source(((name, Line(a, b - a)),)))
