"""Depth of field of the written frames: a layered blur by the circle of confusion.

A thin lens of focal length ``f`` at f-number ``N`` (aperture ``A = f / N``) focused
at ``d_f`` images a point at depth ``d`` as a disc on the sensor of diameter

``c = A f |d - d_f| / (d (d_f - f))``

(``c -> A f / (d_f - f)`` as ``d -> inf``; ``docs/depth_of_field.md``). On a sensor of
pixel pitch ``p`` (mm) it covers ``c / p`` pixels; with ``fy = f / p`` the pixel
focal length, ``c_px = c fy / f``.

The blur (:func:`blur_layers`) splits the pixels into layers by their signed circle
(far positive, near negative) in bins of radius growing by :data:`BIN_RATIO` from
:data:`SHARP_RADIUS` (under it a pixel is sharp), blurs each layer's colour and
coverage with a kernel of the bin's radius (a Gaussian of sigma ``r / 2``: the
standard deviation of a uniform disc of radius ``r``), and composites them back to
front (far, sharp, near), keeping the accumulated colour and coverage apart so that
the blurred edge of a far layer behind a sharp subject does not darken. A sharp
pixel with no blurred near layer over it keeps its exact value. Pixels where nothing
was drawn (depth 0: the sky) are at infinity. Everything is numpy and
``scipy.ndimage``, deterministic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from shotkit.geometry.types import Array

__all__ = [
    "BIN_RATIO",
    "MAX_RADIUS",
    "SHARP_RADIUS",
    "FrameFocus",
    "blur_layers",
    "coc_pixels",
    "defocus",
]

#: Circle radius (px) under which a pixel is left sharp.
SHARP_RADIUS = 0.5
#: Ratio of the radii of successive layers.
BIN_RATIO = 1.5
#: Largest blur radius (px); a larger circle is blurred at this radius.
MAX_RADIUS = 32.0


@dataclass(frozen=True)
class FrameFocus:
    """The lens of each output frame, for the depth of field (``sim.rendered``).

    Attributes
    ----------
    focus_m : (F,) float
        Focus distance (m) of each frame; NaN: none (the frame is left sharp).
    focal_mm : (F,) float
        Focal length (mm) of each frame.
    f_stop : float
        f-number.
    """

    focus_m: Array
    focal_mm: Array
    f_stop: float

    def chunk(self, a: int, b: int) -> FrameFocus:
        """Frames ``a`` to ``b - 1``."""
        return FrameFocus(self.focus_m[a:b], self.focal_mm[a:b], self.f_stop)


def defocus(rgb: np.ndarray, depth: Array, focus: FrameFocus, j: int, fy_px: float) -> np.ndarray:
    """Frame ``j`` of ``focus`` blurred: ``rgb`` (H, W, 3) uint8 by its ``depth`` (H, W)
    (m, 0 where nothing is seen) through a camera of ``fy_px`` pixels focal length.

    A frame without a focus (NaN) or focused nearer than the focal length is returned
    as it is.
    """
    d_f, f = float(focus.focus_m[j]), float(focus.focal_mm[j])
    if not (math.isfinite(d_f) and d_f > f / 1000.0):
        return rgb
    return blur_layers(rgb, coc_pixels(depth, d_f, f, focus.f_stop, fy_px))


def coc_pixels(depth: Array, focus_m: float, focal_mm: float, f_stop: float, fy_px: float) -> Array:
    """Signed circle of confusion diameter (px) of each pixel: far > 0, near < 0.

    Parameters
    ----------
    depth : (H, W) float
        Camera-frame Z (m) of each pixel; 0 (or less) where nothing is seen, taken
        as infinitely far.
    focus_m : float
        Focus distance ``d_f`` (m) along the optical axis; must exceed the focal length.
    focal_mm : float
        Focal length ``f`` (mm).
    f_stop : float
        f-number ``N``.
    fy_px : float
        Focal length in pixels (``f / pitch``) of the frame.

    Returns
    -------
    (H, W) float64
        ``c fy / f`` with ``c = (f / N) f (d - d_f) / (d (d_f - f))`` (all in m).
    """
    f = focal_mm / 1000.0
    aperture = f / f_stop
    d = np.asarray(depth, dtype=np.float64)
    far = d <= 0.0
    safe = np.where(far, 1.0, d)
    c = aperture * f * (safe - focus_m) / (safe * (focus_m - f))
    c = np.where(far, aperture * f / (focus_m - f), c)
    return c * fy_px / f


def _bin_radii(max_radius: float) -> Array:
    """Radii (px) of the layers: SHARP_RADIUS * BIN_RATIO**k up to ``max_radius``."""
    n = max(1, math.ceil(math.log(max_radius / SHARP_RADIUS) / math.log(BIN_RATIO)))
    return SHARP_RADIUS * BIN_RATIO ** np.arange(n + 1)


def _blur(stack: np.ndarray, radius: float) -> np.ndarray:
    """``stack`` (4, h, w) float32 blurred in its last two axes by a Gaussian of sigma
    ``r / 2``.

    From a radius of 4 px the blur runs at a half (8 px: a quarter) of the resolution:
    block means down, the Gaussian, then nearest up and a box of the block's size (a
    linear interpolation); the blocks' own spread (variance ``k^2 / 6``) is taken off
    the Gaussian's.
    """
    sigma = radius / 2.0
    k = 1 if radius < 4.0 else (2 if radius < 8.0 else 4)
    if k == 1:
        return ndimage.gaussian_filter(stack, (0.0, sigma, sigma), truncate=3.0, mode="nearest")
    n, h, w = stack.shape
    H, W = -(-h // k) * k, -(-w // k) * k
    padded = np.pad(stack, ((0, 0), (0, H - h), (0, W - w)), mode="edge")
    small = padded.reshape(n, H // k, k, W // k, k).mean(axis=(2, 4), dtype=np.float32)
    s = math.sqrt(max(sigma * sigma - k * k / 6.0, 0.25)) / k
    small = ndimage.gaussian_filter(small, (0.0, s, s), truncate=3.0, mode="nearest")
    big = small.repeat(k, axis=1).repeat(k, axis=2)
    big = ndimage.uniform_filter(big, (1, k, k), mode="nearest")
    return big[:, :h, :w]


def _layer(
    img: np.ndarray, bins: Array, k: int, radius: float
) -> tuple[tuple[slice, slice], np.ndarray, np.ndarray] | None:
    """Blurred colour (3, h, w) (premultiplied) and coverage (h, w) of layer ``k`` on
    its crop; ``img`` is (3, H, W) float32."""
    mask = bins == k
    rows = np.flatnonzero(mask.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(mask.any(axis=0))
    pad = 0 if radius <= 0 else math.ceil(1.5 * radius) + 1
    h, w = mask.shape
    box = (
        slice(max(rows[0] - pad, 0), min(rows[-1] + pad + 1, h)),
        slice(max(cols[0] - pad, 0), min(cols[-1] + pad + 1, w)),
    )
    m = mask[box].astype(np.float32)
    stack = np.concatenate([img[:, box[0], box[1]] * m, m[None]], axis=0)
    if radius > 0:
        stack = _blur(stack, radius)
    return box, stack[:3], stack[3]


def blur_layers(rgb: np.ndarray, coc: Array, max_radius: float = MAX_RADIUS) -> np.ndarray:
    """The image ``rgb`` (H, W, 3) uint8 blurred by its circles ``coc`` (H, W) (px).

    Parameters
    ----------
    rgb : (H, W, 3) uint8
        The sharp frame.
    coc : (H, W) float
        Signed circle of confusion diameter per pixel (:func:`coc_pixels`).
    max_radius : float
        Largest blur radius (px).

    Returns
    -------
    (H, W, 3) uint8
        A new image; ``rgb`` itself when every pixel is sharp.
    """
    radius = np.minimum(np.abs(np.asarray(coc, dtype=np.float64)) / 2.0, max_radius)
    if not np.any(radius >= SHARP_RADIUS):
        return rgb
    edges = _bin_radii(max_radius)
    # bin 0: sharp; bin j >= 1: radius in [edges[j-1], edges[j]), blurred at their mean
    level = np.searchsorted(edges, radius, side="right")
    level = np.minimum(level, edges.size - 1)
    centres = np.concatenate([[0.0], np.sqrt(edges[:-1] * edges[1:])])
    centres = np.minimum(centres, max_radius)
    signed = np.where(np.asarray(coc) < 0, -level, level)
    order = [*range(edges.size - 1, 0, -1), 0, *range(-1, -edges.size, -1)]
    img = np.ascontiguousarray(rgb.transpose(2, 0, 1), dtype=np.float32)
    acc = np.zeros_like(img)
    cover = np.zeros(rgb.shape[:2], dtype=np.float32)
    for k in order:
        got = _layer(img, signed, k, float(centres[abs(k)]))
        if got is None:
            continue
        (rs, cs), colour, alpha = got
        keep = 1.0 - alpha
        acc[:, rs, cs] = acc[:, rs, cs] * keep + colour
        cover[rs, cs] = cover[rs, cs] * keep + alpha
    seen = cover > 1e-6
    out = img.copy()
    out[:, seen] = acc[:, seen] / cover[seen]
    out = out.transpose(1, 2, 0)
    return np.clip(np.round(out), 0, 255).astype(np.uint8)
