"""The composition example shots of issue 12, with the figures the README gives."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.geometry.track import Track
from shotkit.sim.motion import motion_summary
from shotkit.tasks.qp import ACCELERATION, DAMPER, HELD, JERK

SHOTS = Path(__file__).resolve().parents[1] / "shots"


pytestmark = pytest.mark.shots("deadzone_follow", "rail_dolly", "walking_dialogue")
#: The shared run of the example shots (``example_runs``, tests/conftest.py), set for
#: each test of this module: its shots are simulated once per session, by ``check``.
_SHARED: list[Any] = []


@pytest.fixture(autouse=True)
def _shared_run(example_runs: Any) -> None:
    _SHARED[:] = [example_runs]


def _run(name: str):
    """The plan and trajectory of ``shots/<name>.yaml`` (the shared run)."""
    return _SHARED[0].run(name)


def _frac_x(plan, traj) -> np.ndarray:
    cam = plan.camera
    return (cam.fx * traj.s[:, 0] + cam.cx) / cam.width


def _smooth(traj, framing_slack: bool = False) -> dict:
    """The motion summary, with chatter 0, zigzag 0 and no row that took slack (or, with
    ``framing_slack``, none but the framing tier's)."""
    m = motion_summary(traj)
    assert m["chatter"]["per_s"] == 0.0
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0
    if framing_slack:  # no safety, acceleration or jerk row gave way, nothing was held
        bits = np.nan_to_num(traj.metrics["qp_gave_way"]).astype(np.int64)
        assert not np.any(bits & (DAMPER | ACCELERATION | JERK | HELD))
    else:
        assert np.nanmax(traj.metrics["qp_slack"]) == 0.0
    return m


def test_deadzone_follow():
    """Still while she shuffles (every twist 0 for the first 5.06 s), then a follow in
    which the hard limit holds her head within 0.28 of the centre (binding)."""
    plan, traj = _run("deadzone_follow")
    moving = np.abs(traj.v).max(axis=1) > 0
    assert traj.t[np.argmax(moving)] > 5.0
    assert np.all(traj.T_wc[: int(np.argmax(moving))] == traj.T_wc[0])
    off = np.abs(_frac_x(plan, traj) - 0.5)
    assert off.max() <= 0.28 + 1e-9 and off.max() > 0.27
    assert np.nansum(traj.metrics["qp_active"] >= 4) > 10  # the hard rows bound
    m = _smooth(traj)
    assert m["acc_angular"]["max"] <= 120.0 + 1e-6


def test_rail_dolly():
    """On the rail within 0.25 mm, her head held at 0.40-0.42 of the frame width after
    1.5 s (0.4 asked; the jerk-limited start), abreast of her within 0.37 m along the
    rail."""
    plan, traj = _run("rail_dolly")
    assert np.nanmax(traj.metrics["rail_offset"]) < 2.5e-4
    u = _frac_x(plan, traj)[traj.t >= 1.5]
    assert u.min() > 0.395 and u.max() < 0.42
    track = Track(np.array([[-3.5, -2.0, 1.5], [0.0, -2.4, 1.5], [3.5, -2.0, 1.5]]))
    lag = [
        abs(traj.metrics["rail_position"][k] - track.nearest(plan.world.pose("walker", t)[:3, 3]))
        for k, t in enumerate(traj.t)
    ]
    assert max(lag) < 0.4
    m = _smooth(traj)
    assert m["acc_linear"]["max"] <= 2.0 + 1e-6 and m["first_step_speed"]["linear"] < 0.05
    assert m["jerk_linear"]["max_after_start"] <= 20.0


def test_walking_dialogue():
    """Over Bob's shoulder while Alice walks round the table: after 0.5 s her head is
    at 0.3987-0.461 of the frame width (0.4 asked: under a pixel left of it at 2.9 s),
    within 0.41 from 2 s to 5.2 s; the 0.461, at the end, where the shaped camera lags
    her turn round the table's corner (the greedy law held 0.405-0.445 throughout, never
    within 0.41); Bob's shoulder at 0.787-0.851 (0.85); the camera stays on its side of
    the line (at least 1.3 m) and within the distance band of the start's 3.73 m from her
    (3.37-3.79 m); only the band gives way. (Before her first second's hold was a hold,
    the spline swung her out and back: 0.40-0.465.)"""
    plan, traj = _run("walking_dialogue")
    cam = plan.camera
    k = traj.t >= 0.5
    u = (cam.fx * traj.s[:, 0] + cam.cx) / cam.width
    u2 = (cam.fx * traj.s[:, 2] + cam.cx) / cam.width
    assert 0.398 < u[k].min() and u[k].max() < 0.465
    mid = (traj.t >= 2.0) & (traj.t <= 5.2)
    assert u[mid].max() < 0.41
    assert 0.78 < u2[k].min() and u2[k].max() < 0.855
    assert np.nanmin(traj.metrics["side_distance"]) > 1.3
    heads = np.array([plan.world.anchor("alice", "head", t) for t in traj.t])
    d = np.linalg.norm(traj.T_wc[:, :3, 3] - heads, axis=1)
    assert 3.0 < d.min() and d.max() < 3.8
    assert 0.9 * d[0] - 1e-3 <= d.min() and d.max() <= 1.1 * d[0] + 1e-3
    # only framing-tier rows give way: the distance band and the horizon
    assert set(np.unique(traj.metrics["qp_gave_way"])) <= {0.0, 32.0, 64.0, 96.0}
    m = _smooth(traj, framing_slack=True)
    assert m["acc_linear"]["max"] <= 3.0 + 1e-6 and m["acc_angular"]["max"] <= 180.0 + 1e-6
    assert m["first_step_speed"]["linear"] <= 0.061
