"""Everything that touches pyrender / OpenGL: platform, context, scene, passes.

This is the only module of shotkit that imports pyrender or PyOpenGL, and it does so
inside functions: importing shotkit (or this module) never loads OpenGL.

Platform
--------
PyOpenGL chooses its platform (EGL, OSMesa, GLX) once, at its first import, from the
``PYOPENGL_PLATFORM`` environment variable. ``ensure_platform`` (``shotkit.glplatform``,
below this package and the engines, with the process's context flag) therefore runs before
any OpenGL import and sets ``PYOPENGL_PLATFORM=egl`` (headless; Mesa llvmpipe without a
GPU) unless the user set the variable. When this default fails to make a context,
``offscreen`` probes OSMesa in a fresh subprocess (a process that has loaded PyOpenGL
for EGL cannot simply switch); if OSMesa works there, this process drops its PyOpenGL
and pyrender modules, switches to ``osmesa`` and retries. Worker processes started
afterwards inherit the choice through the environment. A platform the user chose is
never second-guessed. When nothing works, a ``RenderError`` (exit code 4) says what to
install.

Poses
-----
shotkit's camera frame is x right, y down, z forward; an OpenGL camera looks down its
-z with y up. ``cv_to_gl`` is the one conversion: ``T_gl = T_wc @ diag(1, -1, -1, 1)``.
pyrender lights shine along -z of their pose, the convention of ``shotkit`` lights, so
light poses are used as they are.

Shadows
-------
pyrender 0.1.45 computes mesh bounds (for its shadow cameras) with ``np.infty``, which
NumPy 2 removed. ``numpy_infty`` puts the alias back for the duration of one shadowed
render only, and removes it again: nothing is patched at import, and renders without
shadows never see it.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.errors import RenderError
from shotkit.geometry.interchange import camera_to_gl
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array, Pose
from shotkit.glplatform import (
    PLATFORM_ENV,
    ensure_platform,
    mark_context_created,
    platform_defaulted,
)
from shotkit.render.meshes import shape_mesh
from shotkit.render.style import GridLines
from shotkit.scene.world import World

_INSTALL_HINT = (
    "install Mesa EGL (Debian/Ubuntu: libegl1 libegl-mesa0) or OSMesa (libosmesa6, and "
    "PyOpenGL >= 3.1.5: the 3.1.0 that pyrender pins lacks OSMesaCreateContextAttribs); "
    "OSMesa is tried when EGL fails, or set PYOPENGL_PLATFORM=osmesa"
)


# --------------------------------------------------------------------------- poses
def cv_to_gl(T_wc: Pose) -> Pose:
    """OpenGL camera pose (4, 4) of a CV camera pose ``T_wc`` (4, 4).

    ``T_gl = T_wc @ diag(1, -1, -1, 1)``: same centre, y and z axes flipped, so the
    OpenGL camera looks down its -z (= CV +z) with its y up (= CV -y).
    """
    return camera_to_gl(T_wc)


# ------------------------------------------------------------------------ platform
def _forget_opengl_modules() -> None:
    for name in list(sys.modules):
        if name == "OpenGL" or name.startswith(("OpenGL.", "pyrender")):
            del sys.modules[name]


_PROBE = """
import pyrender
r = pyrender.OffscreenRenderer(8, 8)
r.delete()
print("ok")
"""


def probe_platform_subprocess(platform: str, timeout: float = 120.0) -> str | None:
    """Try to make a context with ``platform`` in a fresh Python; None if it works.

    Returns the reason (last line of the error) when it does not.
    """
    env = dict(os.environ)
    env[PLATFORM_ENV] = platform
    try:
        res = subprocess.run(
            [sys.executable, "-c", _PROBE],
            env=env,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"{type(exc).__name__}: {exc}"
    if res.returncode == 0 and res.stdout.strip().endswith("ok"):
        return None
    lines = [ln for ln in res.stderr.strip().splitlines() if ln.strip()]
    return lines[-1] if lines else f"exit code {res.returncode}"


def _new_offscreen(width: int, height: int) -> Any:
    import pyrender  # after ensure_platform; start-up: ~1 s

    return pyrender.OffscreenRenderer(int(width), int(height))


def _reason(exc: BaseException) -> str:
    msg = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {msg[-1]}" if msg else type(exc).__name__


def offscreen(width: int, height: int) -> Any:
    """A ``pyrender.OffscreenRenderer`` of ``width`` x ``height`` pixels.

    Raises
    ------
    RenderError
        When no OpenGL context can be made (see the module docstring for the fallback).
    """
    plat = ensure_platform()
    try:
        r = _new_offscreen(width, height)
    except Exception as exc:
        first = _reason(exc)
        if not (plat == "egl" and platform_defaulted()):
            raise RenderError(
                f"no OpenGL context ({PLATFORM_ENV}={plat}: {first}): {_INSTALL_HINT}"
            ) from exc
        why = probe_platform_subprocess("osmesa")
        if why is not None:
            raise RenderError(
                f"no OpenGL context (EGL: {first}; OSMesa: {why}): {_INSTALL_HINT}"
            ) from exc
        _forget_opengl_modules()
        os.environ[PLATFORM_ENV] = "osmesa"
        try:
            r = _new_offscreen(width, height)
        except Exception as exc2:
            raise RenderError(
                f"no OpenGL context (EGL: {first}; OSMesa in this process: "
                f"{_reason(exc2)}); set {PLATFORM_ENV}=osmesa before starting: {_INSTALL_HINT}"
            ) from exc2
    mark_context_created()
    return r


def probe() -> str | None:
    """Make a tiny context and render an empty scene; None if it works, else why.

    The context is made in this process (so it can no longer fork render workers).
    """
    try:
        r = offscreen(8, 8)
    except RenderError as exc:
        return str(exc)
    try:
        import pyrender  # after ensure_platform; start-up: ~1 s

        scene = pyrender.Scene()
        scene.add(pyrender.IntrinsicsCamera(8.0, 8.0, 4.0, 4.0), pose=np.eye(4))
        r.render(scene)
    except Exception as exc:
        return f"OpenGL context made but rendering failed: {_reason(exc)}"
    finally:
        r.delete()
    return None


# ------------------------------------------------------------------------- shadows
_INFTY = "infty"  # the alias pyrender reads (spelled out of reach of NumPy-2 linters)


@contextmanager
def numpy_infty() -> Iterator[None]:
    """Within the block, ``np.infty`` is ``np.inf`` (NumPy 2 removed the alias).

    Used around pyrender's shadowed render only (``pyrender.Mesh.bounds``). When the
    alias exists (NumPy 1), nothing is changed; otherwise it is removed on leaving.
    """
    if _INFTY in vars(np):
        yield
        return
    setattr(np, _INFTY, np.inf)
    try:
        yield
    finally:
        delattr(np, _INFTY)


# --------------------------------------------------------------------------- scene
def grid_lines(grid: GridLines) -> Array:
    """End points (2 n, 3) of the grid's n line segments, 5 mm above ``grid.z``."""
    n = int(np.floor(grid.extent / grid.spacing + 1e-9))
    ticks = np.arange(-n, n + 1) * grid.spacing
    e, z = grid.extent, grid.z + 1e-3
    segs = []
    for c in ticks:
        segs += [[c, -e, z], [c, e, z], [-e, c, z], [e, c, z]]
    return np.asarray(segs, dtype=np.float64)


