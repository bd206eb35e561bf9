"""The film look's image maths: tone map, sky and ground grid (numpy, no OpenGL).

Tone map
--------
pyrender shades in linear light and writes ``clamp(L ** (1 / 2.2))`` to 8 bits, so
any ``L > 1`` clips: a skin-coloured surface under the example scenes' lights
(``L`` up to about 4) comes out white. The film look therefore renders with every
light (and the ambient) divided by ``ToneMap.headroom`` (4: two stops), which keeps
``L <= headroom`` inside the 8-bit range, and maps each 8-bit level ``c`` back through

``display(c) = aces(gain * headroom * (c / 255) ** 2.2) ** (1 / 2.2)``,

``aces`` the Narkowicz fit of the ACES filmic curve,
``x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)``, and ``gain = 0.72 * 2 ** exposure``
(0.72: the gain that keeps an 18 % grey at 18 %, ``aces(0.13) = 0.18``). The map is
a lookup table of the 256 levels, per channel (the curve runs on each channel). Its
limits: it works from 8-bit input, so light above ``headroom`` still clips before the
curve, and the darkest levels are a little coarser (two stops of the 8 bits are
spent on the headroom); a float framebuffer would avoid both, but pyrender reads
its colour buffer as ``GL_UNSIGNED_BYTE``.

Sky
---
Pixels where nothing is drawn show a sky by the elevation of their ray (world z up):
the horizon colour at 0, the zenith colour straight up (``sqrt`` of the ray's z
component in between), and below the horizon a ground haze. It is painted after the
tone map, in display values.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array, Pose
from shotkit.render.style import GridLines, Sky, ToneMap
from shotkit.scene.ground import is_floor_plane
from shotkit.scene.shapes import PlaneShape
from shotkit.scene.world import World

__all__ = [
    "aces",
    "display_level",
    "ground_grid",
    "sky_image",
    "sky_pixels",
    "sky_table",
    "source_level",
    "tone_lut",
]

#: pyrender's output gamma (``mesh.frag``: ``pow(color, 1 / 2.2)``).
GAMMA = 2.2
#: The gain that keeps an 18 % grey at 18 % through :func:`aces`.
MID_GAIN = 0.72
#: Height (m) of the film look's grid above its floor.
GRID_LIFT = 0.01
#: Most grid lines along an axis the film look draws (``shotfile.shot.MAX_GRID_LINES``).
MAX_LINES = 401


def aces(x: ArrayLike) -> Array:
    """Narkowicz's fit of the ACES filmic tone curve, linear in, linear out in [0, 1].

    Parameters
    ----------
    x : array
        Linear scene values (>= 0).
    """
    v = np.asarray(x, dtype=np.float64)
    y = v * (2.51 * v + 0.03) / (v * (2.43 * v + 0.59) + 0.14)
    return np.clip(y, 0.0, 1.0)


def display_level(tone: ToneMap, level: ArrayLike) -> Array:
    """Display value (0-1) of pyrender's 8-bit output ``level`` (0-255) under ``tone``."""
    lin = (np.asarray(level, dtype=np.float64) / 255.0) ** GAMMA
    gain = MID_GAIN * 2.0**tone.exposure * tone.headroom
    return aces(gain * lin) ** (1.0 / GAMMA)


def tone_lut(tone: ToneMap) -> np.ndarray:
    """The tone map as a lookup table (256,) uint8: output level of each input level."""
    out = np.round(display_level(tone, np.arange(256)) * 255.0)
    return np.clip(out, 0, 255).astype(np.uint8)


def source_level(tone: ToneMap, display: ArrayLike) -> Array:
    """pyrender output levels (0-1) that :func:`display_level` maps nearest to
    ``display`` (0-1, any shape): the clear colour and emissive inputs of a look."""
    d = display_level(tone, np.arange(256))
    want = np.asarray(display, dtype=np.float64)
    idx = np.abs(d[None, :] - want.reshape(-1, 1)).argmin(axis=1)
    return (idx / 255.0).reshape(want.shape)


