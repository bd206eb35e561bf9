"""The zoom in the closed loop: a pure zoom-in, its range and rate, the dolly zoom, outputs."""

from __future__ import annotations

import copy
import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot, load_shot_data, simulate
from shotkit.errors import SpecError
from shotkit.geometry.pinhole import log_zoom
from shotkit.sim.writers import summary, write_csv
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[2]
ALL_LOCKED = ["vx", "vy", "vz", "wx", "wy", "wz"]

#: A ball 4 m ahead, centred, size R/d = 0.075, to be seen at size 0.15: a 2x zoom-in.
BALL = {
    "name": "zoom_in",
    "scene": {
        "objects": [
            {"name": "ball", "shape": {"kind": "sphere", "radius": 0.3},
             "pose": {"position": [0.0, 0.0, 1.0]}},
        ]
    },
    "camera": {"fov": 60, "position": [0.0, -4.0, 1.0], "look_at": [0.0, 0.0, 1.0]},
    "timing": {"duration": 4.0, "dt": 0.01, "fps": 10},
    "task": [
        {"kind": "sphere", "name": "ball", "object": "ball",
         "desired": {"fraction": [[0.5, 0.5]], "size": 0.15}},
    ],
    "control": {"gain": 2.0, "lock": ALL_LOCKED, "zoom": {"fov": [20, 70]}},
}  # fmt: skip


def _run(data: dict) -> Trajectory:
    return simulate(compile_shot(load_shot_data(data, base=ROOT / "shots")))


def _with(**control: object) -> dict:
    data = copy.deepcopy(BALL)
    data["control"].update(control)
    return data


@pytest.mark.parametrize("solver", ["qp", "projection"])
def test_pure_zoom_in_keeps_the_camera_still_and_grows_the_ball(solver):
    traj = _run(_with(solver=solver))
    # the camera does not move, to the bit: every pose is the start's
    assert np.array_equal(traj.T_wc, np.broadcast_to(traj.T_wc[0], traj.T_wc.shape))
    assert np.all(traj.v == 0.0)
    a = traj.s[:, traj.labels.index("ball.a")]
    assert a[0] == pytest.approx(0.075, abs=1e-12)
    assert abs(a[-1] - 0.15) < 1e-4  # the size reached by the lens alone
    # and grew monotonically from the first step on (the cinematic smooth start, 3/s,
    # holds the zoom at rest on step 0)
    assert np.diff(a)[0] == 0.0 and np.all(np.diff(a)[1:] > 0.0)
    # the focal length doubled: tan(fov/2) halved
    assert traj.fov is not None
    assert math.tan(math.radians(traj.fov[-1]) / 2) == pytest.approx(
        math.tan(math.radians(30.0)) / 2.0, rel=1e-3
    )
    assert traj.converged


@pytest.mark.parametrize("solver", ["qp", "projection"])
def test_the_fov_range_holds(solver):
    # a 2x zoom needs fov 32.2 degrees; the range stops it at 40
    traj = _run(_with(solver=solver, zoom={"fov": [40, 70]}))
    assert traj.fov is not None
    assert traj.fov.min() >= 40.0 - 1e-9
    assert traj.fov[-1] == pytest.approx(40.0, abs=1e-9)
    assert not traj.converged
    if solver == "qp":  # the zoom row binds once the range is reached
        assert np.any(traj.metrics["qp_active"].astype(int) & 8)


@pytest.mark.parametrize("solver", ["qp", "projection"])
def test_the_zoom_rate_is_bounded(solver):
    traj = _run(_with(solver=solver, zoom={"fov": [20, 70], "max_rate": 0.25}))
    rate = traj.metrics["zoom_rate"]
    assert np.abs(rate).max() <= 0.25 + 1e-12
    assert np.abs(rate).max() == pytest.approx(0.25)  # it binds (unbounded it starts at 1)
    assert traj.converged


def test_with_zoom_free_the_law_shares_the_work_between_dolly_and_lens():
    # nothing locked: the ball grows by moving in and by zooming in together
    traj = _run(_with(lock=[]))
    assert traj.fov is not None and traj.fov[-1] < 60.0
    assert traj.positions[-1, 1] > -4.0 + 0.1
    assert traj.converged


def test_without_zoom_nothing_is_added():
    data = copy.deepcopy(BALL)
    del data["control"]["zoom"]
    data["control"]["lock"] = []
    traj = _run(data)
    assert traj.fov is None
    assert "zoom_rate" not in traj.metrics
    assert "fov" not in summary(traj)


