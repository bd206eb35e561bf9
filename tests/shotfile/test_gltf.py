"""glTF/GLB scenes (issue 15, item 3): nodes, anchors, transforms, animation, bad input.

The files are written here with pygltflib (``tools/gltf_layout.py``'s ``GlbWriter``), an
independent writer, in glTF's own frame (y up): shotkit must read ``(x, y, z)`` as its
``(x, -z, y)``.
"""

from __future__ import annotations

import base64
import json
import math
import os
import re
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import shotkit.shotfile.gltf as gltf_module
from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.cli import make_app
from shotkit.compile.world import build_world
from shotkit.errors import SpecError
from shotkit.geometry.animation import Chain
from shotkit.limits import Limits
from shotkit.scene.motion import NodePath
from shotkit.scene.shapes import BoxShape, CapsuleShape, MeshShape, ProxiedShape, SphereShape
from shotkit.shotfile.gltf import MAX_ANIMATED_LINKS, MAX_JSON_DEPTH, MAX_NODES
from shotkit.shotfile.load import load_scene

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))  # the writer is a tool, not part of shotkit

from gltf_layout import GlbWriter, box_mesh, quat_y  # noqa: E402

LIGHT = "lights:\n  - {kind: point, position: [0, 0, 5]}\n"


def zup(p: tuple[float, float, float]) -> np.ndarray:
    """A glTF (y-up) point in shotkit's z-up world."""
    return np.array([p[0], -p[2], p[1]])


def _scene(tmp_path: Path, body: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(body + LIGHT, encoding="utf-8")
    return path


@pytest.fixture
def big_glb(tmp_path: Path) -> Path:
    """A 1 + 20 x 10 + 2 = 203 node layout: a root empty ``Hall`` turned 90 degrees about
    glTF's y and moved; 20 ``Rack.i`` meshes under it, each with 8 ``Box.i.j`` meshes
    (one scaled) and an empty ``Tag.i``; a mesh with a matrix; an unnamed empty."""
    w = GlbWriter()
    cube = w.mesh(*box_mesh((1.0, 1.0, 1.0)))
    flat = w.mesh(*box_mesh((2.0, 0.5, 1.0), (0.0, 0.25, 0.0)))
    hall = w.node("Hall", translation=[10.0, 0.0, 0.0], rotation=quat_y(90.0))
    for i in range(20):
        rack = w.node(f"Rack.{i}", hall, mesh=flat, translation=[2.0 * i, 0.0, -1.0])
        for j in range(8):
            kw = {"scale": [2.0, 1.0, 1.0]} if j == 0 else {}
            w.node(f"Box.{i}.{j}", rack, mesh=cube, translation=[0.0, 1.0 + j, 0.0], **kw)
        w.node(f"Tag.{i}", rack, translation=[0.5, 0.25, 0.0])
    m = np.eye(4)
    m[:3, 3] = (1.0, 2.0, 3.0)
    w.node("Pillar", mesh=cube, matrix=[float(v) for v in m.T.reshape(-1)])
    w.node(None, translation=[0.0, 1.0, 0.0])
    path = tmp_path / "layout.glb"
    w.save(path)
    assert len(w.gltf.nodes) >= 200
    return path


def test_nodes_become_objects_and_anchors_at_their_composed_transforms(
    tmp_path: Path, big_glb: Path
) -> None:
    scene, _, meshes = load_scene(_scene(tmp_path, "gltf: {path: layout.glb}\n"))
    world = build_world(scene, meshes)
    names = set(world.objects)
    # 20 racks + 160 boxes + Pillar (meshes), Hall and node_202 (empties with no object)
    assert len(names) == 183
    assert {"Rack_0", "Box_19_7", "Pillar", "Hall", "node_202"} <= names
    # Rack.3: Hall (10, 0, 0) turned +90 deg about y: its local (6, 0, -1) is (-1, 0, -6);
    # the rack's mesh centre is 0.25 above its origin
    R_hall = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)
    rack3 = np.array([10.0, 0.0, 0.0]) + R_hall @ np.array([6.0, 0.25, -1.0])
    np.testing.assert_allclose(world.pose("Rack_3", 0.0)[:3, 3], zup(tuple(rack3)), atol=1e-12)
    # the object's rotation is the node's, in z-up terms: 90 deg about shotkit's z
    Rz90 = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]], dtype=float)
    np.testing.assert_allclose(world.pose("Rack_3", 0.0)[:3, :3], Rz90, atol=1e-12)
    rack = world.obj("Rack_3")
    assert isinstance(rack.shape, ProxiedShape) and isinstance(rack.shape.proxy, BoxShape)
    np.testing.assert_allclose(rack.shape.proxy.extents, [2.0, 1.0, 0.5], atol=1e-6)
    # a child box two levels down, and the scaled one: box size 2 x 1 x 1 (glTF x, z, y)
    box = np.array([10.0, 0.0, 0.0]) + R_hall @ np.array([6.0, 1.0 + 4.0, -1.0])
    np.testing.assert_allclose(world.pose("Box_3_4", 0.0)[:3, 3], zup(tuple(box)), atol=1e-12)
    np.testing.assert_allclose(world.obj("Box_3_0").shape.proxy.extents, [2, 1, 1], atol=1e-6)
    # the empty Tag.3 is an anchor of its rack, the boxes too (their origins)
    assert set(rack.anchors) == {"Tag_3", *(f"Box_3_{j}" for j in range(8))}
    tag = np.array([10.0, 0.0, 0.0]) + R_hall @ np.array([6.5, 0.25, -1.0])
    np.testing.assert_allclose(world.anchor("Rack_3", "Tag_3", 0.0), zup(tuple(tag)), atol=1e-12)
    # a node with a matrix; a root empty is an invisible marker, out of the constraints
    np.testing.assert_allclose(world.pose("Pillar", 0.0)[:3, 3], zup((1.0, 2.0, 3.0)))
    hall = world.obj("Hall")
    assert isinstance(hall.shape, SphereShape) and not hall.visible
    assert not hall.obstacle and not hall.occluder and "Rack_0" in hall.anchors
    # the rendered mesh is the node's: 8 corners around the object's origin
    V = rack.shape.mesh().vertices
    np.testing.assert_allclose(V.min(0), [-1.0, -0.5, -0.25], atol=1e-6)


