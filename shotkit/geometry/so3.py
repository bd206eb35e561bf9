"""SO(3): skew matrices, the rotation exponential and logarithm, unit quaternions.

The bottom of ``geometry/``: ``se3`` and ``rotations`` both build on it (and re-export
its names), so neither imports the other.
"""

from __future__ import annotations

import numpy as np

from shotkit.geometry.types import Array, Rotation, Vec3

__all__ = ["quat_from_matrix", "quat_to_matrix", "skew", "so3_exp", "so3_log"]

#: Below this angle (rad) the series forms are used.
_SMALL = 1e-8


def skew(w: Vec3) -> Array:
    """Skew-symmetric matrix ``[w]x`` (3, 3) with ``skew(w) @ u == cross(w, u)``."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]], dtype=np.float64)


def so3_exp(w: Vec3) -> Rotation:
    """Rotation (3, 3) of rotation vector ``w`` = theta * u (Rodrigues)."""
    w = np.asarray(w, dtype=np.float64)
    theta = float(np.sqrt(w @ w))
    K = skew(w)
    if theta < _SMALL:
        return np.eye(3) + K + 0.5 * (K @ K)
    return np.eye(3) + (np.sin(theta) / theta) * K + ((1.0 - np.cos(theta)) / theta**2) * (K @ K)


def so3_log(R: Rotation) -> Vec3:
    """Rotation vector theta * u (3,) of rotation ``R``, theta in [0, pi].

    Goes through the unit quaternion, which stays accurate near theta = pi.
    """
    q = quat_from_matrix(R)  # (x, y, z, w), w >= 0
    vec = q[:3]
    n = float(np.sqrt(vec @ vec))
    if n < _SMALL:
        return 2.0 * vec / max(q[3], _SMALL)  # first order near identity
    theta = 2.0 * np.arctan2(n, q[3])
    return theta * vec / n


def quat_to_matrix(q: Array) -> Rotation:
    """Rotation (3, 3) of quaternion ``q = (x, y, z, w)``; normalized first."""
    q = np.asarray(q, dtype=np.float64)
    n = float(np.sqrt(q @ q))
    if n == 0.0:
        raise ValueError("quaternion has zero norm")
    x, y, z, w = q / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_matrix(R: Rotation) -> Array:
    """Unit quaternion (x, y, z, w) of rotation ``R``, with ``w >= 0`` (Shepperd's method)."""
    m = np.asarray(R, dtype=np.float64)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0.0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = np.array(
            [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
        )
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = np.array(
            [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
        )
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = np.array(
            [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
        )
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = np.array(
            [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
        )
    q = q / np.sqrt(q @ q)
    if q[3] < 0.0:
        q = -q
    return q
