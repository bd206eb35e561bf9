"""Camera rigs: the rail's geometry, a dolly that stays on its rail (auto and keyed), a
crane that keeps its arm and its limits, and the located errors."""

from __future__ import annotations

import math

import numpy as np
import pydantic
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.errors import SpecError
from shotkit.geometry.track import Track
from shotkit.rigs.dolly import Dolly, stop_distance
from shotkit.shotfile.rigs import CraneSpec, DollySpec
from shotkit.sim.motion import motion_summary, roll_metrics
from shotkit.tasks.braking import Braking, brake_distance
from shotkit.tasks.qp import ACCELERATION, HORIZON, JERK

RAIL = [[-3, -3, 1.5], [0, -3.3, 1.5], [3, -2.8, 1.5]]


def test_track_by_arc_length():
    line = Track(np.array([[0.0, 0, 0], [3, 4, 0]]), smooth=False)
    assert line.length == pytest.approx(5.0)
    np.testing.assert_allclose(line.position(2.5), [1.5, 2.0, 0.0])
    np.testing.assert_allclose(line.tangent(1.0), [0.6, 0.8, 0.0])
    assert line.nearest(np.array([3.0, 0.0, 7.0])) == pytest.approx(1.8)
    assert line.nearest(np.array([-5.0, -5.0, 0.0])) == 0.0
    n1, n2 = line.normals(1.0)
    assert abs(n1 @ line.tangent(1.0)) < 1e-12 and abs(n2 @ n1) < 1e-12
    # a smooth rail through points on a circle of radius 2: its length is the arc's
    a = np.linspace(0.0, math.pi, 7)
    arc = Track(np.c_[2 * np.cos(a), 2 * np.sin(a), np.zeros(7)])
    assert arc.length == pytest.approx(2 * math.pi, rel=2e-3)
    for s in (2.0, 3.14, 4.2):  # inner points (natural ends bend less than a circle)
        assert np.linalg.norm(arc.position(s)) == pytest.approx(2.0, rel=2e-3)
    with pytest.raises(ValueError, match="repeats"):
        Track(np.array([[0.0, 0, 0], [0, 0, 0]]))


def _shot(rig: dict, solver: str = "qp", start=(-3, -3, 1.5)) -> dict:
    return {
        "name": "rail",
        "scene": {"objects": [
            {"name": "walker", "shape": {"kind": "cylinder", "radius": 0.2, "height": 1.7},
             "pose": {"position": [-3, 0, 0.85]}, "anchors": {"chest": [0, 0, 0.45]},
             "motion": {"kind": "waypoints", "interp": "smooth", "points": [
                 {"t": 0, "position": [-3, 0, 0.85]}, {"t": 8, "position": [3, 0.5, 0.85]}]}},
            {"name": "floor", "shape": {"kind": "plane", "size": [40, 40]},
             "pose": {"position": [0, 0, 0]}}]},
        "camera": {"fov": 50, "resolution": [320, 240], "position": list(start),
                   "look_at": [-3, 0, 1.3]},
        "timing": {"duration": 8.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "walker.chest",
                  "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"gain": 2.0, "feedforward": 1.0, "max_linear": 2.0, "max_angular": 90,
                    "solver": solver, "max_linear_accel": 3.0, "max_angular_accel": 180},
        "secondary": [rig, {"kind": "level_horizon", "weight": 2.0}],
    }  # fmt: skip


def _smooth(traj) -> None:
    m = motion_summary(traj)
    assert m["chatter"]["per_s"] == 0.0
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0
    assert m["acc_linear"]["max"] <= 3.0 + 1e-6
    assert m["first_step_speed"]["linear"] <= 0.061


