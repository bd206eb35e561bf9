"""Guides drawn over written frames: thirds, safe frame, desired positions, burn-in.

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
    from PIL import Image, ImageDraw, ImageFont  # start-up: PIL loads to draw overlays only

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
        try:  # Pillow >= 10.1 with FreeType: its built-in font at a size
            font: Any = ImageFont.load_default(size=max(10, round(h / 36)))
        except (TypeError, ImportError):
            font = ImageFont.load_default()
        x0, y0, x1, y1 = d.textbbox((0, 0), text, font=font)
        pad = 4
        top = h - (y1 - y0) - 3 * pad
        d.rectangle([0, top, (x1 - x0) + 2 * pad + pad, h], fill=TEXT_BOX)
        d.text((pad - x0 + pad // 2, top + pad - y0), text, fill=TEXT, font=font)
    return np.asarray(Image.alpha_composite(base, layer).convert("RGB"))