def test_overrides_shape_flags_material_and_ignore(tmp_path: Path, big_glb: Path) -> None:
    body = (
        "gltf:\n  path: layout.glb\n  shape: capsule\n  ignore: ['Rack.1*', 'Pillar']\n"
        "  nodes:\n"
        "    'Box.*': {obstacle: false, occluder: false}\n"
        "    Box.2.3: {shape: {kind: sphere, radius: 0.7}, material: {color: [1, 0, 0]}}\n"
        "    Rack_2: {shape: mesh, visible: false}\n"
    )
    scene, _, meshes = load_scene(_scene(tmp_path, body))
    world = build_world(scene, meshes)
    assert "Pillar" not in world.objects and "Rack_1" not in world.objects
    assert "Box_1_0" not in world.objects and "Rack_10" not in world.objects  # subtrees
    assert "Rack_2" in world.objects and "Box_2_0" in world.objects
    cap = world.obj("Rack_3").shape
    assert isinstance(cap, ProxiedShape) and isinstance(cap.proxy, CapsuleShape)
    # the capsule's axis is the longest side (2 m) and it contains every vertex
    V = cap.mesh().vertices
    rho = np.hypot(V[:, 0], V[:, 1])
    assert np.ptp(V[:, 2]) == pytest.approx(2.0)
    d = np.hypot(np.maximum(np.abs(V[:, 2]) - cap.proxy.half_segment, 0.0), rho)
    assert d.max() <= cap.proxy.radius + 1e-12
    b = world.obj("Box_2_3")
    assert isinstance(b.shape.proxy, SphereShape) and b.shape.proxy.radius == 0.7
    assert b.material.color[:3] == (1.0, 0.0, 0.0) and not b.obstacle and not b.occluder
    r2 = world.obj("Rack_2")
    assert isinstance(r2.shape, MeshShape) and not r2.visible
    from shotkit.constraints.common import select_objects

    default = select_objects(world, None, role="obstacle")
    assert "Box_3_3" not in default and "Rack_3" in default


@pytest.fixture
def animated_glb(tmp_path: Path) -> Path:
    """``Cart`` (a mesh) on a LINEAR path (0, 0, 0) -> (4, 0, 0) -> (4, 0, -2) at t = 0,
    2, 3 s, with a ``Flag`` empty child (an anchor); ``Lift`` moving in STEPs; a ``Spin``
    empty turning 90 deg/s about y at (5, 0, 5) with ``Rider`` (a mesh) 2 m out on x."""
    w = GlbWriter()
    cube = w.mesh(*box_mesh((1.0, 1.0, 1.0)))
    cart = w.node("Cart", mesh=cube)
    w.node("Flag", cart, translation=[0.0, 1.0, 0.0])
    lift = w.node("Lift", mesh=cube, translation=[0.0, 0.0, 10.0])
    spin = w.node("Spin", translation=[5.0, 0.0, 5.0])
    w.node("Rider", spin, mesh=cube, translation=[2.0, 0.0, 0.0])
    keys = np.array([[0, 0, 0], [4, 0, 0], [4, 0, -2]], dtype=float)
    lift_keys = np.array([[0, 0, 10], [0, 3, 10]], dtype=float)
    ts = np.arange(5.0)
    w.animation(
        "Move",
        [
            (cart, "translation", np.array([0.0, 2.0, 3.0]), keys, "LINEAR"),
            (lift, "translation", np.array([1.0, 2.0]), lift_keys, "STEP"),
        ],
    )
    w.animation(
        "Turn", [(spin, "rotation", ts, np.array([quat_y(90.0 * t) for t in ts]), "LINEAR")]
    )
    path = tmp_path / "anim.glb"
    w.save(path)
    return path


ANIM = "gltf:\n  path: anim.glb\n  nodes:\n    Rider: {animation: path}\n"


