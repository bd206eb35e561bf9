"""The look of frames: square pixels at any size, smooth meshes, shadows, background, grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.rotations import look_at
from shotkit.render import Renderer, gl
from shotkit.render.style import DEFAULT_BACKGROUND, FrameStyle, GridLines, Sky, ToneMap
from shotkit.scene.world import (
    BoxShape,
    Light,
    Material,
    MeshShape,
    PlaneShape,
    SceneObject,
    SphereShape,
    World,
)

pytestmark = pytest.mark.render

ROOT = Path(__file__).resolve().parents[2]
SUN = Light(
    "directional",
    look_at([1.0, -1.0, 4.0], [0.0, 0.0, 0.0]) @ np.diag([1.0, -1, -1, 1]),
    intensity=3.0,
)
CAM = PinholeCamera.from_fov(45.0, 320, 240)  # 4:3


def _pose(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _extent(mask: np.ndarray) -> tuple[int, int]:
    """Width and height (pixels) of a mask's bounding box."""
    rows, cols = np.nonzero(mask)
    return int(cols.max() - cols.min() + 1), int(rows.max() - rows.min() + 1)


@pytest.mark.parametrize("size", [(640, 360), (320, 240), (240, 320)])
def test_a_sphere_renders_round_at_any_frame_size(size):
    world = World({"ball": SceneObject("ball", SphereShape(0.5), _pose((0, 0, 0)))}, (SUN,))
    T = look_at([0.0, -4.0, 0.0], [0.0, 0.0, 0.0])
    cam = CAM.resized(*size)
    with Renderer(world, cam) as r:
        w, h = _extent(r.mask("ball", T, alone=True))
    assert abs(w - h) <= 1, (w, h)
    # same vertical field of view: the disc's height does not depend on the width
    f = 0.5 * size[1] / np.tan(np.radians(45.0) / 2.0)
    assert abs(h - 2 * f * 0.5 / np.sqrt(16.0 - 0.25)) <= 2


def test_the_native_aspect_is_the_scaled_camera():
    assert CAM.resized(640, 480) == CAM.scaled(640, 480)
    assert CAM.resized(1280, 720) != CAM.scaled(1280, 720)


def _teapot() -> MeshShape:
    m = trimesh.load(str(ROOT / "scenes" / "teapot.obj"), force="mesh")
    return MeshShape("teapot.obj", np.asarray(m.vertices) * 0.15, np.asarray(m.faces))


def _roughness(img: np.ndarray, mask: np.ndarray) -> float:
    """Mean |second difference| of intensity along rows, inside the mask (eroded by 2)."""
    inner = mask.copy()
    for ax in (0, 1):
        for s in (-2, -1, 1, 2):
            inner &= np.roll(mask, s, axis=ax)
    g = img.astype(np.float64).mean(axis=2)
    d2 = np.abs(g[:, :-2] - 2 * g[:, 1:-1] + g[:, 2:])
    keep = inner[:, :-2] & inner[:, 1:-1] & inner[:, 2:]
    return float(d2[keep].mean())


def test_the_teapot_is_shaded_smooth_in_the_frames_only():
    """The written frames shade loaded meshes smooth; the images in the loop (the
    lighting sensor's Renderer default) keep the faceted teapot of the paper's runs."""
    world = World(
        {"teapot": SceneObject("teapot", _teapot(), np.eye(4), Material((0.85, 0.8, 0.7, 1.0)))},
        (Light("point", _pose((2.5, 1.0, 0.9)), intensity=25.0),),
    )
    T = look_at([-1.2, -0.9, 0.8], [0.04, 0.0, 0.236])
    with Renderer(world, CAM, smooth_meshes=True) as r:
        smooth, mask = r.render(T), r.mask("teapot", T, alone=True)
    with Renderer(world, CAM) as r:
        flat = r.render(T)
    rs, rf = _roughness(smooth, mask), _roughness(flat, mask)
    assert mask.sum() > 5000
    assert rs < 0.5 * rf, (rs, rf)


def _stage() -> tuple[World, np.ndarray]:
    grey = Material((0.7, 0.7, 0.7, 1.0))
    objects = {
        "floor": SceneObject("floor", PlaneShape(np.array([6.0, 6.0])), np.eye(4), grey),
        "man": SceneObject("man", BoxShape(np.array([0.4, 0.4, 1.6])), _pose((0, 0, 0.8))),
    }
    return World(objects, (SUN,)), look_at([0.0, -5.0, 3.0], [0.0, 0.0, 0.3])


