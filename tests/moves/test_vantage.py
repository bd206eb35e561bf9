"""Vantage: the angles' convention, the schedule, gradient and rate vs finite differences,
the builder's defaults and the 180-degree line check."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from shotkit.errors import EntryProblem, SpecError
from shotkit.geometry.rotations import look_at
from shotkit.geometry.so3 import so3_exp as exp_so3
from shotkit.moves._common import ScenePoint
from shotkit.moves.side import KeepSide
from shotkit.moves.vantage import (
    Vantage,
    VantageKey,
    VantageSchedule,
    build_vantage,
    line_crossing,
    line_problem,
    smoothstep5,
    unwrap_azimuths,
)
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, SceneObject, World
from shotkit.shotfile.vantage import VantageSpec
from tests.conftest import Turning

HEAD = np.array([0.0, 0.0, 1.5])


def _yaw(deg: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = exp_so3(np.array([0.0, 0.0, math.radians(deg)]))
    return T


def _figure(yaw_deg: float = 0.0, motion: Any = None, position=(0.0, 0.0, 0.0)) -> SceneObject:
    T = _yaw(yaw_deg)
    T[:3, 3] = position
    return SceneObject("fig", BoxShape(np.full(3, 0.3)), T, motion=motion, anchors={"head": HEAD})


def _fixed(az_deg: float, el_deg: float = 0.0, d: float = 3.0) -> VantageSchedule:
    return VantageSchedule((VantageKey(0.0, math.radians(az_deg), math.radians(el_deg), d),))


def _cost(world: World, schedule: VantageSchedule, **kw: Any) -> Vantage:
    return Vantage(ScenePoint("fig", "head"), "fig", schedule, **kw)


def _at(p) -> np.ndarray:
    return look_at(np.asarray(p, dtype=float), HEAD)


# ----------------------------------------------------------------------------- angles


@pytest.mark.parametrize(
    ("p", "az", "el"),
    [
        ([3.0, 0.0, 1.5], 0.0, 0.0),  # in front, level with the head
        ([0.0, 3.0, 1.5], 90.0, 0.0),  # the subject's left
        ([-3.0, 0.0, 1.5], 180.0, 0.0),  # behind
        ([0.0, -3.0, 1.5], -90.0, 0.0),  # its right
        ([2.0, 2.0, 1.5 + math.sqrt(8.0)], 45.0, 45.0),
    ],
)
def test_angles_around_the_facing(ctx, p, az, el):
    cost = _cost(World({}), _fixed(0.0))
    m = cost.measure(np.asarray(p, dtype=float), World({"fig": _figure()}), 0.0)
    assert m["vantage_azimuth_deg"] == pytest.approx(az, abs=1e-12)
    assert m["vantage_elevation_deg"] == pytest.approx(el, abs=1e-12)
    # the same camera about a figure turned 90 deg left sits 90 deg further right
    turned = cost.measure(np.asarray(p, dtype=float), World({"fig": _figure(90.0)}), 0.0)
    assert math.remainder(turned["vantage_azimuth_deg"] - (az - 90.0), 360.0) == pytest.approx(
        0.0, abs=1e-9
    )


def test_the_wanted_position_and_the_error(ctx):
    world = World({"fig": _figure(90.0)})  # faces +y: its left is -x
    cost = _cost(world, _fixed(90.0, 30.0, 2.0))
    want = cost.desired_position(world, 0.0)
    np.testing.assert_allclose(
        want, HEAD + 2.0 * np.array([-math.cos(math.pi / 6), 0, 0.5]), atol=1e-15
    )
    ev = cost.evaluate(ctx(_at(want), world))
    assert ev.value == pytest.approx(0.0, abs=1e-20)
    assert ev.metrics["vantage_error_deg"] == pytest.approx(0.0, abs=1e-5)  # type: ignore[index]
    off = cost.evaluate(ctx(_at(HEAD + np.array([0.0, 4.0, 0.0])), world))  # in front, level
    assert off.metrics["vantage_error_deg"] == pytest.approx(  # type: ignore[index]
        math.degrees(math.acos(0.0))
    )


def test_an_azimuth_error_moves_the_camera_round_not_along_the_chord(ctx):
    world = World({"fig": _figure()})
    cost = _cost(world, _fixed(120.0, 0.0, 3.0))
    T = _at(HEAD + np.array([3.0, 0.0, 0.0]))  # in front, at the distance and elevation
    g = cost.evaluate(ctx(T, world)).gradient
    step = T[:3, :3] @ (-g[:3])  # world descent
    np.testing.assert_allclose(step[[0, 2]], [0.0, 0.0], atol=1e-12)  # tangential: +y only
    assert step[1] == pytest.approx(3.0**2 * math.radians(120.0) / 3.0)  # d^2 da / rho
    np.testing.assert_array_equal(g[3:], np.zeros(3))


# ----------------------------------------------------------------------------- schedule


def test_smoothstep_rests_at_both_ends():
    assert smoothstep5(0.0) == (0.0, 0.0)
    assert smoothstep5(1.0) == (1.0, 0.0)
    assert smoothstep5(0.5) == (0.5, 1.875)
    h = 1e-6
    for u in (0.1, 0.3, 0.77):
        fd = (smoothstep5(u + h)[0] - smoothstep5(u - h)[0]) / (2 * h)
        assert smoothstep5(u)[1] == pytest.approx(fd, rel=1e-7)


@pytest.mark.parametrize(
    ("values", "way", "out"),
    [
        ([45.0, 180.0], "shortest", [45.0, 180.0]),
        ([-45.0, 180.0], "shortest", [-45.0, -180.0]),
        ([0.0, 180.0], "shortest", [0.0, 180.0]),  # half a turn: increasing
        ([180.0, 0.0], "shortest", [180.0, 360.0]),
        ([45.0, -45.0], "increasing", [45.0, 315.0]),
        ([45.0, 180.0], "decreasing", [45.0, -180.0]),
        ([0.0, 720.0], "as_written", [0.0, 720.0]),
        ([0.0, 90.0, 180.0, 270.0], "shortest", [0.0, 90.0, 180.0, 270.0]),
    ],
)
def test_the_way_round(values, way, out):
    assert unwrap_azimuths(values, way) == pytest.approx(out)


def test_the_schedule_holds_eases_and_gives_its_rates():
    s = VantageSchedule((VantageKey(1.0, 0.0, 0.1, 3.0), VantageKey(3.0, math.pi, 0.3, 2.0)))
    assert s.at(0.0) == (0.0, 0.1, 3.0, 0.0, 0.0, 0.0)
    assert s.at(5.0) == (math.pi, 0.3, 2.0, 0.0, 0.0, 0.0)
    mid = s.at(2.0)
    assert mid[:3] == pytest.approx((math.pi / 2, 0.2, 2.5))
    assert mid[3] == pytest.approx(math.pi * 1.875 / 2.0)  # peak speed of the ease
    h = 1e-6
    for t in (1.3, 2.2, 2.9):
        fd = (np.array(s.at(t + h)[:3]) - np.array(s.at(t - h)[:3])) / (2 * h)
        np.testing.assert_allclose(s.at(t)[3:], fd, rtol=1e-6, atol=1e-9)
    with pytest.raises(ValueError, match="increasing"):
        VantageSchedule((VantageKey(1.0, 0, 0, 1), VantageKey(1.0, 0, 0, 1)))


# ----------------------------------------------------------------------------- derivatives


def _moving_world(rng: np.random.Generator, turning: float = 0.0) -> World:
    T = _yaw(float(rng.uniform(-180, 180)))
    T[:3, 3] = rng.normal(size=3) * 0.5
    if turning:
        fig = Turning(
            "fig",
            BoxShape(np.full(3, 0.3)),
            T,
            anchors={"head": HEAD},
            rate=turning,
            velocity=tuple(rng.normal(size=3) * 0.6),
        )
    else:
        fig = SceneObject(
            "fig",
            BoxShape(np.full(3, 0.3)),
            T,
            motion=LinePath(T[:3, 3], rng.normal(size=3), 0.8),
            anchors={"head": HEAD},
        )
    return World({"fig": fig})


def _moving_schedule() -> VantageSchedule:
    return VantageSchedule(
        (
            VantageKey(0.5, math.radians(30.0), math.radians(5.0), 3.0),
            VantageKey(4.0, math.radians(200.0), math.radians(40.0), 2.0),
        )
    )


def _far(rng, make_random_pose, world, t):
    """A random camera at least 0.5 m from the subject's vertical, not near the azimuth
    error's wrap (opposite the wanted vantage), where the cost has no derivative."""
    cost = _cost(world, _moving_schedule())
    while True:
        T = make_random_pose(rng, scale=3.0)
        p = T[:3, 3] - world.anchor("fig", "head", t)
        m = cost.measure(T[:3, 3], world, t)
        da = math.remainder(m["vantage_azimuth_deg"] - m["vantage_target_azimuth_deg"], 360.0)
        if math.hypot(p[0], p[1]) > 0.5 and abs(da) < 170.0:
            return T


