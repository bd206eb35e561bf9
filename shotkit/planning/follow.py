"""Following a planned guide, and telling when the camera stalls behind it.

:class:`GuideFollowing` is trajectory following (``h = 1/2 ||C - g(t)||^2`` with the
guide's feed-forward, :class:`~shotkit.moves.follow.TrajectoryFollowing`) that also
measures the camera's progress along the guide. The *lag* at time ``t`` is the guide's
arc length at ``t`` minus the arc length of the guide sample nearest to the camera
among those of the last :data:`LAG_WINDOW` seconds (m): a camera on the guide has a lag
near 0; a camera held back (wedged behind an obstacle, pushed off by a reactive cost)
while the guide moves on has a growing lag. The camera *stalls* when the lag exceeds
``stall_lag`` for at least ``stall_time``: :meth:`GuideFollowing.stall_report` finds
those intervals in a simulated trajectory.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.moves._common import ScenePoint, cost_eval
from shotkit.moves.follow import TrajectoryFollowing
from shotkit.planning.guide import Guide
from shotkit.tasks.qp import NO_ROWS, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext, band_reach, distance_band_rows
from shotkit.trajectory import Trajectory
from shotkit.trajectory.runs import true_runs

__all__ = ["LAG_WINDOW", "GuideFollowing", "lag_column", "stall_intervals", "stall_summary"]

#: How far back (s) the camera's nearest guide sample is looked for.
LAG_WINDOW = 3.0


@dataclass(frozen=True)
class GuideFollowing(TrajectoryFollowing):
    """Trajectory following of a planned :class:`~shotkit.planning.guide.Guide`.

    Attributes
    ----------
    guide : Guide
        The plan (its ``curve`` is the followed curve).
    stall_lag : float
        Lag (m) above which the camera counts as held back.
    stall_time : float
        How long (s) the lag must stay above ``stall_lag`` to be a stall.
    target : ScenePoint or None
        The point followed (the planner's target).
    distance : float or None
        The planner's set horizontal camera-target distance (m).
    band : float or None
        With ``target`` and ``distance``: hard rows (solver ``qp``) that hold the
        horizontal distance within ``distance * (1 +- band)``
        (:func:`~shotkit.tasks.secondary.distance_band_rows`); None: no rows.

    Metrics
    -------
    curve_distance
        ``||C - g(t)||`` (m).
    guide_lag
        Arc length (m) by which the camera trails the guide (see the module docstring).
    distance_error
        With a band: ``(r_h - distance) / distance``, ``r_h`` the horizontal distance.
    """

    guide: Guide | None = None
    stall_lag: float = 0.5
    stall_time: float = 0.5
    target: ScenePoint | None = None
    distance: float | None = None
    band: float | None = None

    @property
    def plan(self) -> Guide:
        assert self.guide is not None
        return self.guide

    def lag(self, position: np.ndarray, t: float) -> float:
        """Lag (m) of a camera centre ``position`` (3,) behind the guide at time ``t`` (s)."""
        g = self.plan
        s_now = float(np.interp(t, g.dense_times, g.arc))
        lo = int(np.searchsorted(g.dense_times, t - LAG_WINDOW, side="left"))
        hi = max(int(np.searchsorted(g.dense_times, t, side="right")), lo + 1)
        d = g.dense_points[lo:hi] - position
        k = lo + int(np.argmin((d * d).sum(1)))
        return s_now - float(g.arc[k])

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value, gradient (6,) camera frame, metrics ``curve_distance`` and ``guide_lag``."""
        h, g, dist, rate = self._terms(ctx)
        lag = self.lag(ctx.T_wc[:3, 3], ctx.t)
        metrics = {"curve_distance": dist, "guide_lag": lag}
        if self.band is not None and self.target is not None and self.distance is not None:
            o = self.target.position(ctx.world, ctx.t)
            r = math.hypot(float(ctx.T_wc[0, 3] - o[0]), float(ctx.T_wc[1, 3] - o[1]))
            metrics["distance_error"] = (r - self.distance) / self.distance
        return cost_eval(h, g, metrics, rate)

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The band's rows on the horizontal distance (none without a band)."""
        if self.band is None or self.target is None or self.distance is None:
            return NO_ROWS
        return distance_band_rows(
            ctx.T_wc,
            self.target.motion(ctx.world, ctx.t),
            self.distance,
            self.band,
            horizontal=True,
            reach=band_reach(ctx),
        )

    def stall_report(self, traj: Trajectory) -> dict[str, Any]:
        """Where the camera of ``traj`` stalled behind this guide.

        Returns
        -------
        dict
            ``stalled`` (bool), ``intervals`` (list of ``[t0, t1]`` s, each at least
            ``stall_time`` long with the lag above ``stall_lag``), ``max_lag`` (m),
            ``stall_lag`` and ``stall_time``, and ``plan`` (the guide's
            :meth:`~shotkit.planning.guide.Guide.report`).
        """
        lag = lag_column(traj, self.name)
        if lag is None:  # not simulated with this cost: measure it now
            lag = np.array(
                [self.lag(p, float(t)) for p, t in zip(traj.positions, traj.t, strict=True)]
            )
        spans = stall_intervals(traj.t, lag, self.stall_lag, self.stall_time)
        good = lag[np.isfinite(lag)]
        return {
            "stalled": bool(spans),
            "intervals": spans,
            "max_lag": float(good.max()) if good.size else 0.0,
            "stall_lag": self.stall_lag,
            "stall_time": self.stall_time,
            "plan": self.plan.report(),
        }


def lag_column(traj: Trajectory, name: str) -> np.ndarray | None:
    """The ``guide_lag`` metric (n,) of the cost ``name`` in ``traj``, if recorded."""
    for key in (f"{name}.guide_lag", "guide_lag"):
        if key in traj.metrics:
            return np.asarray(traj.metrics[key], dtype=np.float64)
    return None


def stall_intervals(
    t: np.ndarray, lag: np.ndarray, threshold: float, min_time: float
) -> list[list[float]]:
    """Intervals ``[t0, t1]`` (s) where ``lag`` (n,) stays above ``threshold`` (m) for at
    least ``min_time`` (s); ``t`` (n,) the step times."""
    return [
        [float(t[a]), float(t[b])]
        for a, b in true_runs(np.asarray(lag) > threshold)
        if float(t[b] - t[a]) >= min_time - 1e-9
    ]


def stall_summary(costs: Any, traj: Trajectory) -> dict[str, Any] | None:
    """The ``stall`` entry of ``summary.json``: one report per guide-following cost.

    Parameters
    ----------
    costs : iterable of WeightedCost
        A plan's secondary costs; those with a ``stall_report`` method are reported.
    traj : Trajectory

    Returns
    -------
    dict or None
        ``stalled`` (any guide) and ``guides`` (cost name -> its report); None when
        no cost follows a guide.
    """
    reports = {
        wc.cost.name: wc.cost.stall_report(traj)
        for wc in costs
        if callable(getattr(wc.cost, "stall_report", None))
    }
    if not reports:
        return None
    return {"stalled": any(r["stalled"] for r in reports.values()), "guides": reports}
