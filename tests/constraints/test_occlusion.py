"""Occlusion avoidance: image contacts against brute force, gradient against finite differences."""

from __future__ import annotations

import math

import numpy as np
import pydantic
import pytest
import trimesh
from scipy.spatial import ConvexHull

from shotkit.constraints.occlusion import (
    Z_NEAR,
    Bell,
    DepthGate,
    OcclusionAvoidance,
    build,
)
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.scene.motion import LinePath
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    MeshShape,
    PlaneShape,
    SceneObject,
    SphereShape,
    World,
)
from shotkit.shotfile.constraints import AvoidOcclusionsSpec
from shotkit.tasks.qp import FRAMING

TARGET = np.array([0.0, 0.0, 0.8])


def _ico(r):
    tm = trimesh.creation.icosphere(subdivisions=1, radius=r)
    return MeshShape("ico", np.asarray(tm.vertices), np.asarray(tm.faces))


SHAPES = [
    BoxShape(np.array([0.5, 0.3, 0.9])),
    CylinderShape(0.2, 1.0),
    SphereShape(0.3),
    PlaneShape(np.array([0.8, 0.5])),
    _ico(0.3),
]


def _world(occluders, target_motion=None):
    objs = {
        "hero": SceneObject(
            "hero", SphereShape(0.15), pose_from(np.eye(3), TARGET), motion=target_motion
        ),
        "floor": SceneObject("floor", PlaneShape(np.array([30.0, 30.0])), np.eye(4)),
    }
    for i, (shape, T, motion) in enumerate(occluders):
        objs[f"occ{i}"] = SceneObject(f"occ{i}", shape, T, motion=motion)
    return World(objs)


def _random_occluded_scene(rng, n=3):
    """A camera looking at the target with ``n`` occluders scattered near the line of sight."""
    eye = TARGET + np.r_[rng.uniform(-3.0, 3.0), -rng.uniform(2.5, 4.0), rng.uniform(-0.3, 1.2)]
    T_wc = look_at(eye, TARGET + rng.normal(scale=0.05, size=3))
    occ = []
    for i in range(n):
        s = rng.uniform(0.25, 0.8)  # fraction of the way from the camera to the target
        p = eye + s * (TARGET - eye) + rng.normal(scale=0.35, size=3)
        R = se3.so3_exp(rng.normal(size=3))
        motion = LinePath(p, rng.normal(size=3), 0.3) if i == 1 else None
        occ.append((SHAPES[int(rng.integers(len(SHAPES)))], pose_from(R, p), motion))
    return _world(occ), T_wc


def _brute_contact(shape, T_wo, T_wc, p):
    """Closest point of the projected polytope (scipy hull) to p, and whether p is inside."""
    poly = shape.polytope()
    Pw = poly.vertices @ T_wo[:3, :3].T + T_wo[:3, 3]
    Pc = (Pw - T_wc[:3, 3]) @ T_wc[:3, :3]
    assert Pc[:, 2].min() > Z_NEAR
    xy = Pc[:, :2] / Pc[:, 2:3]
    hull = ConvexHull(xy)
    inside = bool(np.all(hull.equations[:, :2] @ p + hull.equations[:, 2] <= 0.0))
    best, bd = None, np.inf
    ring = hull.vertices
    for a, b in zip(ring, np.roll(ring, -1), strict=True):
        A, B = xy[a], xy[b]
        u = np.clip((p - A) @ (B - A) / ((B - A) @ (B - A)), 0.0, 1.0)
        O = A + u * (B - A)
        if np.linalg.norm(p - O) < bd:
            best, bd = O, float(np.linalg.norm(p - O))
    return best, bd, inside


def test_image_contacts_match_brute_force(rng):
    checked = inside_seen = 0
    for _ in range(60):
        world, T_wc = _random_occluded_scene(rng, n=2)
        cost = OcclusionAvoidance(world, ["hero"], gate=DepthGate(behind=True))
        P_c = (TARGET - T_wc[:3, 3]) @ T_wc[:3, :3]
        p = P_c[:2] / P_c[2]
        c = cost.images.contacts(T_wc, 0.0, P_c, world)
        if c is None:
            continue
        for k, i in enumerate(c.occluder):
            name = cost.occluders[i]
            T_wo = world.pose(name, 0.0)
            Pc = (T_wo[:3, 3] - T_wc[:3, 3]) @ T_wc[:3, :3]
            if Pc[2] < 1.5:  # keep every vertex in front for the reference
                continue
            O, d, inside = _brute_contact(world.obj(name).shape, T_wo, T_wc, p)
            assert bool(c.inside[k]) == inside
            assert abs(c.dist[k]) == pytest.approx(d, abs=1e-10)
            np.testing.assert_allclose(c.O[k], O, atol=1e-9)
            assert c.Z_O[k] > 0
            checked += 1
            inside_seen += inside
    assert checked >= 40 and inside_seen >= 5


