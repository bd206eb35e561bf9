"""Runs of true steps in a per-step mask: index ranges and their time spans."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shotkit.geometry.types import Array


def true_runs(mask: ArrayLike) -> list[tuple[int, int]]:
    """Index ranges ``(i0, i1)`` (inclusive, increasing) of the runs of true in ``mask``
    (n,) bool."""
    on = np.asarray(mask, dtype=bool)
    if not on.size:
        return []
    edges = np.diff(np.concatenate([[False], on, [False]]).astype(np.int8))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return [(int(a), int(b)) for a, b in zip(starts, ends, strict=True)]


def run_spans(t: Array, mask: ArrayLike) -> list[list[float]]:
    """``[t0, t1]`` (s, the first and last step's times ``t`` (n,)) of each run of true in
    ``mask`` (n,)."""
    return [[float(t[a]), float(t[b])] for a, b in true_runs(mask)]
