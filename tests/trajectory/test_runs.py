"""Runs of true steps: index ranges (inclusive) and time spans."""

from __future__ import annotations

import numpy as np

from shotkit.trajectory.runs import run_spans, true_runs


def test_runs_at_the_edges_inside_and_none() -> None:
    assert true_runs(np.zeros(0, bool)) == []
    assert true_runs(np.zeros(4, bool)) == []
    assert true_runs(np.ones(3, bool)) == [(0, 2)]
    mask = np.array([1, 1, 0, 0, 1, 0, 1, 1, 1], bool)
    assert true_runs(mask) == [(0, 1), (4, 4), (6, 8)]
    t = np.arange(9) * 0.5
    assert run_spans(t, mask) == [[0.0, 0.5], [2.0, 2.0], [3.0, 4.0]]