def test_auto_dolly_rides_the_rail_abreast_of_the_walker():
    traj = simulate(
        compile_shot(load_shot_data(_shot({"kind": "dolly", "rail": RAIL, "auto": "walker"})))
    )
    assert np.nanmax(traj.metrics["rail_offset"]) < 1e-3
    # The walker held centred after 2.4 s, within a pixel (fx 343 px): the cinematic
    # smooth start (3/s) eases the first catch (centred after 0.6 s without it); the
    # largest, 2.8e-3, at 7.4 s, where the dolly brakes for the rail's end and the shaped
    # rotation takes the framing over (1.9e-3 under the greedy law)
    assert np.abs(traj.e[120:]).max() < 1.0 / 343.0
    # at the end the camera is abreast of her: its rail point is the one nearest her
    track = Track(np.array(RAIL, dtype=float))
    walker_end = track.nearest(np.array([3.0, 0.5, 0.85]))
    assert traj.metrics["rail_position"][-1] == pytest.approx(walker_end, abs=0.15)
    # nothing gives way but the horizon's band, on one step at the rail's end (7.86 s) by
    # 1.5 mrad/s, where the shaped rotation takes the framing over from the braking dolly
    gave = traj.metrics["qp_gave_way"].astype(int)
    assert not np.any(gave & ~HORIZON) and np.count_nonzero(gave) <= 1
    assert np.nanmax(traj.metrics["qp_slack"]) < 2e-3
    _smooth(traj)


def test_keyed_dolly_is_where_its_keys_say():
    keys = [{"t": 0, "at": 0}, {"t": 4, "at": 0.3}, {"t": 8, "at": 1}]
    rig = {"kind": "dolly", "rail": RAIL, "keys": keys, "by": "fraction"}
    traj = simulate(compile_shot(load_shot_data(_shot(rig))))
    track = Track(np.array(RAIL, dtype=float))
    for key in keys:
        k = round(key["t"] / 0.02)
        assert traj.metrics["rail_position"][k] == pytest.approx(key["at"] * track.length, abs=0.01)
    off = traj.metrics["rail_offset"]
    # On the rail within 1.1 mm: the keys eased within the comfort limits (cinematic)
    # drift 1.03 mm at 5.5 s (0.22 mm under the paper profile's law).
    assert np.nanmax(off[:-5]) < 1.1e-3
    assert np.nanmax(off) < 3e-3  # 2.3 mm past the end of the rail at the last steps
    # centred within a pixel after the smooth start (3/s): 2.1e-3 (shaped law)
    assert np.abs(traj.e[120:]).max() < 1.0 / 343.0
    _smooth(traj)


def test_crane_keeps_its_arm_and_its_limits():
    """A pull up and to the side: the arm stays 3 m (within 5 mm), the pitch stops at
    40 degrees and the yaw at 45, the walker centred."""
    base = [0.0, -4.0, 1.0]
    c10 = math.radians(10)
    start = [0.0, -4 + 3 * math.cos(c10), 1.0 + 3 * math.sin(c10)]
    shot = _shot({"kind": "crane", "base": base, "arm": 3.0, "pitch": [0, 40],
                  "yaw": [45, 135]}, start=start)  # fmt: skip
    shot["scene"]["objects"][0]["motion"] = {"kind": "line", "direction": [1, 0, 0], "speed": 0.4}
    shot["scene"]["objects"][0]["pose"] = {"position": [0, 3, 0.85]}
    shot["camera"]["look_at"] = [0, 3, 1.2]
    shot["secondary"].append({"kind": "move_toward", "position": [3, -4, 6], "weight": 1.0})
    traj = simulate(compile_shot(load_shot_data(shot)))
    arm = traj.metrics["crane_arm"]
    assert np.abs(arm - 3.0).max() < 5e-3
    assert np.nanmax(traj.metrics["crane_pitch"]) <= 40.0 + 0.01
    assert np.nanmax(traj.metrics["crane_pitch"]) > 39.0  # the pull took it to the limit
    assert np.nanmin(traj.metrics["crane_yaw"]) >= 45.0 - 0.01
    assert np.abs(traj.e[50:]).max() < 0.02
    # The limits brake on the braking curve: no safety row gave way (the rate dampers
    # made the acceleration and jerk rows give way at 0.7 and 1.26-1.3 s, 3.07 m/s^2).
    # Under the shaped law the comfort rows give way on 7 steps by up to 2.3 mm/s (from
    # 1.64 s, the pitch limit braking the shaped twist's momentum) and the horizon's band
    # on 29 steps while the arm sweeps at its limits, the roll staying within 1 degree
    # (the gate). A known cost of shaping near a rig's limits (issue 24's note).
    gave = traj.metrics["qp_gave_way"].astype(int)
    assert not np.any(gave & ~(ACCELERATION | JERK | HORIZON))
    assert np.count_nonzero(gave & (ACCELERATION | JERK)) <= 8
    assert np.nanmax(traj.metrics["qp_slack_comfort"]) < 3e-3
    assert np.abs(roll_metrics(traj)).max() < 1.0
    _smooth(traj)


