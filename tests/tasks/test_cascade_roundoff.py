"""``safety_first``: a round-off between the slack cascade and the hierarchy costs the
least it can (issue 24): the rows are retried a little wider, then dropped from the
lowest tier up, never all at once (which left the twist free of every comfort row)."""

from __future__ import annotations

import math

import numpy as np

from shotkit.tasks.control import ControlSettings
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.qp import (
    CASCADE_MARGINS,
    SOLVER_TOL,
    Level,
    _after_cascade,
    slack_cascade,
    solve_daqp,
    solve_hierarchy,
)

SETTINGS = ControlSettings(gain=ConstantGain(1.0), solver="qp", safety_first=True)


def _short(H, f, G, lo, hi):
    """A backend that meets its rows ``2 SOLVER_TOL`` too tight (as DAQP meets them only
    to its tolerance): a set pinned to a point is empty for it."""
    return solve_daqp(H, f, G, lo, hi - 2.0 * SOLVER_TOL)


def _pinned():
    """``x0 <= 1`` (safety, tier 1) and ``x0 >= 1`` (acceleration, tier 2) pin ``x0``;
    ``x1 <= 0.5`` (framing, tier 5); the task asks ``x = (2, 2)``."""
    G = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]])
    h = np.array([1.0, -1.0, 0.5])
    tier = np.array([1, 2, 5])
    eq = [Level(np.eye(2), np.array([2.0, 2.0]))]
    return eq, G, h, tier


def test_a_thin_set_is_retried_wider_not_dropped():
    eq, G, h, tier = _pinned()
    cas = slack_cascade(G, h, tier, solve_daqp)
    assert not cas.dropped.any() and np.all(cas.slack <= 1e-9)
    lo = np.full(h.size, -math.inf)
    assert solve_hierarchy(eq, G, lo, cas.upper, SETTINGS.rtol, _short).x is None
    res, upper, dropped, margin = _after_cascade(
        eq, G, h, tier, cas.upper, cas.dropped, SETTINGS, _short
    )
    assert res.x is not None
    assert 0.0 < margin <= CASCADE_MARGINS[-1]  # widened, no tier dropped
    assert not dropped.any() and np.all(np.isfinite(upper))
    # every row still holds to the solver's tolerance: the safety row and the comfort
    # row meet at x0 = 1, the framing row at x1 = 0.5 (the old fallback gave (2, 2))
    assert np.all(G @ res.x <= h + margin + 1e-9)
    np.testing.assert_allclose(res.x, [1.0, 0.5], atol=2 * margin)


def test_the_tiers_are_dropped_from_the_lowest_up():
    """A backend that fails whenever the framing row is among its rows: only the framing
    tier is dropped, the safety and comfort rows still hold."""

    def no_framing(H, f, G, lo, hi):
        if G.shape[0] and np.any(np.all(np.isclose(G, [0.0, 1.0]), axis=1)):
            return None
        return solve_daqp(H, f, G, lo, hi)

    eq, G, h, tier = _pinned()
    cas = slack_cascade(G, h, tier, solve_daqp)
    res, upper, dropped, _ = _after_cascade(
        eq, G, h, tier, cas.upper, cas.dropped, SETTINGS, no_framing
    )
    assert res.x is not None
    assert dropped.tolist() == [False, False, False, False, False, True]
    assert math.isinf(upper[2]) and np.all(np.isfinite(upper[:2]))
    assert abs(res.x[0] - 1.0) <= 2 * CASCADE_MARGINS[-1]  # safety and comfort held
    assert abs(res.x[1] - 2.0) < 1e-5  # the framing row dropped: the task's own
