"""Pseudo-inverse with a relative singular-value threshold, rank and condition number."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.tasks.linalg import DEFAULT_RTOL, pinv


def _with_singular_values(rng: np.random.Generator, k: int, n: int, sv: list[float]):
    U, _ = np.linalg.qr(rng.normal(size=(k, k)))
    V, _ = np.linalg.qr(rng.normal(size=(n, n)))
    m = len(sv)
    A = U[:, :m] @ np.diag(sv) @ V[:, :m].T
    return A, U[:, :m], V[:, :m]


def _assert_moore_penrose(A: np.ndarray, X: np.ndarray, atol: float) -> None:
    np.testing.assert_allclose(A @ X @ A, A, atol=atol)
    np.testing.assert_allclose(X @ A @ X, X, atol=atol)
    np.testing.assert_allclose((A @ X).T, A @ X, atol=atol)
    np.testing.assert_allclose((X @ A).T, X @ A, atol=atol)


@pytest.mark.parametrize("shape", [(8, 6), (6, 6), (4, 6), (2, 6), (12, 3)])
def test_matches_numpy_on_full_rank(rng, shape):
    for _ in range(10):
        A = rng.normal(size=shape)
        res = pinv(A)
        assert res.pinv.shape == shape[::-1]
        np.testing.assert_allclose(res.pinv, np.linalg.pinv(A), rtol=1e-10, atol=1e-12)
        assert res.rank == min(shape)
        assert res.cond == pytest.approx(np.linalg.cond(A), rel=1e-10)
        _assert_moore_penrose(A, res.pinv, atol=1e-12)


def test_relative_threshold_drops_tiny_singular_values(rng):
    # s_max = 1e3: the threshold is 1e-3; 5e-4 is dropped, 2e-3 kept
    sv = [1e3, 1.0, 2e-3, 5e-4]
    A, U, V = _with_singular_values(rng, 8, 6, sv)
    res = pinv(A)
    assert res.rank == 3
    expected = V[:, :3] @ np.diag([1e-3, 1.0, 500.0]) @ U[:, :3].T
    np.testing.assert_allclose(res.pinv, expected, rtol=1e-8, atol=1e-10)
    # cond is over all min(k, n) singular values: the last two of the 6 are ~0
    assert res.cond > 1e12
    # it is the exact pseudo-inverse of A with the dropped singular value set to zero
    A_kept = U[:, :3] @ np.diag(sv[:3]) @ V[:, :3].T
    _assert_moore_penrose(A_kept, res.pinv, atol=1e-8)
    # the dropped direction is not inverted at all
    np.testing.assert_allclose(res.pinv @ U[:, 3], np.zeros(6), atol=1e-9)
    # numpy with the same relative cutoff agrees
    np.testing.assert_allclose(
        res.pinv, np.linalg.pinv(A, rcond=DEFAULT_RTOL), rtol=1e-8, atol=1e-10
    )


def test_cond_is_ratio_of_extreme_singular_values(rng):
    sv = [50.0, 7.0, 3.0, 2.0, 0.5, 0.25]
    A, _, _ = _with_singular_values(rng, 8, 6, sv)
    res = pinv(A)
    assert res.rank == 6
    assert res.cond == pytest.approx(200.0, rel=1e-10)


def test_rtol_argument(rng):
    A, _, _ = _with_singular_values(rng, 6, 6, [1.0, 1.0, 1.0, 1.0, 1e-4, 1e-9])
    assert pinv(A).rank == 5
    assert pinv(A, rtol=1e-12).rank == 6
    assert pinv(A, rtol=1e-3).rank == 4


@pytest.mark.parametrize("scale", [1e-9, 1.0, 1e9])
def test_threshold_is_scale_invariant(rng, scale):
    A, _, _ = _with_singular_values(rng, 8, 6, [3.0, 2.0, 1.0, 1e-2, 4e-6, 1e-7])
    res = pinv(scale * A)
    assert res.rank == 5  # 4e-6 / 3 > 1e-6, 1e-7 / 3 < 1e-6
    np.testing.assert_allclose(res.pinv * scale, pinv(A).pinv, rtol=1e-7, atol=1e-9)


def test_exactly_rank_deficient(rng):
    B = rng.normal(size=(8, 3))
    A = B @ rng.normal(size=(3, 6))  # rank 3
    res = pinv(A)
    assert res.rank == 3
    np.testing.assert_allclose(res.pinv, np.linalg.pinv(A, rcond=1e-6), rtol=1e-9, atol=1e-11)
    _assert_moore_penrose(A, res.pinv, atol=1e-10)


def test_zero_and_empty():
    res = pinv(np.zeros((4, 6)))
    assert res.rank == 0
    assert res.cond == float("inf")
    np.testing.assert_array_equal(res.pinv, np.zeros((6, 4)))
    res = pinv(np.zeros((0, 6)))
    assert res.rank == 0
    assert res.pinv.shape == (6, 0)
