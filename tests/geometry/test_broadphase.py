"""The broad phase returns a superset of the spheres near a point or a segment, and culls."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry.broadphase import SphereIndex


def _field(rng, n: int, side: float = 40.0, big: int = 0):
    c = rng.uniform(-side, side, (n, 3))
    r = rng.uniform(0.1, 0.9, n)
    if big:
        r[rng.choice(n, big, replace=False)] = rng.uniform(10.0, 30.0, big)
    return c, r


def _seg_dist(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    ll = float(ab @ ab)
    s = np.clip(((c - a) @ ab) / ll, 0.0, 1.0) if ll > 0 else np.zeros(len(c))
    return np.linalg.norm(c - a - s[:, None] * ab, axis=1)


@pytest.mark.parametrize("big", [0, 5])
def test_near_point_holds_every_sphere_within_reach(rng, big):
    c, r = _field(rng, 2000, big=big)
    ix = SphereIndex(c, r)
    for _ in range(200):
        p = rng.uniform(-45.0, 45.0, 3)
        R = float(rng.choice([0.0, 0.5, 2.0, 7.0]))
        got = ix.near_point(p, R)
        want = np.flatnonzero(np.linalg.norm(c - p, axis=1) <= R + r)
        assert set(want) <= set(got.tolist())
        assert len(set(got.tolist())) == got.size  # each once
        if R <= 2.0 and not big:  # and it culls: a small ball holds few of 2000
            assert got.size < 40


@pytest.mark.parametrize("big", [0, 5])
def test_near_segment_holds_every_sphere_within_reach(rng, big):
    c, r = _field(rng, 2000, big=big)
    ix = SphereIndex(c, r, radius_factor=1.5)
    for _ in range(200):
        a = rng.uniform(-45.0, 45.0, 3)
        length = float(rng.choice([0.0, 1.0, 10.0, 120.0]))  # 120 m: cut in pieces
        d = rng.normal(size=3)
        b = a + length * d / np.linalg.norm(d)
        R = float(rng.choice([0.0, 0.5, 2.0]))
        got = ix.near_segment(a, b, R)
        want = np.flatnonzero(_seg_dist(c, a, b) <= R + 1.5 * r)
        assert set(want) <= set(got.tolist())
        assert len(set(got.tolist())) == got.size
        if not big and length <= 10.0 and R <= 0.5:
            assert got.size < 100


def test_nearest_distance_is_the_nearest_centre(rng):
    c, r = _field(rng, 500)
    ix = SphereIndex(c, r)
    for _ in range(50):
        p = rng.uniform(-50.0, 50.0, 3)
        assert ix.nearest_distance(p) == pytest.approx(np.linalg.norm(c - p, axis=1).min())


def test_unbounded_and_empty_queries():
    rng = np.random.default_rng(3)
    c, r = _field(rng, 50)
    ix = SphereIndex(c, r)
    assert sorted(ix.near_point(np.zeros(3), np.inf).tolist()) == list(range(50))
    assert sorted(ix.near_segment(np.zeros(3), np.ones(3), np.inf).tolist()) == list(range(50))
    empty = SphereIndex(np.zeros((0, 3)), np.zeros(0))
    assert empty.near_point(np.zeros(3), 1.0).size == 0
    assert empty.near_segment(np.zeros(3), np.ones(3), 1.0).size == 0
    assert empty.nearest_distance(np.zeros(3)) == np.inf


@pytest.mark.parametrize(
    ("centres", "radii", "factor"),
    [
        (np.zeros((2, 3)), np.ones(3), 1.0),
        (np.full((1, 3), np.nan), np.ones(1), 1.0),
        (np.zeros((1, 3)), -np.ones(1), 1.0),
        (np.zeros((1, 3)), np.ones(1), -1.0),
    ],
)
def test_bad_input_is_refused(centres, radii, factor):
    with pytest.raises(ValueError):
        SphereIndex(centres, radii, factor)
