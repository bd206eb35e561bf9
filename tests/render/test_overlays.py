"""Overlays on written frames: where they are drawn, deterministic bytes, never in the loop."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.render.overlays import SAFE, burn_in_text, draw_overlays

BLACK = np.zeros((120, 160, 3), dtype=np.uint8)


def test_no_overlay_is_the_image_itself():
    assert draw_overlays(BLACK, ()) is BLACK


def test_thirds_and_safe_frame_lines_are_where_they_belong():
    img = draw_overlays(BLACK, ["thirds"])
    assert img[60, 53].max() > 0 and img[60, 107].max() > 0  # x = W/3, 2W/3
    assert img[40, 20].max() > 0 and img[80, 20].max() > 0  # y = H/3, 2H/3
    assert img[10, 10].max() == 0
    safe = draw_overlays(BLACK, ["safe_frame"])
    x = round(0.5 * (1 - SAFE[0]) * 160)
    assert safe[60, x].max() > 0 and safe[60, x + 3].max() == 0


def test_desired_marks_and_burn_in():
    img = draw_overlays(BLACK, ["desired"], desired_px=np.array([[40.0, 30.0], [np.nan, 1.0]]))
    assert img[30, 40, 0] > 200 and img[30, 40, 2] == 0  # yellow cross at (u, v)
    text = burn_in_text("teapot", 12, 0.48)
    assert text == "teapot  frame 00012  t 0.480 s"
    burnt = draw_overlays(BLACK, ["burn_in"], text=text)
    assert burnt[100:, :80].max() > 200 and burnt[:60].max() == 0  # bottom left only
    again = draw_overlays(BLACK, ["burn_in"], text=text)
    assert again.tobytes() == burnt.tobytes()


def test_unknown_overlay_is_refused():
    with pytest.raises(ValueError, match="unknown overlays"):
        draw_overlays(BLACK, ["grid"])


def test_error_marks_put_an_off_frame_position_on_the_edge() -> None:
    """A review picture of a frame that shows only a wall: the desired mark where it
    belongs, the actual position 400 px off to the right drawn on the right edge, and a
    red line between them."""
    from shotkit.render.overlays import ACTUAL, DESIRED, draw_error_marks

    rgb = np.zeros((80, 100, 3), np.uint8)
    out = draw_error_marks(rgb, np.array([[500.0, 40.0]]), np.array([[30.0, 40.0]]), "x")
    assert out is not rgb and not rgb.any()  # a copy; the input is left as it was
    assert tuple(out[40, 30]) == DESIRED[:3]  # the cross's centre
    assert tuple(out[40, 99 - 6]) == ACTUAL[:3]  # the actual dot, clamped 6 px inside
    assert tuple(out[40, 60]) == ACTUAL[:3]  # the error line
    assert out[:10].any()  # the caption


def test_error_marks_skip_a_pair_without_a_position() -> None:
    from shotkit.render.overlays import draw_error_marks

    rgb = np.zeros((40, 40, 3), np.uint8)
    out = draw_error_marks(rgb, np.array([[np.nan, 5.0]]), np.array([[20.0, 20.0]]))
    assert not out.any()
