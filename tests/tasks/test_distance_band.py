"""The distance band (``control.distance_band``, ``keep_distance.band``): its rows by
finite differences, the distances measured on simulated trajectories (a subject walking
away, the over-the-shoulder floor on the foreground character, a planned follow), and
nothing at all without a band."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from shotkit.api import compile_shot, describe, load_shot_data, simulate
from shotkit.errors import SpecError
from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.planning.follow import GuideFollowing
from shotkit.scene.shapes import SphereShape
from shotkit.scene.world import SceneObject, World
from shotkit.tasks.qp import DISTANCE
from shotkit.tasks.secondary import DISTANCE_GAIN, KeepDistance, StepContext, distance_band_rows
from tests.conftest import walking_pair_shot

CAMERA = PinholeCamera.from_fov(60.0, 640, 480)


@pytest.mark.parametrize("horizontal", [False, True])
def test_rows_are_the_distance_rate(rng, make_random_pose, horizontal):
    """``-G[0] v = dr/dt + n . do/dt`` and ``G[1] = -G[0]``: central differences of the
    (horizontal) distance with the camera moving by ``v`` and the target by ``o_dot``."""
    h = 1e-6
    for _ in range(50):
        T = make_random_pose(rng, scale=2.0)
        o, o_dot, v = rng.normal(size=3), rng.normal(size=3), rng.normal(size=6)
        keep = np.array([1.0, 1.0, 0.0 if horizontal else 1.0])

        def r(
            s: float, T: Any = T, o: Any = o, o_dot: Any = o_dot, v: Any = v, keep: Any = keep
        ) -> float:
            c = (T @ se3.exp(s * v))[:3, 3]
            return float(np.linalg.norm((c - (o + s * o_dot)) * keep))

        d = 1.7
        q = distance_band_rows(T, (o, o_dot), d, 0.1, horizontal=horizontal)
        assert q.category == DISTANCE and q.G.shape == (2, 6)
        np.testing.assert_array_equal(q.G[1], -q.G[0])
        np.testing.assert_array_equal(q.G[:, 3:], 0.0)
        r0 = r(0.0)
        drdt = (r(h) - r(-h)) / (2.0 * h)
        n = (T[:3, 3] - o) * keep / r0
        assert -float(q.G[0] @ v) == pytest.approx(drdt + float(n @ (o_dot * keep)), abs=1e-6)
        k = DISTANCE_GAIN
        assert q.upper[0] == pytest.approx(k * (r0 - 0.9 * d) - float(n @ (o_dot * keep)))
        assert q.upper[1] == pytest.approx(k * (1.1 * d - r0) + float(n @ (o_dot * keep)))
        floor = distance_band_rows(T, (o, o_dot), d, 0.1, near_only=True, horizontal=horizontal)
        np.testing.assert_array_equal(floor.G, q.G[:1])


def test_no_band_no_rows_and_the_old_metric():
    world = World({"a": SceneObject("a", SphereShape(0.1), np.eye(4))})
    T = np.eye(4)
    T[:3, 3] = [0.0, -2.0, 0.0]
    ctx = StepContext(0.0, T, world, CAMERA)
    plain = KeepDistance("a", 1.5)
    assert plain.inequalities(ctx).G.shape == (0, 6)
    assert plain.evaluate(ctx).metrics == {"target_distance": 2.0}
    banded = KeepDistance("a", 1.5, band=0.1)
    assert banded.evaluate(ctx).metrics == {
        "target_distance": 2.0,
        "distance_error": pytest.approx(0.5 / 1.5),
    }
    assert banded.inequalities(ctx).G.shape == (2, 6)


# ----------------------------------------------------------------------------- closed loop


def _walk_away(control: dict[str, Any], *, weight: float = 0.3, **entry: Any) -> dict[str, Any]:
    """A walker heading straight away from the camera at 1 m/s, kept centred (2 rows);
    a lazy keep_distance (weight 0.3/s) would let it get away."""
    return {
        "name": "walk_away",
        "scene": {"objects": [{"name": "walker", "shape": {"kind": "sphere", "radius": 0.1},
                               "pose": {"position": [0, 0, 1.2]},
                               "motion": {"kind": "line", "direction": [0.3, 1, 0],
                                          "speed": 1.0}}]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, -4, 1.6],
                   "look_at": [0, 0, 1.2]},
        "timing": {"duration": 6.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "walker", "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"gain": 1.5, "feedforward": 1.0, "max_linear_accel": 3.0,
                    "max_angular_accel": 180, **control},
        "secondary": [{"kind": "keep_distance", "target": "walker", "weight": weight, **entry}],
    }  # fmt: skip


def _distances(plan: Any, traj: Any, name: str) -> np.ndarray:
    return np.array(
        [
            np.linalg.norm(c - plan.world.pose(name, t)[:3, 3])
            for c, t in zip(traj.positions, traj.t, strict=True)
        ]
    )


def test_a_subject_walking_away_stays_within_the_band():
    """Measured from the camera positions: within +-10 % of the start's distance on
    every step (the rows give way only while the camera gets up to speed, under its
    acceleration bound); without the band the lazy cost lets it drift past 10 %."""
    plan = compile_shot(load_shot_data(_walk_away({"distance_band": 0.1})))
    (cost,) = [wc.cost for wc in plan.secondary]
    assert isinstance(cost, KeepDistance) and cost.band == 0.1
    traj = simulate(plan)
    r = _distances(plan, traj, "walker")
    d = r[0]
    err = (r - d) / d
    assert np.abs(err).max() <= 0.1 + 2e-3, np.abs(err).max()
    np.testing.assert_allclose(traj.metrics["distance_error"], err, atol=1e-12)
    # The comparison run needs the band off explicitly: the cinematic profile's default is 0.1.
    free = simulate(compile_shot(load_shot_data(_walk_away({"distance_band": None}))))
    assert "distance_error" not in free.metrics
    r_free = _distances(plan, free, "walker")
    assert np.abs(r_free - d).max() / d > 0.2


def test_an_explicit_band_and_distance():
    """``band`` on the entry wins over the control's; ``distance`` sets the band's centre
    (the camera starts 4.1 m away: outside [2.7, 3.3], it is brought in and kept)."""
    # no acceleration or jerk bound: the rows alone bring it in (with an acceleration
    # bound, the older row order's slack between them depends on the QP backend's version;
    # under the profile's jerk bound alone a greedy loop overshoots far, test_jerk.py)
    control = {"distance_band": 0.3, "max_linear_accel": None, "max_angular_accel": None,
               "max_linear_jerk": None, "max_angular_jerk": None}  # fmt: skip
    plan = compile_shot(load_shot_data(_walk_away(control, weight=0.1, band=0.1, distance=3.0)))
    assert plan.secondary[0].cost.band == 0.1  # type: ignore[attr-defined]
    traj = simulate(plan)
    r = _distances(plan, traj, "walker")
    assert r[0] > 3.3
    late = traj.t > 3.0  # a damper at 2/s: brought in exponentially
    assert np.all(np.abs(r[late] - 3.0) <= 0.3 + 1e-2), (r[late].min(), r[late].max())
    assert abs(r[-1] - 3.0) <= 0.3 + 1e-3


def test_a_band_needs_the_qp_solver():
    data = _walk_away({"solver": "projection"}, band=0.1)
    del data["control"]["max_linear_accel"], data["control"]["max_angular_accel"]
    with pytest.raises(SpecError, match=r"secondary\[0\]\.band: a distance band is hard rows"):
        compile_shot(load_shot_data(data))


def test_rows_only_is_nothing_without_a_band():
    # Band and horizon off explicitly: the cinematic profile adds a 0.1 band and level rows.
    plan = compile_shot(
        load_shot_data(_walk_away({"distance_band": None, "horizon": "free"}, rows_only=True))
    )
    assert plan.secondary == () and plan.rows == ()
    plan = compile_shot(
        load_shot_data(_walk_away({"distance_band": 0.2, "horizon": "free"}, rows_only=True))
    )
    assert plan.secondary == ()
    (rows,) = plan.rows
    assert isinstance(rows, KeepDistance) and rows.band == 0.2
    assert describe(plan)["row_sources"] == [{"name": "keep_distance", "kind": "KeepDistance"}]


def _over_the_shoulder(control: dict[str, Any]) -> dict[str, Any]:
    """Alice walks away from Bob at 0.3 m/s; the camera is behind Bob's shoulder and
    keeps its distance to her: following her, it closes on Bob."""
    return {
        "name": "ots",
        "scene": {"objects": [
            {"name": "alice", "shape": {"kind": "sphere", "radius": 0.1},
             "pose": {"position": [0, 2.0, 1.6]},
             "motion": {"kind": "line", "direction": [0, 1, 0], "speed": 0.3}},
            {"name": "bob", "shape": {"kind": "sphere", "radius": 0.1},
             "pose": {"position": [0.3, 0.0, 1.5]}}]},
        "camera": {"fov": 50, "resolution": [320, 180], "position": [0.9, -1.2, 1.7],
                   "look_at": [0.0, 2.0, 1.5]},
        "timing": {"duration": 6.0, "dt": 0.02, "fps": 10},
        "move": {"kind": "external_view", "subject": "alice", "other": "bob", "side": "right",
                 "at": [0.4, 0.4], "other_at": [0.85, 0.6]},
        "control": {"gain": 1.5, "max_linear_accel": 3.0, "max_angular_accel": 180, **control},
    }  # fmt: skip


def test_over_the_shoulder_never_closes_on_the_foreground_character():
    """Under a band of 0.1 the distance to Bob stays at least 0.9 of the start's on
    every step (measured) and Alice's within +-10 %; without the band the camera ends
    up closing to a fifth of its distance to Bob. Nothing of the floor without a band."""
    # Band and horizon off explicitly: the cinematic profile's defaults would add rows.
    free_plan = compile_shot(
        load_shot_data(_over_the_shoulder({"distance_band": None, "horizon": "free"}))
    )
    assert free_plan.rows == ()
    free = simulate(free_plan)
    r_bob = _distances(free_plan, free, "bob")
    assert r_bob.min() < 0.5 * r_bob[0]
    assert not any(k.endswith("distance_error") for k in free.metrics)

    plan = compile_shot(load_shot_data(_over_the_shoulder({"distance_band": 0.1})))
    (floor,) = [r for r in plan.rows if isinstance(r, KeepDistance)]  # and the level rows
    assert isinstance(floor, KeepDistance) and floor.near_only and floor.band == 0.1
    assert floor.name == "other_floor" and floor.target == "bob"
    traj = simulate(plan)
    r_bob = _distances(plan, traj, "bob")
    assert r_bob.min() >= 0.9 * r_bob[0] - 1e-3
    r_alice = _distances(plan, traj, "alice")
    assert np.abs(r_alice / r_alice[0] - 1.0).max() <= 0.1 + 2e-3
    np.testing.assert_allclose(
        traj.metrics["other_floor.distance_error"], r_bob / r_bob[0] - 1.0, atol=1e-12
    )
    assert "distance.distance_error" in traj.metrics  # the subject's band, named apart
    assert "target_distance" in traj.metrics  # the subject cost's column keeps its name


def _follow_plan(control: dict[str, Any], **entry: Any) -> dict[str, Any]:
    return {
        "name": "plan",
        "scene": {"objects": [{"name": "walker",
                               "shape": {"kind": "cylinder", "radius": 0.2, "height": 1.5},
                               "pose": {"position": [0.0, 0.0, 0.75]},
                               "motion": {"kind": "line", "direction": [1.0, 0.0, 0.0],
                                          "speed": 0.8, "duration": 3.0}}]},
        "camera": {"position": [-3.0, -0.5, 1.6], "look_at": [0.0, 0.0, 1.0]},
        "timing": {"duration": 4.0, "dt": 0.02},
        "task": [{"kind": "point", "point": "walker", "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"max_linear_accel": 3.0, "max_angular_accel": 180, **control},
        "secondary": [{"kind": "follow_plan", "target": "walker", "distance": 3.0,
                       "ease_in": 0.5, "weight": 0.5, **entry}],
    }  # fmt: skip


def test_a_planned_follow_keeps_its_horizontal_distance_in_the_band():
    """The band's share is the rings' tolerance (unless given) and rows on the
    horizontal distance; measured within +-10 % of 3 m on every step."""
    plan = compile_shot(load_shot_data(_follow_plan({"distance_band": 0.1})))
    (cost,) = [wc.cost for wc in plan.secondary]
    assert isinstance(cost, GuideFollowing) and cost.band == 0.1 and cost.distance == 3.0
    radii = {round(float(np.hypot(*(p[:2] - [0.8 * t, 0.0]))), 6) for p, t in zip(
        cost.plan.layer_points[1:], cost.plan.times[1:], strict=True)}  # fmt: skip
    assert max(radii) <= 3.3 + 0.05  # the programme chose from rings inside the band
    traj = simulate(plan)
    walker = np.array([plan.world.pose("walker", t)[:3, 3] for t in traj.t])
    r_h = np.hypot(*(traj.positions[:, :2] - walker[:, :2]).T)
    assert np.abs(r_h / 3.0 - 1.0).max() <= 0.1 + 2e-3
    np.testing.assert_allclose(traj.metrics["distance_error"], r_h / 3.0 - 1.0, atol=1e-12)
    # Band off explicitly: the cinematic profile's default is 0.1.
    unbanded = compile_shot(load_shot_data(_follow_plan({"distance_band": None}))).secondary[0].cost
    assert unbanded.band is None  # type: ignore[attr-defined]
    given = compile_shot(load_shot_data(_follow_plan({"distance_band": 0.1}, tolerance=0.25)))
    assert math.isclose(given.secondary[0].cost.band, 0.1)  # type: ignore[attr-defined]


def test_a_camera_out_of_its_band_turns_back_along_the_jerk_limited_curve() -> None:
    """BandReach.bound: while the camera drifts out, the least approach speed a row can
    ask at this step is the last one changed by a step of the acceleration the camera
    can reach (its acceleration along the row less a step of jerk, capped by the
    acceleration); coming back, the last one less a step of jerk at rest."""
    from shotkit.tasks.secondary import BandReach

    G = np.array([[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]])
    v = np.array([2.0, -0.5, 0.0, 0.0, 0.0, 0.0])  # moving out along both rows
    j, a, dt = 16.0, 2.4, 0.02
    steady = BandReach(v, np.zeros(6), j, a, dt)
    np.testing.assert_allclose(steady.bound(G), [2.0 - j * dt * dt, 0.5 - j * dt * dt])
    # already slowing at 1 m/s^2 along the first row: one more step of jerk on top
    braking = BandReach(v, np.array([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), j, a, dt)
    assert braking.bound(G)[0] == pytest.approx(2.0 - (1.0 + j * dt) * dt)
    # slowing at the braking's acceleration already: no more than it
    full = BandReach(v, np.array([-3.0, 0.0, 0.0, 0.0, 0.0, 0.0]), j, a, dt)
    assert full.bound(G)[0] == pytest.approx(2.0 - a * dt)
    # speeding out at 1 m/s^2: the least it can do is to speed out a little less
    out = BandReach(v, np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), j, a, dt)
    assert out.bound(G)[0] == pytest.approx(2.0 + (1.0 - j * dt) * dt)
    # coming back already: a return that speeds up no faster than linearly, whatever
    # the acceleration (a harder one overshoots to the band's other side)
    back = BandReach(-v, np.array([-3.0, 0.0, 0.0, 0.0, 0.0, 0.0]), j, a, dt)
    np.testing.assert_allclose(back.bound(G), [-2.0 - j * dt * dt, -0.5 - j * dt * dt])


def test_an_over_the_shoulder_walk_is_brought_back_to_its_band() -> None:
    """A newcomer's shot, from the README (two people walking side by side, the camera
    started ahead of them): the framing drives the camera away from Alice, and the band
    could only slow its drift by jerk dt^2 a step (0.16 m/s^2 at dt 0.02): 1.44 times
    the set distance at 7 s, 0.75 at 4 s, no row giving way. Now the camera turns back
    as its jerk and acceleration allow: within 0.51 of the distance (the framing rows
    still push, and the band gives way, reported) and the jerk within the gate."""

    camera = {
        "fov": 50,
        "resolution": [640, 480],
        "position": [-1.8, 3.0, 1.75],
        "look_at": [-3, 0, 1.5],
    }
    data = walking_pair_shot("ots_walk", camera, "right", 4.0, 0.02)
    traj = simulate(compile_shot(load_shot_data(data)))
    error = traj.metrics["distance.distance_error"]
    assert np.nanmax(np.abs(error)) < 0.55
    from shotkit.sim.motion import jerk_after, motion_metrics

    jerk = jerk_after(motion_metrics(traj)["jerk_linear"], traj.t)
    assert jerk is not None and jerk <= 20.0 + 1e-6
