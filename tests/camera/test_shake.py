"""Handheld shake: deterministic per seed, the documented spectrum, impulses, the offsets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.camera.shake import BAND, Impulse, Shake, apply_offsets, noise, phases
from shotkit.geometry.rotations import look_at

#: 60 s at 200 Hz: the RMS of the noise is within a few percent of its long-run value.
TIMES = np.arange(0.0, 60.0, 0.005)
RMS = np.array([0.004, 0.003, 0.002, math.radians(0.25), math.radians(0.35), math.radians(0.15)])
HZ = np.array([1.2, 1.2, 2.0, 1.8, 3.0, 0.7])


def shake(seed: int) -> Shake:
    return Shake(seed, RMS, HZ)


def dominant_hz(x: np.ndarray, dt: float) -> float:
    """Frequency of the largest peak of a Hann-windowed periodogram."""
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(x.size))) ** 2
    return float(np.fft.rfftfreq(x.size, dt)[int(np.argmax(spec))])


def test_the_same_seed_gives_the_same_bytes() -> None:
    a, b = shake(7).offsets(TIMES), shake(7).offsets(TIMES)
    assert a.tobytes() == b.tobytes()
    T = np.broadcast_to(look_at(np.array([0.0, -3.0, 1.6]), np.zeros(3)), (50, 4, 4))
    assert shake(7).apply(T, TIMES[:50]).tobytes() == shake(7).apply(T, TIMES[:50]).tobytes()
    # phases come from SeedSequence's 32-bit words: pinned, so a numpy upgrade that
    # changed them would be caught here
    assert phases(7)[0, 0] == pytest.approx(2 * math.pi * 2_083_679_832 / 2**32, rel=0, abs=0)


def test_a_different_seed_gives_another_path_with_the_same_spectrum() -> None:
    """Seeds 7 and 8: different paths; per axis the RMS is within 5% of the amplitude and
    the dominant frequency within 5% of the centre frequency."""
    a, b = shake(7).offsets(TIMES), shake(8).offsets(TIMES)
    assert np.all(np.abs(a - b).max(axis=0) > 0.5 * RMS)  # really another path
    dt = float(TIMES[1] - TIMES[0])
    for off in (a, b):
        rms = np.sqrt(np.mean(off**2, axis=0))
        np.testing.assert_allclose(rms, RMS, rtol=0.05)
        for j in range(6):
            assert dominant_hz(off[:, j], dt) == pytest.approx(HZ[j], rel=0.05), j


def test_the_spectrum_is_a_band_around_the_centre_frequency() -> None:
    """One octave either side, the power peaking at the centre; sum a^2 / 2 = A^2."""
    assert BAND[0] == -1.0 and BAND[-1] == 1.0 and BAND[BAND.size // 2] == 0.0
    dt = 0.005
    x = noise(TIMES, np.array([1.0]), np.array([2.0]), phases(3)[:1])[:, 0]
    spec = np.abs(np.fft.rfft(x * np.hanning(x.size))) ** 2
    f = np.fft.rfftfreq(x.size, dt)
    inside = (f >= 2.0 / 2**1.05) & (f <= 2.0 * 2**1.05)
    assert spec[inside].sum() > 0.999 * spec.sum()  # band-limited: no power outside it


def test_zero_amplitude_axes_stay_still() -> None:
    s = Shake(1, np.array([0.0, 0.0, 0.0, 0.0, math.radians(1.0), 0.0]), np.ones(6))
    off = s.offsets(TIMES[:400])
    assert np.all(off[:, [0, 1, 2, 3, 5]] == 0.0)
    assert np.abs(off[:, 4]).max() > 0.0


def test_an_impulse_starts_at_its_time_from_zero_and_dies_out() -> None:
    imp = Impulse(2.0, np.array([0.0, 0.01, 0.0]), np.radians([1.5, 0.0, 0.0]), 0.25, 3.0)
    t = np.arange(0.0, 5.0, 0.001)
    off = imp.offsets(t)
    assert np.all(off[t < 2.0] == 0.0)
    assert abs(off[np.searchsorted(t, 2.0), 1]) < 1e-12  # no jump at t0
    envelope = 0.01 * np.exp(-(t - 2.0) / 0.25)
    after = t >= 2.0
    assert np.all(np.abs(off[after, 1]) <= envelope[after] + 1e-15)
    assert np.abs(off[after, 1]).max() > 0.5 * 0.01  # and it is a real kick
    peak = np.abs(np.concatenate([imp.translation, imp.rotation]))
    assert np.all(np.abs(off[t > 4.0]) <= peak * math.exp(-8))  # gone after 8 time constants
    quiet = Shake(0, np.zeros(6), np.ones(6), (imp,))
    np.testing.assert_array_equal(quiet.offsets(t), off)


def test_offsets_are_in_the_camera_frame() -> None:
    T = look_at(np.array([1.0, -3.0, 1.6]), np.array([0.0, 0.0, 1.0]))
    d = np.array([[0.0, 0.0, 0.5, 0.0, 0.0, 0.0]])  # half a metre forward
    moved = apply_offsets(T[None], d)[0]
    np.testing.assert_allclose(moved[:3, 3], T[:3, 3] + 0.5 * T[:3, 2])
    np.testing.assert_array_equal(moved[:3, :3], T[:3, :3])
    roll = apply_offsets(T[None], np.array([[0, 0, 0, 0, 0, 0.1]]))[0]
    np.testing.assert_allclose(roll[:3, 2], T[:3, 2], atol=1e-15)  # same optical axis
    np.testing.assert_array_equal(apply_offsets(T[None], np.zeros((1, 6)))[0], T)
