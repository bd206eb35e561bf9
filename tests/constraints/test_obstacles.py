"""Obstacle avoidance: value (paper eq. 10), gradient against finite differences, cut-off."""

from __future__ import annotations

import numpy as np
import pydantic
import pytest
import trimesh

from shotkit.constraints.closest import closest_point
from shotkit.constraints.common import select_objects
from shotkit.constraints.obstacles import (
    ObstacleAvoidance,
    _cross,
    barrier,
    build,
)
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.scene.motion import CirclePath, LinePath
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    MeshShape,
    PlaneShape,
    SceneObject,
    SphereShape,
    World,
)
from shotkit.shotfile.constraints import AvoidObstaclesSpec


def _scene(rng, n=9, mesh=True):
    objs = {
        "target": SceneObject("target", SphereShape(0.2), pose_from(np.eye(3), [0, 0, 0.5])),
        "floor": SceneObject("floor", PlaneShape(np.array([20.0, 20.0])), np.eye(4)),
    }
    shapes = [
        BoxShape(np.array([0.6, 0.3, 0.8])),
        SphereShape(0.3),
        CylinderShape(0.15, 1.2),
        PlaneShape(np.array([1.0, 0.6])),
    ]
    for i in range(n):
        p = np.r_[rng.uniform(-2.5, 2.5, 2), rng.uniform(0.3, 1.8)]
        T = pose_from(se3.so3_exp(rng.normal(size=3)), p)
        motion = None
        if i % 3 == 1:
            motion = LinePath(p, rng.normal(size=3), 0.4)
        elif i % 3 == 2 and i > 4:
            motion = CirclePath(p - [0.5, 0, 0], 0.5, 0.3)
        objs[f"o{i}"] = SceneObject(f"o{i}", shapes[i % 4], T, motion=motion)
    if mesh:
        tm = trimesh.creation.icosphere(subdivisions=2, radius=0.35)
        shape = MeshShape("ico", np.asarray(tm.vertices), np.asarray(tm.faces))
        objs["rock"] = SceneObject("rock", shape, pose_from(np.eye(3), [1.0, -1.0, 0.4]))
    return World(objs)


def _random_camera(rng):
    eye = np.r_[rng.uniform(-3, 3, 2), rng.uniform(0.3, 2.0)]
    return look_at(eye, np.array([0.0, 0.0, 0.5]) + rng.normal(scale=0.2, size=3))


@pytest.mark.parametrize("influence", [None, 0.8])
def test_gradient_matches_finite_differences(rng, cx, influence):
    world = _scene(rng)
    cost = ObstacleAvoidance(world, exclude=["target"], influence=influence)
    assert "floor" not in cost.obstacles and "target" not in cost.obstacles
    checked = 0
    for k in range(40):
        T_wc = _random_camera(rng)
        t = 0.37 * k
        ev = cost.evaluate(cx.ctx(T_wc, world, t))
        if ev.metrics["clearance"] < 0.05:
            continue  # inside or touching: checked separately
        fd = cx.fd_gradient(cost, T_wc, world, t)
        scale = max(1.0, float(np.abs(ev.gradient).max()))
        np.testing.assert_allclose(ev.gradient, fd, rtol=1e-5, atol=1e-6 * scale)
        np.testing.assert_array_equal(ev.gradient[3:], 0.0)
        checked += int(np.any(ev.gradient != 0.0))
    assert checked >= 20


def test_value_is_the_paper_sum_and_clearance_the_nearest(rng, cx):
    world = _scene(rng, mesh=True)
    cost = ObstacleAvoidance(world, exclude=["target"])
    for k in range(10):
        T_wc = _random_camera(rng)
        t = 0.5 * k
        C = T_wc[:3, 3]
        d = np.array(
            [
                closest_point(world.obj(n).shape, world.pose(n, t), C).distance[0]
                for n in cost.obstacles
            ]
        )
        if d.min() < 0.05:
            continue
        ev = cost.evaluate(cx.ctx(T_wc, world, t))
        assert ev.value == pytest.approx(float(np.sum(0.5 / d**2)), rel=1e-12)
        assert ev.metrics["clearance"] == pytest.approx(float(d.min()), abs=1e-12)


