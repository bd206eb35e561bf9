"""The paper's reactive camera strategies as shots, measured (Marchand & Courty 2000, 5.1-5.2).

Museum walkthrough (``shots/museum_*.yaml``, Figures 5-7): a visitor walks along the
partition wall in the middle of a room, round its end and back; a trolley is pushed
across her path right behind her. The camera focuses on her bounding sphere (3 dof)
with three strategies:

(a) ``museum_focus``, the focusing task alone: the partition comes between camera and
    visitor and the camera goes through it (visibility under 50 %, clearance < 0);
(b) ``museum_static``, plus occlusion avoidance of the static scene: the partition is
    handled, but the trolley hides her (visibility under 95 % on some frames, and only
    because of the trolley: without it every frame is over 95 %);
(c) ``museum_full``, plus predicted occlusion by the trolley and obstacle avoidance:
    visibility at least 95 % on every frame, and more than 0.1 m from any surface at
    every step.

Corridor (``shots/corridor.yaml``, Figure 8): a walker turns right in a narrow L-shaped
corridor; the camera keeps her centred (2 dof) while three secondary tasks (distance
3.5 m, obstacles, occlusion by the corner) share the rest. The distance starts at
3.5 m, drops under 2.5 m at the corner so she stays in view, and comes back to 3.5 m;
no collision; visibility at least 95 % on every frame.

Everything is asserted on the simulated trajectories: clearance and distances from the
trajectory (pure numpy), visibility by rendering every output frame at 160x120
(``render`` tests, skipped with the reason when no OpenGL context can be made). Each
shot is simulated once per session.
"""

from __future__ import annotations

import functools
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.compile.plan import Plan
from shotkit.constraints.clearance import clearance
from shotkit.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
SIZE = (160, 120)  # visibility resolution: fractions agree with 320x240 to about 1 %
THRESHOLD = 0.95

# ----------------------------------------------------------------------------- fixtures


pytestmark = pytest.mark.shots(
    "museum_focus",
    "museum_static",
    "museum_full",
    "museum_full_paper",
    "corridor",
    "corridor_paper",
)
#: The shared run of the example shots (``example_runs``, tests/conftest.py), set for
#: each test of this module: its shots are simulated once per session, by ``check``.
_SHARED: list[Any] = []


@pytest.fixture(autouse=True)
def _shared_run(example_runs: Any) -> None:
    _SHARED[:] = [example_runs]


def run(shot: str) -> tuple[Plan, Trajectory]:
    """The compiled plan and simulated trajectory of ``shots/<shot>.yaml`` (the shared
    run: each shot is simulated once per session)."""
    return _SHARED[0].run(shot)


@functools.cache
def camera_clearance(shot: str) -> np.ndarray:
    """Signed distance (N,) from the camera centre to the nearest surface, per step.

    The obstacle cost reports it as a metric when the shot has one; otherwise it is
    computed as ``shotkit render`` does (every visible, non-ground object but the task's).
    """
    plan, traj = run(shot)
    if "clearance" in traj.metrics:
        return traj.metrics["clearance"]
    task_objects = [o for task in plan.tasks for o in task.source.objects]
    return clearance(traj.positions, traj.t, plan.world, task_objects)


@functools.cache
def visibility(shot: str, target: str, without: str | None = None) -> np.ndarray:
    """Visible fraction of ``target`` in every output frame of the shot (at 160x120),
    optionally with the object ``without`` taken out of the scene."""
    from shotkit.render.visibility import measure_visibility

    plan, traj = run(shot)
    world = plan.world
    if without is not None:
        world = replace(world, objects={k: o for k, o in world.objects.items() if k != without})
    _, fractions = measure_visibility(traj, world, plan.camera, [target], plan.fps, size=SIZE)
    return fractions[target]


def target_distance(shot: str, target: str, anchor: str) -> np.ndarray:
    """Distance (N,) from the camera centre to ``target.anchor`` at each step."""
    plan, traj = run(shot)
    p = np.array([plan.world.anchor(target, anchor, float(t)) for t in traj.t])
    return np.linalg.norm(traj.positions - p, axis=1)


