"""run_shot: load -> compile (once) -> simulate -> measure -> sinks."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import shotkit.api
from shotkit.api import RunOptions, compile_shot, load_shot, run_shot
from shotkit.trajectory import Trajectory


@pytest.mark.render
def test_the_summary_reports_the_measured_trajectory(tmp_path: Path, tiny_with_pillar) -> None:
    """Clearance and visibility are in the Trajectory before any sink runs: the CSV, the
    npz, the plots and the summary all have them, and the summary's numbers are the
    Trajectory's."""
    shot = tiny_with_pillar(tmp_path, "output: {visibility: [board], frames: false}\n")
    out, data = run_shot(shot, RunOptions(out=tmp_path / "out"))
    traj = Trajectory.load(out / "trajectory.npz")
    c, vis = traj.metrics["clearance"], traj.metrics["visibility:board"]
    assert data["clearance"]["min"] == float(np.nanmin(c))
    assert data["visibility"]["board"]["min"] == float(np.nanmin(vis))
    assert data["visibility"]["board"]["frames"] == np.count_nonzero(np.isfinite(vis)) == 6
    assert data["metrics"]["visibility:board"]["min"] == data["visibility"]["board"]["min"]
    header = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()[0].split(",")
    assert {"metric:clearance", "metric:visibility:board"} <= set(header)
    assert {"plots/metric_clearance.png", "plots/visibility_board.png"} <= set(data["files"])
    assert "plots/metric_visibility_board.png" not in data["files"]
    assert json.loads((out / "summary.json").read_text(encoding="utf-8")) == data


def test_a_given_plan_is_not_compiled_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shot = load_shot(Path(__file__).parent / "cli" / "data" / "tiny.yaml")
    plan = compile_shot(shot)
    monkeypatch.setattr(shotkit.api, "compile_shot", lambda *a: pytest.fail("compiled again"))
    opts = RunOptions(out=tmp_path / "out", frames=False, plots=False)
    out, data = run_shot(shot, opts, plan=plan)
    assert data["steps"] == plan.n_steps + 1
    assert sorted(p.name for p in out.iterdir()) == [
        ".shotkit-output",
        "summary.json",
        "trajectory.csv",
        "trajectory.npz",
    ]