def _fd(cost, T_wc, world, cx, t, eps):
    return cx.fd_gradient(cost, T_wc, world, t, eps=eps)


def test_gradient_matches_finite_differences(rng, cx):
    """Random poses where the closest point lies on an edge, at a vertex, or inside.

    Where the closest point jumps from one edge to another within the finite-difference
    step, ``h`` has a kink and no gradient: such poses are recognised (two steps
    disagree) and skipped; they must stay rare.
    """
    checked = skipped = inside_seen = gated = at_vertex = on_edge = 0
    for k in range(150):
        world, T_wc = _random_occluded_scene(rng)
        cost = OcclusionAvoidance(world, ["hero"], bell=Bell(beta=12.0), gate=DepthGate(margin=0.5))
        t = 0.1 * k
        ev = cost.evaluate(cx.ctx(T_wc, world, t))
        if ev.value == 0.0:
            continue
        fd1 = _fd(cost, T_wc, world, cx, t, 1e-6)
        fd2 = _fd(cost, T_wc, world, cx, t, 2.5e-7)
        scale = max(1e-3, float(np.abs(fd1).max()))
        if np.abs(fd1 - fd2).max() > 1e-4 * scale:
            skipped += 1
            continue
        np.testing.assert_allclose(ev.gradient, fd1, rtol=0, atol=1e-5 * scale)
        checked += 1
        inside_seen += ev.metrics["occluded"] > 0
        P_c = (world.pose("hero", t)[:3, 3] - T_wc[:3, 3]) @ T_wc[:3, :3]
        c = cost.images.contacts(T_wc, t, P_c, world)
        gated += bool(np.any((c.gate > 0) & (c.gate < 1)))
        for i, O in zip(c.occluder, c.O, strict=True):  # closest point: a vertex or an edge?
            name = cost.occluders[i]
            T_wo = world.pose(name, t)
            Pw = cost.images.polytopes[i].vertices @ T_wo[:3, :3].T + T_wo[:3, 3]
            Pc = (Pw - T_wc[:3, 3]) @ T_wc[:3, :3]
            front = Pc[:, 2] > Z_NEAR
            xy = Pc[front, :2] / Pc[front, 2:3]
            at_vertex += bool(np.min(np.linalg.norm(xy - O, axis=1)) < 1e-9)
            on_edge += bool(np.min(np.linalg.norm(xy - O, axis=1)) >= 1e-9)
    print(f"checked {checked} skipped {skipped} inside {inside_seen} gated {gated}", end=" ")
    print(f"vertex {at_vertex} edge {on_edge}")
    assert checked >= 60 and at_vertex >= 10 and on_edge >= 60
    assert skipped <= 0.1 * (checked + skipped)
    assert inside_seen >= 10 and gated >= 5


def test_occluder_behind_the_target_causes_no_reaction(cx):
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    box = BoxShape(np.array([0.6, 0.3, 0.6]))
    behind = _world([(box, pose_from(np.eye(3), [0.1, 1.5, 0.8]), None)])
    ev = OcclusionAvoidance(behind, ["hero"]).evaluate(cx.ctx(T_wc, behind))
    assert ev.value == 0.0 and not ev.gradient.any() and ev.metrics["occluded"] == 0.0
    # the same box on the near side reacts and is reported
    front = _world([(box, pose_from(np.eye(3), [0.1, -1.5, 0.8]), None)])
    ev = OcclusionAvoidance(front, ["hero"]).evaluate(cx.ctx(T_wc, front))
    assert ev.value > 0.0 and ev.metrics["occluded"] == 1.0
    assert ev.metrics["occlusion_margin"] < 0.0
    # with behind=True the far box counts too (it covers the target's image point)
    ev = OcclusionAvoidance(behind, ["hero"], gate=DepthGate(behind=True)).evaluate(
        cx.ctx(T_wc, behind)
    )
    assert ev.value > 0.0


