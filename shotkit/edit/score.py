"""The best-of-N score of candidate shots over one interval of a sequence: pure maths.

Every candidate for an interval ``[start, end]`` (scene time, s) has been simulated and
measured; its score reads only its Trajectory's steps inside the interval (scene time
``t + offset``) and the number of continuity gates it fails with its neighbours
(:func:`shotkit.edit.continuity.failures` of the cuts into and out of it). Five terms,
each in [0, 1], 1 the best:

- ``visibility = mean_k mean_i f_k[i]``: the mean visible fraction of each measured
  target ``k`` (the ``visibility:<target>`` metrics, the candidate's ``targets`` or all
  of them) over the interval's steps, NaN steps (no frame) left out, then the mean over
  the targets that have a sample. No sample at all: 0 (nothing seen counts as unseen).
- ``framing = 1 / (1 + E / E0)``: ``E`` the mean of the task error norm ``||e||``
  (normalized image units) over the steps, ``E0`` = :attr:`ScoreScales.error` (0.1);
  1 at zero error, 1/2 at ``E0``. A non-finite error at any step gives 0.
- ``smoothness = 1 / (1 + (a/A + alpha/Alpha + j/J + eta/Eta) / 4)``: the RMS over the
  steps of the camera's linear and angular acceleration and jerk (``a``, ``alpha``,
  ``j``, ``eta``; ``shotkit.sim.motion.motion_metrics``, world-frame finite differences
  of the path, in m/s^2, deg/s^2, m/s^3, deg/s^3; those the Trajectory's metrics hold,
  else computed), each over its scale (:class:`ScoreScales`: the cinematic profile's
  limits, 3 m/s^2, 180 deg/s^2, 20 m/s^3, 1500 deg/s^3). 1 for a still camera, 1/2
  for one whose every RMS is at its limit. A figure with no finite step counts 0.
- ``clearance = clip(c / C0, 0, 1)``: ``c`` the smallest ``clearance`` metric (m) over
  the steps, ``C0`` = :attr:`ScoreScales.clearance` (0.5 m): 0 in contact, 1 from half a
  metre on. No clearance measured (no obstacles): 1.
- ``continuity = 1 / (1 + n)``: ``n`` the failed gates (1 with none, 1/2 with one).

``total = sum_k w_k term_k`` with :class:`ScoreWeights` (defaults 0.3 visibility, 0.2
framing, 0.15 smoothness, 0.15 clearance, 0.2 continuity: they sum to 1, so the total is
in [0, 1]). :func:`score_interval` scores a list of candidates and picks the highest
total, the first listed on a tie; :meth:`ScoreTable.to_json` holds no NaN or infinity.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, fields
from typing import Any, ClassVar

import numpy as np

from shotkit.geometry.types import Array, Index
from shotkit.sim.motion import MOTION_METRICS, motion_metrics
from shotkit.trajectory import VISIBILITY_METRIC, Trajectory

__all__ = [
    "TERMS",
    "Candidate",
    "CandidateScore",
    "ScoreScales",
    "ScoreTable",
    "ScoreTerms",
    "ScoreWeights",
    "best_index",
    "score_interval",
    "score_intervals",
    "score_terms",
    "weighted_total",
]

#: The score's terms, in the order they are listed.
TERMS = ("visibility", "framing", "smoothness", "clearance", "continuity")
#: Relative slack (s) on the interval's ends.
_TIME_EPS = 1e-9
_VIS_PREFIX = VISIBILITY_METRIC.format("")


@dataclass(frozen=True)
class _Figures:
    """Fields that are finite numbers >= 0 (each > 0 with ``_positive``), checked on
    creation."""

    _positive: ClassVar[bool] = False

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value >= 0.0):
                name = f"{type(self).__name__}.{f.name}"
                raise ValueError(f"{name} must be finite and >= 0, got {value}")
        for f in fields(self) if self._positive else ():
            if getattr(self, f.name) == 0.0:
                raise ValueError(f"{type(self).__name__}.{f.name} must be > 0")


@dataclass(frozen=True)
class ScoreWeights(_Figures):
    """The weight of each term in the total (module doc); finite, >= 0, not all 0."""

    visibility: float = 0.3
    framing: float = 0.2
    smoothness: float = 0.15
    clearance: float = 0.15
    continuity: float = 0.2

    def __post_init__(self) -> None:
        super().__post_init__()
        if sum(getattr(self, k) for k in TERMS) <= 0.0:
            raise ValueError("at least one score weight must be > 0")


@dataclass(frozen=True)
class ScoreScales(_Figures):
    """The figures at which a term reaches 1/2 (or 1, clearance); module doc.

    Attributes
    ----------
    error : float
        Mean ``||e||`` (normalized image units) of framing 1/2.
    acc_linear, acc_angular, jerk_linear, jerk_angular : float
        RMS acceleration (m/s^2, deg/s^2) and jerk (m/s^3, deg/s^3) of the smoothness
        (the cinematic profile's limits).
    clearance : float
        Clearance (m) from which the clearance term is 1.
    """

    error: float = 0.1
    acc_linear: float = 3.0
    acc_angular: float = 180.0
    jerk_linear: float = 20.0
    jerk_angular: float = 1500.0
    clearance: float = 0.5

    _positive: ClassVar[bool] = True


@dataclass(frozen=True)
class Candidate:
    """One candidate shot for one interval.

    Attributes
    ----------
    name : str
        The candidate's shot name.
    trajectory : Trajectory
        Its measured run.
    start, end : float
        The interval (scene time, s).
    offset : float
        Scene time (s) of the trajectory's time 0.
    failures : int
        Continuity gates failed with the neighbours.
    targets : tuple of str
        The visibility targets that count (empty: every ``visibility:*`` metric).
    location : str
        ``"file:line"`` of the candidate in the sequence file.
    """

    name: str
    trajectory: Trajectory
    start: float
    end: float
    offset: float = 0.0
    failures: int = 0
    targets: tuple[str, ...] = ()
    location: str = ""


@dataclass(frozen=True)
class ScoreTerms:
    """The terms (each in [0, 1]) and the raw figures they come from (module doc).

    Attributes
    ----------
    visibility, framing, smoothness, clearance, continuity : float
        The terms.
    visible_mean : float or None
        Mean visible fraction (None: no sample).
    error_mean : float or None
        Mean ``||e||`` (None: not finite).
    acc_linear, acc_angular, jerk_linear, jerk_angular : float or None
        RMS figures (m/s^2, deg/s^2, m/s^3, deg/s^3; None: no finite step).
    clearance_min : float or None
        Smallest clearance (m; None: not measured).
    failures : int
        Failed continuity gates.
    steps : int
        Control steps inside the interval.
    """

    visibility: float
    framing: float
    smoothness: float
    clearance: float
    continuity: float
    visible_mean: float | None
    error_mean: float | None
    acc_linear: float | None
    acc_angular: float | None
    jerk_linear: float | None
    jerk_angular: float | None
    clearance_min: float | None
    failures: int
    steps: int


@dataclass(frozen=True)
class CandidateScore:
    """A candidate's terms and total."""

    name: str
    location: str
    terms: ScoreTerms
    total: float


@dataclass(frozen=True)
class ScoreTable:
    """Every candidate of one interval, its score, and the chosen one.

    Attributes
    ----------
    start, end : float
        The interval (scene time, s).
    rows : tuple of CandidateScore
        In the order the candidates were listed.
    chosen : int
        Index in ``rows`` of the best total (the first on a tie).
    weights : ScoreWeights
    scales : ScoreScales
    """

    start: float
    end: float
    rows: tuple[CandidateScore, ...]
    chosen: int
    weights: ScoreWeights
    scales: ScoreScales

    @property
    def best(self) -> CandidateScore:
        return self.rows[self.chosen]

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dictionary; no NaN or infinity (a non-finite figure is null)."""
        rows = []
        for i, row in enumerate(self.rows):
            t = row.terms
            rows.append(
                {
                    "name": row.name,
                    "location": row.location,
                    "chosen": i == self.chosen,
                    "total": _finite(row.total),
                    "terms": {k: _finite(getattr(t, k)) for k in TERMS},
                    "figures": {
                        f.name: _finite(getattr(t, f.name))
                        for f in fields(t)
                        if f.name not in TERMS
                    },
                }
            )
        return {
            "start": _finite(self.start),
            "end": _finite(self.end),
            "chosen": self.best.name,
            "weights": asdict(self.weights),
            "scales": asdict(self.scales),
            "candidates": rows,
        }


def _finite(x: float | int | None) -> float | int | None:
    """``x``, or None when it is not a finite number."""
    if x is None or isinstance(x, bool):
        return x
    if isinstance(x, int):
        return x
    return float(x) if math.isfinite(x) else None


def _interval_steps(traj: Trajectory, start: float, end: float, offset: float) -> Index:
    """Mask (N,) of the steps whose scene time ``t + offset`` is in ``[start, end]``."""
    if not (math.isfinite(start) and math.isfinite(end) and start <= end):
        raise ValueError(f"interval [{start}, {end}] s is not an interval")
    tol = _TIME_EPS * max(1.0, abs(start), abs(end))
    scene = np.asarray(traj.t, dtype=np.float64) + offset
    mask = (scene >= start - tol) & (scene <= end + tol)
    if not mask.any():
        raise ValueError(
            f"shot '{traj.name}' has no step in the interval [{start:.6g}, {end:.6g}] s"
        )
    return mask


def _visibility(traj: Trajectory, mask: Index, targets: tuple[str, ...]) -> float | None:
    """Mean over targets of the mean finite visible fraction in ``mask``; None: no sample."""
    if targets:
        keys = [VISIBILITY_METRIC.format(k) for k in targets]
        missing = [k for k in keys if k not in traj.metrics]
        if missing:
            known = sorted(k for k in traj.metrics if k.startswith(_VIS_PREFIX))
            raise ValueError(
                f"shot '{traj.name}' has no {', '.join(missing)} (measured: {known or 'none'})"
            )
    else:
        keys = sorted(k for k in traj.metrics if k.startswith(_VIS_PREFIX))
    means = []
    for key in keys:
        values = np.asarray(traj.metrics[key], dtype=np.float64)[mask]
        good = values[np.isfinite(values)]
        if good.size:
            means.append(float(good.mean()))
    return float(np.mean(means)) if means else None


def _rms(values: Array) -> float | None:
    """RMS of the finite ``values``; None when there is none."""
    good = values[np.isfinite(values)]
    return float(np.sqrt(np.mean(good * good))) if good.size else None


def _smoothness(traj: Trajectory, mask: Index) -> dict[str, float | None]:
    """RMS of each :data:`MOTION_METRICS` figure over ``mask``."""
    have = all(k in traj.metrics for k in MOTION_METRICS)
    m = {k: traj.metrics[k] for k in MOTION_METRICS} if have else motion_metrics(traj)
    return {k: _rms(np.asarray(m[k], dtype=np.float64)[mask]) for k in MOTION_METRICS}


def _clearance_min(traj: Trajectory, mask: Index) -> float | None:
    """Smallest finite ``clearance`` (m) over ``mask``; None when not measured."""
    if "clearance" not in traj.metrics:
        return None
    c = np.asarray(traj.metrics["clearance"], dtype=np.float64)[mask]
    good = c[np.isfinite(c)]
    return float(good.min()) if good.size else None


def score_terms(
    traj: Trajectory,
    start: float,
    end: float,
    *,
    offset: float = 0.0,
    failures: int = 0,
    targets: tuple[str, ...] = (),
    scales: ScoreScales = ScoreScales(),
) -> ScoreTerms:
    """The five terms of ``traj`` over ``[start, end]`` (scene time, s; module doc).

    Parameters
    ----------
    traj : Trajectory
        A measured run (``visibility:*``, ``clearance`` and motion metrics are read
        when present).
    start, end, offset, failures, targets
        As a :class:`Candidate`'s: the interval (scene time, s), the scene time of the
        trajectory's time 0, the failed continuity gates, the visibility targets.
    scales : ScoreScales

    Raises
    ------
    ValueError
        No step in the interval, a named target without its metric, ``failures < 0``.
    """
    if failures < 0:
        raise ValueError(f"failures must be >= 0, got {failures}")
    mask = _interval_steps(traj, start, end, offset)
    visible = _visibility(traj, mask, targets)
    err = traj.error_norm[mask]
    # a task with no rows frames nothing wrong; a non-finite error at any step is lost
    error_mean = float(err.mean()) if np.all(np.isfinite(err)) else math.inf
    motion = _smoothness(traj, mask)
    ratios = [(motion[k] or 0.0) / getattr(scales, k) for k in MOTION_METRICS]
    c_min = _clearance_min(traj, mask)
    return ScoreTerms(
        visibility=0.0 if visible is None else min(max(visible, 0.0), 1.0),
        framing=1.0 / (1.0 + error_mean / scales.error),
        smoothness=1.0 / (1.0 + sum(ratios) / len(ratios)),
        clearance=1.0 if c_min is None else min(max(c_min / scales.clearance, 0.0), 1.0),
        continuity=1.0 / (1.0 + failures),
        visible_mean=visible,
        error_mean=error_mean if math.isfinite(error_mean) else None,
        acc_linear=motion["acc_linear"],
        acc_angular=motion["acc_angular"],
        jerk_linear=motion["jerk_linear"],
        jerk_angular=motion["jerk_angular"],
        clearance_min=c_min,
        failures=int(failures),
        steps=int(mask.sum()),
    )


def weighted_total(terms: ScoreTerms, weights: ScoreWeights = ScoreWeights()) -> float:
    """``sum_k w_k term_k`` over :data:`TERMS`, summed in that order."""
    total = 0.0
    for k in TERMS:
        total += getattr(weights, k) * getattr(terms, k)
    return total


def best_index(totals: Sequence[float]) -> int:
    """Index of the highest of ``totals``, the first on a tie (a NaN never wins)."""
    if not totals:
        raise ValueError("no candidate to choose from")
    best = 0
    for i, value in enumerate(totals):
        if value > totals[best] or (math.isnan(totals[best]) and not math.isnan(value)):
            best = i
    return best


def score_interval(
    candidates: Sequence[Candidate],
    weights: ScoreWeights = ScoreWeights(),
    scales: ScoreScales = ScoreScales(),
) -> ScoreTable:
    """Score every candidate of one interval and choose the best (module doc).

    Raises
    ------
    ValueError
        No candidate, or candidates over different intervals.
    """
    if not candidates:
        raise ValueError("no candidate to choose from")
    start, end = candidates[0].start, candidates[0].end
    for c in candidates[1:]:
        if (c.start, c.end) != (start, end):
            raise ValueError(
                f"candidate '{c.name}' covers [{c.start:.6g}, {c.end:.6g}] s,"
                f" not [{start:.6g}, {end:.6g}] s as '{candidates[0].name}'"
            )
    rows = []
    for c in candidates:
        terms = score_terms(
            c.trajectory,
            c.start,
            c.end,
            offset=c.offset,
            failures=c.failures,
            targets=c.targets,
            scales=scales,
        )
        rows.append(CandidateScore(c.name, c.location, terms, weighted_total(terms, weights)))
    chosen = best_index([r.total for r in rows])
    return ScoreTable(float(start), float(end), tuple(rows), chosen, weights, scales)


def score_intervals(
    intervals: Sequence[Sequence[Candidate]],
    weights: ScoreWeights = ScoreWeights(),
    scales: ScoreScales = ScoreScales(),
) -> tuple[ScoreTable, ...]:
    """:func:`score_interval` of each interval, in the order given."""
    return tuple(score_interval(c, weights, scales) for c in intervals)
