"""Cinematographic moves, measured on the simulated trajectories of the example shots.

Each test states what a user of the move depends on: locked axes really locked, the
framing held, the curve followed (or, for the tower seen as two points, not), the
side of the line of interest kept.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, describe, load_shot, simulate
from shotkit.compile.plan import Plan
from shotkit.moves import horizon_roll
from shotkit.trajectory import Trajectory

SHOTS = Path(__file__).resolve().parents[1] / "shots"


pytestmark = pytest.mark.shots(
    "pan", "track", "tower_line", "tower_points", "apex", "internal_view", "external_view"
)
#: The shared run of the example shots (``example_runs``, tests/conftest.py), set for
#: each test of this module: its shots are simulated once per session, by ``check``.
_SHARED: list[Any] = []


@pytest.fixture(autouse=True)
def _shared_run(example_runs: Any) -> None:
    _SHARED[:] = [example_runs]


def run(name: str) -> tuple[Plan, Trajectory]:
    """The plan and trajectory of ``shots/<name>.yaml`` (the shared run)."""
    return _SHARED[0].run(name)


def pixels(plan: Plan, traj: Trajectory, i: int) -> np.ndarray:
    """Image points (m, 2) at step i, and their desired positions, in pixels."""
    return plan.camera.to_pixels(traj.image_points[i]), plan.camera.to_pixels(
        traj.image_points_star[i]
    )


def test_pan_is_a_tripod_shot() -> None:
    plan, traj = run("pan")
    info = describe(plan)
    assert info["locked_axes"] == ["vx", "vy", "vz"]
    assert [s["kind"] for s in info["secondary"]] == ["LevelHorizon"]
    assert np.all(traj.v[:, :3] == 0.0)
    assert np.all(traj.positions == traj.positions[0])  # not a micrometre of travel
    # 150 px off at the start, gain 3, the jerk-limited camera: settled after 2.5 s
    late = traj.t > 2.5
    _, p_star = pixels(plan, traj, -1)
    err_px = np.linalg.norm(plan.camera.to_pixels(traj.image_points[late]) - p_star, axis=-1).max()
    assert err_px < 1.0, f"head drifted {err_px:.2f} px off its mark while panning"
    assert max(abs(horizon_roll(T)) for T in traj.T_wc) < np.radians(0.5)
    # the walker really crossed the frame's world: the camera turned a lot
    yaw = np.degrees(np.arctan2(traj.T_wc[:, 1, 2], traj.T_wc[:, 0, 2]))
    assert yaw.max() - yaw.min() > 60.0


def test_track_holds_the_framing_and_moves_with_the_van() -> None:
    plan, traj = run("track")
    assert plan.control.feedforward == 1.0
    late = traj.t > 4.0  # the shaped, jerk-limited camera catches the van's start by 4 s (0.7 px)
    err_px = np.linalg.norm(
        plan.camera.to_pixels(traj.image_points[late]) - pixels(plan, traj, -1)[1], axis=-1
    ).max()
    assert err_px < 1.0, f"framing error {err_px:.2f} px while tracking"
    # camera velocity in the world equals the van's (0.8 m/s along +x)
    dt = traj.dt
    steady = traj.t > 6.0  # the link is established: the camera only follows (by 6 s shaped)
    vel = np.diff(traj.positions[steady], axis=0) / dt
    np.testing.assert_allclose(vel.mean(axis=0), [0.8, 0.0, 0.0], atol=1e-3)


def test_tower_as_a_line_follows_the_trajectory_and_stays_vertical() -> None:
    _, traj = run("tower_line")
    late = traj.t > 2.0
    dist = traj.metrics["curve_distance"]
    assert dist[late].max() < 0.1, f"camera strayed {dist[late].max():.3f} m from the curve"
    rho_theta = traj.s[late]
    assert np.abs(rho_theta[:, 0]).max() < 1e-3  # centred
    theta = np.abs(np.angle(np.exp(1j * rho_theta[:, 1])))
    assert np.minimum(theta, np.pi - theta).max() < 1e-3  # vertical (theta = 0 or pi)


def test_tower_as_two_points_cannot_follow_without_breaking_the_framing() -> None:
    plan_l, line = run("tower_line")
    plan_p, pts = run("tower_points")
    late = pts.t > 2.0
    assert pts.error_norm[late].max() < 1e-3  # the framing is kept...
    far = pts.metrics["curve_distance"][late].max()
    assert far > 2.0, (
        f"with 4 dof fixed the camera still got within {far:.2f} m"
    )  # ...not the curve
    assert far > 20 * line.metrics["curve_distance"][late].max()
    assert describe(plan_p)["null_space_dim"] == 2
    assert describe(plan_l)["null_space_dim"] == 4


def test_apex_puts_each_subject_on_its_third() -> None:
    plan, traj = run("apex")
    p, p_star = pixels(plan, traj, -1)
    np.testing.assert_allclose(p_star[:, 0], [0.333 * 640, 0.667 * 640], atol=1e-6)
    assert np.linalg.norm(p - p_star, axis=1).max() < 0.5
    assert abs(horizon_roll(traj.T_wc[-1])) < np.radians(2.0)


@pytest.mark.parametrize("name", ["external_view", "internal_view"])
def test_views_keep_the_side_of_the_line_of_interest(name: str) -> None:
    plan, traj = run(name)
    side = traj.metrics["side_distance"]
    assert side.min() > 0.0, f"{name} crossed the line of interest"
    p, p_star = pixels(plan, traj, -1)
    assert np.linalg.norm(p - p_star, axis=1).max() < 1.0
    assert abs(horizon_roll(traj.T_wc[-1])) < np.radians(2.0)


def test_internal_view_holds_its_distance() -> None:
    _, traj = run("internal_view")
    alice_head = np.array([-1.0, 0.0, 0.725 + 0.87])
    d = np.linalg.norm(traj.positions[-1] - alice_head)
    assert d == pytest.approx(1.4, abs=0.02)


@pytest.mark.slow
def test_pan_can_hold_a_line(tmp_path: Path) -> None:
    """A tripod pan on the tower's line: the tower ends vertical and centred, the
    camera never leaves its tripod."""
    text = (SHOTS / "tower_line.yaml").read_text(encoding="utf-8")
    head, _, _ = text.partition("task:")
    shot = tmp_path / "tower_pan.yaml"
    shot.write_text(
        head.replace("../scenes/", f"{(SHOTS.parent / 'scenes').as_posix()}/").replace(
            "look_at: [0.0, 0.0, 4.0]", "look_at: [2.0, 1.0, 5.0]"
        )
        + "move: {kind: pan, line: [tower.bottom, tower.top]}\ncontrol: {gain: 2.0}\n",
        encoding="utf-8",
    )
    plan = compile_shot(load_shot(shot))
    assert describe(plan)["locked_axes"] == ["vx", "vy", "vz"]
    traj = simulate(plan)
    assert np.all(traj.positions == traj.positions[0])
    assert traj.error_norm[0] > 0.1 and traj.error_norm[-1] < 1e-6


def test_external_view_keeps_the_start_distance() -> None:
    """Over the shoulder, the camera-subject distance is held (default: the start's):
    it drifted 11 % before the move kept it; the feed-forward is on for the subject."""
    plan, traj = run("external_view")
    head = plan.world.anchor("alice", "head", 0.0)
    r = np.linalg.norm(traj.positions - head, axis=1)
    assert np.abs(r - r[0]).max() / r[0] < 0.07
    assert plan.control.feedforward == 1.0
    assert [w.cost.name for w in plan.secondary][-1] == "distance"


@pytest.mark.slow
def test_keep_distance_without_distance_keeps_the_start_one(tmp_path: Path) -> None:
    text = (SHOTS / "internal_view.yaml").read_text(encoding="utf-8")
    shot = tmp_path / "iv.yaml"
    shot.write_text(
        text.replace("scene: ../scenes/", f"scene: {SHOTS.parent / 'scenes'}/").replace(
            "  distance: 1.4\n", "  keep_distance: false\n"
        )
        + "secondary:\n  - {kind: keep_distance, target: alice.head}\n",
        encoding="utf-8",
    )
    plan = compile_shot(load_shot(shot))
    cost = next(w.cost for w in plan.secondary if w.cost.name == "keep_distance")
    start = np.linalg.norm(plan.T_wc0[:3, 3] - plan.world.anchor("alice", "head", 0.0))
    assert cost.distance == pytest.approx(start)  # type: ignore[attr-defined]
