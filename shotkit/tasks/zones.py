"""Screen-space zones: dead zone, soft zone and hard limits of image positions, per row.

For a row whose error is the image position ``e = x - x*`` (normalized coordinates),
with the dead-zone half-width ``d`` and the soft-zone half-width ``s >= d``, the control
law sees the shaped error::

    phi(e) = 0                                   |e| <= d        (no correction)
           = sign(e) (|e| - d)^2 / (2 (s - d))   d < |e| <= s    (rising smoothly)
           = sign(e) (|e| - (s + d) / 2)         |e| > s         (full correction)

``phi`` is continuous with a continuous slope ``phi'(e)`` (0 inside the dead zone, 1
beyond the soft zone), so the twist does not jump when a feature crosses a boundary;
``s = d`` gives ``phi(e) = e - d sign(e)`` (continuous, slope steps from 0 to 1). The
moving-target feed-forward of a row is scaled by ``phi'(e)``: a subject wandering inside
the dead zone moves the camera not at all.

Hard limits ``|e| <= h`` are rows for the ``qp`` solver, velocity dampers: with the gap
``g = h - |e|`` and its rate ``g_dot = -sign(e) (L v + ds)``, each row within ``reach``
of its limit keeps ``g_dot >= -speed g / reach``.

Under a jerk bound (``safety_first`` with accel and jerk bounds: :class:`ImageBraking`)
that linear damper is not viable: it asks the approach rate to decay at ``speed /
reach`` from wherever it is when the row comes into reach, a deceleration (and a jerk)
the camera may not have. The row is then an image-space braking curve
(:mod:`shotkit.tasks.braking`): the approach rate ``u = sgn (L v + ds)`` at most the
:func:`~shotkit.tasks.braking.viable_speed` of the gap, under the image-rate
acceleration and jerk the camera's bounds give along the row (``|L_v| A_v + |L_w| A_w``,
a share of it), within a reach where the camera, approaching as it does, still stops.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.geometry.types import Array, Interaction
from shotkit.tasks.braking import ImageBraking, stop_distance, viable_speed
from shotkit.tasks.qp import Inequalities


@dataclass(frozen=True)
class Zones:
    """Zones of the rows of one task (normalized image units; rows without a zone have
    ``dead = soft = 0`` and ``hard = inf``).

    Attributes
    ----------
    dead, soft, hard : (k,)
        Half-widths of the dead zone, the soft zone and the hard limits, per row.
    reach : (k,)
        Gap to the hard limit under which its damper row applies, per row.
    speed : (k,)
        Closing speed allowed at ``reach`` (normalized units/s), per row.
    """

    dead: Array
    soft: Array
    hard: Array
    reach: Array
    speed: Array

    @property
    def has_hard(self) -> bool:
        return bool(np.isfinite(self.hard).any())

    def shape(self, e: Array) -> tuple[Array, Array]:
        """Shaped error ``phi(e)`` (k,) and its slope ``phi'(e)`` (k,) (module docstring)."""
        a = np.abs(e)
        sgn = np.sign(e)
        d, s = self.dead, self.soft
        width = s - d
        over = a - d
        soft = (a > d) & (a <= s)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = np.where(soft, over * over / (2.0 * np.where(width > 0, width, 1.0)), 0.0)
            qs = np.where(soft, over / np.where(width > 0, width, 1.0), 0.0)
        beyond = (a > s) | (s == 0.0)  # no zone (d = s = 0): the identity, slope 1
        phi = np.where(beyond, sgn * (a - 0.5 * (s + d)), sgn * q)
        slope = np.where(beyond, 1.0, qs)
        return phi, slope

    def rows(
        self,
        e: Array,
        L: Interaction,
        ds: Array | None,
        brake: ImageBraking | None = None,
        v_prev: Array | None = None,
    ) -> Inequalities:
        """The damper rows ``G v <= upper`` (m, 6) of the hard limits within reach.

        Parameters
        ----------
        e : (k,)
            Raw (unshaped) errors of the task's rows.
        L : (k, 6)
            Their interaction matrix (what the control law uses).
        ds : (k,) or None
            Their own image motion (moving targets, camera still).
        brake : ImageBraking or None
            Under a jerk bound: the rows are braking curves (module docstring).
        v_prev : (6,) or None
            The previous twist (camera frame), with ``brake``.
        """
        if brake is not None and v_prev is not None:
            return self._braking_rows(e, L, ds, brake, np.asarray(v_prev, dtype=np.float64))
        gap = self.hard - np.abs(e)
        near = gap < self.reach
        if not near.any():
            return Inequalities(np.zeros((0, L.shape[1])), np.zeros(0))
        sgn = np.where(e[near] >= 0.0, 1.0, -1.0)
        drift = np.zeros(int(near.sum())) if ds is None else ds[near]
        # g_dot = -sgn (L v + ds) >= -speed g / reach  <=>  sgn L v <= speed g / reach - sgn ds
        G = sgn[:, None] * L[near]
        upper = self.speed[near] * gap[near] / self.reach[near] - sgn * drift
        return Inequalities(G, upper)

    def _braking_rows(
        self, e: Array, L: Interaction, ds: Array | None, brake: ImageBraking, v_prev: Array
    ) -> Inequalities:
        """The hard-limit rows as image-space braking curves (module docstring)."""
        hard = np.isfinite(self.hard)
        if not hard.any():
            return Inequalities(np.zeros((0, L.shape[1])), np.zeros(0))
        idx = np.flatnonzero(hard)
        sgn = np.where(e[idx] >= 0.0, 1.0, -1.0)
        drift = np.zeros(idx.size) if ds is None else ds[idx]
        G = sgn[:, None] * L[idx]
        gap = self.hard[idx] - np.abs(e[idx])
        acc, jerk = brake.along(G)
        u_prev = G[:, :6] @ v_prev[:6] + sgn * drift  # approach rate toward the limit
        keep, uppers = [], []
        for j in range(idx.size):
            if acc[j] <= 0.0 or jerk[j] <= 0.0:
                continue
            # the row starts where the image, approaching as it does and accelerating
            # toward the limit as much as it may, still stops
            s = stop_distance(
                np.array([max(u_prev[j], 0.0) + acc[j] * brake.dt]),
                np.array([acc[j]]),
                float(acc[j]),
                float(jerk[j]),
            )
            if gap[j] >= max(float(self.reach[idx[j]]), float(s[0])):
                continue
            v = viable_speed(gap[j : j + 1], u_prev[j : j + 1], float(acc[j]), float(jerk[j]),
                             brake.dt)  # fmt: skip
            up = float(v[0])
            if up < u_prev[j] - acc[j] * brake.dt:
                # no braking the camera has reaches the curve this step (a subject too
                # fast): the linear damper, as without a jerk bound (the row gives way)
                k = idx[j]
                up = float(self.speed[k] * gap[j] / self.reach[k])
            keep.append(j)
            uppers.append(up - sgn[j] * drift[j])
        if not keep:
            return Inequalities(np.zeros((0, L.shape[1])), np.zeros(0))
        return Inequalities(G[keep], np.array(uppers))
