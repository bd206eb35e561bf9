"""Rotation and pose builders: quaternion, theta-u, Euler angles, look-at.

Quaternions are ordered (x, y, z, w), the order of ``trajectory.csv``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shotkit.geometry.so3 import quat_from_matrix, quat_to_matrix, so3_exp
from shotkit.geometry.types import Array, Pose, Rotation, Vec3

__all__ = [
    "euler_to_matrix",
    "look_at",
    "look_at_problem",
    "pose_from",
    "quat_from_matrix",
    "quat_to_matrix",
    "thetau_to_matrix",
]


def thetau_to_matrix(tu: Vec3) -> Rotation:
    """Rotation (3, 3) of the rotation vector theta * u (radians)."""
    return so3_exp(np.asarray(tu, dtype=np.float64))


def _axis_rotation(axis: str, angle: float) -> Rotation:
    c, s = np.cos(angle), np.sin(angle)
    if axis == "x":
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == "y":
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def euler_to_matrix(angles: Array, seq: str = "xyz") -> Rotation:
    """Rotation (3, 3) from three Euler angles (radians).

    ``seq`` follows scipy's convention: lower case is extrinsic (rotations about the
    fixed world axes, applied in order), upper case intrinsic (about the moving axes).
    ``"xyz"`` is roll-pitch-yaw: ``R = Rz(a2) @ Ry(a1) @ Rx(a0)``.
    """
    if len(seq) != 3 or not (seq.islower() or seq.isupper()) or set(seq.lower()) - set("xyz"):
        raise ValueError(f"bad Euler sequence {seq!r}: three of x, y, z, all lower or all upper")
    a = np.asarray(angles, dtype=np.float64)
    mats = [_axis_rotation(ax, float(ang)) for ax, ang in zip(seq.lower(), a, strict=True)]
    if seq.islower():  # extrinsic: later rotations multiply on the left
        return mats[2] @ mats[1] @ mats[0]
    return mats[0] @ mats[1] @ mats[2]


#: Smallest distance (m) between a camera and the point it looks at.
MIN_LOOK_DISTANCE = 1e-6
#: Smallest sine of the angle between the viewing direction and ``up`` (~0.00006 deg).
MIN_UP_SINE = 1e-6


def look_at_problem(eye: ArrayLike, target: ArrayLike, up: ArrayLike) -> str | None:
    """Why ``look_at(eye, target, up)`` has no well-defined answer (None: it has one).

    The test is scale-free in ``up``: only its direction matters.
    """
    z = np.asarray(target, dtype=np.float64) - np.asarray(eye, dtype=np.float64)
    nz = float(np.linalg.norm(z))
    if not nz >= MIN_LOOK_DISTANCE:
        return (
            f"look_at is {nz:.3g} m from the position: too close to give a viewing direction"
            f" (at least {MIN_LOOK_DISTANCE:g} m)"
        )
    u = np.asarray(up, dtype=np.float64)
    nu = float(np.max(np.abs(u)))
    if not nu > 0.0:
        return "up has zero length"
    u = u / nu  # scale first: a tiny up such as [0, 0, 1e-10] is a direction all the same
    sine = float(np.linalg.norm(np.cross(z / nz, u / np.linalg.norm(u))))
    if not sine >= MIN_UP_SINE:
        return (
            "the viewing direction (look_at - position) is parallel to 'up': give another"
            " 'up' (the world direction shown at the top of the image)"
        )
    return None


def look_at(eye: Vec3, target: Vec3, up: Vec3 = (0.0, 0.0, 1.0)) -> Pose:  # type: ignore[assignment]
    """Camera pose ``T_wc`` (4, 4) at ``eye`` looking at ``target``.

    The camera frame is x right, y down, z forward (optical axis toward ``target``);
    ``up`` (world; only its direction matters) ends up pointing to the top of the image
    (along -y of the camera).

    Raises
    ------
    ValueError
        If ``target`` is within ``MIN_LOOK_DISTANCE`` of ``eye`` or the viewing direction
        is parallel to ``up`` (``look_at_problem``).
    """
    why = look_at_problem(eye, target, up)
    if why is not None:
        raise ValueError(why)
    eye = np.asarray(eye, dtype=np.float64)
    z = np.asarray(target, dtype=np.float64) - eye
    z = z / float(np.linalg.norm(z))
    u = np.asarray(up, dtype=np.float64)
    # scaled by a power of two (exact: the same bits for a unit up), so that a tiny or
    # huge up neither underflows nor overflows in the cross product
    u = np.ldexp(u, -int(np.frexp(np.max(np.abs(u)))[1]))
    x = np.cross(z, u)
    x = x / float(np.linalg.norm(x))
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
    return T


def pose_from(R: Rotation, t: Vec3) -> Pose:
    """Homogeneous pose (4, 4) from rotation ``R`` and translation ``t``."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T