@pytest.mark.parametrize("turning", [0.0, 0.6])
def test_gradient_matches_finite_differences(rng, make_random_pose, ctx, grad_fd, turning):
    world = _moving_world(rng, turning)
    cost = _cost(world, _moving_schedule())
    for _ in range(30):
        t = float(rng.uniform(0.0, 5.0))
        T_wc = _far(rng, make_random_pose, world, t)
        ev = cost.evaluate(ctx(T_wc, world, t))
        np.testing.assert_allclose(ev.gradient, grad_fd(cost, T_wc, world, t), rtol=1e-6, atol=1e-7)
        np.testing.assert_array_equal(ev.gradient[3:], np.zeros(3))


@pytest.mark.parametrize("turning", [0.0, 0.6])
def test_rate_is_the_explicit_time_derivative(rng, make_random_pose, ctx, rate_fd, turning):
    """The subject's travel, its turning (through facing_rate) and the schedule's own
    motion, against central differences in time with the camera held still."""
    world = _moving_world(rng, turning)
    cost = _cost(world, _moving_schedule())
    for _ in range(30):
        t = float(rng.uniform(0.6, 3.9))
        T_wc = _far(rng, make_random_pose, world, t)
        np.testing.assert_allclose(
            cost.rate(ctx(T_wc, world, t)), rate_fd(cost, T_wc, world, t), rtol=1e-5, atol=1e-6
        )
    off = _cost(world, _moving_schedule(), feedforward=0.0)
    np.testing.assert_array_equal(off.rate(ctx(_at([3.0, 1.0, 2.0]), world, 1.0)), np.zeros(6))