def test_node_animation_moves_objects_on_the_analytic_path(
    tmp_path: Path, animated_glb: Path
) -> None:
    scene, _, meshes = load_scene(_scene(tmp_path, ANIM))
    world = build_world(scene, meshes)
    assert isinstance(world.obj("Cart").motion, NodePath)

    def cart(t: float) -> np.ndarray:  # glTF frame, piecewise linear
        if t <= 2.0:
            return np.array([2.0 * min(max(t, 0.0), 2.0), 0.0, 0.0])
        return np.array([4.0, 0.0, -2.0 * (min(t, 3.0) - 2.0)])

    for t in (-1.0, 0.0, 0.5, 1.999, 2.0, 2.25, 2.9, 3.0, 7.0):
        np.testing.assert_allclose(world.pose("Cart", t)[:3, 3], zup(tuple(cart(t))), atol=1e-6)
        # the anchor rides along, 1 m above (glTF y = shotkit z)
        np.testing.assert_allclose(
            world.anchor("Cart", "Flag", t),
            zup(tuple(cart(t))) + np.array([0.0, 0.0, 1.0]),
            atol=1e-6,
        )
    np.testing.assert_allclose(world.twist("Cart", 1.0)[:3], zup((2.0, 0.0, 0.0)), atol=1e-6)
    np.testing.assert_allclose(world.twist("Cart", 2.5)[:3], zup((0.0, 0.0, -2.0)), atol=1e-6)
    np.testing.assert_allclose(world.twist("Cart", 5.0), np.zeros(6))
    ts = np.linspace(0.0, 3.0, 31)
    np.testing.assert_allclose(
        world.path("Cart", ts), np.array([zup(tuple(cart(t))) for t in ts]), atol=1e-6
    )
    # STEP: the value of the last key passed
    for t, y in ((0.0, 0.0), (1.5, 0.0), (1.999, 0.0), (2.0, 3.0), (9.0, 3.0)):
        np.testing.assert_allclose(world.pose("Lift", t)[:3, 3], zup((0.0, y, 10.0)), atol=1e-6)
    # a turning parent carries its child round a circle of 2 m about (5, 0, 5)
    for t in (0.0, 0.5, 1.0, 2.5, 4.0):
        a = math.radians(90.0 * t)
        p = (5.0 + 2.0 * math.cos(a), 0.0, 5.0 - 2.0 * math.sin(a))
        np.testing.assert_allclose(world.pose("Rider", t)[:3, 3], zup(p), atol=1e-6)


def test_an_animation_that_turns_an_object_plays_as_it_is(
    tmp_path: Path, animated_glb: Path
) -> None:
    # no override: Rider (2 m out on the Spin empty turning 90 deg/s about glTF y, which
    # is shotkit's z) turns with it: R_wo(t) = Rz(90 t deg) R_wo(0), w = (0, 0, pi/2)
    scene, _, meshes = load_scene(_scene(tmp_path, "gltf: {path: anim.glb}\n"))
    world = build_world(scene, meshes)
    R0 = world.rotation("Rider", 0.0)
    for t in (0.0, 0.5, 1.0, 2.5, 4.0, 6.0):
        a = math.radians(90.0 * min(t, 4.0))
        Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
        np.testing.assert_allclose(world.rotation("Rider", t), Rz @ R0, atol=1e-9)
        p = (5.0 + 2.0 * math.cos(a), 0.0, 5.0 - 2.0 * math.sin(a))
        np.testing.assert_allclose(world.pose("Rider", t)[:3, 3], zup(p), atol=1e-6)
    for t in (0.5, 2.5):
        np.testing.assert_allclose(
            world.angular_velocity("Rider", t), [0, 0, math.pi / 2], atol=1e-7
        )
        # the spatial twist carries the origin round the circle: v + w x p = dp/dt
        h = 1e-5
        dp = (world.pose("Rider", t + h)[:3, 3] - world.pose("Rider", t - h)[:3, 3]) / (2 * h)
        np.testing.assert_allclose(world.velocity("Rider", t), dp, atol=1e-6)
    np.testing.assert_allclose(world.angular_velocity("Rider", 5.0), np.zeros(3))
    # animation: path keeps the orientation of t = 0
    scene, _, meshes = load_scene(_scene(tmp_path, ANIM))
    world = build_world(scene, meshes)
    np.testing.assert_allclose(world.rotation("Rider", 2.5), world.rotation("Rider", 0.0))
    with pytest.raises(SpecError, match=r"gltf\.animations: no animation named 'Nope'"):
        load_scene(_scene(tmp_path, "gltf: {path: anim.glb, animations: [Move, Nope]}\n"))
    # only the Move clip: Rider stands still
    scene, _, meshes = load_scene(_scene(tmp_path, "gltf: {path: anim.glb, animations: [Move]}\n"))
    assert not build_world(scene, meshes).is_moving("Rider")


def test_an_animation_that_scales_an_object_needs_an_override(tmp_path: Path) -> None:
    w = GlbWriter()
    cube = w.mesh(*box_mesh((1.0, 1.0, 1.0)))
    grow = w.node("Grow", mesh=cube)
    sizes = np.array([[1.0, 1.0, 1.0], [2.0, 1.0, 1.0]])
    w.animation("Grow", [(grow, "scale", np.array([0.0, 1.0]), sizes, "LINEAR")])
    w.save(tmp_path / "grow.glb")
    with pytest.raises(SpecError) as err:
        load_scene(_scene(tmp_path, "gltf: {path: grow.glb}\n"))
    (line,) = err.value.problems
    assert "scene.yaml:1:" in line and "gltf.path" in line
    assert "'Grow'" in line and "scales it" in line and "animation: path" in line


