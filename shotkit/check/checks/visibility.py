"""``expect: visibility``: per target, its least visible fraction and share of poor frames."""

from __future__ import annotations

from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, at_least, at_most, fmt, when
from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array, Index
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import VisibilityExpect
from shotkit.trajectory import Trajectory


def first_seen(frames: Array, below: float) -> int | None:
    """The index of the first frame at least ``below`` visible (None: none is).

    Parameters
    ----------
    frames : array (n,)
        A target's visible fraction (0-1) per measured frame, in time order.
    below : float
        The visible fraction (0-1) from which the target counts as in sight.
    """
    seen = np.flatnonzero(np.asarray(frames) >= below)
    return int(seen[0]) if seen.size else None


def counted_frames(frames: Array, below: float) -> Index | None:
    """The frames a ``since: seen`` visibility gate counts (None: never in sight).

    A reveal is not a loss: the frames before the first one at least ``below`` visible
    are left out from the least visible of them on (the reveal's start, its first
    occurrence); those before it, where the target was getting more hidden, count.
    ``frames`` and ``below`` are :func:`first_seen`'s.

    Returns
    -------
    array of int or None
        Indices into ``frames``: every frame but the reveal's, those from the least
        visible frame before the first one in sight (its first occurrence) up to that
        one; None when no frame is at least ``below`` visible.
    """
    f = np.asarray(frames, dtype=float)
    k0 = first_seen(f, below)
    if k0 is None:
        return None
    k = int(np.argmin(f[:k0])) if k0 > 0 else 0
    return np.concatenate([np.arange(k), np.arange(k0, f.size)])


def evaluate(
    spec: list[VisibilityExpect],
    plan: Plan,
    traj: Trajectory,
    summary: dict[str, Any],
    loc: Loc,
) -> list[CheckResult]:
    """``visibility``: per target of ``spec`` (file order), its ``min`` and
    ``share_below`` gates on the measured frames (``visibility:<target>``, the visible
    fraction at the output frames, NaN between them; absent: not measured). Per target
    ``visibility.<target>.min`` and/or ``.share_below`` (one failed result for a
    ``since: seen`` target never in sight) (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    out: list[CheckResult] = []
    for i, v in enumerate(spec):
        out += _target(v, traj, (*loc, i))
    return out


def _target(v: VisibilityExpect, traj: Trajectory, at: Loc) -> list[CheckResult]:
    """One target's gates: its counted frames (``since``), then ``min``, ``share_below``."""
    name = v.name
    f = traj.metrics.get(f"visibility:{name}")
    frames = f[np.isfinite(f)] if f is not None else np.zeros(0)
    times = traj.t[np.isfinite(f)] if f is not None else np.zeros(0)
    if v.since == "seen" and frames.size:
        keep = counted_frames(frames, v.below)
        if keep is None:  # never in sight: every frame is poor
            return [
                CheckResult(
                    f"visibility.{name}.share_below"
                    if v.share_below is not None
                    else f"visibility.{name}.min",
                    float(frames.max()),
                    f">= {fmt(v.below)} on some frame",
                    False,
                    f"{name} never {fmt(v.below)} visible (at most {fmt(frames.max())};"
                    f" least{when(float(times[int(np.argmin(frames))]))})",
                    (*at, "since"),
                    worst_time=float(times[int(np.argmin(frames))]),
                )
            ]
        frames, times = frames[keep], times[keep]
    out: list[CheckResult] = []
    if v.min is not None:
        out.append(_least(v, frames, times, at))
    if v.share_below is not None:
        share = float(np.mean(frames < v.below)) if frames.size else None
        worst = float(times[int(np.argmin(frames))]) if frames.size else None
        out.append(
            at_most(
                f"visibility.{name}.share_below",
                share,
                v.share_below,
                (*at, "share_below"),
                f"share of frames with {name} under {fmt(v.below)} visible",
                worst_time=worst,
            )
        )
    return out


def _least(v: VisibilityExpect, frames: Array, times: Array, at: Loc) -> CheckResult:
    """The ``min`` gate on the counted frames (n,) at ``times`` (n,) in seconds."""
    assert v.min is not None
    if frames.size == 0:
        return CheckResult(
            f"visibility.{v.name}.min",
            None,
            f">= {fmt(v.min)}",
            False,
            f"visibility of {v.name}: not measured",
            (*at, "min"),
        )
    k = int(np.argmin(frames))
    return at_least(
        f"visibility.{v.name}.min",
        float(frames[k]),
        v.min,
        (*at, "min"),
        f"least visible fraction of {v.name}",
        worst_time=float(times[k]),
    )
