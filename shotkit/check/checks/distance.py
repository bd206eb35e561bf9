"""``expect: distance``: the camera's distance to scene points stays in ranges."""

from __future__ import annotations

from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, fmt, scene_point, when
from shotkit.compile.plan import Plan
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import DistanceExpect
from shotkit.trajectory import Trajectory


def evaluate(
    spec: list[DistanceExpect],
    plan: Plan,
    traj: Trajectory,
    summary: dict[str, Any],
    loc: Loc,
) -> list[CheckResult]:
    """``distance``: per point of ``spec`` (file order), the camera centre's distance
    (m) to it in ``range`` from ``after`` on, the point placed by the plan's world at
    each step's time. One result per point, ``distance.<target>``, its figure the
    worst distance (the one out of range, else the largest) (an
    :class:`~shotkit.check.checks.common.Evaluator`)."""
    out: list[CheckResult] = []
    for i, d in enumerate(spec):
        after = traj.t >= d.after
        at = (*loc, i)
        pts = np.array([scene_point(plan, d.target, t) for t in traj.t])
        dist = np.linalg.norm(traj.T_wc[:, :3, 3] - pts, axis=1)[after]
        times = traj.t[after]
        name = f"distance.{d.target}"
        lo, hi = d.range
        if dist.size == 0:
            out.append(
                CheckResult(
                    name,
                    None,
                    f"in [{fmt(lo)}, {fmt(hi)}]",
                    False,
                    f"distance to {d.target}: no step after the settle time",
                    at,
                )
            )
            continue
        k_lo, k_hi = int(np.argmin(dist)), int(np.argmax(dist))
        ok = bool(dist[k_lo] >= lo and dist[k_hi] <= hi)
        bad = k_lo if dist[k_lo] < lo else k_hi
        out.append(
            CheckResult(
                name,
                float(dist[bad] if not ok else dist[k_hi]),
                f"in [{fmt(lo)}, {fmt(hi)}]",
                ok,
                f"distance to {d.target} {fmt(float(dist[k_lo]))}-{fmt(float(dist[k_hi]))} m"
                + ("" if ok else f", outside [{fmt(lo)}, {fmt(hi)}]{when(float(times[bad]))}"),
                (*at, "range"),
                float(times[bad]),
            )
        )
    return out
