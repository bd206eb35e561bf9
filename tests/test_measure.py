"""The measure phase: clearance and visibility in the Trajectory, before any output."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.measure import MeasureOptions, measure

DATA = Path(__file__).resolve().parent / "cli" / "data"


@pytest.fixture
def pillar_shot(tmp_path: Path, tiny_with_pillar):
    plan = compile_shot(load_shot(tiny_with_pillar(tmp_path)))
    return plan, simulate(plan)


def test_clearance_is_added_and_the_trajectory_is_not_changed(pillar_shot) -> None:
    plan, traj = pillar_shot
    out = measure(traj, plan).trajectory
    assert "clearance" not in traj.metrics
    c = out.metrics["clearance"]
    assert c.shape == (traj.n,) and np.all(np.isfinite(c)) and np.all(c > 0)
    # the camera is ~1 m from the pillar's side at the start
    assert 0.3 < c[0] < 1.5
    assert np.array_equal(out.T_wc, traj.T_wc)


def test_no_obstacle_no_clearance(tmp_path: Path) -> None:
    plan = compile_shot(load_shot(DATA / "tiny.yaml"))
    traj = simulate(plan)
    assert "clearance" not in measure(traj, plan).trajectory.metrics


def test_a_reported_clearance_is_kept(pillar_shot) -> None:
    plan, traj = pillar_shot
    mine = np.full(traj.n, 7.0)
    given = traj.__class__(**{**traj.__dict__, "metrics": {"clearance": mine}})
    assert measure(given, plan).trajectory.metrics["clearance"] is mine
    assert (
        "clearance" not in measure(traj, plan, MeasureOptions(clearance=False)).trajectory.metrics
    )


@pytest.mark.render
def test_visibility_per_frame_and_per_step(pillar_shot) -> None:
    plan, traj = pillar_shot
    m = measure(traj, plan, MeasureOptions(visibility=("board",)))
    f = m.visibility["board"]
    assert m.frame_times.shape == f.shape == (6,)  # 0.5 s at 10 fps, both ends
    assert np.all((f > 0.9) & (f <= 1.0))  # the board is in full view
    per_step = m.trajectory.metrics["visibility:board"]
    assert per_step.shape == (traj.n,)
    assert np.count_nonzero(np.isfinite(per_step)) == f.size
    assert np.array_equal(per_step[np.isfinite(per_step)], f)


def test_a_lens_that_zooms_reports_its_focal_length_per_step():
    """35 mm on full frame with a zoom: the focal length follows the fov per step,
    ``f = f0 tan(fov0 / 2) / tan(fov / 2)`` (the filmback does not change)."""
    import math

    from shotkit.api import compile_shot, load_shot_data, simulate
    from shotkit.measure import measure

    data = {
        "name": "lenszoom",
        "scene": {"objects": [{"name": "ball", "shape": {"kind": "sphere", "radius": 0.15},
                               "pose": {"position": [0, 0, 1]}}]},
        "camera": {"position": [0, -4, 1], "look_at": [0, 0, 1],
                   "lens": {"focal_length": 35, "sensor": "full_frame"}},
        "timing": {"duration": 2.0, "dt": 0.02},
        "task": [{"kind": "sphere", "object": "ball",
                  "desired": {"fraction": [[0.5, 0.5]], "size": 0.1}}],
        "control": {"gain": 2.0, "lock": ["vx", "vy", "vz"], "zoom": {"fov": [10, 60]}},
    }  # fmt: skip
    plan = compile_shot(load_shot_data(data))
    traj = measure(simulate(plan), plan).trajectory
    f = traj.metrics["focal_length_mm"]
    assert f[0] == 35.0 and f[-1] > 80.0  # it zoomed in
    half = [math.tan(math.radians(v) / 2) for v in traj.fov]
    np.testing.assert_allclose(f, 35.0 * half[0] / np.array(half), rtol=1e-12)
