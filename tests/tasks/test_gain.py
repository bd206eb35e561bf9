"""Constant and adaptive gains (ViSP's vpAdaptiveGain parameterization)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.tasks.gain import AdaptiveGain, ConstantGain


def test_constant_gain():
    g = ConstantGain(0.7)
    for x in (0.0, 1e-6, 1.0, 1e6):
        assert g(x) == 0.7


@pytest.mark.parametrize(("l0", "linf", "slope"), [(4.0, 0.4, 30.0), (1.0, 0.1, 2.0)])
def test_adaptive_gain_values(l0, linf, slope):
    g = AdaptiveGain(l0, linf, slope)
    assert g(0.0) == pytest.approx(l0, rel=1e-15)
    assert g(1e4) == pytest.approx(linf, rel=1e-15)
    # closed form a exp(-b x) + c
    a, b, c = l0 - linf, slope / (l0 - linf), linf
    for x in (0.01, 0.1, 0.5, 2.0):
        assert g(x) == pytest.approx(a * math.exp(-b * x) + c, rel=1e-15)
    # decreasing from l0 to linf
    xs = [0.0, 0.001, 0.01, 0.1, 1.0, 10.0]
    vals = [g(x) for x in xs]
    assert all(np.diff(vals) < 0.0)
    assert all(linf <= v <= l0 for v in vals)


@pytest.mark.parametrize(("l0", "linf", "slope"), [(4.0, 0.4, 30.0), (1.0, 0.1, 2.0)])
def test_adaptive_gain_slope_at_zero(l0, linf, slope):
    g = AdaptiveGain(l0, linf, slope)
    h = 1e-6
    d = (g(h) - g(-h)) / (2.0 * h)
    assert d == pytest.approx(-slope, rel=1e-6)


def test_adaptive_gain_visp_numbers():
    # vpAdaptiveGain(4, 0.4, 30): lambda(0.1) = 3.6 exp(-30/3.6 * 0.1) + 0.4
    g = AdaptiveGain(4.0, 0.4, 30.0)
    assert g(0.1) == pytest.approx(3.6 * math.exp(-0.8333333333333334) + 0.4, rel=1e-14)
    assert g(0.1) == pytest.approx(1.9645536, rel=1e-7)


@pytest.mark.parametrize(
    ("l0", "linf", "slope", "match"),
    [
        (1.0, 1.0, 5.0, "l0 > linf"),
        (0.5, 1.0, 5.0, "l0 > linf"),
        (2.0, 1.0, 0.0, "positive slope"),
        (2.0, 1.0, -3.0, "positive slope"),
    ],
)
def test_adaptive_gain_bad_params(l0, linf, slope, match):
    with pytest.raises(ValueError, match=match):
        AdaptiveGain(l0, linf, slope)
