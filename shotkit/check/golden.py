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
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from shotkit.atomicfile import write_texts
from shotkit.check.expectations import CheckResult
from shotkit.errors import GoldenError, OutputError
from shotkit.geometry.so3 import quat_from_matrix
from shotkit.geometry.types import Array
from shotkit.outdir import _reason
from shotkit.render.sampling import sample_fovs, trajectory_frames
from shotkit.shotfile.expect import GoldenTolerance
from shotkit.trajectory import Trajectory

PATH_COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw", "fov")
_FORMATS = ("%.6f", "%.7f", "%.7f", "%.7f", "%.9f", "%.9f", "%.9f", "%.9f", "%.7f")
_HEADER = ",".join(PATH_COLUMNS)
#: How a golden's metrics file begins (its keys are sorted).
_OPENING = '{\n "figures": {'
#: A golden file larger than this is refused, not read.
_MAX_GOLDEN = 64 * 2**20
#: Bounds of a golden's path values and tolerances (m, degrees, s) and of its figures:
#: far beyond any shot, and far from float overflow in the comparison.
_PATH_BOUND = 1e9
_FIGURE_BOUND = 1e300
#: A line git leaves in a file whose merge is not resolved.
_CONFLICT = re.compile(r"^(<<<<<<<|\|\|\|\|\|\|\||=======|>>>>>>>)(?= |\r?$)", re.MULTILINE)
_CONFLICT_LINE = re.compile(
    r"^(?:<<<<<<<|\|\|\|\|\|\|\||=======|>>>>>>>)(?: [^\n]*)?\r?(?:\n|$)", re.MULTILINE
)
_JSON_TYPES = {dict: "an object", list: "an array", str: "a string", bool: "true or false"}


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


def _bad(p: Path | str, line: int | None, message: str) -> GoldenError:
    where = f"{p}:{line}" if line is not None else f"{p}"
    return GoldenError(f"{where}: {message}; fix it, or bless this run with --update")


def read_path(text: str, source: Path | str = "<golden>") -> Array:
    """The sampled path (F, 9) of a golden CSV (``source`` names it in messages).

    Raises
    ------
    GoldenError
        Not the header, a row without 9 values, a value that is not a finite number
        within +-1e9, or no row at all: the line that is wrong.
    """
    lines = text.split("\n")
    if lines[0].rstrip("\r") != _HEADER:
        raise _bad(source, 1, f"the first line is not the header {_HEADER}")
    rows: list[list[float]] = []
    for n, raw in enumerate(lines[1:], start=2):
        row = raw.rstrip("\r")
        if not row.strip():
            continue
        cells = row.split(",")
        if len(cells) != len(PATH_COLUMNS):
            raise _bad(source, n, f"{len(cells)} values, not {len(PATH_COLUMNS)} (cut short?)")
        values = []
        for name, cell in zip(PATH_COLUMNS, cells, strict=True):
            try:
                v = float(cell)
            except ValueError:
                raise _bad(source, n, f"{name}: {cell[:40]!r} is not a number") from None
            if not (math.isfinite(v) and abs(v) <= _PATH_BOUND):
                raise _bad(source, n, f"{name}: {cell[:40]} is not a finite number within ±1e9")
            values.append(v)
        rows.append(values)
    if not rows:
        raise _bad(source, None, "no frames, only the header (cut short?)")
    return np.array(rows)


def _sig(x: float) -> float:
    return float(f"{x:.9g}")


def figures(summary: dict[str, Any]) -> dict[str, float | int | bool | None]:
    """The figures of a summary a golden keeps (flat names, 9 significant digits); a
    cinematic run's (``summary["profile"]``) also its jerk after the start and its
    roll."""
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
    if mo and summary.get("profile") == "cinematic":  # the cinematic gates' figures
        for key in ("jerk_linear", "jerk_angular"):
            v = (mo.get(key) or {}).get("max_after_start")
            out[f"motion.{key}.max_after_start"] = None if v is None else _sig(v)
        roll = (mo.get("roll") or {}).get("max")
        out["motion.roll.max"] = None if roll is None else _sig(roll)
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


