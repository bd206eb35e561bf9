"""glTF/GLB scenes (issue 15, item 3): nodes, anchors, transforms, animation, bad input.

The files are written here with pygltflib (``tools/gltf_layout.py``'s ``GlbWriter``), an
independent writer, in glTF's own frame (y up): shotkit must read ``(x, y, z)`` as its
``(x, -z, y)``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.cli import make_app
from shotkit.compile.world import build_world
from shotkit.errors import SpecError
from shotkit.scene.motion import NodePath
from shotkit.scene.shapes import BoxShape, CapsuleShape, MeshShape, ProxiedShape, SphereShape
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


def test_an_animation_that_turns_an_object_needs_an_override(
    tmp_path: Path, animated_glb: Path
) -> None:
    path = _scene(tmp_path, "gltf: {path: anim.glb}\n")
    with pytest.raises(SpecError) as err:
        load_scene(path)
    (line,) = err.value.problems
    assert "scene.yaml:1:" in line and "gltf.path" in line
    assert "'Rider'" in line and "animation: path" in line
    with pytest.raises(SpecError, match=r"gltf\.animations: no animation named 'Nope'"):
        load_scene(_scene(tmp_path, "gltf: {path: anim.glb, animations: [Move, Nope]}\n"))
    # only the Move clip: Rider stands still, no override needed
    scene, _, meshes = load_scene(_scene(tmp_path, "gltf: {path: anim.glb, animations: [Move]}\n"))
    assert not build_world(scene, meshes).is_moving("Rider")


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
    # by the feed-forward of the node's velocity
    assert np.linalg.norm(traj.e[-1]) < 0.2 * np.linalg.norm(traj.e[0])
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