def test_over_the_subject_and_at_it_there_is_no_gradient(ctx):
    world = World({"fig": _figure()})
    cost = _cost(world, _fixed(90.0, 10.0, 3.0))
    above = look_at(HEAD + np.array([0.0, 0.0, 3.0]), HEAD, up=np.array([1.0, 0.0, 0.0]))
    ev = cost.evaluate(ctx(above, world))
    assert np.all(np.isfinite(ev.gradient)) and all(np.isfinite(v) for v in ev.metrics.values())  # type: ignore[union-attr]
    np.testing.assert_allclose(ev.gradient, np.zeros(6), atol=1e-12)  # at d, no azimuth
    T = np.eye(4)
    T[:3, 3] = HEAD
    at = cost.evaluate(ctx(T, world))
    np.testing.assert_array_equal(at.gradient, np.zeros(6))


# ----------------------------------------------------------------------------- builder


def _spec(**kw: Any) -> VantageSpec:
    return VantageSpec.model_validate({"kind": "vantage", "subject": "fig.head", **kw})


def test_the_builder_takes_the_start_for_what_is_not_given():
    world = World({"fig": _figure()})
    start = _at(HEAD + np.array([0.0, 2.0, 2.0]))  # its left, 45 deg up, 2.83 m
    cost = build_vantage(_spec(vantage="behind"), world, name="v", start=start)
    (key,) = cost.schedule.keys
    assert key.azimuth == pytest.approx(math.pi)
    assert key.elevation == pytest.approx(math.pi / 4)
    assert key.distance == pytest.approx(math.sqrt(8.0))
    change = build_vantage(
        _spec(**{"from": {"vantage": "three_quarter_front", "distance": 3.0},
                 "to": {"vantage": "behind", "elevation_deg": 15.0}},
              start=1.0, duration=5.0),
        world, name="v", start=start,
    )  # fmt: skip
    a, b = change.schedule.keys
    assert (a.t, b.t) == (1.0, 6.0)
    assert (math.degrees(a.azimuth), math.degrees(b.azimuth)) == pytest.approx((45.0, 180.0))
    assert (a.distance, b.distance) == (3.0, 3.0)  # carried over
    assert math.degrees(a.elevation) == pytest.approx(45.0)
    assert math.degrees(b.elevation) == pytest.approx(15.0)


def test_an_attached_subject_faces_where_its_body_does():
    body = _figure(90.0)
    head = SceneObject("fig_head", BoxShape(np.ones(3) * 0.2), _yaw(-90.0), attached_to="fig")
    world = World({"fig": body, "fig_head": head})
    spec = VantageSpec.model_validate(
        {"kind": "vantage", "subject": "fig_head", "vantage": "front"}
    )
    cost = build_vantage(spec, world, name="v", start=_at([0.0, 3.0, 1.5]))
    assert cost.facing == "fig"


def test_the_builder_refuses_a_start_at_the_subject():
    world = World({"fig": _figure()})
    T = np.eye(4)
    T[:3, 3] = HEAD
    with pytest.raises(EntryProblem, match="starts at the subject"):
        build_vantage(_spec(vantage="front"), world, name="v", start=T)


# ----------------------------------------------------------------------------- the line


