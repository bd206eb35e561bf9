"""Writers of the output contract that need no OpenGL: trajectory.csv and summary.json.

Neither file ever holds NaN or infinity. In the CSV a value that does not exist at a
step is an empty field: a visibility metric at a step without a frame, the condition
number of a singular task. In the JSON such a value is ``null``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from shotkit.geometry.rotations import quat_from_matrix
from shotkit.geometry.types import Array
from shotkit.sim.simulate import GAVE_WAY_METRICS
from shotkit.tasks.qp import CATEGORY_NAMES, tier_slack_metric
from shotkit.trajectory import Trajectory
from shotkit.trajectory.runs import run_spans

BASE_COLUMNS = (
    "step", "t", "x", "y", "z", "qx", "qy", "qz", "qw", "error_norm",
    "vx", "vy", "vz", "wx", "wy", "wz", "lambda", "rank", "cond",
)  # fmt: skip


def _fmt(x: float) -> str:
    """Shortest text that reads back as the same float (``repr``); empty if not finite."""
    if math.isfinite(x):
        return repr(float(x))
    return ""


def csv_columns(traj: Trajectory) -> list[str]:
    """Column names: the base columns (and ``fov`` when the shot zooms), then
    ``s:``/``e:`` per task row, costs, metrics."""
    cols = list(BASE_COLUMNS)
    if traj.fov is not None:
        cols.append("fov")
    cols += [f"s:{lab}" for lab in traj.labels]
    cols += [f"s*:{lab}" for lab in traj.labels]
    cols += [f"e:{lab}" for lab in traj.labels]
    cols += [f"cost:{k}" for k in sorted(traj.costs)]
    cols += [f"metric:{k}" for k in sorted(traj.metrics)]
    return cols


def write_csv(traj: Trajectory, path: str | Path) -> None:
    """One row per control step; floats written so they read back bit for bit."""
    en = traj.error_norm
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(",".join(csv_columns(traj)) + "\n")
        costs = [traj.costs[k] for k in sorted(traj.costs)]
        metrics = [traj.metrics[k] for k in sorted(traj.metrics)]
        for i in range(traj.n):
            T = traj.T_wc[i]
            q = quat_from_matrix(T[:3, :3])
            row = [str(i), _fmt(traj.t[i])]
            row += [_fmt(c) for c in T[:3, 3]]
            row += [_fmt(c) for c in q]
            row.append(_fmt(en[i]))
            row += [_fmt(c) for c in traj.v[i]]
            row += [_fmt(traj.lam[i]), str(int(traj.rank[i])), _fmt(traj.cond[i])]
            if traj.fov is not None:
                row.append(_fmt(traj.fov[i]))
            row += [_fmt(c) for c in traj.s[i]]
            row += [_fmt(c) for c in traj.s_star[i]]
            row += [_fmt(c) for c in traj.e[i]]
            row += [_fmt(a[i]) for a in costs]
            row += [_fmt(a[i]) for a in metrics]
            fh.write(",".join(row) + "\n")


def _stat(a: np.ndarray) -> dict[str, float | None]:
    good = a[np.isfinite(a)]
    if good.size == 0:
        return {"min": None, "max": None, "final": None}
    return {
        "min": float(good.min()),
        "max": float(good.max()),
        "final": float(a[-1]) if math.isfinite(a[-1]) else None,
    }


def clearance_summary(traj: Trajectory, threshold: float) -> dict[str, Any] | None:
    """The clearance entry of ``summary.json``: minimum (m) and the steps under
    ``threshold``; None when the run has no clearance metric."""
    c = traj.metrics.get("clearance")
    if c is None or np.all(np.isnan(c)):
        return None
    return {
        "min": float(np.nanmin(c)),
        "threshold": threshold,
        "steps_under": int(np.count_nonzero(c < threshold)),
    }


def gave_way_summary(traj: Trajectory) -> dict[str, Any] | None:
    """The ``gave_way`` entry of ``summary.json`` (``safety_first`` runs only, else None):
    per row category that gave way on some step, ``steps`` (how many), ``spans`` (the
    ``[t0, t1]`` s of each run of such steps) and ``max_slack`` (m/s or rad/s: the
    largest slack of its tier over those steps)."""

    if not all(k in traj.metrics for k in GAVE_WAY_METRICS):
        return None
    bits = np.nan_to_num(traj.metrics["qp_gave_way"], nan=0.0).astype(np.int64)
    out: dict[str, Any] = {}
    for bit, name in CATEGORY_NAMES.items():
        on = (bits & bit) != 0
        if not on.any():
            continue
        col = tier_slack_metric(bit)
        cols = GAVE_WAY_METRICS[1:] if col is None else (col,)
        slack = np.nan_to_num(np.vstack([traj.metrics[c][on] for c in cols]), nan=0.0, posinf=0.0)
        out[name] = {
            "steps": int(on.sum()),
            "spans": run_spans(traj.t, on),
            "max_slack": float(slack.max(initial=0.0)),
        }
    return out


def visibility_summary(fractions: Mapping[str, Array], threshold: float) -> dict[str, Any]:
    """The visibility entry of ``summary.json``: per target, over its measured frames
    (``fractions[name]`` (F,) in [0, 1]), their number, minimum, mean and how many are
    under ``threshold``."""
    return {
        n: {
            "frames": int(f.size),
            "min": float(f.min()) if f.size else None,
            "mean": float(f.mean()) if f.size else None,
            "threshold": threshold,
            "frames_under": int(np.count_nonzero(f < threshold)),
        }
        for n, f in fractions.items()
    }


def summary(traj: Trajectory, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The facts of a run for ``summary.json``."""
    en = traj.error_norm
    out: dict[str, Any] = {
        "shot": traj.name,
        "steps": traj.n,
        "dt": traj.dt,
        "simulated_time": float(traj.t[-1]),
        "converged": traj.converged,
        "initial_error": _finite(en[0]),
        "final_error": _finite(en[-1]),
        "rank_min": int(traj.rank.min()),
        "rank_max": int(traj.rank.max()),
        "cond_max": float(traj.cond.max()) if np.all(np.isfinite(traj.cond)) else None,
        "costs": {k: _stat(v) for k, v in sorted(traj.costs.items())},
        "metrics": {k: _stat(v) for k, v in sorted(traj.metrics.items())},
    }
    if traj.fov is not None:  # a zooming shot: its vertical field of view (degrees)
        out["fov"] = _stat(traj.fov) | {"initial": float(traj.fov[0])}
    if extra:
        out.update(extra)
    return out


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def write_summary(data: dict[str, Any], path: str | Path) -> None:
    """Write ``summary.json``; a NaN or infinity in ``data`` is a bug and raises."""
    text = json.dumps(data, indent=2, sort_keys=True, allow_nan=False)
    Path(path).write_text(text + "\n", encoding="utf-8")
