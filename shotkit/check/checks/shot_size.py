"""``expect: shot_size``: the shot size a subject's height in frame names."""

from __future__ import annotations

from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, fmt, measured_after, timed
from shotkit.compile.plan import Plan
from shotkit.composition import SCREEN_HEIGHT_METRIC
from shotkit.geometry.composition import SHOT_SIZES, shot_size_step
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import ShotSizeExpect
from shotkit.trajectory import Trajectory


def evaluate(
    spec: ShotSizeExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """``shot_size``: at every step from ``after`` on, the size
    (``geometry.composition.shot_size``) of the subject's height in frame heights
    (``screen_height:<subject>``) within ``is`` or ``range``: one result
    ``shot_size.<subject>``, its figure the height of the step farthest out of the
    sizes (in steps of the scale; else the step nearest a bound), with its time (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    name = spec.subject.object
    widest, tightest = spec.sizes
    lo, hi = SHOT_SIZES.index(widest), SHOT_SIZES.index(tightest)
    at = (*loc, "is" if spec.is_ is not None else "range")
    want = widest if lo == hi else f"{widest}..{tightest}"
    series = measured_after(traj, SCREEN_HEIGHT_METRIC.format(name), spec.after)
    if series is None or series[0].size == 0:
        return [
            CheckResult(
                f"shot_size.{name}", None, want, False, f"shot size of {name}: not measured", at
            )
        ]
    r, times = series
    steps = np.array([shot_size_step(float(x)) for x in r])
    out = np.maximum(lo - steps, steps - hi)  # > 0: that many sizes out
    k = int(np.argmax(out))
    ok = bool(out[k] <= 0)
    seen = f"{SHOT_SIZES[int(steps.min())]}..{SHOT_SIZES[int(steps.max())]}"
    msg = (
        f"shot size of {name} {seen} (height {fmt(float(r.min()))}-{fmt(float(r.max()))}"
        f" frame heights)" + ("" if ok else f", {SHOT_SIZES[int(steps[k])]} not {want}")
    )
    res = CheckResult(f"shot_size.{name}", float(r[k]), want, ok, msg, at)
    return [timed(res, float(times[k]))]
