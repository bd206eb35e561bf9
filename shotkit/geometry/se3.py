"""SE(3) and SO(3) in closed form: hat, exponential, logarithm, adjoint, inverse.

Twists are ordered (v, w): linear part first, as everywhere in shotkit.
"""

from __future__ import annotations

import math

import numpy as np

from shotkit.geometry.so3 import skew, so3_exp, so3_log
from shotkit.geometry.types import Array, Pose, Twist

__all__ = [
    "adjoint",
    "exp",
    "hat",
    "interpolate",
    "inv",
    "log",
    "skew",
    "so3_exp",
    "so3_log",
    "transform_points",
    "transform_vectors",
]


def hat(xi: Twist) -> Array:
    """The (4, 4) matrix of twist ``xi = (v, w)`` in se(3)."""
    out = np.zeros((4, 4))
    out[:3, :3] = skew(xi[3:])
    out[:3, 3] = xi[:3]
    return out


def exp(xi: Twist) -> Pose:
    """Exact exponential ``expm(hat(xi))`` (4, 4) of twist ``xi = (v, w)``.

    ``R = I + a K + b K^2`` and ``t = (I + b K + c K^2) v`` with ``K = [w]x``,
    ``a = sin(th)/th``, ``b = (1 - cos th)/th^2``, ``c = (th - sin th)/th^3``; written
    with scalar maths (``K^2 = w w^T - th^2 I``) because this runs once per control step.
    """
    vx, vy, vz, wx, wy, wz = np.asarray(xi, dtype=np.float64).tolist()
    th2 = wx * wx + wy * wy + wz * wz
    th = math.sqrt(th2)
    if th < 1e-3:  # Taylor series: exact to double precision here, no cancellation
        t4 = th2 * th2
        a = 1.0 - th2 / 6.0 + t4 / 120.0
        b = 0.5 - th2 / 24.0 + t4 / 720.0
        c = 1.0 / 6.0 - th2 / 120.0 + t4 / 5040.0
    else:
        st = math.sin(th)
        a = st / th
        b = 2.0 * math.sin(0.5 * th) ** 2 / th2  # (1 - cos th)/th^2 without cancellation
        c = (th - st) / (th2 * th)
    xx, yy, zz = wx * wx - th2, wy * wy - th2, wz * wz - th2
    xy, xz, yz = wx * wy, wx * wz, wy * wz
    v00, v11, v22 = 1.0 + c * xx, 1.0 + c * yy, 1.0 + c * zz
    v01, v10 = c * xy - b * wz, c * xy + b * wz
    v02, v20 = c * xz + b * wy, c * xz - b * wy
    v12, v21 = c * yz - b * wx, c * yz + b * wx
    return np.array(
        [
            [1.0 + b * xx, b * xy - a * wz, b * xz + a * wy, v00 * vx + v01 * vy + v02 * vz],
            [b * xy + a * wz, 1.0 + b * yy, b * yz - a * wx, v10 * vx + v11 * vy + v12 * vz],
            [b * xz - a * wy, b * yz + a * wx, 1.0 + b * zz, v20 * vx + v21 * vy + v22 * vz],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def log(T: Pose) -> Twist:
    """Twist (6,) whose exponential is ``T``; rotation angle in [0, pi]."""
    w = so3_log(T[:3, :3])
    theta = float(np.sqrt(w @ w))
    K = skew(w)
    if theta < 1e-5:
        Vinv = np.eye(3) - 0.5 * K + (K @ K) / 12.0
    else:
        half = 0.5 * theta
        coef = (1.0 - half * np.cos(half) / np.sin(half)) / theta**2
        Vinv = np.eye(3) - 0.5 * K + coef * (K @ K)
    return np.concatenate([Vinv @ T[:3, 3], w])


def inv(T: Pose) -> Pose:
    """Inverse of a rigid transform, using ``R.T`` (no general matrix inverse)."""
    out = np.empty((4, 4))
    Rt = T[:3, :3].T
    out[:3, :3] = Rt
    out[:3, 3] = -(Rt @ T[:3, 3])
    out[3] = (0.0, 0.0, 0.0, 1.0)
    return out


def adjoint(T: Pose) -> Array:
    """Adjoint (6, 6) of ``T_ab``: maps a twist in frame b to the same motion in frame a.

    For ``(v, w)`` ordering: ``Ad = [[R, [t]x R], [0, R]]``.
    """
    R = T[:3, :3]
    A = np.zeros((6, 6))
    A[:3, :3] = R
    A[3:, 3:] = R
    A[:3, 3:] = skew(T[:3, 3]) @ R
    return A


def transform_points(T: Pose, P: Array) -> Array:
    """Apply ``T`` to points ``P`` (n, 3) or (3,); returns the same shape."""
    P = np.asarray(P, dtype=np.float64)
    return P @ T[:3, :3].T + T[:3, 3]


def transform_vectors(T: Pose, D: Array) -> Array:
    """Rotate direction vectors ``D`` (n, 3) or (3,) by ``T`` (no translation)."""
    return np.asarray(D, dtype=np.float64) @ T[:3, :3].T


def interpolate(T0: Pose, T1: Pose, u: float) -> Pose:
    """Geodesic interpolation ``T0 @ exp(u * log(inv(T0) @ T1))``, u in [0, 1]."""
    return T0 @ exp(u * log(inv(T0) @ T1))
