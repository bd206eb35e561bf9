"""``shots/clutter_follow.yaml`` measured (issue 11, items 4-5): a planned follow.

A walker goes 12 m through a room with 26 obstacles and a crossing cart; the camera
follows a guide planned before it moves (``follow_plan``). Required: at least 95 % of
her pixels visible in at least 95 % of the frames, clearance over 0.1 m, the distance
within 30 % of the set 3 m, acceleration at most 3 m/s^2, no chatter, and no stall.
Visibility is rendered at 160x120 (``render``); the rest is read off the trajectory.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.compile.plan import Plan
from shotkit.constraints.clearance import clearance
from shotkit.planning.follow import GuideFollowing, stall_summary
from shotkit.sim.motion import motion_summary
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
SHOT = ROOT / "shots" / "clutter_follow.yaml"
SET_DISTANCE = 3.0


pytestmark = pytest.mark.shots("clutter_follow")
#: The shared run of the example shots (``example_runs``, tests/conftest.py), set for
#: each test of this module: its shots are simulated once per session, by ``check``.
_SHARED: list[Any] = []


@pytest.fixture(autouse=True)
def _shared_run(example_runs: Any) -> None:
    _SHARED[:] = [example_runs]


def run() -> tuple[Plan, Trajectory]:
    """The plan and trajectory of the shot (the shared run)."""
    return _SHARED[0].run("clutter_follow")


def test_the_scene_is_cluttered() -> None:
    plan, _ = run()
    w = plan.world
    static = [n for n, o in w.objects.items() if o.motion is None and o.attached_to is None]
    assert sum(n.split("_")[0] in ("pillar", "crate", "shelf") for n in static) >= 25
    path = w.path("walker", np.linspace(0.0, 14.5, 600))
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).sum() >= 10.0
    assert w.is_moving("cart")


def test_clearance_and_distance() -> None:
    plan, traj = run()
    c = clearance(traj.positions, traj.t, plan.world, ["walker", "walker_head"])
    assert c.min() > 0.1, f"min clearance {c.min():.3f} m"
    chest = np.array([plan.world.anchor("walker", "chest", float(t)) for t in traj.t])
    d = np.linalg.norm(traj.positions - chest, axis=1)
    assert 0.7 * SET_DISTANCE <= d.min() and d.max() <= 1.3 * SET_DISTANCE, (d.min(), d.max())


def test_smooth_and_no_stall() -> None:
    plan, traj = run()
    m = motion_summary(traj)
    assert m["acc_linear"]["max"] <= 3.0, m["acc_linear"]
    assert m["chatter"]["per_s"] == 0.0, m["chatter"]
    assert m["first_step_speed"]["linear"] < 0.05
    stall = stall_summary(plan.secondary, traj)
    assert stall is not None and not stall["stalled"], stall
    (guide,) = [wc.cost for wc in plan.secondary if isinstance(wc.cost, GuideFollowing)]
    assert guide.plan.blocked_samples == 0


@pytest.mark.render
def test_the_walker_stays_in_view() -> None:
    from shotkit.render.visibility import measure_visibility

    plan, traj = run()
    _, fractions = measure_visibility(
        traj, plan.world, plan.camera, ["walker"], plan.fps, size=(160, 120)
    )
    f = fractions["walker"]
    assert np.mean(f >= 0.95) >= 0.95, f"{np.count_nonzero(f < 0.95)} of {f.size} under 95 %"