def test_descent_uncovers_the_target(cx):
    """From an occluded view, steps down the gradient move P out of the occluder's image,
    and a sideways translation does it: the depths of P and O differ."""
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    box = BoxShape(np.array([0.4, 0.2, 0.8]))
    world = _world([(box, pose_from(np.eye(3), [0.05, -2.0, 0.8]), None)])
    cost = OcclusionAvoidance(world, ["hero"], bell=Bell(beta=20.0))
    m0 = cost.evaluate(cx.ctx(T_wc, world)).metrics["occlusion_margin"]
    assert m0 < 0
    g = cost.evaluate(cx.ctx(T_wc, world)).gradient
    assert abs(g[0]) > 10 * abs(g[1])  # mostly a sideways translation (and a pan)
    h0 = cost.evaluate(cx.ctx(T_wc, world)).value
    T = T_wc.copy()
    for _ in range(300):
        ev = cost.evaluate(cx.ctx(T, world))
        v = np.zeros(6)
        v[:3] = -ev.gradient[:3]  # translate only (the primary task would hold the target)
        T = T @ se3.exp(0.05 * v / max(1.0, np.linalg.norm(v)))
    ev = cost.evaluate(cx.ctx(T, world))
    assert ev.value < h0 and ev.metrics["occluded"] == 0.0
    assert ev.metrics["occlusion_margin"] > 0.0


def test_moving_occluder_and_target_are_placed_at_t(cx):
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    box = BoxShape(np.array([0.3, 0.3, 0.3]))
    # crosses the line of sight at y = -2 at t = 2 s (off-centre: no tie between edges)
    start = np.array([-2.03, -2.0, 0.85])
    moving = LinePath(start, np.array([1.0, 0.0, 0.0]), 1.0)
    world = _world([(box, pose_from(np.eye(3), start), moving)])
    cost = OcclusionAvoidance(world, ["hero"])
    assert cost.evaluate(cx.ctx(T_wc, world, 0.0)).value == 0.0
    ev = cost.evaluate(cx.ctx(T_wc, world, 2.0))
    assert ev.metrics["occluded"] == 1.0
    np.testing.assert_allclose(
        ev.gradient, cx.fd_gradient(cost, T_wc, world, 2.0), atol=1e-5 * np.abs(ev.gradient).max()
    )


def test_value_is_the_paper_formula_outside(cx):
    """With inner = 0 and a negligible cut-off, h = alpha/2 exp(-beta d^2)."""
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    box = BoxShape(np.array([0.2, 0.2, 0.2]))
    world = _world([(box, pose_from(np.eye(3), [0.5, -2.0, 0.8]), None)])
    cost = OcclusionAvoidance(
        world, ["hero"], bell=Bell(alpha=2.0, beta=10.0, inner=0.0, cutoff=1e-9)
    )
    ev = cost.evaluate(cx.ctx(T_wc, world))
    # the box spans depths 1.9 to 2.1 and x >= 0.4 m: its far edge is nearest, 0.4/2.1
    d = 0.4 / 2.1
    assert ev.metrics["occlusion_margin"] == pytest.approx(d, rel=1e-12)
    assert ev.value == pytest.approx(math.exp(-10.0 * d * d), rel=1e-6)


def test_camera_inside_an_occluder_is_skipped(cx):
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    big = BoxShape(np.array([2.0, 2.0, 2.0]))
    world = _world([(big, pose_from(np.eye(3), [0.0, -4.0, 0.8]), None)])
    ev = OcclusionAvoidance(world, ["hero"]).evaluate(cx.ctx(T_wc, world))
    assert ev.value == 0.0


def test_straddling_occluder_is_clipped(cx, rng):
    """An occluder crossing the camera plane: its front part counts, the gradient is sound."""
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    wall = BoxShape(np.array([0.2, 3.0, 0.6]))  # from behind the camera to y = -2.5
    world = _world([(wall, pose_from(np.eye(3), [0.25, -4.0, 0.8]), None)])
    cost = OcclusionAvoidance(world, ["hero"], bell=Bell(beta=5.0))
    ev = cost.evaluate(cx.ctx(T_wc, world))
    assert ev.value > 0.0 and np.all(np.isfinite(ev.gradient))
    fd = cx.fd_gradient(cost, T_wc, world)
    np.testing.assert_allclose(ev.gradient, fd, atol=1e-5 * np.abs(fd).max())