def test_fov_is_recorded_in_csv_npz_and_summary(tmp_path):
    traj = _run(BALL)
    write_csv(traj, tmp_path / "t.csv")
    with open(tmp_path / "t.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["fov"]) for r in rows] == traj.fov.tolist()  # type: ignore[union-attr]
    traj.save(tmp_path / "t.npz")
    back = Trajectory.load(tmp_path / "t.npz")
    assert back.fov is not None and np.array_equal(back.fov, traj.fov)
    s = json.loads(json.dumps(summary(traj)))
    assert s["fov"]["initial"] == pytest.approx(60.0)
    assert s["fov"]["final"] == pytest.approx(traj.fov[-1])  # type: ignore[index]


def test_a_fixed_lens_trajectory_file_is_unchanged(tmp_path):
    # no fov: the npz holds no trace of the zoom (same bytes as before it existed)
    data = copy.deepcopy(BALL)
    del data["control"]["zoom"]
    data["control"]["lock"] = []
    _run(data).save(tmp_path / "t.npz")
    import zipfile

    with zipfile.ZipFile(tmp_path / "t.npz") as zf:
        assert "fov" not in json.loads(zf.read("meta.json"))
        assert not any(n.startswith("fov") for n in zf.namelist())


def test_simulate_does_not_mutate_the_plan():
    plan = compile_shot(load_shot_data(BALL, base=ROOT / "shots"))
    before = copy.deepcopy(plan.T_wc0)
    simulate(plan)
    assert np.array_equal(plan.T_wc0, before)
    assert plan.control.zoom is not None and plan.control.zoom.vfov0 == pytest.approx(60.0)


def _problems(data: dict) -> str:
    with pytest.raises(SpecError) as info:
        compile_shot(load_shot_data(data, base=ROOT / "shots"))
    return str(info.value)


def test_inverted_fov_limits_are_a_located_error():
    msg = _problems(_with(zoom={"fov": [70, 20]}))
    assert "control.zoom.fov" in msg and "narrowest" in msg


def test_a_start_outside_the_fov_range_is_a_located_error():
    msg = _problems(_with(zoom={"fov": [20, 50]}))
    assert "control.zoom.fov" in msg and "outside the zoom range" in msg


def test_zoom_keys_are_strict():
    msg = _problems(_with(zoom={"fov": [20, 70], "speed": 1.0}))
    assert "control.zoom.speed" in msg


def test_lighting_costs_refuse_the_zoom():
    data = _with()
    data["secondary"] = [{"kind": "maximize_intensity", "target": "ball"}]
    msg = _problems(data)
    assert "secondary[0]" in msg and "control.zoom" in msg


# ----------------------------------------------------------------------------- the shot


@pytest.fixture(scope="module")
def dolly() -> Trajectory:
    return simulate(compile_shot(load_shot(ROOT / "shots" / "dolly_zoom.yaml")))


def test_dolly_zoom_holds_the_subject_while_the_background_swells(dolly):
    a = dolly.s[:, dolly.labels.index("ball.a")]
    assert np.all(np.abs(a - 0.12) <= 0.002 * 0.12)  # the subject's size within 0.2%
    assert dolly.fov is not None
    # the camera dollies back more than 4 m along its axis, without turning
    assert dolly.positions[0, 1] - dolly.positions[-1, 1] > 4.0
    assert np.ptp(dolly.positions[:, 0]) < 1e-9 and np.ptp(dolly.positions[:, 2]) < 1e-9
    # the moon (radius 1.2 m, 9 m behind the ball): its image height, as a fraction of
    # the frame height, tan(asin(R/d)) / tan(fov/2), grows by more than 90%
    moon, R = np.array([2.2, 9.0, 2.6]), 1.2
    d = np.linalg.norm(dolly.positions - moon, axis=1)
    frac = (R / np.sqrt(d**2 - R**2)) / np.tan(np.radians(dolly.fov) / 2)
    assert frac[-1] / frac[0] > 1.9
    assert dolly.fov[0] == pytest.approx(50.0) and dolly.fov[-1] < 21.0


def test_dolly_zoom_starts_at_rest_and_never_reverses(dolly):
    u = np.c_[dolly.v, dolly.metrics["zoom_rate"]]
    assert np.all(u[0] == 0.0)  # the smooth start: no jump at the first step
    vz, zeta = u[:, 2], u[:, 6]
    assert np.all(vz <= 0.0) and np.all(zeta >= 0.0)  # backwards, zooming in: no sign flip
    assert np.abs(np.diff(u, axis=0)).max() < 0.2  # no step-to-step jump


def test_log_zoom_round_trip():
    assert log_zoom(60.0, 60.0) == 0.0
    assert math.exp(log_zoom(60.0, 30.0)) == pytest.approx(
        math.tan(math.radians(30)) / math.tan(math.radians(15))
    )
