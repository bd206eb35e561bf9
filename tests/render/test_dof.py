"""Depth of field: the circle of confusion against hand computations, the layered blur
on synthetic depth images (sharp pixels kept, far layers blurred), determinism."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.render.dof import FrameFocus, blur_layers, coc_pixels, defocus


def test_the_circle_of_confusion_by_hand() -> None:
    # f = 50 mm, N = 2 (A = 25 mm), focused at 2 m, fy = 1000 px (pitch 0.05 mm):
    # c = A f (d - d_f) / (d (d_f - f)) on the sensor, c fy / f in pixels
    depth = np.array([[4.0, 1.0, 2.0, 0.0]])
    c = coc_pixels(depth, focus_m=2.0, focal_mm=50.0, f_stop=2.0, fy_px=1000.0)
    by_hand = [
        0.025 * 0.05 * 2.0 / (4.0 * 1.95) * 1000.0 / 0.05,  # 4 m: 0.3205 mm = 6.41 px, far
        -0.025 * 0.05 * 1.0 / (1.0 * 1.95) * 1000.0 / 0.05,  # 1 m: 12.82 px, near
        0.0,  # in focus
        0.025 * 0.05 / 1.95 * 1000.0 / 0.05,  # nothing drawn: infinity, A f / (d_f - f)
    ]
    np.testing.assert_allclose(c[0], by_hand, rtol=1e-12, atol=1e-12)
    assert c[0, 0] == pytest.approx(6.4103, abs=1e-4)
    # stopping down halves the circle; a longer lens at the same pixels grows it
    half = coc_pixels(depth, 2.0, 50.0, 4.0, 1000.0)
    np.testing.assert_allclose(half, c / 2.0, rtol=1e-12)


def _scene(h: int = 40, w: int = 60) -> tuple[np.ndarray, np.ndarray]:
    """A sharp subject (left half, depth 2 m) before a striped far wall (8 m)."""
    rgb = np.zeros((h, w, 3), dtype=np.uint8)
    rgb[:, :, 0] = 200
    stripes = (np.arange(w) // 3) % 2 == 0
    rgb[:, stripes, 1] = 255
    rgb[:, ~stripes, 1] = 0
    depth = np.full((h, w), 8.0, dtype=np.float32)
    depth[:, : w // 2] = 2.0
    return rgb, depth


def test_sharp_pixels_stay_and_the_far_layer_blurs() -> None:
    rgb, depth = _scene()
    coc = coc_pixels(depth, 2.0, 50.0, 2.0, 1000.0)
    out = blur_layers(rgb, coc)
    w = rgb.shape[1]
    # the subject in focus, with nothing nearer over it: every byte kept
    np.testing.assert_array_equal(out[:, : w // 2], rgb[:, : w // 2])
    # the far stripes (circle 9.6 px) are smoothed to about their mean, 127.5
    far = out[:, w // 2 + 8 : -8, 1].astype(float)  # away from the subject and the edge
    assert far.std() < 0.1 * rgb[:, w // 2 :, 1].astype(float).std()
    assert abs(far.mean() - 127.5) < 20
    # no dark fringe where the far wall meets the subject: its red stays 200
    assert np.all(out[:, w // 2 :, 0] == 200)


def test_a_near_blur_spreads_over_the_sharp_layer_behind() -> None:
    rgb, depth = _scene()
    coc = coc_pixels(depth, 8.0, 50.0, 2.0, 1000.0)  # focus on the wall: the subject is near
    out = blur_layers(rgb, coc)
    w = rgb.shape[1]
    np.testing.assert_array_equal(out[:, -5:], rgb[:, -5:])  # far from the subject: kept
    assert not np.array_equal(out[:, w // 2 : w // 2 + 3], rgb[:, w // 2 : w // 2 + 3])


def test_all_in_focus_is_the_same_image() -> None:
    rgb, depth = _scene()
    assert blur_layers(rgb, np.zeros(depth.shape)) is rgb
    flat_depth = np.full(depth.shape, 2.0)
    np.testing.assert_array_equal(blur_layers(rgb, coc_pixels(flat_depth, 2.0, 50, 2, 1e3)), rgb)


def test_the_blur_is_deterministic() -> None:
    rgb, depth = _scene()
    rng = np.random.default_rng(3)
    noisy = rng.integers(0, 256, rgb.shape, dtype=np.uint8)
    depth = depth * rng.uniform(0.5, 2.0, depth.shape)
    coc = coc_pixels(depth, 3.0, 85.0, 1.8, 800.0)
    a, b = blur_layers(noisy, coc), blur_layers(noisy.copy(), coc.copy())
    assert a.tobytes() == b.tobytes()
    assert a.dtype == np.uint8 and a.shape == noisy.shape


def test_a_frame_without_a_focus_is_left_sharp() -> None:
    rgb, depth = _scene()
    focus = FrameFocus(np.array([np.nan, 2.0, 0.01]), np.full(3, 50.0), 2.0)
    assert defocus(rgb, depth, focus, 0, 1000.0) is rgb  # no focus (target behind)
    assert defocus(rgb, depth, focus, 2, 1000.0) is rgb  # nearer than the focal length
    assert not np.array_equal(defocus(rgb, depth, focus, 1, 1000.0), rgb)
    part = focus.chunk(1, 3)
    assert part.focus_m.tolist() == [2.0, 0.01] and part.f_stop == 2.0
