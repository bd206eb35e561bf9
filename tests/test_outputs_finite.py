"""No output of any example shot holds NaN or infinity (the output contract).

Every shot in ``shots/`` is run once by the real command (``shotkit check``, the shared
run of ``tests/conftest.py``: what ``render`` writes but the frames; visibility is
measured by its own render pass), then every file written is read back strictly: CSV
fields are finite floats or empty (a value that does not exist at that step), JSON is
parsed with NaN and infinity refused, and every array of ``trajectory.npz`` is finite.
Images (plots) are not numbers: they are left out.
"""

from __future__ import annotations

import csv
import io
import json
import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
SHOTS = sorted((ROOT / "shots").glob("*.yaml"))


def _refuse(name: str) -> float:
    raise ValueError(f"non-finite JSON constant {name}")


def _params() -> list[object]:
    return [
        pytest.param(
            p.stem,
            id=p.stem,
            marks=[
                pytest.mark.shots(p.stem),
                *([pytest.mark.render] if "kind: maximize_" in p.read_text("utf-8") else []),
            ],
        )
        for p in SHOTS
    ]


def _check_file(path: Path) -> None:
    if path.suffix == ".csv":
        rows = list(csv.reader(path.open(encoding="utf-8")))
        header, body = rows[0], rows[1:]
        for i, row in enumerate(body):
            assert len(row) == len(header)
            for name, field in zip(header, row, strict=True):
                if field == "":
                    continue
                value = float(field)
                assert math.isfinite(value), f"{path}: row {i}, {name} = {field}"
    elif path.suffix == ".json" or path.name == ".shotkit-output":
        json.loads(path.read_text(encoding="utf-8"), parse_constant=_refuse)
    elif path.suffix == ".npz":
        with zipfile.ZipFile(path) as zf:
            for name in zf.namelist():
                if name.endswith(".npy"):
                    a = np.lib.format.read_array(io.BytesIO(zf.read(name)))
                    if a.dtype.kind == "f":
                        assert np.all(np.isfinite(a)), f"{path}: {name}"
                else:
                    json.loads(zf.read(name), parse_constant=_refuse)


@pytest.mark.parametrize("shot", _params())
def test_every_output_is_finite(example_runs: Any, shot: str) -> None:
    folder = example_runs.folder(shot)
    files = sorted(p for p in folder.rglob("*") if p.is_file() and p.suffix != ".png")
    assert {p.name for p in files} >= {"summary.json", "trajectory.csv", "trajectory.npz"}
    for path in files:
        _check_file(path)
    _check_file(example_runs.out / "check-suite.json")


@pytest.mark.render
@pytest.mark.shots("museum_full")
def test_visibility_is_empty_on_rows_without_a_frame_and_the_npz_round_trips(
    example_runs: Any,
) -> None:
    """The museum measures visibility per frame (25 fps) on a 100 Hz control loop."""
    folder = example_runs.folder("museum_full")
    rows = list(csv.DictReader((folder / "trajectory.csv").open(encoding="utf-8")))
    col = "metric:visibility:visitor"
    filled = [r for r in rows if r[col] != ""]
    assert 0 < len(filled) < len(rows)
    assert all(0.0 <= float(r[col]) <= 1.0 for r in filled)
    traj = Trajectory.load(folder / "trajectory.npz")
    vis = traj.metrics["visibility:visitor"]
    assert int(np.count_nonzero(np.isnan(vis))) == len(rows) - len(filled)
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert summary["visibility"]["visitor"]["min"] >= 0.97  # the shot's expect
