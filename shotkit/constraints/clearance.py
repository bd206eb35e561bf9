"""Clearance: the camera centre's distance to the nearest obstacle surface, per step."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from shotkit.constraints.closest import ShapeSet
from shotkit.constraints.common import select_objects
from shotkit.geometry.types import Array
from shotkit.scene.world import World


def clearance(positions: Array, t: Array, world: World, exclude: Iterable[str] = ()) -> Array:
    """Signed distance (N,) from each camera centre ``positions`` (N, 3) at times ``t``
    (N,) to the nearest surface of every visible, non-ground object not in ``exclude``
    (negative inside an object). NaN when there is no such object."""
    names = select_objects(world, None, exclude, "obstacles", role="obstacle")
    if not names:
        return np.full(positions.shape[0], np.nan)
    shapes = ShapeSet(world, names)
    out = np.empty(positions.shape[0])
    for i, (q, ti) in enumerate(zip(positions, t, strict=True)):
        closest, _ = shapes.closest(q, float(ti), world)
        out[i] = float(np.min(closest.distance))
    return out