def test_rig_rows_are_physical():
    """Every row a rig gives the qp solver is of category RIG: never relaxed under
    ``safety_first`` (the dolly on its rail, the crane's arm and its limits)."""
    from shotkit.tasks.qp import RIG, InequalitySource
    from shotkit.tasks.secondary import StepContext

    keys = [{"t": 0, "at": 0}, {"t": 8, "at": 1}]
    for rig in (
        {"kind": "dolly", "rail": RAIL, "auto": "walker"},
        {"kind": "dolly", "rail": RAIL, "keys": keys, "by": "fraction"},
        {"kind": "crane", "base": [0.0, -4.0, 1.0], "arm": 3.0, "pitch": [0, 40]},
    ):
        start = (-3, -3, 1.5) if rig["kind"] == "dolly" else (0.0, -1.0, 1.0)
        plan = compile_shot(load_shot_data(_shot(rig, start=start)))
        sources = [wc.cost for wc in plan.secondary if isinstance(wc.cost, InequalitySource)]
        assert sources
        ctx = StepContext(0.5, plan.T_wc0, plan.world, plan.camera)
        for src in sources:
            q = src.inequalities(ctx)
            assert q.G.shape[0] > 0 and q.category == RIG


def test_rig_errors_are_located():
    proj = _shot({"kind": "dolly", "rail": RAIL}, solver="projection")
    del proj["control"]["max_linear_accel"], proj["control"]["max_angular_accel"]
    with pytest.raises(SpecError, match=r"secondary\[0\]: a dolly is a hard constraint"):
        compile_shot(load_shot_data(proj))
    off_rail = r"secondary\[0\]: the camera starts 0.493 m off the rail: put it on the rail"
    with pytest.raises(SpecError, match=off_rail):
        compile_shot(load_shot_data(_shot({"kind": "dolly", "rail": RAIL}, start=(-3, -3.5, 1.5))))
    with pytest.raises(SpecError, match=r"secondary\[0\]: the camera starts .* crane's base"):
        compile_shot(load_shot_data(_shot({"kind": "crane", "base": [0, 0, 0], "arm": 1.0})))
    with pytest.raises(pydantic.ValidationError, match="keys must be in increasing time"):
        DollySpec.model_validate({"kind": "dolly", "rail": RAIL,
                                  "keys": [{"t": 1, "at": 0}, {"t": 1, "at": 1}]})  # fmt: skip
    with pytest.raises(pydantic.ValidationError, match="keys or auto"):
        DollySpec.model_validate({"kind": "dolly", "rail": RAIL, "auto": "x",
                                  "keys": [{"t": 0, "at": 0}]})  # fmt: skip
    with pytest.raises(pydantic.ValidationError, match="pitch: max must exceed min"):
        CraneSpec.model_validate({"kind": "crane", "base": [0, 0, 0], "arm": 2, "pitch": [30, 10]})


# ---- a dolly under the cinematic profile: keyed dollies ease round a rail's kinks


#: A straight rail with two kinks (about 21 and 17 degrees).
KINKED = [[-3, -3, 1.5], [-1, -2.6, 1.5], [1, -3.2, 1.5], [3, -3.0, 1.5]]


def test_stop_distance_is_the_braking_distance_from_no_acceleration():
    for v in (0.5, 1.0, 2.0):  # the deceleration bound reached (v >= A^2 / J)
        assert stop_distance(v, 0.0, 2.5, 15.0) == pytest.approx(brake_distance(v, 2.5, 15.0))
    # below it a triangle: down to -sqrt(J v) and back, over 2 sqrt(v / J)
    assert stop_distance(0.1, 0.0, 2.5, 15.0) == pytest.approx(0.1 * np.sqrt(0.1 / 15.0))
    # monotone in the acceleration and the speed, 0 moving away
    a = np.linspace(-3.0, 3.0, 201)
    for v in (0.0, 0.3, 1.2):
        d = np.array([stop_distance(v, x, 2.5, 15.0) for x in a])
        assert np.all(np.diff(d) >= -1e-12)
    assert stop_distance(-0.5, -1.0, 2.5, 15.0) == 0.0
    assert stop_distance(0.5, 1.0, 2.5, 15.0) > stop_distance(0.6, 0.0, 2.5, 15.0) * 0.5


