"""A scene, a shot file measuring a camera file, and the measured run's gates."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from shotkit import api
from shotkit.check.checks.common import CheckResult
from shotkit.check.expectations import evaluate
from shotkit.compile.plan import Plan
from shotkit.measure import MeasureOptions, measure
from shotkit.sim.motion import motion_summary
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))  # the camera writer is a tool, not part of shotkit

SCENE = """\
objects:
  - name: board
    shape: {kind: box, size: [0.8, 0.05, 0.6]}
    pose: {position: [0.0, 0.0, 1.2]}
    anchors:
      tl: [-0.3, -0.03, 0.2]
      tr: [0.3, -0.03, 0.2]
      br: [0.3, -0.03, -0.2]
      bl: [-0.3, -0.03, -0.2]
  - name: pillar
    shape: {kind: box, size: [0.4, 0.4, 2.0]}
    pose: {position: [1.5, -4.5, 1.0]}
  - name: floor
    shape: {kind: plane, size: [12.0, 12.0]}
    pose: {position: [0.0, 0.0, 0.0]}
lights:
  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 3.0}
"""

GATES = """\
expect:
  defaults: false
  clearance: 0.1
  motion: {acc_linear: 3.0, jerk_linear: 20.0, chatter: 0, zigzag: 0}
"""


@dataclass(frozen=True)
class Run:
    plan: Plan
    traj: Trajectory
    results: dict[str, CheckResult]


def write_shot(
    folder: Path, camera_path: str, more: str = GATES, timing: str | None = None
) -> Path:
    """``folder/shot.yaml`` measuring ``camera_path`` (a YAML mapping's text) in the scene
    above, with ``more`` after it; the path of the shot file."""
    (folder / "scene.yaml").write_text(SCENE, encoding="utf-8")
    timing = timing or "{duration: 4.0, dt: 0.04, fps: 25}"
    text = f"name: measured\nscene: scene.yaml\ncamera_path: {camera_path}\ntiming: {timing}\n"
    shot = folder / "shot.yaml"
    shot.write_text(text + more, encoding="utf-8")
    return shot


def measured(shot: Path | Any) -> Run:
    """Load, compile (the camera imported), sample, measure (no visibility) and check."""
    loaded = api.load_shot(shot) if isinstance(shot, Path) else shot
    plan = api.compile_shot(loaded)
    traj = measure(api.simulate(plan), plan, MeasureOptions()).trajectory
    summary = {"motion": motion_summary(traj), "converged": traj.converged}
    results = evaluate(loaded.spec.expect, plan, traj, summary)
    return Run(plan, traj, {r.name: r for r in results})


@pytest.fixture
def camera_tool() -> Any:
    import camera_glb  # a tool (tools/camera_glb.py), put on the path above

    return camera_glb