#: Elevation steps of the sky's colour table (over e in [-1, 1]).
SKY_STEPS = 2048


def sky_table(sky: Sky) -> np.ndarray:
    """The sky's colour (SKY_STEPS, 3) uint8 at ray elevations ``e`` from -1 to 1.

    The horizon colour at ``e = 0`` blended to the zenith colour by ``sqrt(e)``, and
    below the horizon the ground colour blended in over ``e`` from 0 to -0.1.
    """
    e = np.linspace(-1.0, 1.0, SKY_STEPS)
    up = np.sqrt(np.clip(e, 0.0, 1.0))[:, None]
    down = np.clip(-e / 0.1, 0.0, 1.0)[:, None]
    zen, hor, gnd = (np.asarray(c, dtype=np.float64) for c in (sky.zenith, sky.horizon, sky.ground))
    rgb = hor + up * (zen - hor) + down * (gnd - hor)
    return np.clip(np.round(rgb * 255.0), 0, 255).astype(np.uint8)


def sky_pixels(
    camera: PinholeCamera, T_wc: Pose, table: np.ndarray, rows: np.ndarray, cols: np.ndarray
) -> np.ndarray:
    """The sky (n, 3) uint8 at pixels ``rows``, ``cols`` (n,) seen from ``T_wc`` (4, 4):
    the :func:`sky_table` colour of the world z component of each pixel's unit ray."""
    x = (cols.astype(np.float64) + 0.5 - camera.cx) / camera.fx
    y = (rows.astype(np.float64) + 0.5 - camera.cy) / camera.fy
    R = np.asarray(T_wc, dtype=np.float64)[:3, :3]
    e = (R[2, 0] * x + R[2, 1] * y + R[2, 2]) / np.sqrt(x * x + y * y + 1.0)
    k = np.rint((e + 1.0) * (0.5 * (table.shape[0] - 1))).astype(np.intp)
    return table[np.clip(k, 0, table.shape[0] - 1)]


def sky_image(camera: PinholeCamera, T_wc: Pose, sky: Sky) -> np.ndarray:
    """The sky seen from ``T_wc`` (4, 4) through ``camera``: (H, W, 3) uint8
    (:func:`sky_pixels` at every pixel)."""
    rows, cols = np.indices((camera.height, camera.width)).reshape(2, -1)
    rgb = sky_pixels(camera, T_wc, sky_table(sky), rows, cols)
    return rgb.reshape(camera.height, camera.width, 3)


def ground_grid(
    world: World, spacing: float = 1.0, color: tuple[float, float, float] = (0.3, 0.3, 0.32)
) -> GridLines:
    """A ground grid on the scene's largest static floor plane (``scene.ground``).

    Its height is the plane's plus :data:`GRID_LIFT` (lines drawn at the floor's own
    height break up where the depth buffer cannot tell them from it, at grazing
    views), its extent half the plane's smaller side, so that the square grid stays on
    it (whole ``spacing`` steps, at most :data:`MAX_LINES` lines); without a floor
    plane, the plane z = 0 out to 10 m.
    """
    best_area, best_z, best_half = 0.0, 0.0, 10.0
    for name, obj in world.objects.items():
        if not obj.visible or world.is_moving(name) or not isinstance(obj.shape, PlaneShape):
            continue
        T = world.pose(name, 0.0)
        if not is_floor_plane(obj.shape, T):
            continue
        sx, sy = (float(s) for s in obj.shape.size)
        if sx * sy > best_area:
            best_area, best_z, best_half = sx * sy, float(T[2, 3]), 0.5 * min(sx, sy)
    steps = min(int(np.floor(best_half / spacing + 1e-9)), (MAX_LINES - 1) // 2)
    extent = max(steps, 1) * spacing
    return GridLines(spacing=spacing, extent=extent, color=color, z=best_z + GRID_LIFT)