def test_spec_and_build():
    world, _ = _random_occluded_scene(np.random.default_rng(0))
    spec = AvoidOcclusionsSpec.model_validate(
        {"kind": "avoid_occlusions", "targets": ["hero"], "beta": 40}
    )
    cost = build(spec, world)
    assert cost.name == "avoid_occlusions" and cost.beta == 40.0
    assert cost.occluders == ("occ0", "occ1", "occ2")  # not the target, not the floor
    spec = AvoidOcclusionsSpec.model_validate(
        {"kind": "avoid_occlusions", "targets": ["hero"], "occluders": ["occ2"], "name": "oc"}
    )
    assert build(spec, world).occluders == ("occ2",)
    with pytest.raises(ValueError, match="unknown object"):
        build(
            AvoidOcclusionsSpec.model_validate({"kind": "avoid_occlusions", "targets": ["zz"]}),
            world,
        )
    with pytest.raises(pydantic.ValidationError):
        AvoidOcclusionsSpec.model_validate({"kind": "avoid_occlusions", "targets": []})


def test_attached_occluder_follows_its_parent(cx):
    cart = SceneObject(
        "cart",
        BoxShape(np.array([0.4, 0.4, 0.2])),
        pose_from(np.eye(3), [-2.0, -2.0, 0.1]),
        motion=LinePath(np.array([-2.0, -2.0, 0.1]), np.array([1.0, 0.0, 0.0]), 1.0),
    )
    sign = SceneObject(
        "sign",
        BoxShape(np.array([0.3, 0.05, 0.3])),
        pose_from(np.eye(3), [0, 0, 0.72]),
        attached_to="cart",
    )
    world = World({**_world([]).objects, "cart": cart, "sign": sign})
    cost = OcclusionAvoidance(world, ["hero"], ["sign"])
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    assert cost.evaluate(cx.ctx(T_wc, world, 0.0)).metrics["occluded"] == 0.0
    ev = cost.evaluate(cx.ctx(T_wc, world, 2.05))  # the sign passes in front of the target
    assert ev.metrics["occluded"] == 1.0
    fd = cx.fd_gradient(cost, T_wc, world, 2.05)
    np.testing.assert_allclose(ev.gradient, fd, atol=1e-5 * np.abs(fd).max())


# ----------------------------------------------------------------------------- line of sight


def _delta(cost, T_wc, t, world):
    """Signed image distance (normalized units) of the one occluder to the target."""
    P_c = T_wc[:3, :3].T @ (world.pose("hero", t)[:3, 3] - T_wc[:3, 3])
    c = cost.images.contacts(T_wc, t, P_c, world)
    assert c is not None and c.occluder.size == 1
    return float(c.dist[0])


@pytest.mark.parametrize("moving", [False, True])
def test_line_of_sight_rows_are_the_image_distance_rate(moving, rng, cx):
    """Each damper row is d(delta)/dt = J v + drift (target and occluder moving, the
    camera still): against central differences of the measured image distance along
    random twists, at a pose where the occluder is near the target's image."""
    safety, reach, speed = 0.02, 0.3, 1.5
    box = BoxShape(np.array([0.3, 0.3, 0.3]))
    start = np.array([-0.35, -2.0, 0.85])
    occ = LinePath(start, np.array([1.0, 0.2, 0.1]), 0.6) if moving else None
    hero = LinePath(TARGET, np.array([0.3, 0.0, 1.0]), 0.4) if moving else None
    world = _world([(box, pose_from(np.eye(3), start), occ)], target_motion=hero)
    cost = OcclusionAvoidance(world, ["hero"], bell=Bell(beta=20.0), damper=(safety, reach, speed))
    T_wc = look_at([0.1, -4.0, 0.9], TARGET)
    t, h = 0.1, 1e-6
    d = _delta(cost, T_wc, t, world)
    assert safety < d < reach
    q = cost.inequalities(cx.ctx(T_wc, world, t))
    assert q.G.shape == (1, 6)
    assert q.category == FRAMING  # gives way last under safety_first
    bound = speed * (d - safety) / (reach - safety)
    drift = float(q.upper[0]) - bound
    for _ in range(4):
        v = rng.normal(size=6) * np.r_[0.5, 0.5, 0.5, 0.2, 0.2, 0.2]
        fd = (
            _delta(cost, T_wc @ se3.exp(v * h), t + h, world)
            - _delta(cost, T_wc @ se3.exp(-v * h), t - h, world)
        ) / (2.0 * h)
        assert -float(q.G[0] @ v) + drift == pytest.approx(fd, rel=1e-5, abs=1e-7)
    if not moving:
        assert drift == 0.0


