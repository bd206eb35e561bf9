"""``shotkit measure`` and ``shotkit check`` on a camera path, end to end (a subprocess):
the outputs of a render but the frames, the gates' times in the warning, goldens that
bless and hold, a bad camera file one line and exit 2 with nothing written."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

SHOTKIT = Path(sys.executable).parent / "shotkit"
Q = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))  # looking along +y at the horizon

SHOT = """\
name: dolly
scene:
  objects:
    - {name: board, shape: {kind: box, size: [0.8, 0.05, 0.6]}, pose: {position: [0, 0, 1.2]}}
    - {name: post, shape: {kind: box, size: [0.2, 0.2, 2.0]}, pose: {position: [0.5, -3, 1]}}
  lights: [{kind: directional, direction: [0.3, 0.6, -1.0], intensity: 3.0}]
camera: {resolution: [160, 120]}
camera_path: {file: cam.csv}
timing: {duration: 2.0, dt: 0.04, fps: 25}
expect:
  defaults: false
  clearance: 0.05
  motion: {acc_linear: 3.0}
"""


def _write(folder: Path, pop: bool = False) -> Path:
    rows = ["t,x,y,z,qx,qy,qz,qw,vfov_deg"]
    for k in range(51):
        t = k * 0.04
        x = -1.0 + t + (0.2 if pop and t >= 1.0 - 1e-9 else 0.0)
        rows.append(f"{t:.2f},{x:.6f},-3,1.2,{Q[0]},0,0,{Q[3]},50")
    (folder / "cam.csv").write_text("\n".join(rows) + "\n", encoding="utf-8")
    (folder / "dolly.yaml").write_text(SHOT, encoding="utf-8")
    return folder / "dolly.yaml"


def _run(folder: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [str(SHOTKIT), *args], cwd=folder, capture_output=True, text=True, timeout=300
    )


@pytest.mark.slow
def test_measure_writes_a_render_s_outputs_and_names_when_a_gate_fails(tmp_path: Path) -> None:
    _write(tmp_path, pop=True)
    proc = _run(tmp_path, "measure", "dolly.yaml", "-o", "out")
    assert proc.returncode == 0, proc.stderr
    files = sorted(
        p.relative_to(tmp_path / "out").as_posix() for p in (tmp_path / "out").rglob("*")
    )
    assert "trajectory.csv" in files and "summary.json" in files and "plots/velocities.png" in files
    assert not any(f.startswith("frames") for f in files)
    # the post's centre is on the path at x = 0.5 (1.3 s after the pop): the closest step
    # 1.28 s, 0.08 m inside; the pop at 1 s (0.2 m in a step: 5 m/s more, 125 m/s^2)
    assert "clearance (-0.08 < 0.05 m at 1.28 s)" in proc.stderr
    # (the steps either side of the jump are equal to rounding: either is its time)
    assert re.search(r"acc_linear \(125 > 3 m/s\^2 at (0\.96|1) s\)", proc.stderr), proc.stderr
    # no task to converge: the result line names the camera it measured
    assert "51 steps, measured (cam.csv" in proc.stdout + proc.stderr, proc.stdout
    assert "converged" not in proc.stdout + proc.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["steps"] == 51 and summary["frames"] == 0
    header = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()[0]
    assert "metric:acc_linear" in header and "metric:clearance" in header


@pytest.mark.slow
def test_check_blesses_and_holds_a_camera_path_s_golden(tmp_path: Path) -> None:
    _write(tmp_path)
    (tmp_path / "dolly.yaml").write_text(SHOT.replace("clearance: 0.05", "clearance: -1"))
    args = ("check", "dolly.yaml", "--golden", "goldens", "-o", "runs", "--no-report")
    first = _run(tmp_path, *args, "--update")
    assert first.returncode == 0, first.stdout + first.stderr
    assert (tmp_path / "goldens" / "dolly.path.csv").is_file()
    again = _run(tmp_path, *args)
    assert again.returncode == 0, again.stdout + again.stderr
    verdict = json.loads((tmp_path / "runs" / "dolly" / "check.json").read_text())
    assert verdict["passed"], verdict
    assert any(c["name"].startswith("golden") for c in verdict["checks"]), verdict["checks"]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("camera", "message"),
    [
        ("t,x,y,z,qx,qy,qz,qw\n0,0,-3,1,0,0,0,1\n0,1,-3,1,0,0,0,1\n", "key times must increase"),
        ("t,x,y,z,qx,qy,qz,qw\n0,nan,-3,1,0,0,0,1\n", "line 2: x is 'nan'"),
    ],
)
def test_a_bad_camera_file_is_one_line_exit_2_and_nothing_written(
    tmp_path: Path, camera: str, message: str
) -> None:
    _write(tmp_path)
    (tmp_path / "cam.csv").write_text(camera, encoding="utf-8")
    proc = _run(tmp_path, "measure", "dolly.yaml", "-o", "out")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert (
        lines[0].startswith("dolly.yaml:8:21: camera_path.file: cam.csv: ") and message in lines[0]
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cam.csv", "dolly.yaml"]


@pytest.mark.slow
def test_check_camera_measures_another_file_in_place_of_the_shot_s(tmp_path: Path) -> None:
    _write(tmp_path)
    (tmp_path / "dolly.yaml").write_text(SHOT.replace("clearance: 0.05", "clearance: -1"))
    (tmp_path / "cam.csv").rename(tmp_path / "other.csv")  # the shot's own file is gone
    args = ("check", "dolly.yaml", "--golden", "g", "-o", "runs", "--no-report", "--update")
    proc = _run(tmp_path, *args, "--camera", "other.csv")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    bad = _run(tmp_path, "check", "dolly.yaml", "dolly.yaml", "--camera", "other.csv")
    assert bad.returncode == 2 and "--camera: give one shot file" in bad.stderr