def test_barrier_is_c1_at_the_influence_distance_and_linear_at_contact():
    rho, dc = 0.8, 0.01
    f, s = barrier(np.array([rho - 1e-7, rho, rho + 1e-7, 2.0]), rho, dc)
    assert f[0] == pytest.approx(0.0, abs=1e-12) and f[1:].tolist() == [0.0, 0.0, 0.0]
    assert s[0] == pytest.approx(0.0, abs=1e-5) and s[1] == 0.0
    d = np.linspace(0.02, rho - 0.01, 200)
    f, s = barrier(d, rho, dc)
    assert np.all(f > 0) and np.all(np.diff(f) < 0) and np.all(s < 0)
    h = 1e-7
    fd = (barrier(d + h, rho, dc)[0] - barrier(d - h, rho, dc)[0]) / (2 * h)
    np.testing.assert_allclose(s, fd, rtol=1e-6)
    # below contact and inside: linear continuation, same slope as at contact
    f, s = barrier(np.array([dc, 0.0, -0.1]), None, dc)
    np.testing.assert_allclose(s, -1.0 / dc**3, rtol=1e-12)
    assert f[1] == pytest.approx(f[0] - s[0] * dc)
    assert f[2] > f[1] > f[0]


def test_inside_an_obstacle_the_descent_pushes_out(cx):
    box = SceneObject("box", BoxShape(np.array([2.0, 2.0, 2.0])), np.eye(4))
    world = World({"box": box})
    cost = ObstacleAvoidance(world)
    # camera inside the box, 0.2 m from the +x face, looking along world +y
    T_wc = look_at([0.8, 0.0, 0.0], [0.8, 5.0, 0.0])
    ev = cost.evaluate(cx.ctx(T_wc, world))
    assert ev.metrics["clearance"] == pytest.approx(-0.2)
    step_world = T_wc[:3, :3] @ (-ev.gradient[:3])
    assert step_world[0] > 0 and abs(step_world[1]) < 1e-9 and abs(step_world[2]) < 1e-9
    np.testing.assert_allclose(ev.gradient, cx.fd_gradient(cost, T_wc, world), rtol=1e-5)


def test_moving_obstacle_is_placed_at_t(cx):
    ball = SceneObject(
        "ball",
        SphereShape(0.5),
        pose_from(np.eye(3), [0.0, 0.0, 0.0]),
        motion=LinePath(np.zeros(3), np.array([1.0, 0.0, 0.0]), 1.0),
    )
    world = World({"ball": ball})
    cost = ObstacleAvoidance(world)
    T_wc = look_at([3.0, -2.0, 0.0], [3.0, 0.0, 0.0])
    assert cost.evaluate(cx.ctx(T_wc, world, 0.0)).metrics["clearance"] == pytest.approx(
        np.hypot(3.0, 2.0) - 0.5
    )
    assert cost.evaluate(cx.ctx(T_wc, world, 3.0)).metrics["clearance"] == pytest.approx(1.5)


def test_influence_ignores_far_obstacles(rng, cx):
    world = _scene(rng)
    near = ObstacleAvoidance(world, exclude=["target"], influence=0.5)
    T_wc = look_at([8.0, 8.0, 1.0], [0.0, 0.0, 0.5])  # far from everything
    ev = near.evaluate(cx.ctx(T_wc, world))
    assert ev.value == 0.0 and not ev.gradient.any()
    assert ev.metrics["clearance"] > 5.0


def test_default_selection_and_spec(rng):
    world = _scene(rng, n=4, mesh=False)
    objs = dict(world.objects)
    objs["ghost"] = SceneObject("ghost", SphereShape(0.1), np.eye(4), visible=False)
    objs["lane"] = SceneObject(
        "lane", BoxShape(np.array([5.0, 1.0, 0.02])), pose_from(np.eye(3), [0, 0, 0.01])
    )
    world = World(objs)
    assert select_objects(world, None, ["target"]) == ("o0", "o1", "o2", "o3")
    assert select_objects(world, ["lane", "o1"]) == ("lane", "o1")
    with pytest.raises(ValueError, match="unknown object 'nope'"):
        select_objects(world, ["nope"])

    spec = AvoidObstaclesSpec.model_validate({"kind": "avoid_obstacles", "influence": 1.5})
    cost = build(spec, world, task_objects=["target"])
    assert cost.name == "avoid_obstacles" and cost.influence == 1.5
    assert cost.obstacles == ("o0", "o1", "o2", "o3")
    spec = AvoidObstaclesSpec.model_validate(
        {"kind": "avoid_obstacles", "name": "walls", "obstacles": ["o2"], "weight": 3.0}
    )
    assert build(spec, world).obstacles == ("o2",) and build(spec, world).name == "walls"
    with pytest.raises(pydantic.ValidationError):
        AvoidObstaclesSpec.model_validate({"kind": "avoid_obstacles", "radius": 1.0})
    with pytest.raises(pydantic.ValidationError):
        AvoidObstaclesSpec.model_validate(
            {"kind": "avoid_obstacles", "influence": 0.005, "contact": 0.01}
        )


