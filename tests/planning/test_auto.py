"""``control.plan: auto``: when the compiler plans a guide by itself, and the generalised
guide targets (dialogue, group, occluders)."""

from __future__ import annotations

from typing import Any

import numpy as np

from shotkit.api import compile_shot, describe, load_shot_data
from shotkit.planning.follow import GuideFollowing
from shotkit.planning.guide import (
    DialogueTarget,
    GroupTarget,
    GuideOptions,
    OneTarget,
    clear_position_exists,
    plan_guide_for,
)
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, CylinderShape, SceneObject, World


def pose(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def person(name: str, x: float, y: float, motion: LinePath | None = None) -> SceneObject:
    return SceneObject(name, CylinderShape(0.2, 1.5), pose(x, y, 0.75), motion=motion)


def box(name: str, x: float, y: float, size: tuple[float, float, float], **kw: Any) -> SceneObject:
    return SceneObject(name, BoxShape(np.array(size)), pose(x, y, size[2] / 2), **kw)


def world(*objs: SceneObject) -> World:
    return World({o.name: o for o in objs})


def walk(speed: float = 0.5, duration: float | None = 4.0) -> LinePath:
    return LinePath(np.array([0.0, 0.0, 0.75]), np.array([1.0, 0.0, 0.0]), speed, 0.0, duration)


def shot(
    *,
    moving: bool = True,
    clutter: bool = True,
    control: dict[str, Any] | None = None,
    secondary: list[dict[str, Any]] | None = None,
) -> dict[str, Any]:
    """A walker going 2 m along +x, the camera 3 m behind her, a crate beside her path."""
    walker: dict[str, Any] = {
        "name": "walker",
        "shape": {"kind": "cylinder", "radius": 0.2, "height": 1.5},
        "pose": {"position": [0.0, 0.0, 0.75]},
    }
    if moving:
        walker["motion"] = {
            "kind": "line",
            "direction": [1.0, 0.0, 0.0],
            "speed": 0.5,
            "duration": 4.0,
        }
    objects = [walker]
    if clutter:
        objects.append(
            {
                "name": "crate",
                "shape": {"kind": "box", "size": [0.6, 0.6, 1.2]},
                "pose": {"position": [1.0, -1.5, 0.6]},
            }
        )
    else:  # far away: outside the region the camera may sweep
        objects.append(
            {
                "name": "crate",
                "shape": {"kind": "box", "size": [0.6, 0.6, 1.2]},
                "pose": {"position": [30.0, 30.0, 0.6]},
            }
        )
    return {
        "name": "auto",
        "scene": {"objects": objects},
        "camera": {"position": [-3.0, 0.0, 1.6], "look_at": [0.0, 0.0, 1.0]},
        "timing": {"duration": 4.0, "dt": 0.05},
        "task": [{"kind": "point", "point": "walker", "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"plan": "auto", **(control or {})},
        "secondary": secondary or [],
    }


def summary_of(plan: Any) -> dict[str, Any]:
    """The ``summary.json`` content of ``plan`` simulated (no frames: geometric figures)."""
    from shotkit.sim.simulate import simulate
    from shotkit.sinks import OutputPlan, RenderJob
    from shotkit.sinks.summary import shot_summary

    job = RenderJob(
        trajectory=simulate(plan),
        plan=plan,
        outputs=OutputPlan(size=(64, 48), visibility_threshold=0.95, clearance_threshold=0.3),
    )
    return shot_summary(job)


def guides(data: dict[str, Any]) -> list[GuideFollowing]:
    plan = compile_shot(load_shot_data(data))
    return [wc.cost for wc in plan.secondary if isinstance(wc.cost, GuideFollowing)]


def test_the_auto_guide_is_planned_when_all_three_conditions_hold() -> None:
    plan = compile_shot(load_shot_data(shot()))
    (wc,) = [wc for wc in plan.secondary if isinstance(wc.cost, GuideFollowing)]
    assert wc.cost.name == "guide" and wc.weight == 3.0
    assert describe(plan)["guide"] == "auto"
    g = wc.cost.plan
    np.testing.assert_array_equal(g.dense_points[0], [-3.0, 0.0, 1.6])  # from the camera
    assert g.dense_times[-1] == 4.0  # until she stops


def test_no_auto_guide_when_a_condition_fails() -> None:
    assert guides(shot(moving=False)) == []  # (a) nothing moves
    assert guides(shot(control={"rig": "tripod"})) == []  # (b) a tripod
    assert guides(shot(control={"lock": ["vx", "vy", "vz"]})) == []  # (b) all locked
    curve = {"kind": "move_toward", "position": [0.0, -3.0, 1.6]}
    assert [g.name for g in guides(shot(secondary=[curve]))] == []  # (b) driven position
    assert guides(shot(clutter=False)) == []  # (c) nothing in the swept region
    # plan: off turns it off; the cinematic profile's default is auto (the same shot
    # without the key gets its guide)
    data = shot()
    data["control"]["plan"] = "off"
    assert guides(data) == []
    assert "guide" not in describe(compile_shot(load_shot_data(data)))
    del data["control"]["plan"]
    assert [g.name for g in guides(data)] == [g.name for g in guides(shot())] != []


def test_an_occluder_blocks_sight_lines_but_not_the_clearance() -> None:
    """A screen that is no obstacle (``obstacle: false``) between camera and target: the
    scan finds no clear spot in the screen's shadow, and the clearance ignores it."""
    w = world(
        person("walker", 0.0, 0.0),
        box("screen", -1.5, 0.0, (0.1, 40.0, 2.5), obstacle=False),
    )
    target = OneTarget(w, "walker", np.zeros(3))
    opts = GuideOptions(3.0, 1.6, 1.0, angles=4, rings=1)  # at +x, +y, -x, -y
    ts = np.zeros(1)
    # as an occluder the screen hides the -x candidate; the others see her
    from shotkit.planning.guide import _rings, _scene

    scene = _scene(w, target, (), ("screen",), opts.sight_margin)
    offs, _ = _rings(opts, np.array([3.0]))
    cams = np.concatenate([offs, np.full((1, 4, 1), 1.6)], axis=-1)
    blocked, clr = scene.evaluate(cams, ts)
    assert blocked[0].tolist() == [0.0, 0.0, 1.0, 0.0]
    assert np.all(np.isinf(clr))  # only obstacles count for the clearance
    # a screen all round her: no clear position; without it, one
    ring = [
        box(f"s{k}", 2.0 * np.cos(a), 2.0 * np.sin(a), (0.8, 0.8, 2.5), obstacle=False)
        for k, a in enumerate(np.linspace(0, 2 * np.pi, 16, endpoint=False))
    ]
    w2 = world(person("walker", 0.0, 0.0), *ring)
    t2 = OneTarget(w2, "walker", np.zeros(3))
    names = [o.name for o in ring]
    opts2 = GuideOptions(3.0, 1.6, 1.0)
    assert not clear_position_exists(w2, t2, (), ts, opts2, names)[0]
    assert clear_position_exists(w2, t2, (), ts, opts2, ())[0]


def test_a_dialogue_guide_keeps_the_side_of_the_line() -> None:
    """Two characters walking side by side along +x (the line from A to B points +y);
    the camera starts on the left (-x of the line... seen walking from A to B, left is
    z x (B - A) = -x): every planned layer stays on that side with the margin, and away
    from B. A wall on that side, near the start, does not push it across."""
    a = person("a", 0.0, 0.0, walk())
    b = SceneObject(
        "b",
        CylinderShape(0.2, 1.5),
        pose(0.0, 1.5, 0.75),
        motion=LinePath(np.array([0.0, 1.5, 0.75]), np.array([1.0, 0.0, 0.0]), 0.5, 0.0, 4.0),
    )
    w = world(a, b, box("wall", -1.6, -1.0, (0.3, 1.2, 2.5)))
    gt = DialogueTarget(
        OneTarget(w, "a", np.zeros(3)), OneTarget(w, "b", np.zeros(3)), "left", 0.5, 3.0
    )
    start = np.array([-3.0, -0.5, 1.6])
    opts = GuideOptions(3.0, 1.6, 4.0, height_offset=1.6 - 0.75)
    g = plan_guide_for(w, gt, ["wall"], start, opts)
    side = gt.side_distance(g.layer_points[1:][:, None, :], g.times[1:])[:, 0]
    assert side.min() >= 0.5 - 1e-9, side
    other = gt.other.point(g.times[1:])
    assert np.linalg.norm(g.layer_points[1:, :2] - other[:, :2], axis=1).min() >= 0.9 * 3.0
    # the rings follow her height plus the start's offset
    np.testing.assert_allclose(g.dense_points[:, 2], 1.6)


def test_a_group_guide_scales_its_distance_with_the_spread() -> None:
    """Two people walking apart (spread 1 m -> 3 m): the set distance triples, within the
    group limits' range; the planned layers follow it."""
    a = person(
        "a",
        0.0,
        -1.0,
        LinePath(np.array([0.0, -1.0, 0.75]), np.array([0.0, -1.0, 0.0]), 0.5, 0.0, 4.0),
    )
    b = person(
        "b",
        0.0,
        1.0,
        LinePath(np.array([0.0, 1.0, 0.75]), np.array([0.0, 1.0, 0.0]), 0.5, 0.0, 4.0),
    )
    w = world(a, b)
    members = [OneTarget(w, "a", np.zeros(3)), OneTarget(w, "b", np.zeros(3))]
    ts = np.array([0.0, 2.0, 4.0])
    free = GroupTarget(members)
    np.testing.assert_allclose(free.spread(ts), [1.0, 2.0, 3.0])
    np.testing.assert_allclose(free.distance(ts, 2.0), [2.0, 4.0, 6.0])
    clamped = GroupTarget(members, (1.5, 5.0))
    np.testing.assert_allclose(clamped.distance(ts, 2.0), [2.0, 4.0, 5.0])
    np.testing.assert_allclose(free.point(ts), np.tile([0.0, 0.0, 0.75], (3, 1)))
    assert free.lattice(ts).shape == (3, 54, 3)  # both lattices
    opts = GuideOptions(2.0, 1.6, 4.0, ease_in=0.0, height_offset=0.85)
    g = plan_guide_for(w, clamped, [], np.array([-2.0, 0.0, 1.6]), opts)
    r = np.hypot(*g.layer_points[1:, :2].T)
    want = clamped.distance(g.times[1:], 2.0)
    assert np.all(np.abs(r - want) <= 0.25 * want + 1e-9)  # on the rings of each layer
    assert r[-1] > 4.0  # it moved out with them


def test_the_summary_reports_stalls_and_lost_sight_only_under_plan_auto() -> None:
    """The inline shot simulated with and without ``plan: auto``: the summary's ``stall``
    gains ``reactive`` and ``lost_sight`` (geometric without frames) only when it is on,
    and a run without a guide has no ``stall`` at all, as before."""
    on = summary_of(compile_shot(load_shot_data(shot())))
    stall = on["stall"]
    assert set(stall) == {"stalled", "guides", "reactive", "lost_sight"}
    assert list(stall["guides"]) == ["guide"]
    assert isinstance(stall["reactive"], list) and isinstance(stall["lost_sight"], list)
    for s in stall["lost_sight"]:
        assert s["source"] == "geometric" and 0.0 <= s["min_visibility"] < 0.95
    data = shot()
    data["control"]["plan"] = "off"  # explicitly: the cinematic profile's default is auto
    assert "stall" not in summary_of(compile_shot(load_shot_data(data)))


def test_an_invisible_framing_sphere_plans_with_its_person() -> None:
    """A task on an invisible sphere attached to a walker: the walker (and her head) are
    no obstacles of the guide, and its sight lines end at the walker's body."""
    from shotkit.planning.build import auto_obstacles, seen_object
    from shotkit.scene.world import SphereShape

    w = world(
        person("walker", 0.0, 0.0, walk()),
        SceneObject("head", SphereShape(0.13), pose(0.0, 0.0, 0.88), attached_to="walker"),
        SceneObject(
            "focus",
            SphereShape(1.0),
            pose(0.0, 0.0, 0.35),
            attached_to="walker",
            visible=False,
        ),
        box("crate", 1.0, -1.5, (0.6, 0.6, 1.2)),
    )
    assert auto_obstacles(w, ["focus"], ["focus"]) == (("crate",), ())
    assert seen_object(w, "focus") == "walker"
    seen = OneTarget(w, "focus", np.zeros(3), "walker").lattice(np.array([2.0]))[0]
    body = OneTarget(w, "walker", np.zeros(3)).lattice(np.array([2.0]))[0]
    np.testing.assert_allclose(seen, body)


def test_a_guide_past_occluders_alone_writes_a_strict_summary() -> None:
    """The crate is an occluder but no obstacle: the guide has nothing to keep clear
    of (clearance inf), and ``summary.json`` says no clearance (it raised on the inf)."""
    import json

    data = shot()
    data["scene"]["objects"][1]["obstacle"] = False
    plan = compile_shot(load_shot_data(data))
    (guide,) = [wc.cost for wc in plan.secondary if isinstance(wc.cost, GuideFollowing)]
    assert guide.plan.min_clearance == np.inf
    text = json.dumps(summary_of(plan), allow_nan=False)
    assert json.loads(text)["stall"]["guides"]["guide"]["plan"]["min_clearance"] is None
