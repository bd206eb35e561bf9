"""Object motions: positions at the keys, velocities vs finite differences, clamping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.scene.motion import CirclePath, LinePath, Waypoints
from shotkit.scene.world import BoxShape, SceneObject

H = 1e-6


def _fd_velocity(m, t: float) -> np.ndarray:
    return (m.position(t + H) - m.position(t - H)) / (2.0 * H)


TIMES = np.array([0.0, 1.0, 2.5, 4.0])
POS = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 0.5], [3.0, 2.0, 0.5], [3.0, -1.0, 2.0]])


@pytest.mark.parametrize("interp", ["linear", "smooth"])
def test_waypoints_hit_the_keys(interp):
    w = Waypoints(TIMES, POS, interp=interp)
    for t, p in zip(TIMES, POS, strict=True):
        np.testing.assert_allclose(w.position(float(t)), p, rtol=0, atol=1e-14)


@pytest.mark.parametrize("interp", ["linear", "smooth"])
def test_waypoints_velocity_matches_fd(rng, interp):
    w = Waypoints(TIMES, POS, interp=interp)
    # away from the keys (the linear velocity jumps there)
    ts = rng.uniform(0.0, 4.0, size=50)
    ts = ts[np.min(np.abs(ts[:, None] - TIMES[None]), axis=1) > 1e-3]
    for t in ts:
        np.testing.assert_allclose(w.velocity(float(t)), _fd_velocity(w, float(t)), atol=1e-7)


def test_waypoints_linear_values():
    w = Waypoints(TIMES, POS)
    np.testing.assert_allclose(w.position(0.5), [0.5, 1.0, 0.25], atol=1e-15)
    np.testing.assert_allclose(w.position(1.75), [2.0, 2.0, 0.5], atol=1e-15)
    np.testing.assert_allclose(w.velocity(0.5), [1.0, 2.0, 0.5], atol=1e-15)
    np.testing.assert_allclose(w.velocity(3.0), [0.0, -2.0, 1.0], atol=1e-15)
    # at a key the velocity is the one of the segment that starts there
    np.testing.assert_allclose(w.velocity(1.0), [4.0 / 3.0, 0.0, 0.0], atol=1e-15)


def test_waypoints_smooth_is_natural_and_c1(rng):
    w = Waypoints(TIMES, POS, interp="smooth")
    # continuous velocity through the interior keys
    for t in TIMES[1:-1]:
        np.testing.assert_allclose(
            w.velocity(float(t) - 1e-9), w.velocity(float(t) + 1e-9), atol=1e-7
        )
    # natural spline: zero second derivative at both ends
    for t0, sgn in ((TIMES[0], 1.0), (TIMES[-1], -1.0)):
        acc = (w.velocity(float(t0) + sgn * 1e-5) - w.velocity(float(t0))) / (sgn * 1e-5)
        np.testing.assert_allclose(acc, 0.0, atol=1e-3)


@pytest.mark.parametrize("interp", ["linear", "smooth"])
def test_waypoints_clamp_outside(interp):
    w = Waypoints(TIMES, POS, interp=interp)
    for t in (-5.0, -1e-3):
        np.testing.assert_allclose(w.position(t), POS[0], atol=1e-14)
        np.testing.assert_array_equal(w.velocity(t), np.zeros(3))
    for t in (4.0 + 1e-3, 100.0):
        np.testing.assert_allclose(w.position(t), POS[-1], atol=1e-14)
        np.testing.assert_array_equal(w.velocity(t), np.zeros(3))


@pytest.mark.parametrize(
    ("times", "pos", "match"),
    [
        ([0.0, 1.0, 1.0], np.zeros((3, 3)), "strictly increasing"),
        ([0.0, 2.0, 1.0], np.zeros((3, 3)), "strictly increasing"),
        ([0.0], np.zeros((1, 3)), "at least two"),
        ([0.0, 1.0], np.zeros((3, 3)), "at least two"),
        ([0.0, 1.0], np.zeros((2, 2)), "at least two"),
    ],
)
def test_waypoints_bad_input(times, pos, match):
    with pytest.raises(ValueError, match=match):
        Waypoints(np.array(times), pos)


def test_line_path(rng):
    d = np.array([3.0, 0.0, 4.0])
    m = LinePath(np.array([1.0, 1.0, 0.0]), d, speed=2.0, t_start=1.0, duration=3.0)
    u = d / 5.0
    np.testing.assert_allclose(m.direction, u, atol=1e-16)
    np.testing.assert_allclose(m.position(0.0), [1.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(m.position(1.0), [1.0, 1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(m.position(2.5), np.array([1.0, 1.0, 0.0]) + 3.0 * u, atol=1e-15)
    np.testing.assert_allclose(m.position(4.0), np.array([1.0, 1.0, 0.0]) + 6.0 * u, atol=1e-15)
    np.testing.assert_allclose(m.position(9.0), m.position(4.0), atol=1e-15)  # stops
    for t in rng.uniform(1.01, 3.99, size=20):
        np.testing.assert_allclose(m.velocity(float(t)), _fd_velocity(m, float(t)), atol=1e-8)
        assert np.linalg.norm(m.velocity(float(t))) == pytest.approx(2.0, rel=1e-15)
    np.testing.assert_array_equal(m.velocity(0.5), np.zeros(3))
    np.testing.assert_array_equal(m.velocity(4.5), np.zeros(3))


def test_line_path_forever():
    m = LinePath(np.zeros(3), np.array([0.0, 1.0, 0.0]), speed=0.5)
    np.testing.assert_allclose(m.position(1000.0), [0.0, 500.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(m.velocity(1000.0), [0.0, 0.5, 0.0], atol=1e-16)


def test_line_path_zero_direction():
    with pytest.raises(ValueError, match="zero length"):
        LinePath(np.zeros(3), np.zeros(3), 1.0)


@pytest.mark.parametrize("clockwise", [False, True])
def test_circle_path(rng, clockwise):
    c = np.array([1.0, -2.0, 0.7])
    m = CirclePath(c, radius=2.0, speed=1.5, phase=0.3, clockwise=clockwise, t_start=0.5)
    np.testing.assert_allclose(
        m.position(0.5), c + 2.0 * np.array([math.cos(0.3), math.sin(0.3), 0.0]), atol=1e-15
    )
    np.testing.assert_allclose(m.position(0.0), m.position(0.5), atol=1e-15)  # rests before
    np.testing.assert_array_equal(m.velocity(0.2), np.zeros(3))
    for t in rng.uniform(0.6, 20.0, size=30):
        t = float(t)
        p, v = m.position(t), m.velocity(t)
        assert np.linalg.norm(p - c) == pytest.approx(2.0, rel=1e-14)
        assert p[2] == pytest.approx(0.7, abs=1e-15)
        assert np.linalg.norm(v) == pytest.approx(1.5, rel=1e-14)
        np.testing.assert_allclose(v, _fd_velocity(m, t), atol=1e-8)
        # counter-clockwise seen from above (z up) unless clockwise
        spin = np.cross(p - c, v)[2]
        assert (spin < 0.0) if clockwise else (spin > 0.0)
    # one full turn takes 2 pi r / speed
    period = 2.0 * math.pi * 2.0 / 1.5
    np.testing.assert_allclose(m.position(0.5 + period), m.position(0.5), atol=1e-12)


def test_scene_object_pose_and_twist():
    T_wo = np.eye(4)
    T_wo[:3, :3] = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    T_wo[:3, 3] = [5.0, 5.0, 5.0]
    m = LinePath(np.array([1.0, 2.0, 3.0]), np.array([1.0, 0.0, 0.0]), 2.0)
    obj = SceneObject("o", BoxShape(np.ones(3)), T_wo, motion=m)
    T = obj.pose(1.5)
    np.testing.assert_array_equal(T[:3, :3], T_wo[:3, :3])  # orientation kept
    np.testing.assert_allclose(T[:3, 3], [4.0, 2.0, 3.0], atol=1e-15)  # motion sets position
    np.testing.assert_allclose(obj.twist(1.5), [2.0, 0.0, 0.0, 0.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_array_equal(T_wo[:3, 3], [5.0, 5.0, 5.0])  # not mutated
    still = SceneObject("s", BoxShape(np.ones(3)), T_wo)
    np.testing.assert_array_equal(still.pose(3.0), T_wo)
    np.testing.assert_array_equal(still.twist(3.0), np.zeros(6))


def test_world_path_equals_the_poses_at_each_time() -> None:
    """World.path (vectorized, for the trajectory's object tracks) agrees with pose(t)."""
    from shotkit.geometry.rotations import euler_to_matrix, pose_from
    from shotkit.scene.motion import CirclePath, LinePath, Waypoints
    from shotkit.scene.world import BoxShape, SceneObject, SphereShape, World

    box = BoxShape(np.ones(3))
    R = euler_to_matrix(np.array([0.1, -0.3, 0.7]))
    wp = Waypoints([0.0, 1.0, 2.5], [[0, 0, 1], [1, 2, 1], [3, 0, 2]], "smooth")
    objects = {
        "w": SceneObject("w", box, pose_from(R, [0, 0, 1.0]), motion=wp),
        "l": SceneObject("l", box, np.eye(4), motion=Waypoints([0.5, 2.0], [[0, 0, 0], [1, 1, 0]])),
        "line": SceneObject(
            "line", box, np.eye(4), motion=LinePath([1, 2, 3], [1, 1, 0], 0.7, 0.3, 1.5)
        ),
        "circle": SceneObject(
            "circle", box, np.eye(4), motion=CirclePath([0, 0, 1], 2.0, 0.9, 0.4, True, 0.2)
        ),
        "head": SceneObject(
            "head", SphereShape(0.1), pose_from(np.eye(3), [0, 0, 0.8]), attached_to="w"
        ),
        "hat": SceneObject(
            "hat", SphereShape(0.1), pose_from(np.eye(3), [0.1, 0, 0.2]),
            motion=LinePath([0.1, 0, 0.2], [0, 0, 1], 0.2), attached_to="head",
        ),
        "still": SceneObject("still", box, pose_from(R, [4, 5, 6])),
    }  # fmt: skip
    world = World(objects)
    ts = np.linspace(-0.5, 3.0, 57)
    for name in objects:
        expected = np.array([world.pose(name, float(t))[:3, 3] for t in ts])
        np.testing.assert_allclose(world.path(name, ts), expected, atol=1e-12, err_msg=name)


HOLD_TIMES = np.array([0.0, 1.5, 4.0, 6.0, 9.0])
HOLD_POS = np.array(
    [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [3.0, 1.0, 1.0], [2.0, 1.0, 1.0], [2.0, 1.0, 1.0]]
)


def test_a_repeated_smooth_waypoint_is_a_hold():
    # one natural spline through [A, A, B, ...] swings the object out and back while
    # it should stand (the zoo's people drifted 0.3 m before they walked)
    w = Waypoints(HOLD_TIMES, HOLD_POS, interp="smooth")
    for t in np.linspace(0.0, 1.5, 31):
        np.testing.assert_array_equal(w.position(float(t)), HOLD_POS[0])
        np.testing.assert_array_equal(w.velocity(float(t)), np.zeros(3))
    for t in np.linspace(6.0, 9.0, 31):
        np.testing.assert_array_equal(w.position(float(t)), HOLD_POS[-1])
    np.testing.assert_array_equal(
        w.positions_at(np.linspace(0.0, 1.5, 7)), np.tile(HOLD_POS[0], (7, 1))
    )
    # the keys are met, the velocity is continuous through every key (0 at the holds'
    # ends: the walk leaves and reaches them at rest) and matches finite differences
    for t, p in zip(HOLD_TIMES, HOLD_POS, strict=True):
        np.testing.assert_allclose(w.position(float(t)), p, rtol=0, atol=1e-14)
    for t in HOLD_TIMES[1:-1]:
        np.testing.assert_allclose(
            w.velocity(float(t) - 1e-9), w.velocity(float(t) + 1e-9), atol=1e-7
        )
    for t in (1.5, 6.0):
        np.testing.assert_allclose(w.velocity(t + 1e-9), np.zeros(3), atol=1e-7)
    for t in (2.0, 3.3, 4.5, 5.9):
        np.testing.assert_allclose(w.velocity(t), _fd_velocity(w, t), atol=1e-7)
    # between the holds it still passes through the interior key without stopping
    assert np.linalg.norm(w.velocity(4.0)) > 0.1


def test_smooth_waypoints_without_a_hold_are_the_natural_spline():
    from scipy.interpolate import CubicSpline

    w = Waypoints(TIMES, POS, interp="smooth")
    ref = CubicSpline(TIMES, POS, bc_type="natural")
    ts = np.linspace(0.0, 4.0, 101)
    np.testing.assert_array_equal(w.positions_at(ts), ref(ts))
    np.testing.assert_array_equal(w.velocity(1.7), ref(1.7, 1))


def test_a_smooth_two_point_hold_stands():
    w = Waypoints([0.0, 2.0], [[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]], interp="smooth")
    np.testing.assert_array_equal(w.position(1.0), [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(w.velocity(1.0), np.zeros(3))
