"""Turning objects: keyed, face_travel and look_at turns; poses, twists and anchors of
turning objects and of parts attached to them, against hand-made cases and finite
differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry.so3 import so3_log
from shotkit.scene.motion import LinePath, Waypoints
from shotkit.scene.orientation import (
    DirectionTo,
    HeadingTrack,
    KeyedTurn,
    TravelDirection,
    WorldLink,
    heading_of,
)
from shotkit.scene.world import BoxShape, SceneObject, SphereShape, World

H = 1e-6


def rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def fd_omega(rot, t: float) -> np.ndarray:
    """World angular velocity from rotations a step either side: log(R+ R-^T) / 2h."""
    return so3_log(rot(t + H) @ rot(t - H).T) / (2.0 * H)


def pose(R: np.ndarray, p) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, p
    return T


TIMES = np.array([0.0, 1.0, 2.5, 4.0])
ANGLES = np.radians([[0.0, 0.0, 0.0], [90.0, 10.0, 0.0], [180.0, 0.0, 20.0], [180.0, 0.0, 20.0]])


def test_slerp_keys_are_hit_and_turn_at_constant_rate() -> None:
    turn = KeyedTurn.from_angles(TIMES[:2], [[0.0, 0.0, 0.0], [math.pi / 2, 0.0, 0.0]])
    np.testing.assert_allclose(turn.rotation(0.0), np.eye(3), atol=1e-15)
    np.testing.assert_allclose(turn.rotation(0.5), rz(math.pi / 4), atol=1e-15)
    np.testing.assert_allclose(turn.rotation(1.0), rz(math.pi / 2), atol=1e-15)
    np.testing.assert_allclose(turn.angular_velocity(0.3), [0.0, 0.0, math.pi / 2], atol=1e-15)
    # held before the first key and after the last
    np.testing.assert_allclose(turn.rotation(-1.0), np.eye(3), atol=1e-15)
    np.testing.assert_allclose(turn.rotation(3.0), rz(math.pi / 2), atol=1e-15)
    assert not turn.angular_velocity(3.0).any() and not turn.angular_velocity(-1.0).any()


def test_slerp_takes_the_shorter_arc() -> None:
    turn = KeyedTurn.from_angles([0.0, 1.0], np.radians([[0.0, 0.0, 0.0], [270.0, 0.0, 0.0]]))
    np.testing.assert_allclose(turn.rotation(0.5), rz(-math.pi / 4), atol=1e-14)


@pytest.mark.parametrize("interp", ["slerp", "smooth"])
def test_keyed_angular_velocity_matches_finite_differences(rng, interp) -> None:
    turn = KeyedTurn.from_angles(TIMES, ANGLES, interp)  # type: ignore[arg-type]
    for t, a in zip(TIMES, ANGLES, strict=True):  # through every key
        R = rz(a[0]) @ np.array(
            [[math.cos(a[1]), 0, math.sin(a[1])], [0, 1, 0], [-math.sin(a[1]), 0, math.cos(a[1])]]
        )
        R = R @ np.array(
            [[1, 0, 0], [0, math.cos(a[2]), -math.sin(a[2])], [0, math.sin(a[2]), math.cos(a[2])]]
        )
        np.testing.assert_allclose(turn.rotation(float(t)), R, atol=1e-14)
    ts = rng.uniform(0.0, 4.0, size=40)
    ts = ts[np.min(np.abs(ts[:, None] - TIMES[None]), axis=1) > 1e-3]
    for t in ts:
        np.testing.assert_allclose(
            turn.angular_velocity(float(t)), fd_omega(turn.rotation, float(t)), atol=1e-8
        )
    np.testing.assert_allclose(turn.rotations_at(ts), [turn.rotation(float(t)) for t in ts])


def test_smooth_turn_is_c1_and_holds_at_rest() -> None:
    turn = KeyedTurn.from_angles(TIMES, ANGLES, "smooth")
    for t in TIMES[1:-1]:
        np.testing.assert_allclose(
            turn.angular_velocity(float(t) - 1e-9),
            turn.angular_velocity(float(t) + 1e-9),
            atol=1e-7,
        )
    # the last two keys are equal: a hold, reached at rest
    np.testing.assert_allclose(turn.angular_velocity(2.5), np.zeros(3), atol=1e-12)
    np.testing.assert_allclose(turn.rotation(3.2), turn.rotation(2.5), atol=1e-14)
    # angles as written: 0 -> 270 degrees turns three quarters left (through 135 at mid)
    far = KeyedTurn.from_angles([0.0, 1.0], np.radians([[0.0, 0, 0], [270.0, 0, 0]]), "smooth")
    assert math.degrees(heading_of(far.rotation(0.5))) == pytest.approx(135.0, abs=1e-9)


def test_keyed_turn_refuses_times_that_do_not_increase() -> None:
    with pytest.raises(ValueError, match="strictly increasing"):
        KeyedTurn.from_angles([0.0, 0.0], np.zeros((2, 3)))


def test_face_travel_turns_at_the_rate_limit_and_keeps_heading_when_still() -> None:
    # 2 m along +x in 2 s, then stands, then 2 m along +y from t = 3 to 5
    w = Waypoints(
        np.array([0.0, 2.0, 3.0, 5.0]),
        np.array([[0.0, 0, 0], [2.0, 0, 0], [2.0, 0, 0], [2.0, 2.0, 0]]),
    )
    track = HeadingTrack(TravelDirection(w), 0.0, math.radians(90.0))
    hd = np.degrees(track.headings_at(np.array([1.0, 2.5, 3.0, 3.5, 4.0, 4.5, 8.0])))
    # walking +x: heading 0; standing: kept; from t = 3 it turns 90 deg/s up to 90
    np.testing.assert_allclose(hd, [0.0, 0.0, 0.0, 45.0, 90.0, 90.0, 90.0], atol=1e-9)
    np.testing.assert_allclose(track.angular_velocity(3.2), [0, 0, math.pi / 2], atol=1e-12)
    assert not track.angular_velocity(4.5).any()
    # piecewise linear on its grid: the angular velocity is the slope (finite differences)
    for t in (3.001, 3.4567, 3.9):
        np.testing.assert_allclose(
            track.angular_velocity(t), fd_omega(track.rotation, t), atol=1e-8
        )
    # the same bits whichever times are asked first
    late = HeadingTrack(TravelDirection(w), 0.0, math.radians(90.0))
    late.headings_at(np.array([7.0]))
    assert late.headings_at(np.array([3.5]))[0] == track.headings_at(np.array([3.5]))[0]


def _world(*objs: SceneObject) -> World:
    return World({o.name: o for o in objs})


def test_look_at_faces_a_moving_target() -> None:
    link = WorldLink()
    target = SceneObject(
        "target", SphereShape(0.1), pose(np.eye(3), [5, 0, 0]),
        motion=LinePath(np.array([5.0, 0, 0]), np.array([0.0, 1, 0]), 1.0),
    )  # fmt: skip
    turn = HeadingTrack(DirectionTo(link, "looker", target="target"), 0.0, math.radians(720.0))
    looker = SceneObject("looker", BoxShape(np.ones(3)), np.eye(4), turn=turn)
    world = _world(target, looker)
    link.world = world
    for t in (1.0, 2.0, 5.0):  # well within the rate limit: on the target
        assert world.heading("looker", t) == pytest.approx(math.atan2(t, 5.0), abs=2e-3)
        f = world.facing("looker", t)
        np.testing.assert_allclose(f, [math.cos(world.heading("looker", t)),
                                       math.sin(world.heading("looker", t)), 0.0])  # fmt: skip


def _turning_world() -> World:
    """A body walking +x at 1 m/s and turning 90 deg/s (slerp keys) from t = 0 to 1,
    with an anchor 1 m ahead and a part attached 0.5 m to its left and 1 m up."""
    body = SceneObject(
        "body", BoxShape(np.array([0.4, 0.2, 1.0])), pose(np.eye(3), [0.0, 0.0, 1.0]),
        motion=LinePath(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0, 0]), 1.0),
        anchors={"nose": np.array([1.0, 0.0, 0.0])},
        turn=KeyedTurn.from_angles([0.0, 1.0], [[0.0, 0, 0], [math.pi / 2, 0, 0]]),
    )  # fmt: skip
    part = SceneObject(
        "part", SphereShape(0.1), pose(np.eye(3), [0.0, 0.5, 1.0]), attached_to="body",
        anchors={"tip": np.array([0.2, 0.0, 0.0])},
    )  # fmt: skip
    return _world(body, part)


def test_anchors_and_attached_parts_turn_with_their_object() -> None:
    world = _turning_world()
    t = 0.5  # body at (0.5, 0, 1), turned 45 degrees
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    np.testing.assert_allclose(world.anchor("body", "nose", t), [0.5 + c, s, 1.0], atol=1e-14)
    np.testing.assert_allclose(
        world.pose("part", t)[:3, 3], [0.5 - 0.5 * s, 0.5 * c, 2.0], atol=1e-14
    )
    np.testing.assert_allclose(world.rotation("part", t), rz(math.pi / 4), atol=1e-14)
    np.testing.assert_allclose(
        world.anchor("part", "tip", t), [0.5 - 0.5 * s + 0.2 * c, 0.5 * c + 0.2 * s, 2.0],
        atol=1e-14,
    )  # fmt: skip
    assert world.heading("part", t) == pytest.approx(math.pi / 4)
    ts = np.linspace(-0.5, 1.5, 9)
    np.testing.assert_allclose(
        world.path("part", ts), [world.pose("part", float(u))[:3, 3] for u in ts], atol=1e-14
    )
    np.testing.assert_allclose(world.poses("part", ts), [world.pose("part", float(u)) for u in ts])


@pytest.mark.parametrize("name", ["body", "part"])
def test_twist_moves_every_point_as_finite_differences_do(name: str) -> None:
    world = _turning_world()
    for t in (0.2, 0.5, 0.9):
        for x_local in (np.zeros(3), np.array([1.0, -0.3, 0.4])):

            def point(u: float, x=x_local) -> np.ndarray:
                T = world.pose(name, u)
                return T[:3, :3] @ x + T[:3, 3]

            fd = (point(t + H) - point(t - H)) / (2.0 * H)
            np.testing.assert_allclose(world.point_velocity(name, point(t), t), fd, atol=1e-8)
        np.testing.assert_allclose(
            world.angular_velocity(name, t), fd_omega(lambda u: world.rotation(name, u), t),
            atol=1e-8,
        )  # fmt: skip
    fd = (world.pose(name, 0.5 + H)[:3, 3] - world.pose(name, 0.5 - H)[:3, 3]) / (2.0 * H)
    np.testing.assert_allclose(world.velocity(name, 0.5), fd, atol=1e-8)


def test_an_object_without_a_turn_keeps_the_translating_twist() -> None:
    obj = SceneObject(
        "walker", SphereShape(0.2), pose(rz(0.3), [1.0, 2.0, 0.0]),
        motion=LinePath(np.array([1.0, 2.0, 0.0]), np.array([0.0, 1, 0]), 2.0),
    )  # fmt: skip
    world = _world(obj)
    np.testing.assert_array_equal(world.twist("walker", 1.0), [0.0, 2.0, 0.0, 0.0, 0.0, 0.0])
    assert not world.turns("walker")
    assert world.heading("walker", 1.0) == pytest.approx(0.3)
