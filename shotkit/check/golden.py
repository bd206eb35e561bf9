"""Goldens a reviewer can read: the sampled camera path as CSV, the figures as JSON.

``<golden>/<shot>.path.csv`` holds the camera at every output frame time (``fps``):
``t, x, y, z`` (s, m, world), the orientation quaternion ``qx, qy, qz, qw`` (sign fixed:
``qw >= 0``) and the vertical ``fov`` (degrees), in a fixed format (7 decimals for
metres and degrees, 9 for the quaternion), so a diff in a pull request shows what
moved. ``<golden>/<shot>.metrics.json`` holds the run's figures (9 significant digits)
and the tolerances the shot was blessed with.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from shotkit.check.expectations import CheckResult
from shotkit.errors import OutputError
from shotkit.geometry.so3 import quat_from_matrix
from shotkit.geometry.types import Array
from shotkit.render.sampling import sample_fovs, trajectory_frames
from shotkit.shotfile.expect import GoldenTolerance
from shotkit.sim.trajectory import Trajectory

PATH_COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw", "fov")
_FORMATS = ("%.6f", "%.7f", "%.7f", "%.7f", "%.9f", "%.9f", "%.9f", "%.9f", "%.7f")


def sampled_path(traj: Trajectory, fps: float, vfov: float) -> Array:
    """The camera at the frame times (F, 9): ``t, x, y, z, qx, qy, qz, qw, fov``."""
    times, T = trajectory_frames(traj.t, traj.T_wc, traj.v, fps)
    out = np.empty((times.shape[0], 9))
    out[:, 0] = times
    out[:, 1:4] = T[:, :3, 3]
    for k in range(times.shape[0]):
        q = quat_from_matrix(T[k, :3, :3])
        out[k, 4:8] = q if q[3] >= 0 else -q
    out[:, 8] = vfov if traj.fov is None else sample_fovs(traj.t, traj.fov, times)
    return out


def path_text(path: Array) -> str:
    """The CSV text of a sampled path (fixed format; ``-0`` written as ``0``)."""
    lines = [",".join(PATH_COLUMNS)]
    for row in path:
        cells = [f % (0.0 if v == 0.0 else v) for f, v in zip(_FORMATS, row, strict=True)]
        lines.append(
            ",".join("0" + c[2:] if c.startswith("-0.") and float(c) == 0 else c for c in cells)
        )
    return "\n".join(lines) + "\n"


def read_path(text: str) -> Array:
    """The sampled path (F, 9) of a golden CSV."""
    rows = [r for r in text.splitlines()[1:] if r.strip()]
    return np.array([[float(c) for c in r.split(",")] for r in rows]).reshape(-1, 9)


def _sig(x: float) -> float:
    return float(f"{x:.9g}")


def figures(summary: dict[str, Any]) -> dict[str, float | int | bool | None]:
    """The figures of a summary a golden keeps (flat names, 9 significant digits)."""
    out: dict[str, float | int | bool | None] = {
        "steps": int(summary["steps"]),
        "converged": bool(summary["converged"]),
        "initial_error": _sig(summary["initial_error"]),
        "final_error": _sig(summary["final_error"]),
    }
    mo = summary.get("motion") or {}
    for key in ("acc_linear", "acc_angular", "jerk_linear", "jerk_angular"):
        v = (mo.get(key) or {}).get("max")
        out[f"motion.{key}.max"] = None if v is None else _sig(v)
    if mo:
        out["motion.chatter.per_s"] = _sig(mo["chatter"]["per_s"])
        out["motion.zigzag"] = int(mo["zigzag"]["linear"] + mo["zigzag"]["angular"])
        out["motion.first_step_speed"] = _sig(mo["first_step_speed"]["linear"])
    for name, v in sorted((summary.get("visibility") or {}).items()):
        out[f"visibility.{name}.min"] = None if v.get("min") is None else _sig(v["min"])
    c = summary.get("clearance")
    if c and c.get("min") is not None:
        out["clearance.min"] = _sig(c["min"])
    return out


@dataclass(frozen=True)
class Golden:
    """A shot's golden: the sampled path (F, 9), its figures and its tolerances."""

    path: Array
    figures: dict[str, Any]
    tolerance: dict[str, float]


def golden_files(folder: Path, shot: str) -> tuple[Path, Path]:
    return folder / f"{shot}.path.csv", folder / f"{shot}.metrics.json"


def golden_texts(
    shot: str, path: Array, figs: dict[str, Any], tol: GoldenTolerance
) -> tuple[str, str]:
    """The two files' texts (deterministic: fixed formats, sorted keys)."""
    meta = {"shot": shot, "tolerance": tol.model_dump(), "figures": figs}
    return path_text(path), json.dumps(meta, indent=1, sort_keys=True) + "\n"


def read_golden(folder: Path, shot: str) -> Golden | None:
    """The golden of ``shot`` in ``folder`` (None when it has none)."""
    p_csv, p_json = golden_files(folder, shot)
    if not p_csv.is_file() or not p_json.is_file():
        return None
    meta = json.loads(p_json.read_text(encoding="utf-8"))
    return Golden(read_path(p_csv.read_text(encoding="utf-8")), meta["figures"], meta["tolerance"])