@dataclass
class GLScene:
    """A pyrender scene built from a World.

    Attributes
    ----------
    scene : pyrender.Scene
    camera_node : pyrender.Node
        Pose: ``cv_to_gl(T_wc)``.
    nodes : dict[str, pyrender.Node]
        Mesh node of each rendered object (visible objects only), in World order.
    moving : tuple[str, ...]
        Names of the rendered objects whose pose changes over time.
    """

    scene: Any
    camera_node: Any
    nodes: dict[str, Any]
    moving: tuple[str, ...]


def _material(mat: Any) -> Any:
    import pyrender  # after ensure_platform; start-up: ~1 s

    color = [float(c) for c in mat.color]
    return pyrender.MetallicRoughnessMaterial(
        baseColorFactor=color,
        metallicFactor=float(mat.metallic),
        roughnessFactor=float(mat.roughness),
        alphaMode="BLEND" if color[3] < 1.0 else "OPAQUE",
    )


def _light(light: Any) -> Any:
    import pyrender  # after ensure_platform; start-up: ~1 s

    color = np.asarray(light.color, dtype=np.float64)
    if light.kind == "point":
        return pyrender.PointLight(color=color, intensity=float(light.intensity))
    if light.kind == "directional":
        return pyrender.DirectionalLight(color=color, intensity=float(light.intensity))
    if light.kind == "spot":
        return pyrender.SpotLight(
            color=color,
            intensity=float(light.intensity),
            innerConeAngle=float(light.inner_cone),
            outerConeAngle=float(light.outer_cone),
        )
    raise RenderError(f"unknown light kind {light.kind!r} (point, directional, spot)")