def frames_under(f: np.ndarray) -> str:
    return f"{np.count_nonzero(f < THRESHOLD)} of {f.size} frames under {THRESHOLD:.0%}"


# ----------------------------------------------------------------------------- museum


def test_museum_shots_share_the_start_and_the_task() -> None:
    """The three strategies differ only by their secondary tasks."""
    plans = [run(s)[0] for s in ("museum_focus", "museum_static", "museum_full")]
    for p in plans[1:]:
        np.testing.assert_array_equal(p.T_wc0, plans[0].T_wc0)
        np.testing.assert_array_equal(p.tasks[0].s_star, plans[0].tasks[0].s_star)
        assert p.n_steps == plans[0].n_steps
    # museum_full has the automatic guide too (plan: auto, the cinematic default); the
    # other two run the paper's strategies alone (plan: off: the guide spares them both
    # failures)
    names = [[wc.cost.name for wc in p.secondary] for p in plans]
    assert names[0] == ["level_horizon"]
    assert names[1] == ["static_occluders", *names[0]]
    own = ["static_occluders", "moving_occluders", "avoid_obstacles"]
    assert names[2] == [*own, *names[0], "guide"]
    for shot in ("museum_focus", "museum_static", "museum_full"):
        traj = run(shot)[1]
        assert np.abs(traj.e).max() < 0.05, f"{shot}: the focusing task was not held"


def test_museum_focus_only_goes_through_the_partition() -> None:
    c = camera_clearance("museum_focus")
    assert c.min() < 0.0, f"min clearance {c.min():.3f} m: the camera never entered a wall"
    plan, traj = run("museum_focus")
    inside = np.flatnonzero(c < 0.0)
    others = [n for n in plan.world.objects if n != "partition"]
    to_partition = clearance(traj.positions[inside], traj.t[inside], plan.world, others)
    assert to_partition.max() < 0.0, "the camera is inside something else than the partition"


def test_museum_static_and_full_never_touch_a_wall() -> None:
    for shot, margin in (("museum_static", 0.0), ("museum_full", 0.1)):
        c = camera_clearance(shot)
        assert np.all(np.isfinite(c))
        assert c.min() > margin, f"{shot}: min clearance {c.min():.3f} m (want > {margin})"


@pytest.mark.render
def test_museum_focus_only_loses_the_visitor() -> None:
    f = visibility("museum_focus", "visitor")
    assert f.min() < 0.5, f"min visibility {f.min():.3f}: {frames_under(f)}"


@pytest.mark.render
def test_museum_static_is_occluded_by_the_trolley() -> None:
    f = visibility("museum_static", "visitor")
    assert f.min() < THRESHOLD, f"min visibility {f.min():.3f}"
    no_trolley = visibility("museum_static", "visitor", without="trolley")
    assert no_trolley.min() >= THRESHOLD, (
        f"without the trolley the visitor is still hidden: min {no_trolley.min():.3f}, "
        f"{frames_under(no_trolley)}"
    )


@pytest.mark.render
def test_museum_full_keeps_the_visitor_in_view() -> None:
    f = visibility("museum_full", "visitor")
    assert f.min() >= THRESHOLD, f"min visibility {f.min():.3f}: {frames_under(f)}"


# ----------------------------------------------------------------------------- corridor


def test_corridor_distance_drops_at_the_corner_and_recovers() -> None:
    plan, traj = run("corridor")
    d = target_distance("corridor", "walker", "eyes")
    # the keep_distance cost is 1/2 (d - d0)^2 with this distance
    np.testing.assert_allclose(traj.costs["keep_distance"], 0.5 * (d - 3.5) ** 2, atol=1e-9)
    assert abs(d[0] - 3.5) < 0.02, f"starts at {d[0]:.3f} m"
    i = int(np.argmin(d))
    assert d[i] < 2.5, f"min distance {d[i]:.2f} m: the camera did not close in"
    # the minimum is at the corner: the walker is in the turn (x > 0.2, y < 0)
    w = plan.world.pose("walker", float(traj.t[i]))[:3, 3]
    assert w[0] > 0.2 and w[1] < 0.0, f"closest with the walker at {w[:2]}"
    assert d.max() < 4.0, f"max distance {d.max():.2f} m"
    assert abs(d[-1] - 3.5) < 0.1, f"ends {d[-1]:.2f} m away"
    # ... and it has come back round the corner: camera and walker in the second leg
    assert traj.positions[-1, 1] < -1.0 and traj.positions[-1, 0] > 1.2


