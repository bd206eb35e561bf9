"""The zoom axis of the control vector: its settings and its per-step rate bounds.

With zoom on, the control vector is ``u = (vx, vy, vz, wx, wy, wz, zeta)``: the camera
twist and ``zeta = d(ln z)/dt`` (1/s), the relative rate of change of the focal length
(``z = f / f0``, ``f0`` the start's). The field-of-view range and the rate limit are
bounds on ``zeta`` at each step: ``rate_bounds``. The qp solver keeps them as hard rows;
the projection law clamps ``zeta`` to them after its uniform saturation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shotkit.geometry.pinhole import log_zoom


@dataclass(frozen=True)
class ZoomSettings:
    """The focal length as a controlled axis.

    Attributes
    ----------
    vfov0 : float
        Vertical field of view at the start (degrees): ``z = 1`` there.
    log_min, log_max : float
        Range of ``ln z``: ``log_min <= 0 <= log_max`` (the widest field of view gives
        ``log_min``).
    max_rate : float or None
        Bound on ``|zeta| = |d(ln f)/dt|`` (1/s); None: only the range bounds it.
    """

    vfov0: float
    log_min: float
    log_max: float
    max_rate: float | None = None

    @classmethod
    def from_fov(
        cls, vfov0: float, fov_range: tuple[float, float], max_rate: float | None = None
    ) -> ZoomSettings:
        """From the start's field of view and the range ``(narrowest, widest)`` (degrees)."""
        narrow, wide = fov_range
        return cls(vfov0, log_zoom(vfov0, wide), log_zoom(vfov0, narrow), max_rate)


def rate_bounds(zoom: ZoomSettings, log_z: float, dt: float) -> tuple[float, float]:
    """Bounds ``(lo, hi)`` on ``zeta`` (1/s) for one step of ``dt`` (s) from ``ln z``.

    The range: ``ln z + zeta dt`` stays in ``[log_min, log_max]`` (a step may end exactly
    on a limit); the rate: ``|zeta| <= max_rate``. Always ``lo <= 0 <= hi``, so holding
    the zoom is feasible even if round-off left ``ln z`` a hair outside its range.
    """
    lo = min(0.0, (zoom.log_min - log_z) / dt)
    hi = max(0.0, (zoom.log_max - log_z) / dt)
    if zoom.max_rate is not None:
        lo, hi = max(lo, -zoom.max_rate), min(hi, zoom.max_rate)
    return lo, hi


def clamp_rate(zeta: float, bounds: tuple[float, float]) -> float:
    """``zeta`` (1/s) clamped to ``bounds``."""
    lo, hi = bounds
    return min(max(zeta, lo), hi) if math.isfinite(zeta) else zeta
