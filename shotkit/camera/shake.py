"""Handheld shake: seeded, deterministic noise per camera axis, and impulses at given times.

The shake is an offset of the *rendered* camera from the simulated one, in the camera
frame: a translation ``d`` (m) and a rotation vector ``r`` (rad), rendered as
``T_render = T_wc @ [exp(r) | d]``. It is a function of time alone, never fed back to
the servo: the simulated trajectory and the control are the same with or without it.

Noise spectrum
--------------
Each axis ``j`` (x right, y down, z forward; translation and rotation alike) with RMS
amplitude ``A_j`` and centre frequency ``f_j`` is a sum of ``K = 11`` sinusoids::

    n_j(t) = sum_k a_jk sin(2 pi f_jk t + phi_jk),   f_jk = f_j 2^(u_k),
    u_k = -1, -0.8, ..., 1 (octaves),   a_jk = A_j sqrt(2) w_k / sqrt(sum_k w_k^2),
    w_k = exp(-u_k^2 / (2 * 0.5^2))

a band one octave either side of ``f_j``, its power a Gaussian bump in log-frequency
(standard deviation half an octave) that peaks at ``f_j``: the dominant frequency is
``f_j`` and the RMS over a long window is ``A_j`` exactly (``sum a^2 / 2 = A^2``); over
a window ``T`` it is within a few percent once ``T f_j`` exceeds about 20. The spectrum
is the same for every seed; the seed draws only the phases ``phi_jk``, uniform in
``[0, 2 pi)`` from the 32-bit words of ``numpy.random.SeedSequence(seed)``
(``generate_state``: stable across numpy versions), 11 per axis in the order tx ty tz
rx ry rz, so one part's path does not depend on whether the other is given.

Impulses
--------
An impulse at ``t0`` (a footstep, a bump) adds to each axis a damped oscillation::

    A e^(-(t - t0) / tau) sin(2 pi f (t - t0))   for t >= t0 (0 before)

which starts at zero (no jump) and dies out with the time constant ``tau``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shotkit.geometry.so3 import so3_exp
from shotkit.geometry.types import Array

__all__ = ["BAND", "Impulse", "Shake", "noise"]

#: Offsets of the components from the centre frequency, in octaves.
BAND = np.linspace(-1.0, 1.0, 11)
#: Standard deviation (octaves) of the Gaussian bump of the spectrum.
BAND_SIGMA = 0.5
_WEIGHTS = np.exp(-(BAND**2) / (2.0 * BAND_SIGMA**2))
_WEIGHTS = _WEIGHTS / np.sqrt(np.sum(_WEIGHTS**2))
#: The order of the six axes of an offset.
AXES = ("tx", "ty", "tz", "rx", "ry", "rz")


def phases(seed: int) -> Array:
    """The phases (6, K) in [0, 2 pi) of the six axes, drawn from ``seed`` (>= 0)."""
    words = np.random.SeedSequence(seed).generate_state(len(AXES) * BAND.size, dtype=np.uint32)
    return (words.astype(np.float64) * (2.0 * math.pi / 2.0**32)).reshape(len(AXES), BAND.size)


def noise(times: Array, rms: Array, centre_hz: Array, phase: Array) -> Array:
    """Band-limited noise (module docstring) of several axes at ``times``.

    Parameters
    ----------
    times : (n,)
        Times (s).
    rms : (m,)
        RMS amplitude of each axis (any unit: the output's).
    centre_hz : (m,)
        Centre (dominant) frequency of each axis (Hz), positive.
    phase : (m, K)
        Phases of the components (rad).

    Returns
    -------
    (n, m)
        The noise of each axis at each time.
    """
    t = np.asarray(times, dtype=np.float64)
    freqs = np.asarray(centre_hz, dtype=np.float64)[:, None] * 2.0 ** BAND[None, :]  # (m, K)
    amps = np.asarray(rms, dtype=np.float64)[:, None] * math.sqrt(2.0) * _WEIGHTS[None, :]
    arg = 2.0 * math.pi * freqs[None, :, :] * t[:, None, None] + phase[None, :, :]
    return np.einsum("mk,nmk->nm", amps, np.sin(arg))


@dataclass(frozen=True)
class Impulse:
    """A bump at one time: a damped oscillation on each axis.

    Attributes
    ----------
    t : float
        When it starts (s).
    translation : (3,)
        Envelope amplitude per camera axis (m).
    rotation : (3,)
        Envelope amplitude per camera axis (rad).
    decay : float
        Time constant ``tau`` of the envelope (s).
    frequency : float
        Oscillation frequency (Hz).
    """

    t: float
    translation: Array
    rotation: Array
    decay: float
    frequency: float

    def offsets(self, times: Array) -> Array:
        """The impulse's offsets (n, 6) at ``times`` (n,): translation (m), rotation (rad)."""
        s = np.asarray(times, dtype=np.float64) - self.t
        after = s >= 0.0
        sc = np.where(after, s, 0.0)
        wave = np.where(
            after, np.exp(-sc / self.decay) * np.sin(2.0 * math.pi * self.frequency * sc), 0.0
        )
        amp = np.concatenate([self.translation, self.rotation])
        return wave[:, None] * amp[None, :]


@dataclass(frozen=True)
class Shake:
    """Seeded handheld shake of the rendered camera (module docstring: the spectrum).

    Attributes
    ----------
    seed : int
        Draws the phases of the noise (>= 0).
    rms : (6,)
        RMS amplitude per axis: translation x y z (m), then rotation x y z (rad), camera
        frame. 0: no noise on that axis.
    centre_hz : (6,)
        Centre (dominant) frequency per axis (Hz).
    impulses : tuple of Impulse
    """

    seed: int
    rms: Array
    centre_hz: Array
    impulses: tuple[Impulse, ...] = field(default_factory=tuple)

    def offsets(self, times: Array) -> Array:
        """Offsets (n, 6) at ``times`` (n,): ``(dx, dy, dz)`` (m) and ``(rx, ry, rz)`` (rad),
        camera frame; the same times always give the same values (bit for bit)."""
        t = np.asarray(times, dtype=np.float64)
        out = noise(t, self.rms, self.centre_hz, phases(self.seed))
        for imp in self.impulses:
            out = out + imp.offsets(t)
        return out

    def apply(self, T_wc: Array, times: Array) -> Array:
        """Shaken poses (n, 4, 4): ``T_wc[i] @ [exp(r_i) | d_i]`` at ``times`` (n,)."""
        return apply_offsets(T_wc, self.offsets(times))

    def summary(self, offsets: Array) -> dict[str, Any]:
        """The ``shake`` entry of ``summary.json``, from the frames' offsets (F, 6)."""
        o = np.asarray(offsets, dtype=np.float64).reshape(-1, 6)
        rms = np.sqrt(np.mean(o**2, axis=0)) if o.shape[0] else np.zeros(6)
        peak = np.abs(o).max(axis=0) if o.shape[0] else np.zeros(6)
        return {
            "seed": self.seed,
            "translation_rms_m": [float(x) for x in self.rms[:3]],
            "rotation_rms_deg": [math.degrees(x) for x in self.rms[3:]],
            "translation_hz": [float(x) for x in self.centre_hz[:3]],
            "rotation_hz": [float(x) for x in self.centre_hz[3:]],
            "impulses": len(self.impulses),
            "frames": {
                "translation_rms_m": [float(x) for x in rms[:3]],
                "rotation_rms_deg": [math.degrees(x) for x in rms[3:]],
                "translation_max_m": [float(x) for x in peak[:3]],
                "rotation_max_deg": [math.degrees(x) for x in peak[3:]],
            },
        }


def apply_offsets(T_wc: Array, offsets: Array) -> Array:
    """Poses (n, 4, 4) offset in their own frame: ``T_wc[i] @ [exp(r_i) | d_i]``.

    Parameters
    ----------
    T_wc : (n, 4, 4)
        Camera poses in the world.
    offsets : (n, 6)
        ``(dx, dy, dz)`` (m) and rotation vectors ``(rx, ry, rz)`` (rad), camera frame.
    """
    T_wc = np.asarray(T_wc, dtype=np.float64)
    out = np.empty_like(T_wc)
    for i, (T, o) in enumerate(zip(T_wc, np.asarray(offsets, dtype=np.float64), strict=True)):
        D = np.eye(4)
        D[:3, :3] = so3_exp(o[3:])
        D[:3, 3] = o[:3]
        out[i] = T @ D
    return out
