"""CSV and JSON camera paths: the documented columns and keys, shotkit's own CSVs read as
they are, every bad key one located line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from shotkit import api
from shotkit.errors import SpecError
from shotkit.footage.keys import PathProblem
from shotkit.footage.table import read_csv_path, read_json_path

from .conftest import measured, write_shot

#: Looking along +y at the horizon: R_wc is -90 degrees about x.
Q = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))


def _csv(rows: list[tuple[float, float]], header: str = "t,x,y,z,qx,qy,qz,qw,vfov_deg") -> str:
    """``(t, x)`` rows at y = -4, z = 1.2, looking along +y, 50 degrees."""
    lines = [header]
    for t, x in rows:
        lines.append(f"{t},{x},-4,1.2,{Q[0]},{Q[1]},{Q[2]},{Q[3]},50")
    return "\n".join(lines) + "\n"


def test_a_csv_is_interpolated_linearly_between_its_keys(tmp_path: Path) -> None:
    (tmp_path / "cam.csv").write_text("# a comment\n" + _csv([(0, -1), (2, 1)]), encoding="utf-8")
    run = measured(write_shot(tmp_path, "{file: cam.csv}", more="", timing="{duration: 2.0}"))
    traj = run.traj
    assert traj.dt == 0.01 and traj.n == 201
    assert np.allclose(traj.positions[:, 0], -1.0 + traj.t, atol=1e-12)
    assert np.allclose(traj.T_wc[0, :3, 2], [0.0, 1.0, 0.0], atol=1e-12)  # z forward = +y
    assert traj.fov is None and run.plan.camera.fy == pytest.approx(
        240 / math.tan(math.radians(25))
    )


def test_shotkit_s_own_camera_csv_reads_as_it_is() -> None:
    header = "frame,t,x,y,z,qx,qy,qz,qw,vfov_deg"
    lines = [header] + [f"{k},{k * 0.04},{k * 0.1},-4,1.2,{Q[0]},0,0,{Q[3]},40" for k in range(3)]
    path = read_csv_path("\n".join(lines))
    T = path.poses(np.array([0.06]))
    assert T[0, 0, 3] == pytest.approx(0.15)
    vfov = path.vfov(np.array([0.0]))
    assert vfov is not None and vfov[0] == 40.0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("t,x,y,z\n0,0,0,0\n", "line 1: the header has no column qx, qy, qz, qw"),
        (_csv([(0, 0), (1, 0)]).replace("\n1,0,", "\n1,nan,"), "line 3: x is 'nan', not a finite"),
        (_csv([(0, 0), (1, 0)]).replace("\n1,0,", "\n1,abc,"), "line 3: x 'abc' is not a number"),
        (_csv([(0, 0), (1, 0), (0.5, 0)]), "key times must increase: key 2 is at 0.5 s"),
        (_csv([]), "line 1: a header and no keys"),
        ("", "is empty"),
    ],
)
def test_a_bad_csv_says_where(text: str, message: str) -> None:
    with pytest.raises(PathProblem) as err:
        read_csv_path(text)
    assert message in str(err.value)


def test_json_keys_with_step_interpolation() -> None:
    keys = [
        {"t": 0.0, "position": [0, -4, 1.2], "quaternion": list(Q), "vfov_deg": 50},
        {"t": 1.0, "position": [1, -4, 1.2], "quaternion": list(Q), "vfov_deg": 30},
    ]
    path = read_json_path(json.dumps({"interpolation": "STEP", "keys": keys}))
    T = path.poses(np.array([0.5, 1.0]))
    assert T[0, 0, 3] == 0.0 and T[1, 0, 3] == 1.0
    vfov = path.vfov(np.array([0.5, 1.0]))
    assert vfov is not None and list(vfov) == [50.0, 30.0]


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        ("[1, 2]", 'needs an object {"keys": [...]}'),
        ('{"keys": [{"t": 0}]}', "keys[0]: needs t (s), position"),
        ('{"keys": [], "fps": 3}', "unknown field 'fps'"),
        ("{nope", "line 1: not JSON"),
    ],
)
def test_a_bad_json_says_where(doc: str, message: str) -> None:
    with pytest.raises(PathProblem) as err:
        read_json_path(doc)
    assert message in str(err.value)


def test_a_shot_with_a_camera_path_and_a_task_is_refused_at_both(tmp_path: Path) -> None:
    (tmp_path / "cam.csv").write_text(_csv([(0, -1), (2, 1)]), encoding="utf-8")
    more = "task:\n  - {kind: point, name: b, point: board, desired: {fraction: [[0.5, 0.5]]}}\n"
    shot = write_shot(tmp_path, "{file: cam.csv}", more=more)
    with pytest.raises(SpecError) as err:
        api.load_shot(shot)
    (line,) = err.value.lines()
    assert line.startswith(f"{shot}:6:3: task: a shot with a camera_path is measured as it is")


def test_a_shot_with_neither_is_refused(tmp_path: Path) -> None:
    shot = tmp_path / "s.yaml"
    shot.write_text(
        "scene: {objects: [{name: b, shape: {kind: sphere, radius: 1},"
        " pose: {position: [0, 1, 0]}}]}\n"
        "camera: {position: [0, 0, 0]}\ntiming: {duration: 1}\n"
    )
    with pytest.raises(SpecError, match="give 'task' or a 'move' \\(or a 'camera_path'"):
        api.load_shot(shot)


def test_an_unknown_suffix_asks_for_the_format(tmp_path: Path) -> None:
    with pytest.raises(SpecError, match=r"cannot tell the format of 'cam\.txt'"):
        api.load_shot(write_shot(tmp_path, "{file: cam.txt}", more=""))
