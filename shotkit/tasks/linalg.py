"""Pseudo-inverse with a relative threshold, its rank and condition number.

The SVD goes straight to LAPACK's dgesdd through scipy (the routine numpy.linalg.svd
calls), which halves the wrapper overhead on the small matrices of a control step.
scipy.linalg is imported at the first SVD, not with the module: ``validate`` and
``compile`` load no LAPACK wrapper (150 ms of start-up, half of it numpy.f2py).
"""

from __future__ import annotations

from functools import cache
from typing import Any, NamedTuple

import numpy as np

from shotkit.geometry.types import Array

DEFAULT_RTOL = 1e-6


@cache
def _gesdd() -> Any:
    """LAPACK's dgesdd, through scipy (imported once, at the first call)."""
    from scipy.linalg.lapack import dgesdd  # start-up: scipy.linalg costs ~150 ms

    return dgesdd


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
    U, sv, Vt, info = _gesdd()(A, compute_uv=1, full_matrices=0)
    if info != 0:
        raise np.linalg.LinAlgError("SVD did not converge")
    smax, smin = float(sv[0]), float(sv[-1])
    if smin > rtol * smax:  # full rank, nothing dropped: the usual case, kept fast
        return PinvResult((Vt.T / sv) @ U.T, int(sv.shape[0]), smax / smin)
    if smax <= 0.0:
        return PinvResult(np.zeros((n, k)), 0, float("inf"))
    keep = sv > rtol * smax
    rank = int(np.count_nonzero(keep))
    cond = float(smax / smin) if smin > 0.0 else float("inf")
    inv_s = np.where(keep, 1.0 / np.where(keep, sv, 1.0), 0.0)
    return PinvResult((Vt.T * inv_s) @ U.T, rank, cond)