def build_scene(
    world: World,
    camera: PinholeCamera,
    *,
    background: tuple[float, float, float],
    znear: float,
    zfar: float,
    t: float = 0.0,
    grid: GridLines | None = None,
    smooth_meshes: bool = False,
) -> GLScene:
    """A pyrender scene of ``world`` at time ``t`` seen through ``camera``.

    Objects with ``visible=False`` are left out. ``grid``: a ground grid (not an object:
    it has no label and is left out of segmentation passes). ``smooth_meshes``: loaded
    meshes shaded smooth (the written frames; ``render.meshes.shape_mesh``). The camera is a
    ``pyrender.IntrinsicsCamera(fx, fy, cx, cy, znear, zfar)``; its node starts at the
    identity (set it with ``set_camera``).
    """
    ensure_platform()
    import pyrender  # after ensure_platform; start-up: ~1 s
    import trimesh  # start-up: trimesh costs ~0.7 s

    from shotkit.render.ordered import OrderedScene  # imports pyrender: after the platform

    scene = OrderedScene(
        bg_color=[*(float(c) for c in background), 1.0],
        ambient_light=[float(c) for c in world.ambient],
    )
    nodes: dict[str, Any] = {}
    moving: list[str] = []
    for name, obj in world.objects.items():
        if not obj.visible:
            continue
        m = shape_mesh(obj.shape, smooth_meshes)
        tm = trimesh.Trimesh(
            vertices=m.vertices,
            faces=m.faces,
            vertex_normals=m.normals,
            process=False,
        )
        mesh = pyrender.Mesh.from_trimesh(tm, material=_material(obj.material), smooth=m.smooth)
        nodes[name] = scene.add(mesh, name=name, pose=world.pose(name, t))
        if world.is_moving(name):
            moving.append(name)
    if grid is not None:  # GL lines: one pixel wide at any distance, unlit
        lines = pyrender.MetallicRoughnessMaterial(
            baseColorFactor=[0.0, 0.0, 0.0, 1.0],
            emissiveFactor=[float(c) for c in grid.color],
            metallicFactor=0.0,
            roughnessFactor=1.0,
        )
        prim = pyrender.Primitive(positions=grid_lines(grid), mode=1, material=lines)
        scene.add(pyrender.Mesh([prim]), name="grid")
    for i, light in enumerate(world.lights):
        scene.add(_light(light), name=f"light{i}", pose=np.asarray(light.T_wl, dtype=np.float64))
    cam = pyrender.IntrinsicsCamera(
        fx=camera.fx, fy=camera.fy, cx=camera.cx, cy=camera.cy, znear=znear, zfar=zfar
    )
    camera_node = scene.add(cam, name="camera", pose=np.eye(4))
    return GLScene(scene, camera_node, nodes, tuple(moving))


def scale_lights(gs: GLScene, scale: float) -> None:
    """Multiply every light's intensity and the ambient light of ``gs`` by ``scale``
    (the film look's headroom, ``render.look``)."""
    for node in gs.scene.light_nodes:
        node.light.intensity = float(node.light.intensity) * scale
    gs.scene.ambient_light = np.asarray(gs.scene.ambient_light, dtype=np.float64) * scale


def set_intrinsics(gs: GLScene, camera: PinholeCamera) -> None:
    """Give the scene's camera the focal lengths and principal point of ``camera``."""
    cam = gs.camera_node.camera
    cam.fx, cam.fy, cam.cx, cam.cy = camera.fx, camera.fy, camera.cx, camera.cy


def set_camera(gs: GLScene, T_wc: Pose) -> None:
    """Place the camera at ``T_wc`` (4, 4), CV convention."""
    gs.scene.set_pose(gs.camera_node, cv_to_gl(T_wc))


def set_time(gs: GLScene, world: World, t: float) -> None:
    """Move the moving objects to ``world.pose(name, t)``."""
    for name in gs.moving:
        gs.scene.set_pose(gs.nodes[name], world.pose(name, t))


# -------------------------------------------------------------------------- passes
def color_pass(r: Any, gs: GLScene, shadows: bool = False) -> np.ndarray:
    """RGB image (H, W, 3) uint8 of the scene.

    ``shadows``: directional and spot lights cast shadows (pyrender's shadow maps;
    point lights never do).
    """
    return color_depth_pass(r, gs, shadows)[0]


def color_depth_pass(r: Any, gs: GLScene, shadows: bool = False) -> tuple[np.ndarray, Array]:
    """RGB image (H, W, 3) uint8 and depth (H, W) float32 (0 where empty), one pass."""
    import pyrender  # after ensure_platform; start-up: ~1 s

    flags = pyrender.RenderFlags.NONE
    if not shadows:
        color, depth = r.render(gs.scene, flags=flags)
    else:
        flags |= pyrender.RenderFlags.SHADOWS_DIRECTIONAL | pyrender.RenderFlags.SHADOWS_SPOT
        with numpy_infty():
            color, depth = r.render(gs.scene, flags=flags)
    return np.ascontiguousarray(color), np.asarray(depth)


def depth_pass(r: Any, gs: GLScene) -> Array:
    """Depth (H, W) float32: camera-frame Z (m) of the nearest surface, 0 where empty."""
    import pyrender  # after ensure_platform; start-up: ~1 s

    return np.asarray(r.render(gs.scene, flags=pyrender.RenderFlags.DEPTH_ONLY))


def seg_pass(r: Any, gs: GLScene, colors: dict[str, tuple[int, int, int]]) -> np.ndarray:
    """Segmentation image (H, W, 3) uint8: each named object in its colour, else black.

    Objects not in ``colors`` are not drawn at all (they hide nothing). Multisampling
    is off in this pass, so colours are exact (no blending at edges).
    """
    import pyrender  # after ensure_platform; start-up: ~1 s

    node_map = {gs.nodes[name]: np.asarray(c, dtype=np.float64) for name, c in colors.items()}
    color, _ = r.render(gs.scene, flags=pyrender.RenderFlags.SEG, seg_node_map=node_map)
    return np.ascontiguousarray(color)
