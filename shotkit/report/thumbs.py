"""The contact sheet: frames picked evenly over a shot, as small embedded JPEGs."""

from __future__ import annotations

import base64
import io
from pathlib import Path

import numpy as np

from shotkit.safeio import read_image

__all__ = ["contact_indices", "thumbnail"]


def contact_indices(count: int, n: int = 16) -> list[int]:
    """``n`` frame indices spread evenly over ``count`` frames, first and last included.

    Parameters
    ----------
    count : int
        Number of frames.
    n : int
        Most indices wanted.

    Returns
    -------
    list of int
        Sorted, distinct; all of ``range(count)`` when ``count <= n``.
    """
    if count <= n:
        return list(range(count))
    picks = np.round(np.linspace(0, count - 1, n)).astype(int)
    return sorted({int(i) for i in picks})


def thumbnail(path: Path, width: int = 320) -> tuple[str, int, int] | None:
    """A frame shrunk to ``width`` pixels, as a ``data:image/jpeg`` URI.

    Parameters
    ----------
    path : Path
        An image file.
    width : int
        Width of the thumbnail (never larger than the image).

    Returns
    -------
    (uri, width, height) or None
        None when the file cannot be read as an image. The same file gives the same
        bytes (Pillow's JPEG encoder has no timestamp).

    Raises
    ------
    SpecError
        Not a regular file (a FIFO would block), or an image over
        :data:`~shotkit.limits.MAX_FRAME_SIDE` pixels a side (a decompression bomb).
    """
    from PIL import Image, UnidentifiedImageError  # start-up: PIL loads only to draw the thumbnails

    try:
        rgb = read_image(path)
    except (OSError, UnidentifiedImageError, ValueError):
        return None
    w, h = rgb.size
    if w > width:
        h = max(1, round(h * width / w))
        w = width
        rgb = rgb.resize((w, h), Image.Resampling.LANCZOS)
    buf = io.BytesIO()
    rgb.save(buf, format="JPEG", quality=82)
    uri = "data:image/jpeg;base64," + base64.b64encode(buf.getvalue()).decode("ascii")
    return uri, w, h
