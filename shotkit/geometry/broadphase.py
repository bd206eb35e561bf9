"""Broad phase: which of many fixed bounding spheres can come near a point or a segment.

:class:`SphereIndex` keeps the centres of ``n`` spheres in a k-d tree
(:class:`scipy.spatial.cKDTree`). For a query shape ``Q`` (a point or a segment) and a
distance ``R`` it returns the indices of a *superset* of the spheres with

    ``dist(c_i, Q) <= R + r_i``

in no particular order, each once: the tree is asked for the centres within
``R + r_max`` of ``Q`` (spheres much larger than the rest are kept apart and always
returned). The caller runs its own exact test on the candidates: culling changes how
many objects are looked at, never which ones pass.

Units are the caller's (metres in shotkit); frames: the centres' frame (world).
"""

from __future__ import annotations

import math

import numpy as np

from shotkit.geometry.types import Array, Index, Vec3

#: A sphere larger than this many times the median radius (and than 1e-6) is not put in
#: the tree (it would widen every query by its radius): it is always a candidate.
_BIG = 4.0


class SphereIndex:
    """Fixed spheres (centres ``(n, 3)``, radii ``(n,)``) ready for proximity queries.

    Parameters
    ----------
    centres : (n, 3)
        Sphere centres.
    radii : (n,)
        Radii (>= 0).
    radius_factor : float
        Each radius is multiplied by this (>= 0) before use.

    Notes
    -----
    Building costs O(n log n); a query O(log n + k) for k spheres returned.
    """

    def __init__(self, centres: Array, radii: Array, radius_factor: float = 1.0) -> None:
        c = np.asarray(centres, dtype=np.float64).reshape(-1, 3)
        r = np.asarray(radii, dtype=np.float64).reshape(-1)
        if r.shape[0] != c.shape[0]:
            raise ValueError(f"{c.shape[0]} centres but {r.shape[0]} radii")
        if not (np.isfinite(c).all() and np.isfinite(r).all()) or (r < 0.0).any():
            raise ValueError("centres and radii must be finite, radii >= 0")
        if not radius_factor >= 0.0:
            raise ValueError(f"radius_factor must be >= 0, got {radius_factor}")
        self.n = int(c.shape[0])
        self.centres = c
        self.radii = r
        self.factor = float(radius_factor)
        fr = self.factor * r
        med = float(np.median(fr)) if self.n else 0.0
        big = fr > max(_BIG * med, 1e-6)
        self._big = np.flatnonzero(big)
        self._small = np.flatnonzero(~big)
        self._r_max = float(fr[self._small].max()) if self._small.size else 0.0
        self._tree = None
        if self._small.size:
            from scipy.spatial import cKDTree  # start-up: scipy.spatial costs ~0.4 s

            self._tree = cKDTree(c[self._small])
        self._all = np.arange(self.n)

    def __len__(self) -> int:
        return self.n

    def nearest_distance(self, p: Vec3) -> float:
        """Distance from ``p`` (3,) to the nearest centre in the tree (``inf`` if none)."""
        if self._tree is None:
            return math.inf
        d, _ = self._tree.query(p)
        return float(d)

    def near_point(self, p: Vec3, R: float) -> Index:
        """Indices of a superset of the spheres with ``|c_i - p| <= R + r_i``.

        Parameters
        ----------
        p : (3,)
            Query point.
        R : float
            Distance (>= 0; ``inf``: every sphere).
        """
        if self._tree is None or not math.isfinite(R):
            return self._all
        hit = self._tree.query_ball_point(p, R + self._r_max, return_sorted=False)
        found = self._small[hit] if hit else self._small[:0]
        return found if not self._big.size else np.concatenate([self._big, found])

    def near_balls(self, m: Array, R: Array) -> Index:
        """Indices of a superset of the spheres with ``|c_i - m_j| <= R_j + f r_i`` for
        some ``j``: ``m`` (k, 3) ball centres, ``R`` (k,) their radii (finite, >= 0)."""
        if self._tree is None:
            return self._all
        m = np.asarray(m, dtype=np.float64).reshape(-1, 3)
        R = np.asarray(R, dtype=np.float64).reshape(-1)
        hits = self._tree.query_ball_point(m, R + self._r_max, return_sorted=False)
        rows = [h for h in hits if h]
        if not rows:
            found = self._small[:0]
        elif len(rows) == 1:
            found = self._small[rows[0]]
        else:
            found = self._small[np.unique(np.concatenate(rows))]
        return found if not self._big.size else np.concatenate([self._big, found])

    def near_segment(self, a: Vec3, b: Vec3, R: float) -> Index:
        """Indices of a superset of the spheres with ``dist(c_i, [a, b]) <= R + r_i``.

        The tree is asked for the ball around the segment (its half length plus the
        reach); a segment longer than 8 reaches is cut into pieces (at most 16), each
        asked for its own ball, every point within the reach of a piece being inside.
        """
        if self._tree is None or not math.isfinite(R):
            return self._all
        a = np.asarray(a, dtype=np.float64)
        ab = np.asarray(b, dtype=np.float64) - a
        length = math.sqrt(float(ab @ ab))
        reach = R + self._r_max
        pieces = min(16, max(1, math.ceil(length / (8.0 * reach)))) if reach > 0.0 else 16
        mids = a + ((np.arange(pieces) + 0.5) / pieces)[:, None] * ab
        return self.near_balls(mids, np.full(pieces, 0.5 * length / pieces + R))
