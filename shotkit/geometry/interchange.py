"""Frame conventions of other tools: OpenGL, USD and glTF cameras, y-up worlds.

shotkit's world is right-handed with **z up**; its camera frame is the computer-vision
one, **x right, y down, z forward** (``T_wc`` maps camera to world coordinates).

- An OpenGL camera (pyrender, USD's ``UsdGeomCamera``, glTF's camera) looks down its
  **-z** with **+y up** and x right. The same camera's OpenGL frame is
  ``T_gl = T_wc @ F`` with ``F = diag(1, -1, -1, 1)`` (:func:`camera_to_gl`): same
  centre, y and z flipped. ``F`` is its own inverse.
- glTF's world is **y up** (and, like shotkit's, right-handed, in metres). A z-up world
  point ``p = (x, y, z)`` is the y-up point ``A p = (x, z, -y)``: ``A`` is a rotation of
  -90 degrees about x (world +z becomes +y, world +y becomes -z, x stays). This is the
  mapping Blender's glTF exporter and importer use, so a .glb made here opens in Blender
  z up, as it was.
- A pose ``T_wo`` of a z-up world (an object) becomes the y-up node transform
  ``A T_wo A^-1`` (:func:`world_to_yup`) whose mesh holds the points ``A p`` (object
  frame, :func:`points_to_yup`): the node's rotation is the identity when the object's is.
- A camera pose becomes the glTF camera node ``A T_wc F`` (:func:`camera_to_gltf`). A
  camera looking along world +y at the horizon (x right = world +x, y down = world -z)
  is the identity node: glTF's camera looks down -z, and world +y is glTF's -z.

Every function takes one pose (4, 4) or a stack (n, 4, 4) and returns the same shape.
"""

from __future__ import annotations

import numpy as np

from shotkit.geometry.so3 import quat_from_matrix, quat_to_matrix
from shotkit.geometry.types import Array

__all__ = [
    "CV_TO_GL",
    "Z_UP_TO_Y_UP",
    "camera_from_gl",
    "camera_from_gltf",
    "camera_to_gl",
    "camera_to_gltf",
    "continuous_quats",
    "points_to_yup",
    "pose_from_trs",
    "pose_to_trs",
    "world_from_yup",
    "world_to_yup",
]

#: ``F``: CV camera frame <-> OpenGL camera frame (y and z flipped); its own inverse.
CV_TO_GL = np.diag([1.0, -1.0, -1.0, 1.0])
#: ``A``: z-up world -> y-up world, ``(x, y, z) -> (x, z, -y)`` (a proper rotation).
Z_UP_TO_Y_UP = np.array(
    [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
)
_Y_UP_TO_Z_UP = Z_UP_TO_Y_UP.T


def _poses(T: Array) -> Array:
    T = np.asarray(T, dtype=np.float64)
    if T.shape[-2:] != (4, 4) or T.ndim not in (2, 3):
        raise ValueError(f"need a pose (4, 4) or poses (n, 4, 4), got {T.shape}")
    return T


def camera_to_gl(T_wc: Array) -> Array:
    """OpenGL (USD) camera pose(s) ``T_wc @ F`` of CV camera pose(s), same world.

    Parameters
    ----------
    T_wc : (4, 4) or (n, 4, 4)
        CV camera poses (x right, y down, z forward) in the world.

    Returns
    -------
    Same shape: camera poses whose frame looks down -z with +y up.
    """
    return _poses(T_wc) @ CV_TO_GL


def camera_from_gl(T_gl: Array) -> Array:
    """CV camera pose(s) of OpenGL camera pose(s): the inverse of :func:`camera_to_gl`."""
    return _poses(T_gl) @ CV_TO_GL


def world_to_yup(T: Array) -> Array:
    """The y-up pose(s) ``A T A^-1`` of pose(s) ``T`` of a z-up world (object frames).

    Parameters
    ----------
    T : (4, 4) or (n, 4, 4)
        Poses in shotkit's z-up world; the frame they map from is re-expressed with the
        same axis change (its points go through :func:`points_to_yup`).
    """
    return Z_UP_TO_Y_UP @ _poses(T) @ _Y_UP_TO_Z_UP


def world_from_yup(T: Array) -> Array:
    """The inverse of :func:`world_to_yup`: ``A^-1 T A``."""
    return _Y_UP_TO_Z_UP @ _poses(T) @ Z_UP_TO_Y_UP


def points_to_yup(P: Array) -> Array:
    """Points or directions (n, 3) of a z-up frame in its y-up twin: ``(x, z, -y)``."""
    P = np.asarray(P, dtype=np.float64)
    return P @ Z_UP_TO_Y_UP[:3, :3].T


def camera_to_gltf(T_wc: Array) -> Array:
    """glTF camera node transform(s) ``A T_wc F`` of CV camera pose(s) in the z-up world.

    Parameters
    ----------
    T_wc : (4, 4) or (n, 4, 4)
        CV camera poses in shotkit's world.

    Returns
    -------
    Same shape: node transforms in glTF's y-up world whose -z is the optical axis and
    +y the image's up.
    """
    return Z_UP_TO_Y_UP @ _poses(T_wc) @ CV_TO_GL


def camera_from_gltf(T_node: Array) -> Array:
    """CV camera pose(s) in the z-up world of glTF camera node transform(s)."""
    return _Y_UP_TO_Z_UP @ _poses(T_node) @ CV_TO_GL


def pose_to_trs(T: Array) -> tuple[Array, Array]:
    """Translation (n, 3) and unit quaternions x-y-z-w (n, 4) of rigid poses (n, 4, 4).

    A single pose (4, 4) gives (3,) and (4,). The rotation must be proper (det +1).
    """
    T = _poses(T)
    single = T.ndim == 2
    Ts = T[None] if single else T
    t = Ts[:, :3, 3].copy()
    q = np.array([quat_from_matrix(R) for R in Ts[:, :3, :3]]).reshape(-1, 4)
    return (t[0], q[0]) if single else (t, q)


def pose_from_trs(t: Array, q: Array) -> Array:
    """Poses (n, 4, 4) of translations (n, 3) and quaternions x-y-z-w (n, 4).

    The inverse of :func:`pose_to_trs`; (3,) and (4,) give one pose (4, 4).
    Quaternions are normalized.
    """
    t = np.asarray(t, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    single = t.ndim == 1
    ts, qs = t.reshape(-1, 3), q.reshape(-1, 4)
    out = np.tile(np.eye(4), (ts.shape[0], 1, 1))
    out[:, :3, 3] = ts
    for k, qk in enumerate(qs):
        out[k, :3, :3] = quat_to_matrix(qk)
    return out[0] if single else out


def continuous_quats(q: Array) -> Array:
    """Quaternions (n, 4) with signs chosen so consecutive ones have a dot product >= 0.

    ``q`` and ``-q`` are the same rotation, but an interpolation between keys (glTF's
    LINEAR slerp) takes the long way round when their dot product is negative.
    """
    q = np.array(q, dtype=np.float64).reshape(-1, 4)
    for k in range(1, q.shape[0]):
        if float(q[k] @ q[k - 1]) < 0.0:
            q[k] = -q[k]
    return q
