"""A dolly under the cinematic profile: keyed dollies ease round a rail's kinks and from
rest, and a dolly without keys stops at the rail's end within the jerk bound."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.geometry.track import Track
from shotkit.rigs.dolly import Dolly, stop_distance
from shotkit.sim.motion import motion_summary
from shotkit.tasks.braking import Braking, brake_distance

from .test_rigs import _shot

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