def _is_golden(p: Path, shot: str) -> bool:
    """Whether the existing file ``p`` is a golden of ``shot`` that shotkit wrote."""
    if p.is_symlink() or not p.is_file():
        return False
    try:
        text = p.read_text(encoding="utf-8")
        if p.name.endswith(".path.csv"):
            return text.split("\n", 1)[0] == ",".join(PATH_COLUMNS)
        meta = json.loads(text)
    except (OSError, UnicodeDecodeError, ValueError):
        return False
    return (
        isinstance(meta, dict)
        and meta.get("shot") == shot
        and {"figures", "tolerance"} <= set(meta)
    )


def write_golden(folder: Path, shot: str, texts: tuple[str, str]) -> bool:
    """Write the golden's files when they differ from what is there; True if written.

    Raises
    ------
    OutputError
        A file of that name exists and is not a golden of ``shot`` (shotkit never
        writes over a file it did not write); then neither file is written.
    """
    for p in golden_files(folder, shot):
        if (p.exists() or p.is_symlink()) and not _is_golden(p, shot):
            raise OutputError(
                f"{p}: exists and is not a shotkit golden of {shot}; not overwriting it"
                " (move it, or give another --golden folder)"
            )
    folder.mkdir(parents=True, exist_ok=True)
    changed = False
    for p, text in zip(golden_files(folder, shot), texts, strict=True):
        if not p.is_file() or p.read_text(encoding="utf-8") != text:
            tmp = p.with_name(p.name + ".tmp")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(p)
            changed = True
    return changed


def _angle_deg(q: Array, r: Array) -> Array:
    """Rotation angle (degrees) between unit quaternions (F, 4), row by row:
    ``4 asin(|q - r| / 2)`` on the same hemisphere (well conditioned near 0, where
    ``2 acos(q . r)`` loses half the digits)."""
    sign = np.where((q * r).sum(axis=1) < 0.0, -1.0, 1.0)
    d = np.linalg.norm(q - sign[:, None] * r, axis=1)
    return np.degrees(4.0 * np.arcsin(np.clip(d / 2.0, 0.0, 1.0)))


def compare(
    golden: Golden, path: Array, figs: dict[str, Any], tol: GoldenTolerance
) -> list[CheckResult]:
    """The golden comparison as checks: path (position, orientation, fov) and figures.

    ``tol`` (the shot file's) is used; the golden's own is recorded for reviewers.
    """
    loc = ("expect", "golden")
    out: list[CheckResult] = []
    g = golden.path
    if g.shape != path.shape or not np.allclose(g[:, 0], path[:, 0], atol=1e-6):
        out.append(
            CheckResult(
                "golden.path",
                None,
                f"{g.shape[0]} frames",
                False,
                f"the run has {path.shape[0]} frames at other times than the golden's"
                f" {g.shape[0]} (a different duration, fps or stop)",
                loc,
            )
        )
    else:
        pos = np.linalg.norm(path[:, 1:4] - g[:, 1:4], axis=1)
        ang = _angle_deg(path[:, 4:8], g[:, 4:8])
        fov = np.abs(path[:, 8] - g[:, 8])
        for name, err, limit, unit in (
            ("golden.position", pos, tol.position, "m"),
            ("golden.angle", ang, tol.angle, "deg"),
            ("golden.fov", fov, tol.fov, "deg"),
        ):
            k = int(np.argmax(err)) if err.size else 0
            worst = float(err[k]) if err.size else 0.0
            ok = worst <= limit
            out.append(
                CheckResult(
                    name,
                    worst,
                    f"<= {limit:.3g} {unit}",
                    ok,
                    f"camera {name.split('.')[1]} off the golden by up to {worst:.3g} {unit}"
                    + (f" at t={path[k, 0]:.2f}s" if not ok else "")
                    + ("" if ok else f" (> {limit:.3g})"),
                    (*loc, name.split(".")[1]),
                    float(path[k, 0]) if err.size else None,
                )
            )
    for key in sorted(set(golden.figures) | set(figs)):
        want, got = golden.figures.get(key), figs.get(key)
        name = f"golden.{key}"
        if (
            isinstance(want, bool)
            or isinstance(got, bool)
            or (isinstance(want, int) and isinstance(got, int))
        ):
            ok = want == got
            msg = f"{key} {got} (golden {want})"
        elif want is None or got is None:
            ok = want is None and got is None
            msg = f"{key} {got} (golden {want})"
        else:
            limit = tol.metrics * max(abs(float(want)), 1.0)
            ok = abs(float(got) - float(want)) <= limit or (
                math.isnan(float(got)) and math.isnan(float(want))
            )
            msg = f"{key} {float(got):.9g} (golden {float(want):.9g}, tolerance {limit:.3g})"
        out.append(
            CheckResult(
                name,
                None if got is None else float(got),
                f"golden {want}",
                ok,
                msg,
                (*loc, "metrics"),
            )
        )
    return out
