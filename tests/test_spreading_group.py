"""shots/spreading_group.yaml: group framing of three people walking apart (issue 12)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.errors import SpecError
from shotkit.features.group import extents
from shotkit.sim.motion import motion_summary

SHOT = Path(__file__).resolve().parents[1] / "shots" / "spreading_group.yaml"
SETTLE = 1.5  # s


@pytest.mark.shots("spreading_group")
def test_every_head_in_frame_and_the_framing_size_held(example_runs):
    """Every head (a 0.12 m sphere) is wholly in frame with at least 0.02 of the frame
    width to spare at every step (measured: 0.17); after 1.5 s the group's box fills
    0.45 of the frame within 10 % (measured 0.436-0.450); the camera moves smoothly."""
    plan, traj = example_runs.run("spreading_group")
    cam = plan.camera
    worst = np.inf
    for k in range(traj.n):
        T_cw = np.linalg.inv(traj.T_wc[k])
        for who in ("ann", "ben", "cat"):
            P = T_cw[:3, :3] @ plan.world.anchor(who, "head", traj.t[k]) + T_cw[:3, 3]
            xl, xh, yl, yh = (float(a[0]) for a in extents(P[None], np.array([0.12])))
            u0, u1 = (cam.fx * xl + cam.cx) / cam.width, (cam.fx * xh + cam.cx) / cam.width
            v0, v1 = (cam.fy * yl + cam.cy) / cam.height, (cam.fy * yh + cam.cy) / cam.height
            # margins in frame widths (vertical ones scaled from the height)
            aspect = cam.height / cam.width
            worst = min(worst, u0, 1 - u1, v0 * aspect, (1 - v1) * aspect)
    assert worst >= 0.02, worst
    size = traj.s[traj.t >= SETTLE, 2]
    assert np.all(np.abs(size / 0.45 - 1.0) <= 0.10), (size.min(), size.max())
    m = motion_summary(traj)
    assert m["chatter"]["per_s"] == 0.0
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0
    assert m["acc_linear"]["max"] <= 2.0 + 1e-6 and m["acc_angular"]["max"] <= 90.0 + 1e-6
    assert m["first_step_speed"]["linear"] <= 0.05
    assert np.nanmax(traj.metrics["qp_slack"]) == 0.0


def _variant(policy: str) -> dict:
    data = yaml.safe_load(SHOT.read_text(encoding="utf-8"))
    data["task"][0]["policy"] = policy
    if policy == "zoom":  # from far away with a long lens: the zoom widens as they part
        data["camera"]["position"] = [0.0, -8.0, 1.6]
        data["camera"]["fov"] = 13.0
        data["control"]["zoom"] = {"fov": [10, 70]}
        del data["task"][0]["distance"]
    else:
        data["control"]["zoom"] = {"fov": [15, 90]}
        data["task"][0]["distance"] = [1.5, 5.0]
    return data


def _centroid_distance(plan, traj) -> np.ndarray:
    heads = [
        np.array([plan.world.anchor(w, "head", t) for w in ("ann", "ben", "cat")]).mean(axis=0)
        for t in traj.t
    ]
    return np.linalg.norm(traj.T_wc[:, :3, 3] - np.array(heads), axis=1)


@pytest.mark.slow
def test_policy_zoom_frames_the_group_with_the_lens_alone():
    """The camera stays put (it moves 9 mm) and the fov opens 13 -> 51 degrees; the box
    fills 0.446-0.450 of the frame after 1.5 s."""
    plan = compile_shot(load_shot_data(_variant("zoom"), base=SHOT.parent))
    traj = simulate(plan)
    assert np.linalg.norm(traj.T_wc[-1, :3, 3] - traj.T_wc[0, :3, 3]) < 0.02
    assert traj.fov[0] == 13.0 and traj.fov.max() > 45.0
    size = traj.s[traj.t >= SETTLE, 2]
    assert np.all(np.abs(size / 0.45 - 1.0) <= 0.10), (size.min(), size.max())
    m = motion_summary(traj)
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0


@pytest.mark.slow
def test_policy_dolly_then_zoom_moves_first_then_zooms():
    """The camera backs away with the lens near 50 degrees until its distance to the
    group nears the 5 m end of its range; then the zoom opens (to 89 degrees) and the
    distance stays within 5 m; the box fills 0.421-0.450 after 1.5 s."""
    plan = compile_shot(load_shot_data(_variant("dolly_then_zoom"), base=SHOT.parent))
    traj = simulate(plan)
    dist = _centroid_distance(plan, traj)
    opened = traj.fov > 50.5
    assert opened.any() and traj.fov.max() > 80.0
    first = int(np.argmax(opened))
    assert dist[first] > 1.5 + 0.75 * 3.5  # the zoom takes over near the far end
    # before: the lens hardly moves (it narrows to 45.7 degrees at 1 s, while the camera
    # is near the 1.5 m end of the range, where the zoom may help too, and makes up for
    # the shaped dolly's ramp; 47.8 under the greedy law, 48.2 before the cinematic
    # profile)
    assert np.all((traj.fov[:first] > 45.5) & (traj.fov[:first] <= 50.5))
    assert dist.max() <= 5.0 + 0.01
    size = traj.s[traj.t >= SETTLE, 2]
    assert np.all(np.abs(size / 0.45 - 1.0) <= 0.10), (size.min(), size.max())
    m = motion_summary(traj)
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0


@pytest.mark.slow
def test_policies_that_need_what_is_missing_are_located():
    data = yaml.safe_load(SHOT.read_text(encoding="utf-8"))
    data["task"][0]["policy"] = "zoom"
    with pytest.raises(SpecError, match=r"task\[0\]\.policy: policy 'zoom' needs the zoom"):
        compile_shot(load_shot_data(data, base=SHOT.parent))
    data = _variant("dolly_then_zoom")
    del data["task"][0]["distance"]
    with pytest.raises(SpecError, match=r"task\[0\]\.distance: policy 'dolly_then_zoom' needs"):
        compile_shot(load_shot_data(data, base=SHOT.parent))
