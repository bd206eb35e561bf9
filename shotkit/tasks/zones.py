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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.geometry.types import Array, Interaction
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

    def rows(self, e: Array, L: Interaction, ds: Array | None) -> Inequalities:
        """The damper rows ``G v <= upper`` (m, 6) of the hard limits within reach.

        Parameters
        ----------
        e : (k,)
            Raw (unshaped) errors of the task's rows.
        L : (k, 6)
            Their interaction matrix (what the control law uses).
        ds : (k,) or None
            Their own image motion (moving targets, camera still).
        """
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
