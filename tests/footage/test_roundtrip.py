"""shotkit's own exports, imported back: a simulated shot's ``camera.glb`` and
``camera.usda`` measured as camera paths give the shot's own figures, to float32
rounding (glTF's keys are float32; USD's doubles)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit import api
from shotkit.export import export_scene
from shotkit.measure import MeasureOptions, measure
from shotkit.sim.motion import motion_summary

from .conftest import SCENE

#: A turning, zooming camera coming to a board (a shot of its own, small and quick): its
#: control step is a frame (1/25 s), so that the export's keys are the steps.
SHOT = """\
name: simulated
scene: scene.yaml
camera:
  fov: 55
  resolution: [320, 240]
  position: [1.2, -3.0, 1.7]
  look_at: [0.3, 0.0, 1.0]
timing: {duration: 2.0, dt: 0.04, fps: 25}
task:
  - kind: points
    name: board
    points: [board.tl, board.tr, board.br, board.bl]
    desired:
      from_camera: {position: [0.3, -1.6, 1.3], look_at: [0.0, 0.0, 1.2]}
control: {max_linear: 1.0, max_angular: 40}
"""
IMPORTED = """\
name: imported
scene: scene.yaml
camera: {resolution: [320, 240]}
camera_path: {file: %s}
timing: {duration: 2.0, dt: 0.04, fps: 25}
"""


def _figures(traj: Any) -> dict[str, float]:
    mo = motion_summary(traj)
    out = {k: mo[k]["max"] for k in ("acc_linear", "acc_angular", "jerk_linear", "jerk_angular")}
    out["roll"] = mo["roll"]["max"]
    out["first_step"] = mo["first_step_speed"]["linear"]
    out["clearance"] = float(np.nanmin(traj.metrics["clearance"]))
    return out


@pytest.fixture(scope="module")
def simulated(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Any, Any]:
    folder = tmp_path_factory.mktemp("roundtrip")
    (folder / "scene.yaml").write_text(SCENE, encoding="utf-8")
    (folder / "sim.yaml").write_text(SHOT, encoding="utf-8")
    plan = api.compile_shot(api.load_shot(folder / "sim.yaml"))
    traj = measure(api.simulate(plan), plan, MeasureOptions()).trajectory
    scene = export_scene(traj, plan)
    pytest.importorskip("pygltflib")
    from shotkit.export.gltf import write_glb  # optional: shotkit[export]

    write_glb(scene, folder / "camera.glb")
    return folder, plan, traj


@pytest.mark.parametrize(("name", "rel"), [("camera.glb", 2**-20), ("camera.usda", 1e-9)])
def test_an_export_imported_back_measures_the_same(
    simulated: tuple[Path, Any, Any], name: str, rel: float
) -> None:
    folder, plan, traj = simulated
    if name.endswith(".usda"):
        pytest.importorskip("pxr")
        from shotkit.export.usd import write_usd  # optional: shotkit[export]

        write_usd(export_scene(traj, plan), folder / name)
    (folder / "imp.yaml").write_text(IMPORTED % name, encoding="utf-8")
    iplan = api.compile_shot(api.load_shot(folder / "imp.yaml"))
    itraj = measure(api.simulate(iplan), iplan, MeasureOptions()).trajectory
    assert itraj.n == traj.n and np.array_equal(itraj.t, traj.t)
    scale = float(np.abs(traj.positions).max())
    assert np.allclose(itraj.positions, traj.positions, rtol=0, atol=4 * rel * scale)
    assert np.allclose(itraj.T_wc[:, :3, :3], traj.T_wc[:, :3, :3], rtol=0, atol=4 * rel)
    assert traj.fov is None and itraj.fov is None  # a fixed field of view: the camera's
    assert iplan.camera.fy == pytest.approx(plan.camera.fy, rel=1e-6)  # USD: float mm
    assert iplan.camera.width == 320 and iplan.camera.height == 240
    # the figures: differences of poses rounded to ``rel``, divided by dt per order
    dt = plan.dt
    sim, imp = _figures(traj), _figures(itraj)
    assert sim["acc_linear"] > 0.5 and sim["acc_angular"] > 5.0  # the camera moves and turns
    tol = {
        "acc_linear": 8 * rel * scale / dt**2,
        "acc_angular": 8 * rel * 57.3 / dt**2,
        "jerk_linear": 16 * rel * scale / dt**3,
        "jerk_angular": 16 * rel * 57.3 / dt**3,
        "roll": 8 * rel * 57.3,
        "first_step": 4 * rel * scale / dt,
        "clearance": 4 * rel * scale,
    }
    for key, value in sim.items():
        assert imp[key] == pytest.approx(value, abs=tol[key]), key
    # the twists carry each step to the next as the simulation's did (chatter's input)
    assert np.allclose(itraj.v[:-1], traj.v[:-1], rtol=0, atol=8 * rel * scale / dt)
