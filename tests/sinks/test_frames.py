"""The frames sink's PNG writer: the one place frames become PNG files."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from shotkit.errors import UsageError
from shotkit.sinks.frames import PngWriter


@pytest.mark.parametrize("level", [-1, 10])
def test_a_level_outside_0_to_9_is_refused(level: int) -> None:
    with pytest.raises(UsageError, match="PNG compress level must be 0-9"):
        PngWriter(level)


def test_the_writer_keeps_the_pixels_and_its_bytes_depend_only_on_them(tmp_path) -> None:
    rgb = np.random.default_rng(1).integers(0, 256, (12, 16, 3), dtype=np.uint8)
    w = PngWriter()
    assert w.suffix == ".png"
    w(tmp_path / "a.png", rgb)
    w(tmp_path / "b.png", rgb.copy())
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    with Image.open(tmp_path / "a.png") as im:
        assert np.array_equal(np.asarray(im), rgb)