def test_a_shot_follows_an_animated_node(tmp_path: Path, animated_glb: Path) -> None:
    _scene(tmp_path, ANIM)
    shot = {
        "name": "follow_cart",
        "scene": "scene.yaml",
        "camera": {
            "fov": 60,
            "resolution": [64, 48],
            "position": [-1, -6, 2],
            "look_at": [0, 0, 0],
        },
        "timing": {"duration": 1.0, "dt": 0.05, "fps": 5},
        "task": [
            {
                "kind": "point",
                "name": "cart",
                "point": "Cart.Flag",
                "desired": {"fraction": [[0.5, 0.5]]},
            }
        ],
        "control": {"gain": 2.0, "feedforward": 1.0},
    }
    traj = simulate(compile_shot(load_shot_data(shot, base=tmp_path)))
    assert traj.n == 21 and np.all(np.isfinite(traj.T_wc))
    # the camera turned with the cart (2 m/s along shotkit x), the anchor held on screen
    # by the feed-forward of the node's velocity: the error down to 0.36 of the start's
    # in the 1 s shot under the cinematic smooth start (3/s; 0.14 without it, 0.92
    # without the feed-forward)
    assert np.linalg.norm(traj.e[-1]) < 0.5 * np.linalg.norm(traj.e[0])
    assert traj.objects["Cart"].moving
    np.testing.assert_allclose(traj.objects["Cart"].path[-1], [2.0, 0.0, 0.0], atol=1e-6)


