"""The composition measure of a run (``shotkit.composition``), from a Trajectory and a
Plan alone: a camera made elsewhere (poses set by hand) measures by the hand-made
numbers.

The camera stands at (0, -4, 1) looking along world +y at 90 degrees of vertical field
of view on a 200 x 100 frame (``fx = fy = 50`` px): world x is image right, world z
image up, and a point at world (X, y, z) is at depth ``y + 4``. Two boxes 0.4 x 0.4 x 2 m
stand on the floor 2 m either side of the axis, ``a`` facing +x (image right).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.composition import CompositionAsk, composition_metrics
from shotkit.geometry.rotations import look_at
from shotkit.measure import MeasureOptions, measure

ROOT = Path(__file__).resolve().parents[1]


def _box(name: str, x: float, **kw: object) -> dict[str, object]:
    return {"name": name, "shape": {"kind": "box", "size": [0.4, 0.4, 2.0]},
            "pose": {"position": [x, 0.0, 1.0], **kw}}  # fmt: skip


def _run(*objects: dict[str, object]):
    data = {
        "name": "still",
        "scene": {"objects": list(objects)},
        "camera": {"fov": 90, "resolution": [200, 100], "position": [0, -4, 1],
                   "look_at": [0, 0, 1]},
        "timing": {"duration": 0.1, "dt": 0.05},
        "task": [{"kind": "point", "point": "a", "desired": {"fraction": [[0.5, 0.5]]}}],
    }  # fmt: skip
    plan = compile_shot(load_shot_data(data))
    traj = simulate(plan)
    T = look_at(np.array([0.0, -4.0, 1.0]), np.array([0.0, 0.0, 1.0]))
    return plan, replace(traj, T_wc=np.repeat(T[None], traj.n, axis=0))


@pytest.fixture(scope="module")
def two_boxes():
    return _run(_box("a", -2.0), _box("b", 2.0, euler=[0, 0, 180]))


def test_headroom_lead_room_thirds_and_size_by_hand(two_boxes) -> None:
    plan, traj = two_boxes
    m = composition_metrics(traj, plan, CompositionAsk(("a",)))
    # the box's top near corners: z = 2 (image y = -1 m) at depth 3.8
    assert m["headroom:a"] == pytest.approx(np.full(traj.n, (50 - 50 / 3.8) / 100))
    left = (100 - 50 * 2.2 / 3.8) / 200  # near outer edge
    right = (100 - 50 * 1.8 / 4.2) / 200  # far inner edge
    ahead = 1.0 - right  # a faces image right
    assert m["lead_room:a"] == pytest.approx(np.full(traj.n, ahead / (ahead + left)))
    # eyes at 0.9 of 2 m, centre depth 4: (100 - 50 * 2 / 4, 50 - 50 * 0.8 / 4) px
    ex, ey = 75 / 200, 40 / 100
    assert m["thirds:a"] == pytest.approx(np.full(traj.n, min(ex - 1 / 3, ey - 1 / 3)))
    assert m["thirds_point:a"] == pytest.approx(np.full(traj.n, math.hypot(ex - 1 / 3, ey - 1 / 3)))
    assert m["screen_height:a"] == pytest.approx(np.full(traj.n, 50 * 2 / (4 * 100)))
    assert np.all(m["shot_size:a"] == 0)  # extreme long
    assert set(m) == {f"{k}:a" for k in
                      ("headroom", "lead_room", "thirds", "thirds_point", "screen_height",
                       "shot_size")}  # fmt: skip


def test_facing_away_from_the_room_and_the_balance_of_a_pair(two_boxes) -> None:
    plan, traj = two_boxes
    m = composition_metrics(traj, plan, CompositionAsk(("b",), (("a", "b"),)))
    # b, on the right, faces image left (yaw 180): the room ahead is the wide one
    behind = 1.0 - (100 + 50 * 2.2 / 3.8) / 200
    ahead = (100 + 50 * 1.8 / 4.2) / 200
    assert m["lead_room:b"] == pytest.approx(np.full(traj.n, ahead / (ahead + behind)))
    assert m["balance:a+b"] == pytest.approx(np.zeros(traj.n), abs=1e-12)  # mirror images
    assert "headroom:a" not in m  # a pair's subjects get their balance, nothing more


def test_an_eyes_anchor_is_used(tmp_path) -> None:
    plan, traj = _run({**_box("a", -2.0), "anchors": {"eyes": [0.0, 0.0, 0.5]}})
    m = composition_metrics(traj, plan, CompositionAsk(("a",)))
    ex, ey = 75 / 200, (50 - 50 * 0.5 / 4) / 100  # world z 1.5
    assert m["thirds:a"] == pytest.approx(np.full(traj.n, min(ex - 1 / 3, ey - 1 / 3)))


def test_a_zoom_scales_the_image_about_the_centre(two_boxes) -> None:
    plan, traj = two_boxes
    vfov = math.degrees(2 * math.atan(0.5))  # tan(vfov / 2) = 0.5: twice the focal length
    zoomed = replace(traj, fov=np.full(traj.n, vfov))
    m = composition_metrics(zoomed, plan, CompositionAsk(("a",)))
    assert m["screen_height:a"] == pytest.approx(np.full(traj.n, 0.5))
    assert m["headroom:a"] == pytest.approx(np.full(traj.n, 0.5 - 1 / 3.8))


def test_another_frame_size_sees_wider_at_the_same_vertical_fov(two_boxes) -> None:
    plan, traj = two_boxes
    m = composition_metrics(traj, plan, CompositionAsk(("a",), size=(400, 100)))
    assert m["headroom:a"] == pytest.approx(np.full(traj.n, (50 - 50 / 3.8) / 100))
    left = (200 - 50 * 2.2 / 3.8) / 400
    right = (200 - 50 * 1.8 / 4.2) / 400
    assert m["lead_room:a"] == pytest.approx(np.full(traj.n, (1 - right) / (1 - right + left)))


def test_behind_the_camera_nothing_is_measured(two_boxes) -> None:
    plan, traj = two_boxes
    T = look_at(np.array([0.0, 4.0, 1.0]), np.array([0.0, 8.0, 1.0]))  # back to them
    away = replace(traj, T_wc=np.repeat(T[None], traj.n, axis=0))
    m = composition_metrics(away, plan, CompositionAsk(("a",), (("a", "b"),)))
    assert all(np.all(np.isnan(v)) for v in m.values())


def test_measure_adds_composition_only_when_asked(two_boxes) -> None:
    plan, traj = two_boxes
    plain = measure(traj, plan).trajectory.metrics
    assert not any(":" in k and k.split(":")[0] in {"headroom", "lead_room", "balance"}
                   for k in plain)  # fmt: skip
    asked = measure(traj, plan, MeasureOptions(composition=CompositionAsk(("a",)))).trajectory
    assert "headroom:a" in asked.metrics and set(plain) < set(asked.metrics)


@pytest.mark.slow
def test_the_lead_room_example_holds_its_composition_gates(tmp_path) -> None:
    """``shots/composition/lead_room_walk.yaml`` under ``shotkit check`` (as CI runs it):
    every gate and its golden hold, the composition figures are those of
    ``docs/guide/composition.md``."""
    shot = ROOT / "shots" / "composition" / "lead_room_walk.yaml"
    cmd = [str(Path(sys.executable).parent / "shotkit"), "check", str(shot)]
    cmd += ["-o", str(tmp_path / "o"), "--jobs", "1"]  # in this one process (conftest's why)
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    report = json.loads((tmp_path / "o" / "lead_room_walk" / "check.json").read_text())
    figures = {c["name"]: c["figure"] for c in report["checks"]}
    assert figures["lead_room.walker.min"] == pytest.approx(0.514, abs=1e-3)
    assert figures["headroom.walker.min"] == pytest.approx(0.275, abs=1e-3)
    assert figures["thirds.walker"] < 0.02
    assert report["passed"]
