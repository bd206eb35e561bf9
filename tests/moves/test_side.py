"""KeepSide: side conventions, barrier values, gradient and rate vs finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry.rotations import look_at
from shotkit.moves._common import ScenePoint
from shotkit.moves.side import KeepSide, side_normal
from shotkit.scene.motion import CirclePath, LinePath
from shotkit.scene.world import BoxShape, SceneObject, World
from tests.conftest import walking_pair_shot


def _obj(name: str, p, motion=None, anchors=None) -> SceneObject:
    T = np.eye(4)
    T[:3, 3] = p
    return SceneObject(name, BoxShape(np.full(3, 0.2)), T, motion=motion, anchors=anchors or {})


def _static_world() -> World:
    return World({"a": _obj("a", [0.0, 0.0, 0.0]), "b": _obj("b", [1.0, 0.0, 0.7])})


def _moving_world(rng: np.random.Generator) -> World:
    a = _obj(
        "a",
        [0.0, 0.0, 0.0],
        LinePath(np.zeros(3), rng.normal(size=3), 0.6),
        {"head": np.array([0.0, 0.1, 1.7])},
    )
    b = _obj("b", [2.0, 0.5, 0.0], CirclePath(np.array([1.5, 0.5, 0.0]), 0.5, 0.9))
    return World({"a": a, "b": b})


def _camera_at(p) -> np.ndarray:
    return look_at(p, [0.5, 0.0, 0.3])


def test_side_normal_convention():
    a, b = np.zeros(3), np.array([1.0, 0.0, 5.0])
    np.testing.assert_allclose(side_normal(a, b, "left"), [0.0, 1.0, 0.0])  # type: ignore[arg-type]
    np.testing.assert_allclose(side_normal(a, b, "right"), [0.0, -1.0, 0.0])  # type: ignore[arg-type]
    assert side_normal(a, np.array([0.0, 0.0, 2.0]), "left") is None


@pytest.mark.parametrize(
    ("side", "y", "d", "h"),
    [
        ("left", 2.0, 2.0, 0.0),
        ("left", 0.5, 0.5, 0.0),
        ("left", 0.2, 0.2, 0.5 * 0.3**2),
        ("left", -1.0, -1.0, 0.5 * 1.5**2),
        ("right", -2.0, 2.0, 0.0),
        ("right", 1.0, -1.0, 0.5 * 1.5**2),
    ],
)
def test_known_values(ctx, side, y, d, h):
    cost = KeepSide(ScenePoint("a"), ScenePoint("b"), side, margin=0.5)
    ev = cost.evaluate(ctx(_camera_at([0.3, y, 1.0]), _static_world()))
    assert ev.value == pytest.approx(h, abs=1e-15)
    assert ev.metrics == {"side_distance": pytest.approx(d)}
    if h == 0.0:
        np.testing.assert_array_equal(ev.gradient, np.zeros(6))


def test_gradient_points_across_the_plane(ctx):
    cost = KeepSide(ScenePoint("a"), ScenePoint("b"), "left", margin=0.5)
    T_wc = _camera_at([0.3, -1.0, 1.0])
    g = cost.evaluate(ctx(T_wc, _static_world())).gradient
    # descent -g in the world is +y (toward the left side), of size margin - d = 1.5
    np.testing.assert_allclose(T_wc[:3, :3] @ (-g[:3]), [0.0, 1.5, 0.0], atol=1e-14)
    np.testing.assert_array_equal(g[3:], np.zeros(3))


@pytest.mark.parametrize("side", ["left", "right"])
def test_gradient_matches_finite_differences(rng, make_random_pose, ctx, grad_fd, side):
    world = _moving_world(rng)
    cost = KeepSide(ScenePoint("a", "head"), ScenePoint("b"), side, margin=0.8)
    n_inside = 0
    for _ in range(40):
        T_wc = make_random_pose(rng, scale=2.0)
        t = float(rng.uniform(0.0, 5.0))
        ev = cost.evaluate(ctx(T_wc, world, t))
        d = ev.metrics["side_distance"]  # type: ignore[index]
        if abs(d - 0.8) < 1e-4:  # the barrier's edge: no second derivative there
            continue
        n_inside += d < 0.8
        np.testing.assert_allclose(ev.gradient, grad_fd(cost, T_wc, world, t), rtol=1e-6, atol=1e-8)
        np.testing.assert_array_equal(ev.gradient[3:], np.zeros(3))
    assert 5 < n_inside < 35  # both branches exercised


@pytest.mark.parametrize("side", ["left", "right"])
def test_rate_is_the_explicit_time_derivative(rng, make_random_pose, ctx, rate_fd, side):
    world = _moving_world(rng)
    cost = KeepSide(ScenePoint("a", "head"), ScenePoint("b"), side, margin=0.8)
    for _ in range(40):
        T_wc = make_random_pose(rng, scale=2.0)
        t = float(rng.uniform(0.01, 5.0))
        c = ctx(T_wc, world, t)
        d = cost.evaluate(c).metrics["side_distance"]  # type: ignore[index]
        if abs(d - 0.8) < 1e-3:
            continue
        np.testing.assert_allclose(
            cost.rate(c), rate_fd(cost, T_wc, world, t), rtol=1e-5, atol=1e-7
        )
    off = KeepSide(ScenePoint("a", "head"), ScenePoint("b"), side, 0.8, feedforward=0.0)
    np.testing.assert_array_equal(off.rate(ctx(make_random_pose(rng), world, 1.0)), np.zeros(6))


def test_vertical_line_defines_no_side(ctx):
    world = World({"a": _obj("a", [0.0, 0.0, 0.0]), "b": _obj("b", [0.0, 0.0, 2.0])})
    cost = KeepSide(ScenePoint("a"), ScenePoint("b"), "left")
    ev = cost.evaluate(ctx(_camera_at([1.0, 1.0, 1.0]), world))
    assert ev.value == 0.0
    np.testing.assert_array_equal(ev.gradient, np.zeros(6))
    assert math.isnan(ev.metrics["side_distance"])  # type: ignore[index]
    np.testing.assert_array_equal(cost.rate(ctx(_camera_at([1.0, 1.0, 1.0]), world)), np.zeros(6))


def test_rejects_bad_arguments():
    with pytest.raises(ValueError, match="side"):
        KeepSide(ScenePoint("a"), ScenePoint("b"), "up")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="margin"):
        KeepSide(ScenePoint("a"), ScenePoint("b"), "left", margin=-1.0)


def test_scene_point_parse_and_motion(rng):
    world = _moving_world(rng)
    assert ScenePoint.parse("a.head") == ScenePoint("a", "head")
    assert ScenePoint.parse("b") == ScenePoint("b", None)
    p, v = ScenePoint("a", "head").motion(world, 1.0)
    np.testing.assert_allclose(p, world.anchor("a", "head", 1.0))
    np.testing.assert_allclose(v, world.twist("a", 1.0)[:3])


@pytest.mark.parametrize("side", ["left", "right"])
def test_side_rate_matches_finite_differences(rng, make_random_pose, ctx, side):
    """d_dot = J v + c of the qp damper against (d(t + h) - d(t - h)) / 2h along a twist,
    the line moving."""
    from shotkit.geometry import se3

    world = _moving_world(rng)
    cost = KeepSide(ScenePoint("a", "head"), ScenePoint("b"), side, margin=0.8)
    h = 1e-6
    for _ in range(30):
        T_wc = make_random_pose(rng, scale=2.0)
        t = float(rng.uniform(0.01, 5.0))
        v = rng.normal(size=6)
        got = cost.side_rate(ctx(T_wc, world, t))
        assert got is not None
        d, J, c = got

        def side_at(T: np.ndarray, tw: np.ndarray, t0: float, dt: float) -> float:
            moved = ctx(T @ se3.exp(tw * dt), world, t0 + dt)
            return cost.side_rate(moved)[0]  # type: ignore[index]

        fd = (side_at(T_wc, v, t, h) - side_at(T_wc, v, t, -h)) / (2 * h)
        assert J @ v + c == pytest.approx(fd, rel=1e-5, abs=1e-6)
        assert d == pytest.approx(cost.evaluate(ctx(T_wc, world, t)).metrics["side_distance"])  # type: ignore[index]


@pytest.mark.slow
def test_the_damper_row_holds_the_camera_on_its_side(tmp_path):
    """A strong pull across the line of interest: the projection law's barrier gives way
    and the camera crosses; under the qp solver the side's damper row holds it (d > 0)."""
    from pathlib import Path

    import yaml

    from shotkit.api import compile_shot, load_shot_data, simulate

    shots = Path(__file__).resolve().parents[2] / "shots"
    data = yaml.safe_load((shots / "external_view.yaml").read_text(encoding="utf-8"))
    pull = {"kind": "move_toward", "position": [2.4, 1.5, 1.7], "weight": 2.0}
    data["secondary"] = [pull]
    data["timing"]["duration"] = 4.0
    for bound in ("max_linear_accel", "max_angular_accel"):  # the damper alone holds it
        data["control"].pop(bound, None)
    out = {}
    for solver in ("projection", "qp"):
        data.setdefault("control", {})["solver"] = solver
        traj = simulate(compile_shot(load_shot_data(data, name=solver, base=shots)))
        out[solver] = traj.metrics["side_distance"]
    assert out["projection"].min() < 0.0  # the pull wins over the soft barrier
    assert out["qp"].min() > 0.0


def test_a_camera_started_across_the_line_is_brought_back_from_rest():
    """A newcomer's over-the-shoulder walk with ``side: left`` while the camera stands
    0.8 m on the right: the side's damper (a safety row, above the comfort rows) asked
    for the whole way back at once, a first step of 0.94 m/s. Now the camera is brought
    back as its jerk allows: from rest, within the motion limits, across in 1.5 s."""
    from shotkit.api import compile_shot, load_shot_data, simulate
    from shotkit.sim.motion import motion_metrics

    camera = {"fov": 50, "position": [-2.2, 2.8, 1.7], "look_at": [-3.0, 0.0, 1.4]}
    data = walking_pair_shot("wrong_side", camera, "left", 2.0, 0.01)
    traj = simulate(compile_shot(load_shot_data(data)))
    side = traj.metrics["side_distance"]
    assert side[0] < -0.5  # it starts across the line
    assert np.linalg.norm(traj.v[0, :3]) <= 0.05  # the first step from rest
    m = motion_metrics(traj)
    assert np.nanmax(m["acc_linear"]) <= 3.0 + 1e-6
    assert side[int(1.5 / 0.01)] >= -1e-6  # on its side by 1.5 s