def test_attached_objects_follow_their_parent(cx):
    """An object attached to a moving parent is placed through World.pose (composed)."""
    cart = SceneObject(
        "cart",
        BoxShape(np.array([0.4, 0.4, 0.2])),
        pose_from(np.eye(3), [0.0, 0.0, 0.1]),
        motion=LinePath(np.array([0.0, 0.0, 0.1]), np.array([1.0, 0.0, 0.0]), 1.0),
    )
    pole = SceneObject(
        "pole",
        CylinderShape(0.05, 1.0),
        pose_from(np.eye(3), [0.0, 0.0, 0.6]),  # in the cart's frame
        attached_to="cart",
    )
    world = World({"cart": cart, "pole": pole})
    cost = ObstacleAvoidance(world, ["pole"])
    T_wc = look_at([2.0, -1.0, 0.7], [2.0, 5.0, 0.7])
    # at t = 2 s the pole stands at x = 2, 1 m in front of the camera
    ev = cost.evaluate(cx.ctx(T_wc, world, 2.0))
    assert ev.metrics["clearance"] == pytest.approx(0.95)
    np.testing.assert_allclose(ev.gradient, cx.fd_gradient(cost, T_wc, world, 2.0), rtol=1e-6)


def test_damper_rows_match_finite_differences_of_the_distance(rng, cx):
    """``d_dot = J v + c`` (qp velocity damper) against ``(d(t + h) - d(t - h)) / 2h`` along
    a random twist, moving obstacles included (their motion is the ``c`` part)."""
    world = _scene(rng)
    cost = ObstacleAvoidance(world, exclude=["target"], influence=1.5)
    h = 1e-6
    checked = 0
    for k in range(40):
        T_wc = _random_camera(rng)
        t = 0.37 * k + 0.1  # off t = 0, where the motions start (a kink in time)
        v = rng.normal(size=6)
        d, J, c = cost.distance_rates(cx.ctx(T_wc, world, t))
        if not d.size or d.min() < 0.05:
            continue
        near = [n for n in cost.obstacles if _dist(world, n, T_wc, t) < cost.reach]
        dp = np.array([_dist(world, n, T_wc @ se3.exp(h * v), t + h) for n in near])
        dm = np.array([_dist(world, n, T_wc @ se3.exp(-h * v), t - h) for n in near])
        np.testing.assert_allclose(J @ v + c, (dp - dm) / (2 * h), atol=1e-6)
        np.testing.assert_array_equal(J[:, 3:], 0.0)
        rows = cost.inequalities(cx.ctx(T_wc, world, t))
        np.testing.assert_array_equal(rows.G, -J)
        expect = cost.damper_speed * (d - cost.safety) / (cost.reach - cost.safety) + c
        np.testing.assert_allclose(rows.upper, expect, rtol=1e-15)
        checked += d.size
    assert checked >= 20


def _dist(world, name, T_wc, t):
    return float(closest_point(world.obj(name).shape, world.pose(name, t), T_wc[:3, 3]).distance[0])


def test_damper_distances_are_ordered_as_the_obstacles(rng, cx):
    world = _scene(rng)
    cost = ObstacleAvoidance(world, exclude=["target"], influence=1.5)
    with pytest.raises(ValueError, match="safety"):
        ObstacleAvoidance(world, exclude=["target"], influence=0.5, safety=0.5)
    T_wc = _random_camera(rng)
    d, _, _ = cost.distance_rates(cx.ctx(T_wc, world, 0.0))
    expect = sorted(_dist(world, n, T_wc, 0.0) for n in cost.obstacles)
    expect = [x for x in expect if x < cost.reach]
    np.testing.assert_allclose(sorted(d), expect, atol=1e-12)


