"""A physical lens on a pinhole camera: focal length in millimetres on a sensor, focus.

A lens of focal length ``f`` (mm) in front of a sensor (filmback) of ``w_s x h_s`` mm
images the scene like a pinhole camera whose focal length in pixels is ``f / p``, where
``p`` (mm) is the size of one (square) pixel on the sensor. When the resolution
``W x H`` has the sensor's aspect, ``p = w_s / W = h_s / H`` and the vertical field of
view is ``2 atan(h_s / (2 f))``. When the aspects differ, the *sensor fit* says which
part of the sensor the image covers (Maya's film fit; Blender's sensor fit):

- ``fill`` — the image is the largest region of its own aspect inside the sensor: it
  spans the sensor in one direction and crops the other, ``p = min(w_s / W, h_s / H)``
  (a 16:9 frame from a 3:2 sensor uses its full width, as a real camera does);
- ``overscan`` — the sensor is the largest region of its aspect inside the image: the
  image shows more than the sensor, ``p = max(w_s / W, h_s / H)``;
- ``horizontal`` — the image's width is the sensor's width, ``p = w_s / W``;
- ``vertical`` — the image's height is the sensor's height, ``p = h_s / H``.

Then ``fx = fy = f / p`` (pixels) and the field of view along a side of ``n`` pixels is
``2 atan(n p / (2 f))``. Focus distances are measured along the optical axis (the
camera's z axis), as a focus puller sets them: a point's camera-frame depth ``Z``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from shotkit.geometry.types import Array

__all__ = ["SENSOR_FITS", "SensorFit", "axial_distance", "fov_deg", "pixel_pitch"]

SensorFit = Literal["fill", "overscan", "horizontal", "vertical"]
#: The sensor fits, in the order the docs list them.
SENSOR_FITS: tuple[SensorFit, ...] = ("fill", "overscan", "horizontal", "vertical")


def pixel_pitch(sensor_mm: tuple[float, float], size: tuple[int, int], fit: SensorFit) -> float:
    """Size of one square pixel on the sensor (mm) under a sensor fit.

    Parameters
    ----------
    sensor_mm : (width, height)
        Sensor (filmback) size, mm, both positive.
    size : (width, height)
        Image resolution, pixels, both positive.
    fit : {"fill", "overscan", "horizontal", "vertical"}
        Which part of the sensor the image covers (module docstring).

    Returns
    -------
    float
        ``p`` (mm per pixel): the pinhole focal length in pixels is ``f_mm / p``.
    """
    px_w = sensor_mm[0] / size[0]
    px_h = sensor_mm[1] / size[1]
    if fit == "fill":
        return min(px_w, px_h)
    if fit == "overscan":
        return max(px_w, px_h)
    if fit == "horizontal":
        return px_w
    if fit == "vertical":
        return px_h
    raise ValueError(f"unknown sensor fit {fit!r}; expected one of {', '.join(SENSOR_FITS)}")


def fov_deg(focal_px: float, pixels: float) -> float:
    """Field of view (degrees) along an image side of ``pixels`` at focal length
    ``focal_px`` (pixels): ``2 atan(pixels / (2 focal_px))``."""
    return math.degrees(2.0 * math.atan2(pixels / 2.0, focal_px))


def axial_distance(T_wc: Array, P_w: Array) -> Array:
    """Distance along the optical axis from each camera to a point: its depth ``Z``.

    Parameters
    ----------
    T_wc : (n, 4, 4)
        Camera poses in the world (camera frame: x right, y down, z forward).
    P_w : (n, 3) or (3,)
        The point in the world at each pose (m).

    Returns
    -------
    (n,)
        ``Z = z_c . (P - C)`` (m): positive in front of the camera, zero or negative
        when the point is beside or behind it.
    """
    T_wc = np.asarray(T_wc, dtype=np.float64)
    P = np.broadcast_to(np.asarray(P_w, dtype=np.float64), (T_wc.shape[0], 3))
    axis = T_wc[:, :3, 2]
    return np.einsum("ij,ij->i", axis, P - T_wc[:, :3, 3])
