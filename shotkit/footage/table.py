"""A CSV or JSON of camera poses at times as a :class:`CameraPath` (no extra needed).

Both hold, per key, the time ``t`` (s, increasing), the camera centre ``x, y, z`` (m) and
its orientation as the unit quaternion ``qx, qy, qz, qw`` of ``R_wc``, in shotkit's
conventions: world z up, camera frame x right, y down, z forward (``T_wc`` maps camera
to world coordinates); optionally the vertical field of view ``vfov_deg`` (degrees).
Positions are interpolated linearly and rotations by slerp between keys.

- CSV: a header line naming the columns (any order; further columns are ignored, so
  shotkit's own ``trajectory.csv`` and ``camera_rendered.csv`` read as they are), then
  one line per key; lines starting with ``#`` and blank lines are skipped.
- JSON: ``{"interpolation": "LINEAR" | "STEP" (optional), "keys": [{"t": 0.0,
  "position": [x, y, z], "quaternion": [qx, qy, qz, qw], "vfov_deg": 50.0}, ...]}``
  (``vfov_deg`` in every key or in none).
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from shotkit.footage.keys import MAX_KEYS, PathProblem, checked_times, checked_values, keyed_node
from shotkit.geometry.animation import Chain, Interpolation
from shotkit.geometry.camerapath import CameraPath, ScalarKeys
from shotkit.geometry.types import Array

__all__ = ["CSV_COLUMNS", "read_csv_path", "read_json_path"]

#: The columns a CSV must have (and ``vfov_deg``, optional).
CSV_COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw")


def _path(
    times: Array, rows: Array, vfov: Array | None, interp: Interpolation, what: str
) -> CameraPath:
    """The path of checked keys: ``rows`` (k, 7) ``x y z qx qy qz qw``."""
    t = checked_times(times, what)
    v = checked_values(rows, 7, t.size, what)
    fov = None
    if vfov is not None:
        f = checked_values(vfov, 1, t.size, f"{what} vfov_deg")[:, 0]
        bad = np.flatnonzero((f <= 0.0) | (f >= 180.0))
        if bad.size:
            raise PathProblem(f"{what}: key {bad[0]}: vfov_deg {f[bad[0]]:g} outside (0, 180)")
        fov = ScalarKeys(t, f, interp)
    node = keyed_node(t, v[:, :3], v[:, 3:], interp)
    return CameraPath(chain=Chain((node,)), fov=fov, source=what)


def read_csv_path(text: str) -> CameraPath:
    """The camera path of a CSV's text (module docstring).

    Raises
    ------
    PathProblem
        A missing column, a cell that is not a number (with its line), bad keys.
    """
    lines = [
        (k + 1, ln.strip())
        for k, ln in enumerate(text.splitlines())
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        raise PathProblem("is empty: it needs a header line and a line per key")
    header_line, header = lines[0]
    names = [c.strip() for c in header.split(",")]
    missing = [c for c in CSV_COLUMNS if c not in names]
    if missing:
        raise PathProblem(
            f"line {header_line}: the header has no column {', '.join(missing)} (it needs"
            f" {','.join(CSV_COLUMNS)}, and vfov_deg optionally)"
        )
    if len(lines) - 1 > MAX_KEYS:
        raise PathProblem(f"{len(lines) - 1} keys, more than {MAX_KEYS}")
    want = [*CSV_COLUMNS, *(["vfov_deg"] if "vfov_deg" in names else [])]
    col = [names.index(c) for c in want]
    data = np.empty((len(lines) - 1, len(want)))
    for r, (number, line) in enumerate(lines[1:]):
        cells = line.split(",")
        for j, (c, name) in enumerate(zip(col, want, strict=True)):
            cell = cells[c].strip() if c < len(cells) else ""
            try:
                data[r, j] = float(cell)
            except ValueError:
                raise PathProblem(f"line {number}: {name} {cell!r} is not a number") from None
            if not math.isfinite(data[r, j]):
                raise PathProblem(f"line {number}: {name} is {cell!r}, not a finite number")
    if data.shape[0] == 0:
        raise PathProblem(f"line {header_line}: a header and no keys")
    vfov = data[:, 8] if data.shape[1] > 8 else None
    return _path(data[:, 0], data[:, 1:8], vfov, "LINEAR", "keys")


def _key(k: int, key: Any) -> tuple[float, list[float], float | None]:
    what = f"keys[{k}]"
    if not isinstance(key, dict):
        raise PathProblem(f"{what}: a key is an object with t, position, quaternion")
    unknown = sorted(set(key) - {"t", "position", "quaternion", "vfov_deg"})
    if unknown:
        raise PathProblem(f"{what}: unknown field {unknown[0]!r}")
    pos, quat = key.get("position"), key.get("quaternion")
    t, vfov = key.get("t"), key.get("vfov_deg")
    ok = (
        isinstance(t, int | float)
        and not isinstance(t, bool)
        and isinstance(pos, list)
        and len(pos) == 3
        and isinstance(quat, list)
        and len(quat) == 4
        and all(isinstance(x, int | float) and not isinstance(x, bool) for x in pos + quat)
        and (vfov is None or (isinstance(vfov, int | float) and not isinstance(vfov, bool)))
    )
    if not ok:
        raise PathProblem(
            f"{what}: needs t (s), position [x, y, z] (m) and quaternion [qx, qy, qz, qw], numbers"
        )
    assert isinstance(t, int | float) and isinstance(pos, list) and isinstance(quat, list)
    return float(t), [float(x) for x in pos + quat], None if vfov is None else float(vfov)


def read_json_path(text: str) -> CameraPath:
    """The camera path of a JSON document's text (module docstring).

    Raises
    ------
    PathProblem
        Not JSON, a key of the wrong shape (``keys[3]``), bad keys.
    """
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise PathProblem(f"line {exc.lineno}: not JSON ({exc.msg})") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("keys"), list):
        raise PathProblem('needs an object {"keys": [...]}')
    unknown = sorted(set(doc) - {"keys", "interpolation"})
    if unknown:
        raise PathProblem(f"unknown field {unknown[0]!r} (keys, interpolation)")
    interp = doc.get("interpolation", "LINEAR")
    if interp not in ("LINEAR", "STEP"):
        raise PathProblem(f"interpolation {interp!r}: LINEAR or STEP")
    if len(doc["keys"]) > MAX_KEYS:
        raise PathProblem(f"{len(doc['keys'])} keys, more than {MAX_KEYS}")
    keys = [_key(k, key) for k, key in enumerate(doc["keys"])]
    if not keys:
        raise PathProblem("keys: no keys")
    given = [f is not None for _, _, f in keys]
    if any(given) and not all(given):
        raise PathProblem(f"keys[{given.index(not given[0])}]: vfov_deg in every key or in none")
    times = np.array([t for t, _, _ in keys])
    rows = np.array([r for _, r, _ in keys])
    vfov = np.array([f for _, _, f in keys], dtype=np.float64) if given[0] else None
    return _path(times, rows, vfov, interp, "keys")
