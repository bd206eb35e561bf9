"""Pinhole intrinsics: field of view, pixels <-> normalized <-> frame fractions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera, project, to_camera
from shotkit.geometry.rotations import look_at


def test_from_fov_focal_length():
    cam = PinholeCamera.from_fov(60.0, 640, 480)
    f = 240.0 / math.tan(math.radians(30.0))
    assert cam.fx == pytest.approx(f, rel=1e-15)
    assert cam.fy == pytest.approx(f, rel=1e-15)
    assert cam.fx == pytest.approx(415.69219381653056, rel=1e-14)
    assert (cam.cx, cam.cy, cam.width, cam.height) == (320.0, 240.0, 640, 480)
    assert cam.vfov == pytest.approx(math.radians(60.0), rel=1e-14)


@pytest.mark.parametrize("vfov", [10.0, 45.0, 90.0, 150.0])
def test_vfov_round_trip_and_frame_edges(vfov):
    cam = PinholeCamera.from_fov(vfov, 1920, 1080)
    assert cam.vfov == pytest.approx(math.radians(vfov), rel=1e-14)
    # the top and bottom edges of the frame are at +-tan(vfov / 2) in normalized units
    top = cam.to_normalized(np.array([cam.cx, 0.0]))
    bottom = cam.to_normalized(np.array([cam.cx, float(cam.height)]))
    t = math.tan(math.radians(vfov) / 2.0)
    np.testing.assert_allclose(top, [0.0, -t], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(bottom, [0.0, t], rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("vfov", [0.0, 180.0, -10.0, 200.0])
def test_from_fov_rejects_bad_fov(vfov):
    with pytest.raises(ValueError, match="field of view"):
        PinholeCamera.from_fov(vfov, 640, 480)


def test_pixel_normalized_round_trip(rng):
    cam = PinholeCamera(500.0, 480.0, 317.5, 241.25, 640, 480)
    for shape in [(2,), (7, 2), (3, 4, 2)]:
        xy = rng.normal(scale=0.5, size=shape)
        np.testing.assert_allclose(cam.to_normalized(cam.to_pixels(xy)), xy, atol=1e-15)
        uv = rng.uniform(0.0, 640.0, size=shape)
        np.testing.assert_allclose(cam.to_pixels(cam.to_normalized(uv)), uv, atol=1e-12)
        assert cam.to_pixels(xy).shape == shape


def test_pixel_known_values():
    cam = PinholeCamera(500.0, 400.0, 320.0, 240.0, 640, 480)
    np.testing.assert_array_equal(cam.to_pixels(np.array([0.0, 0.0])), [320.0, 240.0])
    np.testing.assert_array_equal(cam.to_pixels(np.array([0.1, -0.2])), [370.0, 160.0])
    np.testing.assert_array_equal(cam.to_normalized(np.array([0.0, 0.0])), [-0.64, -0.6])


def test_fraction_to_normalized():
    cam = PinholeCamera.from_fov(60.0, 640, 480)
    np.testing.assert_array_equal(cam.fraction_to_normalized(np.array([0.5, 0.5])), [0.0, 0.0])
    tl = cam.fraction_to_normalized(np.array([0.0, 0.0]))
    np.testing.assert_allclose(tl, [-320.0 / cam.fx, -240.0 / cam.fy], rtol=1e-15)
    br = cam.fraction_to_normalized(np.array([1.0, 1.0]))
    np.testing.assert_allclose(br, -tl, rtol=1e-15)
    # rule of thirds, upper-left power point, vectorized
    thirds = cam.fraction_to_normalized(np.array([[1 / 3, 1 / 3], [2 / 3, 2 / 3]]))
    np.testing.assert_allclose(thirds[0], [-(320 / 3) / cam.fx, -80.0 / cam.fy], rtol=1e-14)
    np.testing.assert_allclose(thirds[1], -thirds[0], rtol=1e-14)


def test_scaled_keeps_fov_and_fractions():
    cam = PinholeCamera.from_fov(55.0, 1280, 720)
    small = cam.scaled(320, 180)
    assert (small.width, small.height) == (320, 180)
    assert small.vfov == pytest.approx(cam.vfov, rel=1e-15)
    hfov = 2.0 * math.atan2(cam.width / 2.0, cam.fx)
    assert 2.0 * math.atan2(small.width / 2.0, small.fx) == pytest.approx(hfov, rel=1e-15)
    fr = np.array([[0.0, 0.0], [0.25, 0.8], [1.0, 1.0]])
    np.testing.assert_allclose(
        small.fraction_to_normalized(fr), cam.fraction_to_normalized(fr), rtol=1e-14
    )
    # the same camera built directly at the small resolution
    direct = PinholeCamera.from_fov(55.0, 320, 180)
    for a in ("fx", "fy", "cx", "cy"):
        assert getattr(small, a) == pytest.approx(getattr(direct, a), rel=1e-14)


def test_project_and_to_camera(rng):
    T_wc = look_at([1.0, -2.0, 1.5], [0.0, 0.0, 0.0])
    P_w = rng.normal(scale=0.3, size=(6, 3))
    P_c = to_camera(se3.inv(T_wc), P_w)
    np.testing.assert_allclose(se3.transform_points(T_wc, P_c), P_w, atol=1e-14)
    xy = project(P_c)
    np.testing.assert_allclose(xy * P_c[:, 2:3], P_c[:, :2], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(project(np.array([2.0, -1.0, 4.0])), [0.5, -0.25])
