"""No output of any example shot holds NaN or infinity (the output contract).

Every shot in ``shots/`` is rendered by the real command (frames and plots skipped:
they are images; visibility is still measured, by its own render pass), then every file
written is read back strictly: CSV fields are finite floats or empty (a value that does
not exist at that step), JSON is parsed with NaN and infinity refused, and every array
of ``trajectory.npz`` is finite.
"""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from shotkit.sim.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
SHOTS = sorted((ROOT / "shots").glob("*.yaml"))
SHOTKIT = Path(sys.executable).parent / "shotkit"


def _refuse(name: str) -> float:
    raise ValueError(f"non-finite JSON constant {name}")


@pytest.fixture(scope="module")
def outputs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("all") / "out"
    args = [str(SHOTKIT), "render", *map(str, SHOTS), "--no-frames", "--no-plots", "-q"]
    result = subprocess.run([*args, "--out", str(out)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return out


@pytest.mark.render
@pytest.mark.slow
@pytest.mark.parametrize("shot", [p.stem for p in SHOTS])
def test_every_output_is_finite(outputs: Path, shot: str) -> None:
    folder = outputs / shot
    files = sorted(p for p in folder.rglob("*") if p.is_file())
    assert {p.name for p in files} >= {"summary.json", "trajectory.csv", "trajectory.npz"}
    for path in files:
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


@pytest.mark.render
@pytest.mark.slow
def test_visibility_is_empty_on_rows_without_a_frame_and_the_npz_round_trips(
    outputs: Path,
) -> None:
    """The museum measures visibility per frame (25 fps) on a 100 Hz control loop."""
    folder = outputs / "museum_full"
    rows = list(csv.DictReader((folder / "trajectory.csv").open(encoding="utf-8")))
    col = "metric:visibility:visitor"
    filled = [r for r in rows if r[col] != ""]
    assert 0 < len(filled) < len(rows)
    assert all(0.0 <= float(r[col]) <= 1.0 for r in filled)
    traj = Trajectory.load(folder / "trajectory.npz")
    vis = traj.metrics["visibility:visitor"]
    assert int(np.count_nonzero(np.isnan(vis))) == len(rows) - len(filled)
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert summary["visibility"]["visitor"]["min"] >= 0.98
