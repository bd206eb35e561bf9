"""camera.lens and camera.shake in shot files: equivalence with fov, the compiled Plan,
and the located problems that need the rest of the shot."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data
from shotkit.errors import SpecError
from shotkit.geometry.lens import fov_deg

DATA = Path(__file__).resolve().parents[1] / "cli" / "data"

BASE: dict[str, Any] = {
    "name": "lens",
    "scene": "board.yaml",
    "camera": {
        "resolution": [640, 480],
        "position": [0.3, -1.6, 1.2],
        "look_at": [0.0, 0.0, 1.0],
    },
    "timing": {"duration": 1.0},
    "task": [{"kind": "point", "point": "board.tl", "desired": {"normalized": [[0, 0]]}}],
}


def shot(**camera: Any) -> dict[str, Any]:
    data = copy.deepcopy(BASE)
    data["camera"].update(camera)
    return data


def plan_of(data: dict[str, Any]) -> Any:
    return compile_shot(load_shot_data(data, base=DATA))


def problems(data: dict[str, Any]) -> list[str]:
    with pytest.raises(SpecError) as info:
        plan_of(data)
    return info.value.lines()


def test_focal_length_sets_the_camera() -> None:
    plan = plan_of(shot(lens={"focal_length": 35}))
    assert plan.camera.fy == pytest.approx(700.0)  # 35 mm / (24 mm / 480 px)
    assert math.degrees(plan.camera.vfov) == pytest.approx(math.degrees(2 * math.atan(24 / 70)))
    assert plan.lens.focal_mm == 35.0 and plan.lens.sensor_mm == (36.0, 24.0)
    assert plan.lens.fit == "fill" and plan.lens.sensor_name == "full_frame"
    assert plan.shake is None


def test_a_lens_without_focal_length_takes_the_cameras() -> None:
    """fov 40 on super35 (fill at 4:3: 24.89 / 640 < 18.66 / 480): the focal length that
    gives it, and the camera is the fov's, unchanged."""
    plan = plan_of(shot(fov=40, lens={"sensor": "super35", "f_stop": 4}))
    p = min(24.89 / 640, 18.66 / 480)
    assert plan.lens.focal_mm == pytest.approx(240 / math.tan(math.radians(20)) * p)
    assert math.degrees(plan.camera.vfov) == pytest.approx(40.0)
    ref = plan_of(shot(fov=40))
    assert plan.camera == ref.camera
    k = plan_of(shot(intrinsics={"fx": 800, "fy": 800, "cx": 320, "cy": 240}, lens={}))
    assert k.lens.focal_mm == pytest.approx(800 * 0.05)


def test_sensor_sizes_and_fits() -> None:
    plan = plan_of(shot(resolution=[1280, 720], lens={"focal_length": 50, "sensor": [36, 24]}))
    assert fov_deg(plan.camera.fx, 1280) == pytest.approx(math.degrees(2 * math.atan(36 / 100)))
    vert = plan_of(shot(resolution=[1280, 720], lens={"focal_length": 50, "fit": "vertical"}))
    assert fov_deg(vert.camera.fy, 720) == pytest.approx(math.degrees(2 * math.atan(24 / 100)))
    assert plan.lens.sensor_name is None


def test_focus_and_shake_reach_the_plan() -> None:
    plan = plan_of(
        shot(
            lens={"focal_length": 35, "focus": {"target": "board.tl"}},
            shake={
                "seed": 5,
                "translation": {"amplitude": 0.01, "frequency": [1, 2, 3]},
                "rotation": {"amplitude": [1, 2, 0], "frequency": 2},
                "impulses": [{"t": 0.5, "rotation": [2, 0, 0]}],
            },
        )
    )
    assert plan.lens.focus_target == ("board", "tl") and plan.lens.focus_distance is None
    s = plan.shake
    assert s.seed == 5
    np.testing.assert_allclose(s.rms, [0.01, 0.01, 0.01, *np.radians([1, 2, 0])])
    np.testing.assert_allclose(s.centre_hz, [1, 2, 3, 2, 2, 2])
    (imp,) = s.impulses
    assert imp.t == 0.5 and imp.decay == 0.2 and imp.frequency == 4.0
    np.testing.assert_allclose(imp.rotation, np.radians([2, 0, 0]))
    np.testing.assert_array_equal(imp.translation, np.zeros(3))
    manual = plan_of(shot(lens={"focal_length": 35, "focus": {"distance": 3.2}}))
    assert manual.lens.focus_distance == 3.2


