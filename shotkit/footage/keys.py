"""What every reader of a camera path checks, and how it says what is wrong.

A reader raises :class:`PathProblem` with a message that names the place in the camera
file (``animation 0, sampler 1``, ``line 7``); ``shotkit.footage.load`` puts the shot
file's location (``camera_path.file``) in front of it.
"""

from __future__ import annotations

import numpy as np

from shotkit.geometry.animation import Channel, Interpolation, NodeTransform, Path
from shotkit.geometry.interchange import continuous_quats
from shotkit.geometry.types import Array

__all__ = ["MAX_KEYS", "PathProblem", "checked_times", "checked_values", "keyed_node"]

#: Most keys a camera path may hold (per channel).
MAX_KEYS = 1_000_000


class PathProblem(ValueError):
    """A camera file that cannot be used: the message says where in it and why."""


def checked_times(times: Array, what: str) -> Array:
    """Key times (k,) s as float64, or :class:`PathProblem`: at least one, finite,
    increasing (``what`` names them in the message)."""
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    if t.size == 0:
        raise PathProblem(f"{what}: no keys")
    if t.size > MAX_KEYS:
        raise PathProblem(f"{what}: {t.size} keys, more than {MAX_KEYS}")
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise PathProblem(f"{what}: key {bad[0]} has the time {t[bad[0]]!r}, not a number")
    back = np.flatnonzero(np.diff(t) <= 0.0)
    if back.size:
        k = int(back[0]) + 1
        raise PathProblem(
            f"{what}: key times must increase: key {k} is at {t[k]:.9g} s, after {t[k - 1]:.9g} s"
        )
    return t


def checked_values(values: Array, width: int, count: int, what: str) -> Array:
    """Key values (count, width) as float64, or :class:`PathProblem` (NaN, infinite,
    the wrong count, a zero quaternion when ``width`` is 4)."""
    v = np.asarray(values, dtype=np.float64)
    if v.size != count * width:
        raise PathProblem(f"{what}: {v.size} numbers for {count} keys of {width}")
    v = v.reshape(count, width)
    bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
    if bad.size:
        raise PathProblem(f"{what}: key {bad[0]} is not a number ({list(v[bad[0]])})")
    if width == 4:
        small = np.flatnonzero(np.linalg.norm(v, axis=1) < 1e-9)
        if small.size:
            raise PathProblem(f"{what}: key {small[0]} is a zero quaternion")
    return v


def keyed_node(
    times: Array,
    positions: Array,
    quats: Array,
    interpolation: Interpolation = "LINEAR",
) -> NodeTransform:
    """One node keyed at ``times`` (k,): translations (k, 3) and unit quaternions x-y-z-w
    (k, 4) (signs made continuous, so that slerp takes the short way)."""
    parts: list[tuple[Path, Array]] = [
        ("translation", positions),
        ("rotation", continuous_quats(quats)),
    ]
    return NodeTransform(
        channels=tuple(Channel(p, times, v, interpolation) for p, v in parts),
    )
