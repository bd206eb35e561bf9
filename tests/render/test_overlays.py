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