def test_keyed_dolly_eases_round_the_rail_kinks():
    """Before: the keyed velocity turned at once at the kinks (19.7 m/s^2 and 990 m/s^3
    on the zoo's dolly_1); the eased keyed path keeps within the profile's bounds."""
    keys = [{"t": 0, "at": 0}, {"t": 8, "at": 1}]
    rig = {"kind": "dolly", "rail": KINKED, "smooth": False, "keys": keys, "by": "fraction"}
    traj = simulate(compile_shot(load_shot_data(_shot(rig))))
    m = motion_summary(traj)
    assert m["acc_linear"]["max"] <= 3.0
    assert m["jerk_linear"]["max"] <= 20.0
    assert m["first_step_speed"]["linear"] == pytest.approx(0.0, abs=1e-6)
    assert np.all(traj.metrics["qp_gave_way"] == 0)
    off = traj.metrics["rail_offset"]
    track = Track(np.array(KINKED, dtype=float), smooth=False)
    pos = traj.metrics["rail_position"]
    # the kinks' corners are cut (by 3.2 cm at 1.1 m/s), on the rail away from them
    assert np.nanmax(off) < 0.04
    kinks = np.cumsum(np.linalg.norm(np.diff(np.array(KINKED, dtype=float), axis=0), axis=1))[:-1]
    far = np.min(np.abs(pos[:, None] - kinks[None, :]), axis=1) > 0.4
    assert np.nanmax(off[far]) < 1e-3
    assert pos[0] == pytest.approx(0.0, abs=1e-6)
    assert pos[-1] == pytest.approx(track.length, abs=2e-3)  # at the last key, at rest
    assert np.abs(np.diff(pos[-3:])).max() < 1e-3


def test_eased_keys_rest_at_the_first_and_last_key():
    track = Track(np.array(KINKED, dtype=float), smooth=False)
    rig = Dolly(track, (np.array([1.0, 5.0, 9.0]), np.array([0.0, 3.0, track.length])))
    ts, C, V, width = rig.eased(Braking(2.66, 17.7))
    assert 0.04 <= width < 1.0
    before, after = ts <= 1.0, ts >= 9.0
    np.testing.assert_allclose(C[before], np.repeat(track.position(0.0)[None], before.sum(), 0))
    np.testing.assert_allclose(
        C[after], np.repeat(track.position(track.length)[None], after.sum(), 0)
    )
    assert np.abs(V[before | after]).max() < 1e-9
    # the inner key (away from the kinks) at its time, within the smoothing
    k = np.searchsorted(ts, 5.0)
    assert np.linalg.norm(C[k] - track.position(3.0)) < 0.01


def test_dolly_stops_at_the_rail_end_within_the_jerk_bound():
    """The walker walks past the rail's end: the end stop used to rein the speed in at a
    rate (an acceleration step of ``END_RATE v``, 36 m/s^3 on shots/rail_dolly); now the
    dolly brakes on a jerk-limited stop distance."""
    short = [[-3, -3, 1.5], [-0.5, -3.3, 1.5], [1.5, -3.1, 1.5]]
    traj = simulate(
        compile_shot(load_shot_data(_shot({"kind": "dolly", "rail": short, "auto": "walker"})))
    )
    m = motion_summary(traj)
    assert m["jerk_linear"]["max"] <= 20.0
    assert m["acc_linear"]["max"] <= 3.0
    assert np.all(traj.metrics["qp_gave_way"] == 0)
    length = Track(np.array(short, dtype=float)).length
    pos = traj.metrics["rail_position"]
    assert pos.max() <= length + 1e-9
    assert pos[-1] > length - 0.3  # it still goes (nearly) to the end
    assert np.nanmax(traj.metrics["rail_offset"]) < 1e-3
