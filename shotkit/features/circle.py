"""3-D circle seen as an image ellipse: ``s = (xg, yg, n20, n11, n02)``.

Normalized image coordinates. ``(xg, yg)`` is the centre (centroid) of the image
ellipse, ``n_ij = mu_ij / a`` its centred second-order moments normalized by its area
``a``: ``[[n20, n11], [n11, n02]]`` is the covariance of the uniform distribution on the
ellipse, a quarter of ``M`` for the ellipse ``(p - g)^T M^-1 (p - g) <= 1`` (a circle
of image radius ``rho`` has ``n20 = n02 = rho^2 / 4``, ``n11 = 0``).

Measurement in closed form. In the camera frame, the circle has centre ``c``, unit
normal ``n``, radius ``r``; its plane is ``n . X = h`` with ``h = n . c``. A ray ``X``
meets the plane at ``(h / n.X) X``, on the circle iff
``|h X - (n.X) c|^2 = r^2 (n.X)^2``, so the image is the conic ``x~^T Q x~ = 0``,
``x~ = (x, y, 1)``, with::

    Q = h^2 I - h (n c^T + c n^T) + (|c|^2 - r^2) n n^T.

Interaction (Chaumette 2004, "Image moments: a general and useful set of features for
visual servoing", ellipse case), with the plane of the circle written
``1 / Z = A x + B y + C`` (``(A, B, C) = n / h``) and ``1/Zg = A xg + B yg + C``::

    L_xg  = [-1/Zg, 0, xg/Zg + 4(A n20 + B n11), xg yg + 4 n11, -(1 + xg^2 + 4 n20), yg]
    L_yg  = [0, -1/Zg, yg/Zg + 4(A n11 + B n02), 1 + yg^2 + 4 n02, -xg yg - 4 n11, -xg]
    L_n20 = [-2(A n20 + B n11), 0, 2((1/Zg + A xg) n20 + B xg n11),
             2(yg n20 + xg n11), -4 xg n20, 2 n11]
    L_n11 = [-(A n11 + B n02), -(A n20 + B n11),
             A yg n20 + (3 A xg + 3 B yg + 2 C) n11 + B xg n02,
             3 yg n11 + xg n02, -yg n20 - 3 xg n11, n02 - n20]
    L_n02 = [0, -2(A n11 + B n02), 2((1/Zg + B yg) n02 + A yg n11),
             4 yg n02, -2(xg n02 + yg n11), -2 n11]

(derived from the moment rows ``L_mij`` of a planar region up to order 3, using that
the centred third-order moments of an ellipse vanish). A circle has 5 degrees of
freedom (centre and normal), so ``L`` has rank 5 in general.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.features.sources import FeatureBuild, point_of
from shotkit.geometry.primitives import Circle
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose
from shotkit.scene.world import Source

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import CircleFeatureSpec


ELLIPSE_LABELS = ("xg", "yg", "n20", "n11", "n02")


def ellipse_from_conic(Q: Array) -> FeatureVec:
    """Ellipse moments ``(xg, yg, n20, n11, n02)`` (5,) of the conic ``x~^T Q x~ = 0``.

    Parameters
    ----------
    Q : (3, 3)
        Symmetric conic matrix in normalized image coordinates, any scale and sign; it
        must be a real, non-degenerate ellipse.

    Raises
    ------
    ValueError
        When the conic is not a real ellipse.
    """
    a, b, c = Q[0, 0], Q[0, 1], Q[1, 1]
    d, e, f = Q[0, 2], Q[1, 2], Q[2, 2]
    det = a * c - b * b
    scale = max(a * a + c * c + 2.0 * b * b, 1e-300)
    if det <= 1e-12 * scale:
        raise ValueError("the image of the primitive is not an ellipse (it is unbounded)")
    # centre g = -Q2^-1 q
    xg = -(c * d - b * e) / det
    yg = -(a * e - b * d) / det
    # (p - g)^T Q2 (p - g) = k, so M = k Q2^-1 and the covariance is M / 4
    k = a * xg * xg + 2.0 * b * xg * yg + c * yg * yg - f
    if k * a <= 0.0:
        raise ValueError("the image of the primitive is an empty (imaginary) ellipse")
    m = k / (4.0 * det)
    return np.array([xg, yg, m * c, -m * b, m * a])


def ellipse_interaction(s: FeatureVec, abc: Array) -> Interaction:
    """Interaction matrix (5, 6) of ellipse moments ``s`` (5,) (Chaumette 2004).

    Parameters
    ----------
    s : (5,)
        ``(xg, yg, n20, n11, n02)``, normalized image coordinates.
    abc : (3,)
        ``(A, B, C)`` of the plane ``1 / Z = A x + B y + C`` of the contour (1/metres).
    """
    xg, yg, n20, n11, n02 = (float(v) for v in s)
    A, B, C = (float(v) for v in abc)
    iz = A * xg + B * yg + C  # 1 / Zg
    return np.array(
        [
            [-iz, 0.0, xg * iz + 4.0 * (A * n20 + B * n11), xg * yg + 4.0 * n11,
             -(1.0 + xg * xg + 4.0 * n20), yg],
            [0.0, -iz, yg * iz + 4.0 * (A * n11 + B * n02), 1.0 + yg * yg + 4.0 * n02,
             -xg * yg - 4.0 * n11, -xg],
            [-2.0 * (A * n20 + B * n11), 0.0, 2.0 * ((iz + A * xg) * n20 + B * xg * n11),
             2.0 * (yg * n20 + xg * n11), -4.0 * xg * n20, 2.0 * n11],
            [-(A * n11 + B * n02), -(A * n20 + B * n11),
             A * yg * n20 + (3.0 * A * xg + 3.0 * B * yg + 2.0 * C) * n11 + B * xg * n02,
             3.0 * yg * n11 + xg * n02, -yg * n20 - 3.0 * xg * n11, n02 - n20],
            [0.0, -2.0 * (A * n11 + B * n02), 2.0 * ((iz + B * yg) * n02 + A * yg * n11),
             4.0 * yg * n02, -2.0 * (xg * n02 + yg * n11), -2.0 * n11],
        ]
    )  # fmt: skip


def camera_circle(T_cw: Pose, prim: Circle) -> tuple[Array, Array, float]:
    """Centre ``c`` (3,), unit normal ``n`` (3,) and radius of ``prim`` in the camera frame."""
    R = T_cw[:3, :3]
    return R @ prim.c + T_cw[:3, 3], R @ prim.n, float(prim.r)


def circle_conic(c: Array, n: Array, r: float) -> Array:
    """Conic matrix (3, 3) of the image of the circle ``(c, n, r)`` (camera frame)."""
    h = float(n @ c)
    return (
        h * h * np.eye(3) - h * (np.outer(n, c) + np.outer(c, n)) + (c @ c - r * r) * np.outer(n, n)
    )


@dataclass(frozen=True)
class CircleFeature:
    """Ellipse moments ``(xg, yg, n20, n11, n02)`` of the image of a 3-D Circle."""

    kind: ClassVar[str] = "circle"

    @property
    def dim(self) -> int:
        return 5

    @property
    def labels(self) -> tuple[str, ...]:
        return ELLIPSE_LABELS

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        Centre 1, second moments 2 (area-normalized).
        """
        return (1, 1, 2, 2, 2)

    def measure(self, T_cw: Pose, prim: Circle) -> FeatureVec:
        """Moments (5,) of the image ellipse of ``prim`` (world frame) seen from ``T_cw``."""
        return ellipse_from_conic(circle_conic(*camera_circle(T_cw, prim)))

    def depth(self, T_cw: Pose, prim: Circle) -> Array:
        """``(A, B, C)`` (3,), 1/metres: the circle's plane as ``1/Z = A x + B y + C``.

        Raises
        ------
        ValueError
            When the plane passes through the camera centre.
        """
        c, n, _ = camera_circle(T_cw, prim)
        h = float(n @ c)
        if abs(h) < 1e-12:
            raise ValueError("the circle's plane passes through the camera centre")
        return n / h

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (5, 6) at ``s``, ``depth`` the plane ``(A, B, C)``."""
        return ellipse_interaction(s, depth)

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return s - s_star

    def in_front(self, T_cw: Pose, prim: Circle) -> bool:
        """The whole circle in front (Z > 1e-6 m) and its plane 1e-6 m or more from the
        camera centre (otherwise the image degenerates to a segment)."""
        return self.why_not(T_cw, prim) is None

    def why_not(self, T_cw: Pose, prim: Circle) -> str | None:
        """What makes ``in_front`` False, in words (None: the circle is measurable)."""
        c, n, r = camera_circle(T_cw, prim)
        if not abs(float(n @ c)) > 1e-6:
            return "the circle is seen edge-on (its plane passes through the camera centre)"
        if not c[2] - r * np.sqrt(max(0.0, 1.0 - n[2] * n[2])) > 1e-6:
            return "part of the circle is behind the camera"
        return None

    def image_points(self, s: FeatureVec) -> Array:
        """Centre of the image ellipse (1, 2)."""
        return np.asarray(s[:2], dtype=np.float64).reshape(1, 2)


def build(entry: CircleFeatureSpec, world: World) -> FeatureBuild:
    """A ``circle`` entry: a circle of the given centre, normal and radius on an object."""
    name, c = point_of(world, entry.centre)
    prim = Circle(c, np.asarray(entry.normal), entry.radius)
    return FeatureBuild(CircleFeature(), Source(((name, prim),)))
