"""Lens optics: the sensor fit, focal length in mm against the field of view, focus depth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.camera.lens import Lens
from shotkit.geometry.lens import axial_distance, fov_deg, pixel_pitch
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.rotations import look_at

FULL_FRAME = (36.0, 24.0)


def test_matching_aspects_give_the_textbook_fov() -> None:
    """A 3:2 image on a 3:2 sensor: every fit agrees, vfov = 2 atan(h / 2f)."""
    for fit in ("fill", "overscan", "horizontal", "vertical"):
        p = pixel_pitch(FULL_FRAME, (600, 400), fit)  # type: ignore[arg-type]
        assert p == pytest.approx(0.06)
        assert fov_deg(35.0 / p, 400) == pytest.approx(math.degrees(2 * math.atan(24 / 70)))
        assert fov_deg(35.0 / p, 600) == pytest.approx(math.degrees(2 * math.atan(36 / 70)))


@pytest.mark.parametrize(
    ("size", "fit", "pitch", "spans"),
    [
        # 4:3 on a 3:2 sensor: fill keeps the sensor's height (the sides are cropped)
        ((640, 480), "fill", 24 / 480, "height"),
        ((640, 480), "vertical", 24 / 480, "height"),
        ((640, 480), "horizontal", 36 / 640, "width"),
        ((640, 480), "overscan", 36 / 640, "width"),
        # 16:9 on a 3:2 sensor: fill keeps the sensor's width (top and bottom cropped)
        ((1920, 1080), "fill", 36 / 1920, "width"),
        ((1920, 1080), "vertical", 24 / 1080, "height"),
        ((1920, 1080), "overscan", 24 / 1080, "height"),
    ],
)
def test_sensor_fit_rule(size: tuple[int, int], fit: str, pitch: float, spans: str) -> None:
    p = pixel_pitch(FULL_FRAME, size, fit)  # type: ignore[arg-type]
    assert p == pytest.approx(pitch, rel=1e-12)
    w_mm, h_mm = size[0] * p, size[1] * p  # the image's extent on the sensor plane
    if spans == "width":
        assert w_mm == pytest.approx(36.0)
    else:
        assert h_mm == pytest.approx(24.0)
    if fit == "fill":  # the image lies inside the sensor
        assert w_mm <= 36.0 + 1e-9 and h_mm <= 24.0 + 1e-9
    if fit == "overscan":  # the sensor lies inside the image
        assert w_mm >= 36.0 - 1e-9 and h_mm >= 24.0 - 1e-9


def test_35mm_full_frame_lens_is_the_fov_camera() -> None:
    """35 mm on full frame at 640x480 (fill): the vfov-37.85-degree pinhole camera."""
    cam = Lens(35.0, FULL_FRAME).camera(640, 480)
    vfov = math.degrees(2 * math.atan(24 / 70))
    ref = PinholeCamera.from_fov(vfov, 640, 480)
    assert (cam.fx, cam.fy, cam.cx, cam.cy) == pytest.approx((ref.fx, ref.fy, ref.cx, ref.cy))
    assert math.degrees(cam.vfov) == pytest.approx(37.849288832, abs=1e-8)
    assert cam.fx == pytest.approx(700.0)  # 35 mm / 0.05 mm per pixel


def test_16_9_frame_crops_the_sensor_height() -> None:
    """A 16:9 frame of a 35 mm full-frame lens: the horizontal fov is the sensor's width."""
    cam = Lens(35.0, FULL_FRAME, "fill").camera(1280, 720)
    assert fov_deg(cam.fx, 1280) == pytest.approx(math.degrees(2 * math.atan(36 / 70)))
    assert fov_deg(cam.fy, 720) < math.degrees(2 * math.atan(24 / 70))
    zoomed = Lens(35.0, FULL_FRAME).camera(1280, 720, focal_mm=70.0)
    assert zoomed.fx == pytest.approx(2 * cam.fx)


def test_axial_distance_is_the_depth_along_the_optical_axis() -> None:
    T = look_at(np.array([0.0, -3.0, 1.0]), np.array([0.0, 0.0, 1.0]))
    poses = np.stack([T, T, T])
    points = np.array([[0.0, 0.0, 1.0], [1.5, 0.0, 0.2], [0.0, -4.0, 1.0]])
    Z = axial_distance(poses, points)
    # straight ahead: 3 m; off the axis at the same depth: still 3 m; behind: -1 m
    assert Z == pytest.approx([3.0, 3.0, -1.0])
