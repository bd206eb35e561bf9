"""Pinhole camera: intrinsics, projection to normalized and pixel coordinates.

Camera frame: x right, y down, z forward (computer-vision convention). Normalized
coordinates are ``x = X / Z``, ``y = Y / Z``; pixels are ``u = fx x + cx``,
``v = fy y + cy`` with the origin at the top-left corner of the image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.geometry.se3 import transform_points
from shotkit.geometry.types import Array, Pose


@dataclass(frozen=True)
class PinholeCamera:
    """Intrinsics of a pinhole camera.

    Attributes
    ----------
    fx, fy : float
        Focal lengths in pixels.
    cx, cy : float
        Principal point in pixels (from the top-left corner).
    width, height : int
        Resolution in pixels.
    """

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def from_fov(cls, vfov_deg: float, width: int, height: int) -> PinholeCamera:
        """Square pixels, centred principal point, vertical field of view in degrees."""
        if not 0.0 < vfov_deg < 180.0:
            raise ValueError(f"vertical field of view must be in (0, 180) degrees, got {vfov_deg}")
        f = 0.5 * height / np.tan(np.radians(vfov_deg) / 2.0)
        return cls(f, f, width / 2.0, height / 2.0, int(width), int(height))

    @property
    def vfov(self) -> float:
        """Vertical field of view in radians."""
        return float(2.0 * np.arctan2(self.height / 2.0, self.fy))

    def scaled(self, width: int, height: int) -> PinholeCamera:
        """The same camera at another resolution (same field of view)."""
        sx, sy = width / self.width, height / self.height
        return PinholeCamera(
            self.fx * sx, self.fy * sy, self.cx * sx, self.cy * sy, int(width), int(height)
        )

    def resized(self, width: int, height: int) -> PinholeCamera:
        """The same camera re-derived at another frame size, pixels kept square.

        The vertical field of view and the pixels' aspect (``fx / fy``) are kept: both
        focal lengths scale by ``height / self.height``, and the principal point keeps its
        place as a fraction of the frame. A frame of another aspect ratio therefore sees
        more (wider) or less (narrower) horizontally, never a stretched image; at the
        same aspect ratio this is :meth:`scaled` exactly.
        """
        sx, sy = width / self.width, height / self.height
        return PinholeCamera(
            self.fx * sy, self.fy * sy, self.cx * sx, self.cy * sy, int(width), int(height)
        )

    def with_vfov(self, vfov_deg: float) -> PinholeCamera:
        """The same camera zoomed to a vertical field of view (degrees).

        Both focal lengths are scaled by ``tan(vfov / 2) / tan(vfov' / 2)`` (the aspect
        of the pixels kept); the principal point and the resolution stay.
        """
        z = math.tan(0.5 * self.vfov) / math.tan(math.radians(vfov_deg) / 2.0)
        return PinholeCamera(self.fx * z, self.fy * z, self.cx, self.cy, self.width, self.height)

    def to_pixels(self, xy: Array) -> Array:
        """Normalized coordinates (..., 2) to pixel coordinates (..., 2)."""
        xy = np.asarray(xy, dtype=np.float64)
        return np.stack([self.fx * xy[..., 0] + self.cx, self.fy * xy[..., 1] + self.cy], -1)

    def to_normalized(self, uv: Array) -> Array:
        """Pixel coordinates (..., 2) to normalized coordinates (..., 2)."""
        uv = np.asarray(uv, dtype=np.float64)
        return np.stack([(uv[..., 0] - self.cx) / self.fx, (uv[..., 1] - self.cy) / self.fy], -1)

    def fraction_to_normalized(self, fxy: Array) -> Array:
        """Frame fractions (0..1 from the top-left corner) (..., 2) to normalized coords."""
        fxy = np.asarray(fxy, dtype=np.float64)
        uv = np.stack([fxy[..., 0] * self.width, fxy[..., 1] * self.height], -1)
        return self.to_normalized(uv)


def to_camera(T_cw: Pose, P_w: Array) -> Array:
    """World points (n, 3) or (3,) into the camera frame."""
    return transform_points(T_cw, P_w)


def project(P_c: Array) -> Array:
    """Normalized coordinates (n, 2) of camera-frame points (n, 3); Z must be non-zero."""
    P_c = np.asarray(P_c, dtype=np.float64)
    return P_c[..., :2] / P_c[..., 2:3]


def log_zoom(vfov0_deg: float, vfov_deg: float) -> float:
    """``ln z`` of the zoom factor ``z = f / f0`` from field of view ``vfov0`` to ``vfov``.

    ``z = tan(vfov0 / 2) / tan(vfov / 2)`` (degrees in, dimensionless out): zooming in
    (a smaller field of view) is ``ln z > 0``.
    """
    return math.log(math.tan(math.radians(vfov0_deg) / 2.0)) - math.log(
        math.tan(math.radians(vfov_deg) / 2.0)
    )


def zoomed_vfov(vfov0_deg: float, log_z: Array | float) -> Array:
    """Vertical field of view (degrees) at ``ln z`` from ``vfov0``; the inverse of ``log_zoom``.

    ``vfov = 2 atan(tan(vfov0 / 2) exp(-ln z))``, elementwise on an array of ``ln z``.
    """
    t0 = math.tan(math.radians(vfov0_deg) / 2.0)
    return np.degrees(2.0 * np.arctan(t0 * np.exp(-np.asarray(log_z, dtype=np.float64))))
