"""The Utah teapot: data, tessellation, orientation, the generated OBJ file."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))  # the generator is a tool, not part of shotkit

import teapot  # noqa: E402
from teapot_data import GROUPS, PATCHES, VERTICES  # noqa: E402


def test_data_is_the_classic_set() -> None:
    assert VERTICES.shape == (306, 3) and PATCHES.shape == (32, 16)
    assert PATCHES.min() == 1 and PATCHES.max() == 306
    assert sum(b - a for a, b in GROUPS.values()) == 32
    # mirror-symmetric about the y = 0 plane
    key = {tuple(v) for v in np.round(VERTICES, 6)}
    assert all(tuple(v) in key for v in np.round(VERTICES * [1, -1, 1], 6))
    assert VERTICES[:, 2].min() == 0.0 and VERTICES[:, 2].max() == 3.15
    # the first rim patch starts at the classic first point
    assert tuple(VERTICES[PATCHES[0, 0] - 1]) == (1.4, 0.0, 2.4)


def test_tessellation() -> None:
    V, F = teapot.tessellate(8)
    assert V.shape == (2081, 3) and F.shape == (4032, 3)
    assert F.min() == 0 and F.max() == V.shape[0] - 1
    assert np.all(F[:, 0] != F[:, 1]) and np.all(F[:, 1] != F[:, 2])
    lo, hi = V.min(0), V.max(0)
    assert np.allclose(lo, [-3.0, -2.0, 0.0], atol=1e-6)
    assert np.allclose(hi[1:], [2.0, 3.15], atol=1e-6)
    assert 3.4 < hi[0] < 3.525  # the spout's tip (inside its control polygon)
    # each edge of a merged mesh is shared by at most two triangles, consistently
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert counts.max() <= 2
    V2, F2 = teapot.tessellate(8, scale=0.5)
    assert np.allclose(V2, 0.5 * V) and np.array_equal(F2, F)


def _hits(A, B, C, o, d) -> int:
    """Number of triangles the ray o + t d (t > 0) crosses (Moller-Trumbore)."""
    e1, e2 = B - A, C - A
    p = np.cross(d, e2)
    det = (e1 * p).sum(1)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = o - A
    u = (s * p).sum(1) * inv
    q = np.cross(s, e1)
    v = (q * d).sum(1) * inv
    t = (e2 * q).sum(1) * inv
    return int(np.count_nonzero(ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)))


def test_triangles_face_outward() -> None:
    """A ray leaving a face along its (winding) normal crosses the teapot an even number
    of times: it starts outside. Exceptions: the rim's inner side (it faces the pot's
    inside, which the lid hides) and where handle and spout enter the body."""
    V, F = teapot.tessellate(6)
    A, B, C = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(B - A, C - A)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    centre = (A + B + C) / 3
    sample = np.arange(0, len(F), 4)
    odd = [i for i in sample if _hits(A, B, C, centre[i] + 1e-5 * n[i], n[i]) % 2]
    assert len(odd) < 0.05 * len(sample)


def test_generated_obj_matches_the_scene_file(tmp_path) -> None:
    out = tmp_path / "teapot.obj"
    assert teapot.main([str(out)]) == 0
    assert out.read_bytes() == (ROOT / "scenes" / "teapot.obj").read_bytes()
    text = out.read_text()
    assert text.count("\nv ") + text.startswith("v ") == 2081
    assert text.count("\nf ") == 2 * 4032  # two-sided
    one = teapot.teapot_obj(one_sided=True)
    assert one.count("\nf ") == 4032
