"""shots/spreading_group.yaml: group framing of three people walking apart (issue 12)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.features.group import extents
from shotkit.sim.motion import motion_summary

SHOT = Path(__file__).resolve().parents[1] / "shots" / "spreading_group.yaml"
SETTLE = 1.5  # s


def test_every_head_in_frame_and_the_framing_size_held():
    """Every head (a 0.12 m sphere) is wholly in frame with at least 0.02 of the frame
    width to spare at every step (measured: 0.17); after 1.5 s the group's box fills
    0.45 of the frame within 10 % (measured 0.436-0.450); the camera moves smoothly."""
    plan = compile_shot(load_shot(SHOT))
    traj = simulate(plan)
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
