"""PNG files of rendered images: the one encoder of frames, plots' images and artifacts."""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: zlib level of the PNG frames: 1 is ~4x faster to encode than Pillow's default 6 for
#: files ~10-25 % larger on rendered frames (see benchmarks/bench_render.py).
PNG_COMPRESS_LEVEL = 1


def write_png(path: Path, rgb: np.ndarray, compress_level: int = PNG_COMPRESS_LEVEL) -> None:
    """Write an RGB image (H, W, 3) uint8 as PNG (no timestamp: same pixels, same bytes)."""
    from PIL import Image  # start-up: PIL loads only to write an image

    Image.fromarray(rgb).save(path, format="PNG", compress_level=compress_level)