def test_corridor_never_touches_a_wall() -> None:
    c = camera_clearance("corridor")
    assert c.min() > 0.1, f"min clearance {c.min():.3f} m"


@pytest.mark.render
def test_corridor_keeps_the_walker_in_view() -> None:
    f = visibility("corridor", "walker")
    assert f.min() >= THRESHOLD, f"min visibility {f.min():.3f}: {frames_under(f)}"


# ----------------------------------------------------------------------------- figures


def test_compare_distance_matches_the_world(tmp_path: Path) -> None:
    """The figure script's distance (from the stored object path) is the world's."""
    from shotkit.plots.compare import main, with_target_distance

    traj = run("corridor")[1]
    d = with_target_distance(traj, "walker", (0.0, 0.0, 0.85)).metrics["target_distance"]
    np.testing.assert_allclose(d, target_distance("corridor", "walker", "eyes"), atol=1e-12)
    traj.save(tmp_path / "c.npz")
    out, dist = tmp_path / "bird.png", tmp_path / "dist.png"
    args = [str(out), f"camera={tmp_path / 'c.npz'}", "--hide", "walker_head"]
    args += ["--ground", "floor", "--distance-to", "walker", "--offset", "0", "0", "0.85"]
    assert main([*args, "--distance-plot", str(dist), "--reference", "3.5"]) == 0
    assert out.stat().st_size > 10_000 and dist.stat().st_size > 10_000
    assert main([str(out), f"camera={tmp_path / 'c.npz'}", "--distance-to", "nobody"]) == 2


@pytest.mark.parametrize("shot", ["museum_full", "corridor"])
def test_the_task_priority_solver_moves_smoothly(shot: str) -> None:
    """Issue 11: on the shots that chattered under the projection law (kept as
    ``<shot>_paper``), the qp solver gives no chatter and stays within 3 m/s^2 and
    180 deg/s^2 with visibility and clearance as good; nor does its acceleration zigzag
    (museum_full's did for 2 s, 42 steps, while the trolley's predicted occlusion switched
    on and off every step; the amplitude's release time stopped that)."""
    from shotkit.sim.motion import motion_summary

    new, paper = run(shot)[1], run(f"{shot}_paper")[1]
    m, mp = motion_summary(new), motion_summary(paper)
    assert m["chatter"]["per_s"] == 0.0 and mp["chatter"]["per_s"] > 0.5
    assert m["zigzag"]["linear"] == 0 and m["zigzag"]["angular"] == 0, m["zigzag"]
    assert m["acc_linear"]["max"] <= 3.0 and mp["acc_linear"]["max"] > 50.0
    assert m["acc_angular"]["max"] <= 180.0
    assert m["first_step_speed"]["linear"] <= 0.061  # one step at 3 m/s^2 from rest
    assert camera_clearance(shot).min() > 0.3


@pytest.mark.render
@pytest.mark.parametrize(
    ("shot", "target", "least", "as_well"),
    [("museum_full", "visitor", 0.95, False), ("corridor", "walker", 0.996, True)],
)
def test_the_task_priority_solver_sees_as_much(
    shot: str, target: str, least: float, as_well: bool
) -> None:
    """The smooth camera keeps its target in sight. corridor (the qp solver with
    acceleration bounds, paper profile) sees it at least as well as the chattering
    projection law (issue 11: 0.996, measured 0.99792 both). museum_full under the
    cinematic profile does not any more: its jerk-limited camera lags the trolley (min
    0.957 here, 0.972 at 640x480, against the projection law's 0.986; 0.997 with
    acceleration bounds only): it holds the default gate's 0.95 (issue 24)."""
    f = visibility(shot, target).min()
    assert f >= least, f"min visibility {f:.5f} < {least}"
    if as_well:
        assert f >= visibility(f"{shot}_paper", target).min() - 1e-4