@pytest.mark.render
@pytest.mark.slow
def test_render_a_gltf_shot(tmp_path: Path, animated_glb: Path) -> None:
    _scene(tmp_path, ANIM)
    shot = tmp_path / "follow.yaml"
    shot.write_text(
        "name: follow\nscene: scene.yaml\n"
        "camera: {fov: 60, resolution: [64, 48], position: [-1, -6, 2], look_at: [0, 0, 0]}\n"
        "timing: {duration: 0.4, dt: 0.05, fps: 5}\n"
        "task: [{kind: point, name: c, point: Cart, desired: {fraction: [[0.5, 0.5]]}}]\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    res = CliRunner().invoke(make_app(), ["render", str(shot), "--out", str(out)])
    assert res.exit_code == 0, res.output
    frames = sorted((out / "frames").glob("*.png"))
    assert len(frames) == 3
    from PIL import Image

    img = np.asarray(Image.open(frames[-1]).convert("RGB"), dtype=float)
    assert img.std() > 1.0  # the cart is drawn, not an empty frame


def _render_fails(tmp_path: Path, scene_body: str) -> str:
    _scene(tmp_path, scene_body)
    shot = tmp_path / "s.yaml"
    shot.write_text(
        "scene: scene.yaml\ncamera: {position: [0, -5, 1], look_at: [0, 0, 0]}\n"
        "timing: {duration: 0.2, dt: 0.05, fps: 5}\n"
        "task: [{kind: point, name: c, point: Cart, desired: {fraction: [[0.5, 0.5]]}}]\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    res = CliRunner().invoke(make_app(), ["render", str(shot), "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert not out.exists() and not [p for p in tmp_path.iterdir() if p.name.startswith(".out")]
    return str(res.output)


def test_bad_input_is_one_located_line_and_exit_2(tmp_path: Path, animated_glb: Path) -> None:
    out = _render_fails(tmp_path, "gltf: {path: missing.glb}\n")
    assert "scene.yaml:1:" in out and "gltf.path: glTF file not found: missing.glb" in out
    (tmp_path / "corrupt.glb").write_bytes(b"glTF\x02\x00\x00\x00\xff\x00\x00\x00junk")
    out = _render_fails(tmp_path, "gltf: {path: corrupt.glb}\n")
    assert "gltf.path: cannot read corrupt.glb:" in out and "cut short" in out
    (tmp_path / "text.glb").write_bytes(b"not a file at all")
    out = _render_fails(tmp_path, "gltf: {path: text.glb}\n")
    assert "cannot read text.glb: not a glTF file" in out
    out = _render_fails(tmp_path, ANIM + "    Wagon: {shape: capsule}\n")
    assert "scene.yaml:5:" in out and "gltf.nodes.Wagon: unknown node 'Wagon' in anim.glb" in out
    out = _render_fails(tmp_path, ANIM + "    'Z*': {visible: false}\n  bogus: 1\n")
    assert "gltf.bogus" in out


def test_duplicate_names_and_clashes_with_objects_are_errors(tmp_path: Path) -> None:
    w = GlbWriter()
    cube = w.mesh(*box_mesh((1.0, 1.0, 1.0)))
    w.node("Crate.1", mesh=cube)
    w.node("Crate_1", mesh=cube, translation=[2.0, 0.0, 0.0])
    w.node("Post", mesh=cube, translation=[4.0, 0.0, 0.0])
    w.save(tmp_path / "dup.glb")
    body = (
        "gltf: {path: dup.glb}\nobjects:\n"
        "  - {name: Post, shape: {kind: sphere, radius: 1}, pose: {position: [0, 0, 0]}}\n"
    )
    with pytest.raises(SpecError) as err:
        load_scene(_scene(tmp_path, body))
    text = "\n".join(err.value.problems)
    assert "nodes 0 ('Crate.1') and 1 ('Crate_1') both give the object name 'Crate_1'" in text
    assert "objects[0].name: object name 'Post' is also a node of dup.glb" in text


def test_cubic_spline_is_refused_with_the_reason(tmp_path: Path) -> None:
    w = GlbWriter()
    n = w.node("Cart", mesh=w.mesh(*box_mesh((1.0, 1.0, 1.0))))
    w.animation("Move", [(n, "translation", np.array([0.0, 1.0]), np.zeros((2, 3)), "LINEAR")])
    w.gltf.animations[0].samplers[0].interpolation = "CUBICSPLINE"
    w.save(tmp_path / "cubic.glb")
    with pytest.raises(SpecError, match="CUBICSPLINE interpolation is not supported"):
        load_scene(_scene(tmp_path, "gltf: {path: cubic.glb}\n"))


@pytest.mark.parametrize(
    ("kind", "proxy"),
    [
        ("sphere", {"kind": "sphere", "radius": 0.4}),
        ("cylinder", {"kind": "cylinder", "radius": 0.3, "height": 1.0}),
    ],
)
def test_a_sphere_or_cylinder_feature_on_a_node_with_that_proxy(
    tmp_path: Path, big_glb: Path, kind: str, proxy: dict
) -> None:
    """A node whose proxy is a sphere (cylinder) is one for the sphere (cylinder) feature:
    the shot compiles and runs (the feature's primitive is the proxy's)."""
    import yaml

    flow = yaml.safe_dump(proxy, default_flow_style=True).strip()
    _scene(tmp_path, f"gltf:\n  path: {big_glb.name}\n  nodes:\n    Pillar: {{shape: {flow}}}\n")
    shot = {
        "name": f"{kind}_proxy",
        "scene": "scene.yaml",
        "camera": {"fov": 60, "resolution": [64, 48], "position": [1, -6, 3], "look_at": [1, 0, 2]},
        "timing": {"duration": 0.5, "dt": 0.05, "fps": 5},
        "task": [
            {
                "kind": kind,
                "name": "pillar",
                "object": "Pillar",
                "desired": {"from_camera": {"position": [1, -5, 3], "look_at": [1, 0, 2]}},
            }
        ],
        "control": {"gain": 2.0},
    }
    traj = simulate(compile_shot(load_shot_data(shot, base=tmp_path)))
    assert traj.n == 11 and np.all(np.isfinite(traj.T_wc))
    assert np.linalg.norm(traj.e[-1]) < np.linalg.norm(traj.e[0])


# ----------------------------------------------------------------------------- hostile files
# (issue 23): a downloaded glTF is a normal input; nothing in it may crash shotkit or make
# it do unbounded work. The base file is ``conftest.py``'s: Root (animated) > Box > Tag.

LEAKS = re.compile(r"Error\b|Exception|Traceback|NoneType|object is not|pydantic|https?://")


def _clean(line: str) -> None:
    """One short line in the file's terms: no Python exception, no library's text."""
    assert "\n" not in line and not LEAKS.search(line), line
    assert "gltf.path: cannot read scene.gltf: " in line, line


def _set(doc: dict, path: tuple, value: object) -> dict:
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return doc


@pytest.mark.parametrize(
    ("path", "value", "expected"),
    [
        (("nodes",), 7, "/nodes: expected a list of nodes, got 7"),
        (("nodes",), "abc", '/nodes: expected a list of nodes, got "abc"'),
        (("nodes", 1), "abc", '/nodes/1: expected an object, got "abc"'),
        (("nodes", 0, "children"), 7, "/nodes/0: children: expected a list of node indices"),
        (("nodes", 0, "children"), None, "/nodes/0/children: expected a list of node indices"),
        (("meshes", 0, "primitives"), 3, "/meshes/0/primitives: expected a list of primitives"),
        (("animations",), 3, "/animations: expected a list of animations, got 3"),
        (("animations", 0, "channels"), 3, "/animations/0/channels: expected a list of"),
        (("animations", 0, "samplers"), 3, "/animations/0/samplers: expected a list of"),
        (
            ("animations", 0, "channels", 0, "target"),
            [],
            "/animations/0/channels/0/target: expected an object, got a list",
        ),
        (
            ("materials", 0, "pbrMetallicRoughness"),
            [1],
            "/materials/0/pbrMetallicRoughness: expected an object, got a list",
        ),
        (("buffers", 0, "uri"), 5, "/buffers/0/uri: expected a string, got 5"),
        (
            ("accessors", 0, "componentType"),
            [5126],
            "/accessors/0/componentType: expected a component type",
        ),
        (("accessors", 0, "count"), "8", '/accessors/0/count: expected an integer, got "8"'),
    ],
)
def test_a_json_item_of_the_wrong_type_is_one_located_line(
    tmp_path: Path, gltf_kit, path: tuple, value: object, expected: str
) -> None:
    line = gltf_kit.load_error(tmp_path, _set(gltf_kit.base_doc(), path, value))
    _clean(line)
    assert expected.replace(": children:", "/children:") in line


def test_json_nested_deeper_than_the_limit_is_refused_before_parsing(
    tmp_path: Path, gltf_kit
) -> None:
    text = json.dumps(gltf_kit.base_doc())[:-1] + ', "extras": ' + "[" * 100_000
    text += "]" * 100_000 + "}"
    line = gltf_kit.load_error(tmp_path, text)
    _clean(line)
    assert f"nests 100001 deep, deeper than the limit of {MAX_JSON_DEPTH}" in line
    # brackets inside strings are not nesting; at the limit the file reads
    doc = gltf_kit.base_doc()
    doc["extras"] = {"text": "[[[{{{" * 1000, "deep": json.loads("[" * 60 + "]" * 60)}
    load_scene(gltf_kit.write_case(tmp_path, doc))


def test_a_declared_count_is_checked_against_the_bytes_before_allocating(
    tmp_path: Path, gltf_kit
) -> None:
    doc = gltf_kit.base_doc()
    doc["accessors"][0] = {"componentType": 5126, "count": 10**9, "type": "VEC3"}
    tracemalloc.start()
    try:
        line = gltf_kit.load_error(tmp_path, doc)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    _clean(line)
    assert "/accessors/0: 1000000000 elements without a bufferView" in line
    assert peak < 20 * 2**20
    for key, value, expected in (
        ("count", 9, "/accessors/0: 9 elements need 108 bytes of buffer view 0, which has 96"),
        ("byteOffset", 4, "/accessors/0: 8 elements need 100 bytes"),
    ):
        doc = gltf_kit.base_doc()
        doc["accessors"][0][key] = value
        _clean(line := gltf_kit.load_error(tmp_path, doc))
        assert expected in line
    for key, value, expected in (
        ("byteLength", 10**12, "/bufferViews/0: bytes 0 to 1000000000000 of a buffer of"),
        ("byteOffset", -4, "/bufferViews/0/byteOffset: -4 is out of range"),
        ("byteStride", 4, "/bufferViews/0/byteStride: 4 bytes, less than one element"),
    ):
        doc = gltf_kit.base_doc()
        doc["bufferViews"][0][key] = value
        _clean(line := gltf_kit.load_error(tmp_path, doc))
        assert expected in line
    doc = gltf_kit.base_doc()
    doc["buffers"][0]["byteLength"] = 10**15
    assert "/buffers/0: 272 bytes, shorter than its byteLength" in gltf_kit.load_error(
        tmp_path, doc
    )


class _CountingChain(Chain):
    links = 0

    def __post_init__(self) -> None:
        type(self).links += len(self.nodes)


def _nested(doc: dict, n: int, mesh: bool = False) -> dict:
    """``doc`` with ``n`` more nodes, each the child of the one before, under Tag."""
    first = len(doc["nodes"])
    doc["nodes"][2]["children"] = [first]
    for k in range(n):
        node: dict = {"name": f"N{k}", "translation": [0.0, 0.001, 0.0]}
        if k + 1 < n:
            node["children"] = [first + k + 1]
        if mesh:
            node["mesh"] = 0
        doc["nodes"].append(node)
    return doc


def test_a_deep_hierarchy_is_walked_in_linear_work(
    tmp_path: Path, gltf_kit, monkeypatch: pytest.MonkeyPatch
) -> None:
    """2,000 nested nodes (every one an anchor of Box): the node transforms held in the
    chains made are linear in the nodes (a copy of the parent's chain a node was
    quadratic: 2 million for these)."""
    monkeypatch.setattr(gltf_module, "Chain", _CountingChain)
    _CountingChain.links = 0
    n = 2000
    scene, _, _ = load_scene(gltf_kit.write_case(tmp_path, _nested(gltf_kit.base_doc(), n)))
    box = next(o for o in scene.objects if o.name == "Box")
    assert len(box.anchors) == n + 1
    assert box.anchors[f"N{n - 1}"][2] == pytest.approx(1.0 + 0.001 * n)
    assert _CountingChain.links <= 4 * (n + 3)
    # an animated parent of nested objects: each follows a path as deep as it is (at
    # load and at every step): refused over the limit (lowered here to 2,000), counted
    # before the work
    monkeypatch.setattr(gltf_module, "MAX_ANIMATED_LINKS", 2000)
    _CountingChain.links = 0
    line = gltf_kit.load_error(tmp_path, _nested(gltf_kit.base_doc(), 200, mesh=True))
    _clean(line)
    assert "need more than 2000 node transforms" in line
    assert _CountingChain.links <= 2000 + 200 + 3
    assert MAX_ANIMATED_LINKS == 100_000  # the documented limit
    doc = gltf_kit.base_doc()
    doc["nodes"] += [{}] * MAX_NODES
    assert f"nodes, over the limit of {MAX_NODES}" in gltf_kit.load_error(tmp_path, doc)


def test_cycles_and_two_parents_are_errors_naming_the_nodes(tmp_path: Path, gltf_kit) -> None:
    doc = gltf_kit.base_doc()
    doc["nodes"] += [{"name": "A", "children": [4]}, {"name": "B", "children": [3]}]
    line = gltf_kit.load_error(tmp_path, doc)
    _clean(line)
    assert "/nodes: nodes 3 ('A') -> 4 ('B') -> 3 form a cycle" in line
    del doc["scenes"], doc["scene"]  # the roots: every node nobody lists as a child
    assert "nodes 3 ('A') -> 4 ('B') -> 3 form a cycle" in gltf_kit.load_error(tmp_path, doc)
    doc = gltf_kit.base_doc()
    doc["nodes"][2]["children"] = [0]  # Root > Box > Tag > Root: no root left
    line = gltf_kit.load_error(tmp_path, doc)
    assert "nodes 0 ('Root') -> 1 ('Box') -> 2 ('Tag') -> 0 form a cycle" in line
    doc["nodes"][2]["children"] = [2]
    assert "/nodes/2/children/0: node 2 is its own child" in gltf_kit.load_error(tmp_path, doc)
    doc["nodes"][2]["children"] = [1]
    line = gltf_kit.load_error(tmp_path, doc)
    assert "/nodes/2/children/0: node 1 has two parents, nodes 0 and 2" in line


def test_buffer_files_are_regular_files_inside_the_folder_and_within_the_limit(
    tmp_path: Path, gltf_kit
) -> None:
    outside = tmp_path / "secret.bin"
    outside.write_bytes(gltf_kit.BLOB)
    case = tmp_path / "case"
    case.mkdir()
    (case / "link.bin").symlink_to(outside)
    (case / "folder.bin").mkdir()
    os.mkfifo(case / "pipe.bin")
    for uri, expected in (
        ("/etc/passwd", '"/etc/passwd" is an absolute path or a URL'),
        ("file:///etc/passwd", '"file:///etc/passwd" is an absolute path or a URL'),
        ("../../../../etc/hostname", '"../../../../etc/hostname" is outside the glTF file'),
        ("../secret.bin", '"../secret.bin" is outside the glTF file\'s folder'),
        ("link.bin", '"link.bin" is outside the glTF file\'s folder'),
        ("/dev/zero", '"/dev/zero" is an absolute path'),
        ("folder.bin", '"folder.bin" is a folder, not a buffer file'),
        ("pipe.bin", '"pipe.bin" is a FIFO, not a buffer file'),
        ("missing.bin", 'buffer file not found: "missing.bin"'),
    ):
        line = gltf_kit.load_error(case, _set(gltf_kit.base_doc(), ("buffers", 0, "uri"), uri))
        _clean(line)
        assert f"/buffers/0/uri: {expected}" in line, uri
    # a device inside the folder (by a symlink that stays in: /dev is the folder)
    doc = _set(gltf_kit.base_doc(), ("buffers", 0, "uri"), "zero")
    folder = Path("/dev")
    from shotkit.shotfile.gltf import _Bad, _Buffers

    with pytest.raises(_Bad, match='"zero" is a character device'):
        _Buffers(doc, None, folder, 2**20, 0).buffer(0, "/x")
    # the buffer counts against --max-mesh-mb with the file itself
    size = len(json.dumps(gltf_kit.base_doc()))
    line = gltf_kit.load_error(case, gltf_kit.base_doc(), limits=Limits(max_mesh_bytes=size + 100))
    _clean(line)
    assert 'cube.bin" takes the glTF file and its buffers over the limit of' in line
    load_scene(gltf_kit.write_case(case, gltf_kit.base_doc()), Limits(max_mesh_bytes=size + 300))
    # a data: URI still reads
    doc = gltf_kit.base_doc()
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(
        gltf_kit.BLOB
    ).decode("ascii")
    scene, _, _ = load_scene(gltf_kit.write_case(case, doc))
    assert [o.name for o in scene.objects] == ["Root", "Box"]


def test_messages_say_what_is_wrong_in_the_files_terms(tmp_path: Path, gltf_kit) -> None:
    nan = float("nan")
    for path, value, expected in (
        (("nodes", 1, "translation"), [nan, 0, 0], "/nodes/1/translation: not finite (nan)"),
        (("nodes", 1, "rotation"), [0, nan, 0, 1], "/nodes/1/rotation: not finite (nan)"),
        (("nodes", 1, "rotation"), [0, 0, 0, 0], "/nodes/1/rotation: a zero quaternion"),
        (("nodes", 1, "rotation"), [1e300, 0, 0, 1], "rotation: its norm is 1e+300: not a unit"),
        (("nodes", 1, "scale"), [1e300, 1, 1], "/nodes/1: its mesh reaches out 5e+299 m"),
        (("nodes", 0, "scale"), [1e300, 1, 1], "/nodes/1: its world transform overflows"),
        (("nodes", 1, "mesh"), 10**300, "/nodes/1/mesh: no mesh 1e+300 (the file has 1)"),
        (("nodes", 1, "name"), "x" * 10**6, "/nodes/1: expected"),
        (("nodes", 0, "children", 0), 10**300, "/nodes/0/children/0: no node 1e+300"),
        (("accessors", 0, "count"), 10**300, "/accessors/0: 10000000000000000525... (301"),
    ):
        doc = _set(gltf_kit.base_doc(), path, value)
        if path[:2] == ("nodes", 0):
            doc["nodes"][1]["scale"] = [1e300, 1, 1]
        if path[-1] == "name":  # a long name is fine; it is shortened where it is shown
            doc["nodes"][1]["rotation"] = [0, 0, 0, 0]
            expected = "/nodes/1/rotation: a zero quaternion"
        line = gltf_kit.load_error(tmp_path, doc)
        _clean(line)
        assert expected in line and len(line) < 400, line
    # finite but absurd vertices: a located line, not a dump of the object model
    blob = bytearray(gltf_kit.BLOB)
    blob[:12] = np.array([3e38, 0.0, 0.0], dtype="<f4").tobytes()
    line = gltf_kit.load_error(tmp_path, gltf_kit.base_doc(), blob=bytes(blob))
    _clean(line)
    assert "/nodes/1: its mesh reaches out 1.5e+38 m: beyond shotkit's bound of 1e+06 m" in line
    blob[:12] = np.array([np.inf, 0.0, 0.0], dtype="<f4").tobytes()
    line = gltf_kit.load_error(tmp_path, gltf_kit.base_doc(), blob=bytes(blob))
    assert "/accessors/0: holds numbers that are not finite" in line


def test_animation_keys_and_paths_are_bounded(
    tmp_path: Path, gltf_kit, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A path animated out to 3e38 m, key times beyond 1e6 s, more keys than the limit
    and more evaluation work than the limit: each one located line."""
    blob = bytearray(gltf_kit.BLOB)
    end = len(blob) - 12  # the last translation key (4, 0, 0)
    blob[end : end + 4] = np.array([3e38], dtype="<f4").tobytes()
    line = gltf_kit.load_error(tmp_path, gltf_kit.base_doc(), blob=bytes(blob))
    _clean(line)
    assert "/nodes/0: its animation takes it to 3e+38 m: beyond shotkit's bound" in line
    blob = bytearray(gltf_kit.BLOB)
    times = len(blob) - 24 - 8  # the key times (0, 2)
    blob[times + 4 : times + 8] = np.array([1e30], dtype="<f4").tobytes()
    line = gltf_kit.load_error(tmp_path, gltf_kit.base_doc(), blob=bytes(blob))
    _clean(line)
    assert "/animations/0/samplers/0/input: a key time of 1e+30 s, beyond 1e+06 s" in line
    monkeypatch.setattr(gltf_module, "MAX_KEYS", 1)
    line = gltf_kit.load_error(tmp_path, gltf_kit.base_doc())
    assert "/animations/0/samplers/0/input: accessor 2 has 2 elements, over the limit of 1" in line
    monkeypatch.setattr(gltf_module, "MAX_KEYS", 2)
    monkeypatch.setattr(gltf_module, "MAX_ANIMATED_EVALS", 3)
    line = gltf_kit.load_error(tmp_path, gltf_kit.base_doc())
    assert "needs more than 3 node transforms at their key times" in line


def test_instances_and_aliased_accessors_count_against_the_limit(tmp_path: Path, gltf_kit) -> None:
    """A small file can ask for much: one mesh on many nodes is that many meshes in the
    scene, and accessors viewing the same bytes decode to that many arrays."""
    doc = gltf_kit.base_doc()
    doc["nodes"][0]["children"] += list(range(3, 53))
    doc["nodes"] += [{"name": f"Copy{k}", "mesh": 0} for k in range(50)]
    limits = Limits(max_mesh_bytes=len(json.dumps(doc)) + len(gltf_kit.BLOB) + 2000)
    line = gltf_kit.load_error(tmp_path, doc, limits=limits)
    _clean(line)
    assert "/mesh: the nodes' meshes so far (each instance counted, at 12 bytes" in line
    assert "(--max-mesh-mb)" in line
    scene, _, _ = load_scene(gltf_kit.write_case(tmp_path, doc))  # within the default
    assert len(scene.objects) == 52
    # 200 animated nodes, each with key accessors of its own over the same two views of
    # 10,000 keys: 64 MB decoded from a file of 220 kB
    blob = gltf_kit.BLOB + bytes(160_000)
    doc = gltf_kit.base_doc()
    doc["buffers"][0]["byteLength"] = len(blob)
    start = len(gltf_kit.BLOB)
    doc["bufferViews"] += [
        {"buffer": 0, "byteOffset": start, "byteLength": 40_000},
        {"buffer": 0, "byteOffset": start + 40_000, "byteLength": 120_000},
    ]
    times = {"bufferView": 4, "componentType": 5126, "count": 10_000, "type": "SCALAR"}
    moves = {"bufferView": 5, "componentType": 5126, "count": 10_000, "type": "VEC3"}
    anim = doc["animations"][0]
    for k in range(200):
        doc["accessors"] += [dict(times), dict(moves)]
        anim["samplers"].append({"input": 4 + 2 * k, "output": 5 + 2 * k})
        anim["channels"].append(
            {"sampler": 1 + k, "target": {"node": 3 + k, "path": "translation"}}
        )
        doc["nodes"].append({"name": f"Walker{k}"})
        doc["scenes"][0]["nodes"].append(3 + k)
    limits = Limits(max_mesh_bytes=len(json.dumps(doc)) + len(blob) + 500)
    line = gltf_kit.load_error(tmp_path, doc, blob=blob, limits=limits)
    _clean(line)
    assert "the accessors decoded so far take" in line and "over 8 times the limit" in line
