"""Guides drawn over written frames: thirds, safe frame, desired positions, burn-in;
and the marks of a review picture (``draw_error_marks``).

Drawn with Pillow on the finished RGB image, after rendering, on the frames that are
written only (never on an image in the loop: lighting sensor, visibility). Same inputs,
same pixels: nothing depends on the time of day or the machine (the burn-in uses
Pillow's built-in default font).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from shotkit.geometry.types import Array
from shotkit.render.style import OVERLAYS

#: RGBA of the guide lines (thirds, safe frame), the desired-position marks, and the
#: burn-in's text and box.
GUIDE = (255, 255, 255, 110)
DESIRED = (255, 210, 0, 255)
TEXT = (255, 255, 255, 255)
TEXT_BOX = (0, 0, 0, 150)
#: Safe-frame rectangles, as fractions of the frame: action safe, title safe.
SAFE = (0.9, 0.8)


def burn_in_text(name: str, frame: int, t: float) -> str:
    """``"teapot  frame 00012  t 0.480 s"``."""
    return f"{name}  frame {frame:05d}  t {t:.3f} s"


def draw_overlays(
    rgb: np.ndarray,
    overlays: Sequence[str],
    *,
    desired_px: Array | None = None,
    text: str = "",
) -> np.ndarray:
    """A copy of ``rgb`` (H, W, 3) uint8 with the named overlays drawn, in ``OVERLAYS`` order.

    Parameters
    ----------
    rgb : (H, W, 3) uint8
    overlays : sequence of str
        Names from ``OVERLAYS``; empty returns ``rgb`` itself.
    desired_px : (m, 2), optional
        Pixel coordinates of the desired feature positions (``desired``): a cross and a
        circle each; non-finite rows are skipped.
    text : str
        The ``burn_in`` line, drawn bottom left on a dark box.
    """
    if not overlays:
        return rgb
    from PIL import Image, ImageDraw  # start-up: PIL loads to draw overlays only

    unknown = [o for o in overlays if o not in OVERLAYS]
    if unknown:
        raise ValueError(f"unknown overlays {unknown} (known: {', '.join(OVERLAYS)})")
    h, w = rgb.shape[:2]
    lw = max(1, round(h / 480))
    base = Image.fromarray(rgb).convert("RGBA")
    layer = Image.new("RGBA", base.size, (0, 0, 0, 0))
    d = ImageDraw.Draw(layer)
    if "thirds" in overlays:
        for k in (1, 2):
            x, y = round(k * w / 3), round(k * h / 3)
            d.line([(x, 0), (x, h)], fill=GUIDE, width=lw)
            d.line([(0, y), (w, y)], fill=GUIDE, width=lw)
    if "safe_frame" in overlays:
        for s in SAFE:
            mx, my = 0.5 * (1 - s) * w, 0.5 * (1 - s) * h
            d.rectangle(
                [round(mx), round(my), round(w - mx) - 1, round(h - my) - 1],
                outline=GUIDE,
                width=lw,
            )
    if "desired" in overlays and desired_px is not None:
        r = 6 * lw
        for u, v in np.asarray(desired_px, dtype=np.float64).reshape(-1, 2):
            if not (np.isfinite(u) and np.isfinite(v)):
                continue
            d.line([(u - r, v), (u + r, v)], fill=DESIRED, width=lw)
            d.line([(u, v - r), (u, v + r)], fill=DESIRED, width=lw)
            d.ellipse([u - r, v - r, u + r, v + r], outline=DESIRED, width=lw)
    if "burn_in" in overlays and text:
        font = _font(h)
        x0, y0, x1, y1 = d.textbbox((0, 0), text, font=font)
        pad = 4
        top = h - (y1 - y0) - 3 * pad
        d.rectangle([0, top, (x1 - x0) + 2 * pad + pad, h], fill=TEXT_BOX)
        d.text((pad - x0 + pad // 2, top + pad - y0), text, fill=TEXT, font=font)
    return np.asarray(Image.alpha_composite(base, layer).convert("RGB"))


#: RGBA of a review picture's actual image positions and their error lines.
ACTUAL = (255, 60, 60, 255)


def _font(h: int) -> Any:
    """Pillow's built-in font at a size for a frame ``h`` pixels high."""
    from PIL import ImageFont  # start-up: PIL loads to draw overlays only

    try:  # Pillow >= 10.1 with FreeType: its built-in font at a size
        return ImageFont.load_default(size=max(10, round(h / 36)))
    except (TypeError, ImportError):
        return ImageFont.load_default()


def _on_frame(u: float, v: float, w: int, h: int, margin: float) -> tuple[float, float, bool]:
    """``(u, v)`` clamped into the frame (``margin`` px in), and whether it was in it."""
    inside = 0.0 <= u < w and 0.0 <= v < h
    return min(max(u, margin), w - 1 - margin), min(max(v, margin), h - 1 - margin), inside


def draw_error_marks(
    rgb: np.ndarray, actual_px: Array, desired_px: Array, caption: str = ""
) -> np.ndarray:
    """A copy of ``rgb`` (H, W, 3) uint8 showing a framing error: each desired position
    (the ``desired`` overlay's cross and circle), each actual one (a red dot), a red
    line between them, and ``caption`` on a dark band at the top.

    A position off the frame is drawn on its edge as a hollow square, so that a frame
    that shows only a wall still says where the subject went.

    Parameters
    ----------
    rgb : (H, W, 3) uint8
    actual_px, desired_px : (m, 2)
        Pixel coordinates, the same points in the same order; a pair with a non-finite
        coordinate is skipped.
    caption : str
        One line, e.g. the failed check's message and time.
    """
    from PIL import Image, ImageDraw  # start-up: PIL loads to draw overlays only

    h, w = rgb.shape[:2]
    lw = max(1, round(h / 480))
    r = 6 * lw
    base = Image.fromarray(rgb).convert("RGBA")
    layer = Image.new("RGBA", base.size, (0, 0, 0, 0))
    d = ImageDraw.Draw(layer)
    pairs = zip(
        np.asarray(actual_px, np.float64).reshape(-1, 2),
        np.asarray(desired_px, np.float64).reshape(-1, 2),
        strict=True,
    )
    for a, s in pairs:
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(s))):
            continue
        au, av, a_in = _on_frame(float(a[0]), float(a[1]), w, h, r)
        su, sv, s_in = _on_frame(float(s[0]), float(s[1]), w, h, r)
        d.line([(au, av), (su, sv)], fill=ACTUAL, width=lw)
        for u, v, inside, colour in ((su, sv, s_in, DESIRED), (au, av, a_in, ACTUAL)):
            if not inside:
                d.rectangle([u - r, v - r, u + r, v + r], outline=colour, width=lw)
        d.line([(su - r, sv), (su + r, sv)], fill=DESIRED, width=lw)
        d.line([(su, sv - r), (su, sv + r)], fill=DESIRED, width=lw)
        d.ellipse([su - r, sv - r, su + r, sv + r], outline=DESIRED, width=lw)
        d.ellipse([au - r / 2, av - r / 2, au + r / 2, av + r / 2], fill=ACTUAL)
    if caption:
        font = _font(h)
        x0, y0, _, y1 = d.textbbox((0, 0), caption, font=font)
        pad = 4
        d.rectangle([0, 0, w, (y1 - y0) + 2 * pad], fill=TEXT_BOX)
        d.text((pad - x0, pad - y0), caption, fill=TEXT, font=font)
    return np.asarray(Image.alpha_composite(base, layer).convert("RGB"))
