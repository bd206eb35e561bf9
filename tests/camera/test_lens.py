"""``Lens.summary``: the lens figures of ``summary.json`` over the shot."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.camera.lens import Lens
from shotkit.geometry.pinhole import PinholeCamera


def _camera() -> PinholeCamera:
    return PinholeCamera(fx=800.0, fy=800.0, cx=320.0, cy=240.0, width=640, height=480)


def test_a_zoom_gives_its_focal_lengths_over_the_shot() -> None:
    """A lens that zooms from 24 to 67 mm: the start stays the 24 mm of the file, and
    ``focal_length`` says where it went (a summary of 24 mm alone hid the zoom)."""
    lens = Lens(focal_mm=24.0, sensor_mm=(36.0, 24.0))
    focal = np.array([24.0, 30.0, 67.0, 66.0, np.nan])  # a step without a figure is passed over
    out = lens.summary(_camera(), None, focal)
    assert out["focal_length_mm"] == 24.0
    assert out["focal_length"] == {"start_mm": 24.0, "end_mm": 66.0, "min_mm": 24.0, "max_mm": 67.0}


@pytest.mark.parametrize("focal", [None, np.zeros(0), np.full(3, np.nan)])
def test_a_fixed_lens_is_its_focal_length_all_along(focal: np.ndarray | None) -> None:
    out = Lens(focal_mm=35.0, sensor_mm=(36.0, 24.0)).summary(_camera(), None, focal)
    assert out["focal_length"] == {"start_mm": 35.0, "end_mm": 35.0, "min_mm": 35.0, "max_mm": 35.0}
