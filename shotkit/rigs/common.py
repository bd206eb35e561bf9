"""What the rigs share: equality rows for the ``qp`` solver."""

from __future__ import annotations

import numpy as np

from shotkit.geometry.types import Array
from shotkit.tasks.qp import RIG, Inequalities

#: Half-width (m/s or rad/s) of the band an equality row is kept in.
EQUALITY_TOL = 1e-7


def equality_rows(G: Array, b: Array) -> Inequalities:
    """``G v = b`` (m, 6) as the two-sided rows ``|G v - b| <= EQUALITY_TOL``."""
    return Inequalities(
        np.vstack([G, -G]), np.concatenate([b + EQUALITY_TOL, EQUALITY_TOL - b]), RIG
    )


def world_linear_rows(R_wc: Array, directions: Array) -> Array:
    """Rows (m, 6) giving ``d_i . (R_wc v_lin)``: the world velocity of the camera centre
    along the unit directions ``d`` (m, 3)."""
    G = np.zeros((directions.shape[0], 6))
    G[:, :3] = directions @ R_wc
    return G