def test_line_of_sight_rows_only_near_and_in_front(cx):
    box = BoxShape(np.array([0.3, 0.3, 0.3]))
    T_wc = look_at([0.0, -4.0, 0.8], TARGET)
    far = _world([(box, pose_from(np.eye(3), [-1.2, -2.0, 0.8]), None)])
    behind = _world([(box, pose_from(np.eye(3), [0.25, 2.0, 0.8]), None)])
    for world in (far, behind):
        cost = OcclusionAvoidance(world, ["hero"], bell=Bell(beta=20.0), damper=(0.02, 0.2, 1.0))
        assert cost.inequalities(cx.ctx(T_wc, world)).G.shape == (0, 6)
    plain = OcclusionAvoidance(far, ["hero"], bell=Bell(beta=20.0))
    assert plain.inequalities(cx.ctx(T_wc, far)).G.shape == (0, 6)
    with pytest.raises(ValueError, match="beyond the cost's image reach"):
        OcclusionAvoidance(far, ["hero"], bell=Bell(beta=20.0), damper=(0.02, 5.0, 1.0))
    with pytest.raises(ValueError, match="safety"):
        OcclusionAvoidance(far, ["hero"], bell=Bell(beta=20.0), damper=(0.3, 0.2, 1.0))
    with pytest.raises(pydantic.ValidationError, match="safety must be smaller than reach"):
        AvoidOcclusionsSpec.model_validate(
            {
                "kind": "avoid_occlusions",
                "targets": ["hero"],
                "line_of_sight": {"safety": 0.3, "reach": 0.2},
            }
        )


def _crossing_shot(damper: bool, speed: float) -> dict:
    """A crate crossing between the camera and a ball the camera keeps centred."""
    sec = {"kind": "avoid_occlusions", "targets": ["hero"], "beta": 20.0, "weight": 0.05}
    if damper:
        sec["line_of_sight"] = {"safety": 0.05, "reach": 0.25, "speed": 1.0}
    crate = {"kind": "line", "direction": [1, 0, 0], "speed": speed}
    return {
        "name": "crossing",
        "scene": {
            "objects": [
                {"name": "hero", "shape": {"kind": "sphere", "radius": 0.15},
                 "pose": {"position": [0, 0, 1.0]}},
                {"name": "crate", "shape": {"kind": "box", "size": [0.5, 0.5, 0.5]},
                 "pose": {"position": [-1.5, -2.0, 1.0]}, "motion": crate},
            ]
        },
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, -4, 1.0],
                   "look_at": [0, 0, 1.0]},
        "timing": {"duration": 8.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "hero", "desired": {"normalized": [[0.0, 0.0]]}}],
        "control": {"gain": 2.0, "solver": "qp", "max_linear": 2.0, "max_angular": 90,
                    "max_linear_accel": 3.0, "max_angular_accel": 180},
        "secondary": [sec],
    }  # fmt: skip


def test_line_of_sight_damper_keeps_a_crossing_crate_off_the_target():
    """Closed loop, solver qp: a crate crossing the line of sight at 0.4 m/s hides the ball
    for 62 steps under the soft cost alone (weight 0.05); with the damper (safety 0.05)
    the ball's image stays at least 0.05 from the crate's on every step, smoothly. A crate
    too fast for the acceleration bounds (1 m/s) makes the rows infeasible: they take
    slack and the run stays finite."""
    from shotkit.api import compile_shot, load_shot_data, simulate
    from shotkit.sim.motion import motion_summary

    def run(damper, speed):
        return simulate(compile_shot(load_shot_data(_crossing_shot(damper, speed))))

    soft = run(False, 0.4)
    assert np.nansum(soft.metrics["occluded"]) > 30
    hard = run(True, 0.4)
    assert np.nansum(hard.metrics["occluded"]) == 0
    assert np.nanmin(hard.metrics["occlusion_margin"]) >= 0.05 - 1e-3
    m = motion_summary(hard)
    assert m["chatter"]["per_s"] == 0.0
    assert m["zigzag"]["linear"] == m["zigzag"]["angular"] == 0
    assert m["acc_linear"]["max"] <= 3.0
    fast = run(True, 1.0)
    assert np.nanmax(fast.metrics["qp_slack"]) > 0.0 and np.all(np.isfinite(fast.v))


def test_line_of_sight_is_a_braking_curve_under_the_jerk_bound():
    """Under the cinematic profile's jerk bound the line-of-sight row is an image-space
    braking curve: the crossing crate is kept off the ball with nothing giving way (the
    linear damper gave way on steps 133-150 and 172-193, slack 5.15)."""
    from shotkit.api import compile_shot, load_shot_data, simulate

    hard = simulate(compile_shot(load_shot_data(_crossing_shot(True, 0.4))))
    assert np.all(hard.metrics["qp_gave_way"] == 0)
    assert np.nanmax(hard.metrics["qp_slack"]) == 0.0
    assert np.nanmin(hard.metrics["occlusion_margin"]) >= 0.05 - 1e-3