def test_shadows_darken_the_floor_under_the_character():
    world, T = _stage()
    # floor pixels beside the box, away from the light (the sun is at +x -y +z)
    with Renderer(world, CAM) as r:
        plain = r.render(T)
        floor = r.mask("floor", T)
    had_infty = "infty" in vars(np)  # numpy < 2 has it; 2 removed it
    with Renderer(world, CAM, style=FrameStyle(shadows=True)) as r:
        shadowed = r.render(T)
    # the shadow falls toward -x +y: the floor just left of and behind the box
    u, v = _project(T, np.array([-0.45, 0.3, 0.0]))
    box = (slice(v - 2, v + 3), slice(u - 2, u + 3))
    assert floor[box].all()
    before, after = plain[box].mean(), shadowed[box].mean()
    assert after < 0.7 * before, (before, after)
    lit = (slice(200, 230), slice(20, 60))  # open floor, foreground left: unchanged
    assert abs(int(plain[lit].mean()) - int(shadowed[lit].mean())) <= 2
    # the alias lives only inside the shadowed render: numpy is left as it was
    assert ("infty" in vars(np)) == had_infty


def _project(T: np.ndarray, P: np.ndarray) -> tuple[int, int]:
    from shotkit.geometry import se3
    from shotkit.geometry.pinhole import project, to_camera

    uv = CAM.to_pixels(project(to_camera(se3.inv(T), P[None])))[0]
    return int(uv[0]), int(uv[1])


def test_numpy_infty_is_there_inside_the_block_only():
    had = "infty" in vars(np)
    with gl.numpy_infty():
        assert np.infty == np.inf  # noqa: NPY201
    assert ("infty" in vars(np)) == had


def test_gradient_background_and_grid():
    world, T = _stage()
    top, bottom = (0.8, 0.2, 0.1), (0.1, 0.2, 0.8)
    with Renderer(world, CAM, style=FrameStyle.with_gradient(top, bottom)) as r:
        img = r.render(T)
    np.testing.assert_array_equal(
        img[0, 0],
        np.round(np.array(top) * 255 * (1 - 0.5 / 240) + np.array(bottom) * 255 * 0.5 / 240),
    )
    assert img[0, 0, 0] > img[20, 0, 0]  # red fades downward
    with Renderer(world, CAM) as r:
        plain = r.render(T)
        labels = r.render_labels(T)
    grid_lines = GridLines(spacing=0.5, extent=3.0, color=(1, 1, 0))
    with Renderer(world, CAM, style=FrameStyle(grid=grid_lines)) as r:
        grid = r.render(T)
        np.testing.assert_array_equal(r.render_labels(T), labels)  # not an object
    yellow = (grid[..., 2].astype(int) < grid[..., 0] - 40) & (plain[..., 2] >= plain[..., 0] - 5)
    assert yellow.sum() > 500
    bg = np.round(np.array(DEFAULT_BACKGROUND) * 255)
    np.testing.assert_allclose(plain[0, 0], bg, atol=1)


def test_the_film_look_keeps_a_lit_skin_ball_off_255() -> None:
    """A skin-coloured ball under walking_dialogue's lights (a point light of 20 at 3 m,
    a directional light of 2, ambient 0.3): about half its pixels clip in the flat look,
    none in the film look; its sky fills the background; the labels do not change."""
    skin = Material(color=(0.85, 0.68, 0.55, 1.0))
    ball = SceneObject("ball", SphereShape(0.3), _pose((0, 0, 1.2)), material=skin)
    point = Light("point", _pose((0.0, -2.0, 3.0)), intensity=20.0)
    sun = Light(
        "directional",
        look_at([-0.2, -0.6, 1.0], [0, 0, 0]) @ np.diag([1, -1, -1, 1]),
        intensity=2.0,
    )
    world = World({"ball": ball}, (point, sun), ambient=(0.3, 0.3, 0.3))
    T = look_at([0.0, -2.5, 1.4], [0.0, 0.0, 1.2])
    film = FrameStyle(shadows=True, tone=ToneMap(exposure=-1.0), sky=Sky())
    with Renderer(world, CAM, smooth_meshes=True) as r:
        flat = r.render(T)
        mask = r.mask("ball", T)
        labels = r.render_labels(T)
    with Renderer(world, CAM, style=film, smooth_meshes=True) as r:
        filmed = r.render(T)
        np.testing.assert_array_equal(r.render_labels(T), labels)
    clipped = [float(np.mean((img[mask] == 255).any(axis=1))) for img in (flat, filmed)]
    assert clipped[0] > 0.3 and clipped[1] == 0.0, clipped
    assert filmed[0, 0, 2] > filmed[0, 0, 0]  # a blue sky at the top
