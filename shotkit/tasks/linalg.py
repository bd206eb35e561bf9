"""Pseudo-inverse with a relative threshold, its rank and condition number."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from shotkit.geometry.types import Array

DEFAULT_RTOL = 1e-6


class PinvResult(NamedTuple):
    """Moore-Penrose pseudo-inverse of a (k, n) matrix.

    Attributes
    ----------
    pinv : (n, k) array
    rank : int
        Number of singular values kept (``s_i > rtol * s_max``).
    cond : float
        ``s_max / s_min`` over all ``min(k, n)`` singular values (inf if one is zero).
    """

    pinv: Array
    rank: int
    cond: float


def pinv(A: Array, rtol: float = DEFAULT_RTOL) -> PinvResult:
    """Pseudo-inverse of ``A`` (k, n) dropping singular values below ``rtol * s_max``."""
    k, n = A.shape
    if k == 0 or n == 0:
        return PinvResult(np.zeros((n, k)), 0, float("inf"))
    U, sv, Vt = np.linalg.svd(A, full_matrices=False)
    smax = sv[0]
    if smax <= 0.0:
        return PinvResult(np.zeros((n, k)), 0, float("inf"))
    keep = sv > rtol * smax
    rank = int(np.count_nonzero(keep))
    smin = sv[-1]
    cond = float(smax / smin) if smin > 0.0 else float("inf")
    inv_s = np.where(keep, 1.0 / np.where(keep, sv, 1.0), 0.0)
    return PinvResult((Vt.T * inv_s) @ U.T, rank, cond)