def _pair_world() -> World:
    fig = _figure()
    other = SceneObject("other", BoxShape(np.full(3, 0.3)), np.eye(4))
    other.T_wo[:3, 3] = [4.0, 0.0, 0.0]  # the line of interest runs along +x
    return World({"fig": fig, "other": other})


def test_a_vantage_across_the_line_is_found():
    world = _pair_world()
    side = KeepSide(ScenePoint("fig"), ScenePoint("other"), "left", name="line")
    sched = VantageSchedule(
        (
            VantageKey(1.0, math.radians(45.0), 0.0, 3.0),
            VantageKey(3.0, math.radians(-90.0), 0.0, 3.0),
        )
    )
    cost = _cost(world, sched)
    t, depth = line_crossing(cost, side, world, 4.0)  # type: ignore[misc]
    assert 1.0 < t < 3.0 and depth > 0.0
    assert line_crossing(cost, side, world, 1.5) is None  # not yet across at 1.5 s
    message = line_problem(cost, side, world, 4.0)
    assert message is not None and "across the line of line" in message
    assert line_problem(_cost(world, sched, across_line="stop"), side, world, 4.0) is None


def test_the_compiler_refuses_a_vantage_across_a_keep_side_line():
    from shotkit.api import compile_shot, load_shot_data

    data = {
        "name": "v",
        "scene": {
            "objects": [
                {"name": "fig", "shape": {"kind": "capsule", "radius": 0.25, "height": 1.7},
                 "pose": {"position": [0.0, 0.0, 0.85]}, "anchors": {"head": [0.0, 0.0, 0.6]}},
                {"name": "other", "shape": {"kind": "box", "size": [0.3, 0.3, 1.0]},
                 "pose": {"position": [4.0, 0.0, 0.5]}},
            ]
        },
        "camera": {"fov": 50, "position": [2.0, 2.0, 1.8], "look_at": [0.0, 0.0, 1.45]},
        "timing": {"duration": 3.0, "dt": 0.05},
        "task": [{"kind": "point", "point": "fig.head", "desired": {"fraction": [[0.5, 0.4]]}}],
        "secondary": [
            {"kind": "keep_side", "line": ["fig", "other"], "side": "left"},
            {"kind": "vantage", "subject": "fig.head", "keys": [
                {"at": 0.0, "vantage": "three_quarter_front"},
                {"at": 2.0, "vantage": "profile_right"}]},
        ],
    }  # fmt: skip
    with pytest.raises(SpecError, match=r"secondary\[1\]: vantage: at t = .* across the line"):
        compile_shot(load_shot_data(data))
    data["secondary"][1]["across_line"] = "stop"  # type: ignore[index]
    plan = compile_shot(load_shot_data(data))
    assert [w.cost.name for w in plan.secondary] == ["keep_side", "vantage"]


# ----------------------------------------------------------------------------- closed loop


def test_the_camera_goes_round_the_subject_not_along_the_chord():
    """Front to behind (180 degrees, way increasing) under the cinematic defaults with a
    point task holding the head: the camera passes the subject's left profile at the set
    distance (a chord would pass through the subject), and ends behind it."""
    from shotkit.api import compile_shot, load_shot_data, simulate

    data = {
        "name": "round",
        "scene": {
            "objects": [
                {"name": "fig", "shape": {"kind": "capsule", "radius": 0.25, "height": 1.7},
                 "pose": {"position": [0.0, 0.0, 0.85]}, "anchors": {"head": [0.0, 0.0, 0.6]}},
            ]
        },
        "camera": {"fov": 50, "position": [3.0, 0.0, 1.45], "look_at": [0.0, 0.0, 1.45]},
        "timing": {"duration": 8.0, "dt": 0.02},
        "task": [{"kind": "point", "point": "fig.head", "desired": {"fraction": [[0.5, 0.5]]}}],
        "secondary": [
            {"kind": "vantage", "subject": "fig.head", "way": "increasing",
             "from": {"vantage": "front"}, "to": {"vantage": "behind"},
             "start": 0.5, "duration": 6.0},
        ],
    }  # fmt: skip
    traj = simulate(compile_shot(load_shot_data(data)))
    az = traj.metrics["vantage_azimuth_deg"]
    dist = traj.metrics["vantage_distance"]
    assert dist.min() > 2.9 and dist.max() < 3.1  # on the sphere all the way
    assert np.any(np.abs(az - 90.0) < 2.0)  # through the left profile
    assert not np.any((az < -5.0) & (az > -175.0))  # never on the right
    assert abs(abs(az[-1]) - 180.0) < 1.0
    # mid-move the cinematic 3 m/s^2 bound binds (2.9 m/s round 3 m): a lag of 6 degrees
    assert traj.metrics["vantage_error_deg"].max() < 8.0
    assert traj.metrics["vantage_error_deg"][-1] < 1.0