def _read_text(p: Path) -> str:
    """The UTF-8 text of the golden file ``p``, refused when it is too large, not UTF-8
    or holds a git conflict marker (located at its line)."""
    try:
        size = p.stat().st_size
        if size > _MAX_GOLDEN:
            raise _bad(p, None, f"{size / 2**20:.3g} MiB, too large for a golden (64 MiB)")
        data = p.read_bytes()
    except OSError as exc:
        raise GoldenError(f"{p}: cannot read it: {exc.strerror or exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise _bad(
            p, line, f"not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start})"
        ) from None
    m = _CONFLICT.search(text)
    if m is not None:
        line = text.count("\n", 0, m.start()) + 1
        raise _bad(p, line, f"a git conflict marker ({m.group(1)}): the golden is half-merged")
    return text


def _line_of(text: str, keys: tuple[str, ...]) -> int | None:
    """The line of the JSON key path ``keys`` in ``text`` (each key searched after the
    one before), or None when one is not found."""
    pos = 0
    for key in keys:
        found = text.find(json.dumps(key, ensure_ascii=False), pos)
        if found < 0:
            return None
        pos = found
    return text.count("\n", 0, pos) + 1


def _number(v: object, bound: float) -> bool:
    """Whether ``v`` is a JSON number (not a bool), finite and within ``bound``."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        return False
    try:
        return math.isfinite(float(v)) and abs(float(v)) <= bound
    except OverflowError:  # an integer of hundreds of digits
        return False


def read_metrics(p: Path, shot: str) -> dict[str, Any]:
    """The checked content of ``<shot>.metrics.json``: shot, tolerance, figures.

    Raises
    ------
    GoldenError
        Not JSON, not an object with those three keys, of another shot, or a value of
        the wrong type: where (line and JSON pointer).
    """
    text = _read_text(p)
    try:
        meta = json.loads(text)
    except json.JSONDecodeError as exc:
        raise _bad(p, exc.lineno, f"not JSON ({exc.msg} at column {exc.colno})") from None
    except RecursionError:
        raise _bad(p, None, "not JSON shotkit reads (nested too deep)") from None
    except ValueError:  # Python's bound on integer digits (4300); words differ by version
        raise _bad(p, None, "not JSON shotkit reads (an integer of over 4300 digits)") from None
    if not isinstance(meta, dict):
        what = "null" if meta is None else _JSON_TYPES.get(type(meta), "a number")
        raise _bad(p, 1, f"{what}, not an object (shot, tolerance, figures)")
    for key in ("shot", "tolerance", "figures"):
        if key not in meta:
            raise _bad(p, None, f"no {key!r} (a golden holds shot, tolerance and figures)")
    if meta["shot"] != shot:
        line = _line_of(text, ("shot",))
        where = f"{p}:{line}" if line is not None else f"{p}"
        other = json.dumps(meta["shot"])[:40]
        if isinstance(meta["shot"], str):  # another shot's: --update does not replace it
            raise GoldenError(
                f"{where}: /shot: {other}: the golden of another shot, not of"
                f" {json.dumps(shot)} (renamed? move the file, or fix its 'shot')"
            )
        raise _bad(p, line, f"/shot: {other} is not this shot's name {json.dumps(shot)}")
    for key, bound, allowed in (
        ("tolerance", _PATH_BOUND, "a finite number"),
        ("figures", _FIGURE_BOUND, "a finite number, true, false or null"),
    ):
        group = meta[key]
        if not isinstance(group, dict):
            raise _bad(p, _line_of(text, (key,)), f"/{key}: not an object")
        for name, v in group.items():
            if not name.isprintable() or len(name) > 200:
                raise _bad(
                    p,
                    _line_of(text, (key,)),
                    f"/{key}/{json.dumps(name)[1:-1][:60]}: not a name (a control character,"
                    " or over 200 characters)",
                )
            ok = _number(v, bound) or (key == "figures" and (v is None or isinstance(v, bool)))
            if not ok:
                shown = json.dumps(v)[:40]
                raise _bad(
                    p,
                    _line_of(text, (key, name)),
                    f"/{key}/{name}: {shown} is not {allowed}",
                )
    return meta


def read_golden(folder: Path, shot: str) -> Golden | None:
    """The golden of ``shot`` in ``folder`` (None when it has none).

    Raises
    ------
    GoldenError
        A golden file that is corrupt (:func:`read_path`, :func:`read_metrics`).
    """
    p_csv, p_json = golden_files(folder, shot)
    if not p_csv.is_file() or not p_json.is_file():
        return None
    meta = read_metrics(p_json, shot)
    return Golden(read_path(_read_text(p_csv), p_csv), meta["figures"], meta["tolerance"])


def _replaceable(p: Path, shot: str) -> bool:
    """Whether the existing file ``p`` may be replaced by a golden of ``shot``: a golden
    of it that shotkit wrote, even one gone bad -- empty, cut short, half-merged (git
    conflict markers), edited to the wrong shape or types, bytes that are not UTF-8 --
    but not a file of anything else (another shot's golden, notes of the user's)."""
    try:
        if p.is_symlink() or not p.is_file() or p.stat().st_size > _MAX_GOLDEN:
            return False
        text = p.read_bytes().decode("utf-8", errors="replace")
    except OSError:
        return False
    # what a merge, a stray byte or a crash adds: markers, undecodable bytes, NULs (a
    # file cut by a power loss may read as zeros)
    text = _CONFLICT_LINE.sub("", text).replace("\ufffd", "").replace("\x00", "")
    if not text.strip():
        return True
    if p.name.endswith(".path.csv"):
        first = text.lstrip().split("\n", 1)[0].rstrip("\r")
        return first == _HEADER or _HEADER.startswith(first)
    try:
        meta = json.loads(text)
    except (ValueError, RecursionError):  # cut short: the start of a golden, or its keys
        body = text.lstrip()
        return body.startswith("{") and (
            _OPENING.startswith(body[: len(_OPENING)].rstrip())
            or any(f'"{k}":' in body for k in ("figures", "tolerance"))
            or f'"shot": {json.dumps(shot)}' in body
        )
    if not isinstance(meta, dict):
        return False
    # it names this shot, or it has only a golden's keys (``{}`` among them) and names
    # no other shot
    return meta.get("shot") == shot or (
        set(meta) <= {"shot", "figures", "tolerance"} and not isinstance(meta.get("shot"), str)
    )


def check_golden_target(folder: Path, shot: str) -> None:
    """Refuse, before a run, a golden that ``--update`` must not write over.

    Raises
    ------
    OutputError
        A file of a golden's name exists and is not a golden of ``shot`` (shotkit never
        writes over a file it did not write), or the golden folder is a file.
    """
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"golden folder {folder}: is a file, not a folder")
    for p in golden_files(folder, shot):
        if (p.exists() or p.is_symlink()) and not _replaceable(p, shot):
            raise OutputError(
                f"{p}: exists and is not a shotkit golden of {shot}; not overwriting it"
                " (move it, or give another --golden folder)"
            )


def write_golden(folder: Path, shot: str, texts: tuple[str, str]) -> bool:
    """Write the golden's files when they differ from what is there; True if written.

    Both files go through temporary files in ``folder`` (fsync, rename), written
    before either is renamed: a full disk leaves the previous golden as it was and no
    temporary file behind.

    Raises
    ------
    OutputError
        A file of that name exists and is not a golden of ``shot`` (shotkit never
        writes over a file it did not write; then neither file is written), or the
        folder cannot be written (the message names it).
    """
    check_golden_target(folder, shot)
    changed: list[tuple[Path, str]] = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for p, text in zip(golden_files(folder, shot), texts, strict=True):
            if not p.is_file() or p.read_bytes() != text.encode("utf-8"):
                changed.append((p, text))
        write_texts(changed)
    except OSError as exc:
        name = Path(exc.filename).name if exc.filename else "its files"
        raise OutputError(f"golden folder {folder}: cannot write {name}: {_reason(exc)}") from None
    return bool(changed)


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