def test_the_shake_never_reaches_the_loop() -> None:
    """The same shot with and without a shake simulates bit for bit the same."""
    from shotkit.api import simulate

    still = simulate(plan_of(shot(lens={"focal_length": 35})))
    shaken = simulate(
        plan_of(
            shot(
                lens={"focal_length": 35},
                shake={
                    "rotation": {"amplitude": 2, "frequency": 3},
                    "impulses": [{"t": 0.2, "translation": [0, 0.1, 0]}],
                },
            )
        )
    )
    assert still.T_wc.tobytes() == shaken.T_wc.tobytes()
    assert still.v.tobytes() == shaken.v.tobytes()
    assert still.e.tobytes() == shaken.e.tobytes()


def test_problems_that_need_the_rest_of_the_shot_are_all_told() -> None:
    lines = problems(
        shot(
            fov=50,
            lens={"focal_length": 35, "focus": {"target": "ghost"}},
            shake={
                "impulses": [{"t": 0.5, "rotation": [1, 0, 0]}, {"t": 2, "rotation": [1, 0, 0]}]
            },
        )
    )
    assert lines == [
        "<dict>: camera.lens.focal_length: give the lens's focal_length or the camera's fov,"
        " not both (fov 50 is a 25.73 mm lens on this sensor, focal_length 35 a fov of 37.85"
        " degrees)",
        "<dict>: camera.lens.focus.target: unknown object 'ghost'; scene objects: board",
        "<dict>: camera.shake.impulses[1].t: the impulse at t = 2 s is after the end of the"
        " shot (timing.duration: 1 s)",
    ]


def test_focal_lengths_out_of_range_in_pixels() -> None:
    (line,) = problems(shot(lens={"focal_length": 0.01, "sensor": [5000, 5000]}))
    assert line.startswith("<dict>: camera.lens.focal_length: a 0.01 mm lens on a 5000x5000 mm")
    assert "pixels are 0.01 to 1e+07" in line
    (line,) = problems(
        shot(intrinsics={"fx": 8, "fy": 8, "cx": 3, "cy": 2}, lens={"focal_length": 5})
    )
    assert "give the lens's focal_length or the camera's intrinsics, not both" in line


def test_an_impulse_needs_an_amplitude() -> None:
    (line,) = problems(shot(shake={"impulses": [{"t": 0.5}]}))
    assert line == (
        "<dict>: camera.shake.impulses[0]: an impulse needs a 'translation' or a"
        " 'rotation' amplitude"
    )


def test_a_focus_pull_eases_from_one_focus_to_the_other() -> None:
    """From 2 m to 6 m at 0.2 s over 0.5 s: smoothstep, so 4 m half-way, at 0.45 s."""
    plan = plan_of(
        shot(lens={"focus": {"distance": 2.0, "pull": {"distance": 6.0, "at": 0.2, "over": 0.5}}})
    )
    lens = plan.lens
    T = np.repeat(np.eye(4)[None], 5, axis=0)
    d = lens.focus(plan.world, T, np.array([0.0, 0.2, 0.325, 0.45, 0.9]))
    # s = 0.25 at 0.325 s: 3 s^2 - 2 s^3 = 0.15625 of the way
    np.testing.assert_allclose(d, [2.0, 2.0, 2.0 + 4.0 * 0.15625, 4.0, 6.0], rtol=1e-12)
    # to a scene point: its depth along the optical axis once the pull is over
    to = plan_of(shot(lens={"focus": {"distance": 2.0, "pull": {"to": "board.tl", "at": 0.0}}}))
    T0 = plan.T_wc0
    P = np.array([-0.2, -0.011, 1.2])  # board.tl in the world
    depth = float((np.linalg.inv(T0) @ np.append(P, 1.0))[2])
    got = to.lens.focus(to.world, T0[None], np.array([1.0]))
    assert got[0] == pytest.approx(depth, abs=1e-12)
    assert plan_of(shot(lens={"focus": {"distance": 2.0}})).lens.pull is None


def test_focus_pull_and_depth_of_field_problems_are_located() -> None:
    bad = shot(lens={"focus": {"target": "board.tl", "pull": {"to": "ghost", "at": 3.0}}})
    bad["output"] = {"depth_of_field": True}
    assert problems(bad) == [
        "<dict>: camera.lens.focus.pull.at: the focus pull at t = 3 s is after the end of the"
        " shot (timing.duration: 1 s)",
        "<dict>: camera.lens.focus.pull.to: unknown object 'ghost'; scene objects: board",
        "<dict>: output.depth_of_field: the depth of field needs camera.lens with an f_stop"
        " and a focus",
    ]
    (line,) = problems(
        shot(lens={"focus": {"distance": 2.0, "pull": {"to": "board.tl", "distance": 3, "at": 0}}})
    )
    assert "camera.lens.focus.pull: give the pull's 'to' (a scene point) or 'distance'" in line