def _damper_rates_unshared(cost, ctx):
    """``distance_rates`` as it was before the query was shared: its own closest pass."""
    C = ctx.T_wc[:3, 3]
    res, _ = cost.shapes.closest(C, ctx.t, ctx.world, cull=cost.reach)
    near = np.flatnonzero(res.distance < cost.reach)
    n_w = res.normal[near]
    J = np.zeros((near.size, 6))
    J[:, :3] = n_w @ ctx.T_wc[:3, :3]
    c = np.zeros(near.size)
    for k in cost._moving:
        hit = np.flatnonzero(near == k)
        if hit.size:
            xi = ctx.world.twist(cost.obstacles[k], ctx.t)
            vel = xi[:3] + np.cross(xi[3:], res.point[k])
            c[hit[0]] = -float(n_w[hit[0]] @ vel)
    return res.distance[near], J, c


def test_evaluate_and_dampers_share_one_query_with_the_same_bits(rng, cx, monkeypatch):
    """One closest-point query per step serves the cost and the qp dampers, and the rows
    are bit for bit those of a separate query."""
    from shotkit.constraints import obstacles as mod

    made = []
    real = mod.ShapeQuery

    def counting(*a, **k):
        made.append(1)
        return real(*a, **k)

    monkeypatch.setattr(mod, "ShapeQuery", counting)
    world = _scene(rng, n=12)
    cost = ObstacleAvoidance(world, exclude=["target"], influence=1.5)
    rows = 0
    for k in range(30):
        T_wc = _random_camera(rng)
        ctx = cx.ctx(T_wc, world, 0.29 * k)
        made.clear()
        ev = cost.evaluate(ctx)
        d, J, c = cost.distance_rates(ctx)
        q = cost.inequalities(ctx)
        assert len(made) == 1
        ref = _damper_rates_unshared(cost, cx.ctx(T_wc, world, 0.29 * k))
        for a, b in zip((d, J, c), ref, strict=True):
            assert a.tobytes() == b.tobytes()
        assert q.G.tobytes() == (-J).tobytes()
        alone = cost.evaluate(cx.ctx(T_wc, world, 0.29 * k))
        assert ev.value == alone.value and ev.gradient.tobytes() == alone.gradient.tobytes()
        rows += d.size
    assert rows >= 20


def test_cross_is_numpys_bit_for_bit(rng):
    vs = [rng.normal(size=3) for _ in range(50)]
    vs += [np.array([0.0, -0.0, 1.5]), np.array([-0.0, -0.0, -0.0]), np.zeros(3)]
    for a in vs:
        for b in vs[:10] + vs[-3:]:
            assert _cross(a.tolist(), b.tolist()).tobytes() == np.cross(a, b).tobytes()


@pytest.mark.parametrize("cylinders", [True, False])
def test_primitive_only_dampers_equal_a_separate_query_bit_for_bit(rng, cx, cylinders):
    """Without meshes the dampers read the query's rows directly (objects in the set's
    order when no cylinder reorders the rows, sorted back when one does)."""
    world = _scene(rng, n=12, mesh=False)
    if not cylinders:
        world = World(
            {n: o for n, o in world.objects.items() if not isinstance(o.shape, CylinderShape)}
        )
    cost = ObstacleAvoidance(world, exclude=["target"], influence=1.5)
    assert not cost.shapes._meshes and cost._sorted == (not cylinders)
    rows = 0
    for k in range(30):
        T_wc = _random_camera(rng)
        d, J, c = cost.distance_rates(cx.ctx(T_wc, world, 0.29 * k))
        ref = _damper_rates_unshared(cost, cx.ctx(T_wc, world, 0.29 * k))
        for a, b in zip((d, J, c), ref, strict=True):
            assert a.tobytes() == b.tobytes()
        rows += d.size
    assert rows >= 20


def test_barrier_between_contact_and_influence_is_barriers_bit_for_bit(rng):
    from shotkit.constraints.obstacles import _barrier_between

    for influence, contact in ((1.5, 0.01), (0.3, 0.05), (4.0, 0.2)):
        d = rng.uniform(contact, influence, 200)
        d[:2] = contact, np.nextafter(influence, 0.0)
        f, s = barrier(d, influence, contact)
        g, t = _barrier_between(d, influence)
        assert f.tobytes() == g.tobytes() and s.tobytes() == t.tobytes()
