"""Image sensors for image-in-the-loop costs: what the camera sees, on demand.

A sensor is injected into ``simulate(plan, sensor=...)`` and reaches the costs as
``StepContext.sensor``. ``observe(T_wc, t)`` returns an :class:`Observation` at the
sensor's *control resolution* (160 x 120 by default: the servo loop needs the shading,
not the detail of the output frames):

``gray`` (H, W) float64 in [0, 1]
    **Linear** intensity (relative luminance, Rec. 709 weights of linear RGB). pyrender
    writes display values ``c = linear^(1/2.2)`` (its shader's gamma, not the exact
    sRGB curve); the sensor undoes it, ``linear = c^2.2``, so ``gray`` is proportional
    to the light the surface sends back: a Lambertian surface under a light of twice
    the intensity is twice as bright. (Display values would weight dark and bright
    regions differently, and the costs would no longer be means of radiance.)
``depth`` (H, W) float
    Camera-frame Z (m) of the nearest surface, 0 where nothing is seen.
``mask`` (H, W) bool
    Pixels where the sensor's target is the **visible** (nearest) surface; other
    objects' masks come from ``mask_of(name)``.
``camera``
    The PinholeCamera of these images (the plan's camera scaled to the resolution).

Pixel ``(row i, column j)`` samples normalized coordinates
``x = (j + 0.5 - cx) / fx``, ``y = (i + 0.5 - cy) / fy`` (OpenGL pixel centres; see
:func:`pixel_grid`).

A sensor keeps its last observation, keyed by ``(t, T_wc bytes)``: two costs of one
control step share one rendering. ``RenderSensor`` renders with pyrender (one GL context,
release it with ``close()``); ``FakeSensor`` computes a Lambertian sphere analytically in
numpy, deterministic and without OpenGL, for tests.

One GL context at a time: pyrender's EGL contexts in a process share one display, and
closing one context terminates the display under the others (their next call fails
with ``EGL_BAD_DISPLAY``). Close the sensor before making another Renderer (the frame
renderer after the simulation); opening and closing them in turn works.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array, Pose
from shotkit.render.renderer import Closing, Renderer
from shotkit.scene.world import SphereShape, World
from shotkit.shotfile.lighting import DEFAULT_RESOLUTION

#: Gamma of pyrender's output encoding (``mesh.frag``: ``pow(color, 1/2.2)``).
DISPLAY_GAMMA = 2.2
#: Rec. 709 / sRGB luminance weights of linear R, G, B.
LUMA = np.array([0.2126, 0.7152, 0.0722])

# 8-bit display value -> linear intensity
_LINEAR_LUT = (np.arange(256, dtype=np.float64) / 255.0) ** DISPLAY_GAMMA


def linear_gray(rgb: np.ndarray) -> Array:
    """Linear luminance (H, W) float64 in [0, 1] of an 8-bit display image (H, W, 3)."""
    lin = _LINEAR_LUT[np.asarray(rgb, dtype=np.uint8)[..., :3]]
    return lin @ LUMA


def pixel_grid(camera: PinholeCamera) -> tuple[Array, Array]:
    """Normalized coordinates ``x`` (W,) of the columns and ``y`` (H,) of the rows."""
    x = (np.arange(camera.width, dtype=np.float64) + 0.5 - camera.cx) / camera.fx
    y = (np.arange(camera.height, dtype=np.float64) + 0.5 - camera.cy) / camera.fy
    return x.astype(np.float64), y.astype(np.float64)


@dataclass(frozen=True)
class Observation:
    """One view at the control resolution (see the module docstring for each array).

    ``labels`` (H, W) int and ``label_ids`` (object name -> label) give the visible
    pixels of every rendered object; ``mask`` is those of ``target``.
    """

    gray: Array
    depth: Array
    mask: np.ndarray
    camera: PinholeCamera
    target: str | None = None
    labels: np.ndarray | None = None
    label_ids: dict[str, int] = field(default_factory=dict)

    def mask_of(self, name: str) -> np.ndarray:
        """Visible pixels (H, W) bool of object ``name`` (all False if it is not seen).

        Raises
        ------
        KeyError
            ``name`` is not an object this sensor draws.
        """
        if name == self.target:
            return self.mask
        if self.labels is None or name not in self.label_ids:
            raise KeyError(
                f"the sensor does not draw object {name!r}"
                f" (drawn: {', '.join(sorted(self.label_ids)) or self.target})"
            )
        return self.labels == self.label_ids[name]


class Sensor(Protocol):
    """What an image-in-the-loop cost needs from ``StepContext.sensor``."""

    @property
    def camera(self) -> PinholeCamera: ...

    def observe(self, T_wc: Pose, t: float) -> Observation: ...


def _key(T_wc: Pose, t: float) -> tuple[float, bytes]:
    return float(t), np.ascontiguousarray(T_wc, dtype=np.float64).tobytes()


class RenderSensor(Closing):
    """Renders the World with pyrender at the control resolution.

    Three passes per new pose: colour, depth and object labels (the visible mask of
    every object); two if the Renderer offers ``render_color_depth`` (pyrender's colour
    pass computes the depth anyway). The last observation is cached by
    ``(t, T_wc bytes)``.

    Parameters
    ----------
    world : World
    camera : PinholeCamera
        The shot's camera; the sensor uses ``camera.scaled(*resolution)`` (same field of
        view).
    resolution : (width, height)
    target : str, optional
        Object whose visible pixels make ``Observation.mask``.

    Raises
    ------
    RenderError
        No OpenGL context could be made.
    KeyError
        ``target`` is not a rendered object (unknown, or ``visible: false``).
    """

    def __init__(
        self,
        world: World,
        camera: PinholeCamera,
        resolution: tuple[int, int] = DEFAULT_RESOLUTION,
        target: str | None = None,
    ) -> None:
        w, h = (int(resolution[0]), int(resolution[1]))
        self._camera = camera.scaled(w, h)
        self.target = target
        self._renderer: Any = Renderer(world, self._camera)
        self._ids = {name: self._renderer.label(name) for name in self._renderer.names}
        if target is not None and target not in self._ids:
            self.close()
            raise KeyError(
                f"target {target!r} is not a rendered object"
                f" (rendered: {', '.join(sorted(self._ids)) or 'none'})"
            )
        self._last: tuple[tuple[float, bytes], Observation] | None = None
        #: Number of renderings made (cache misses), for tests and benchmarks.
        self.renders = 0

    @property
    def camera(self) -> PinholeCamera:
        return self._camera

    def observe(self, T_wc: Pose, t: float) -> Observation:
        """The view from ``T_wc`` at time ``t`` (cached for a repeated pose and time)."""
        key = _key(T_wc, t)
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        r = self._renderer
        if r is None:
            raise RuntimeError("RenderSensor already closed")
        T = np.asarray(T_wc, dtype=np.float64)
        both = getattr(r, "render_color_depth", None)
        if both is not None:  # one pass for colour and depth, when the renderer has it
            rgb, depth = both(T, t)
        else:
            rgb, depth = r.render(T, t), r.render_depth(T, t)
        labels = r.render_labels(T, t)
        tid = self._ids.get(self.target) if self.target is not None else None
        obs = Observation(
            gray=linear_gray(rgb),
            depth=np.asarray(depth, dtype=np.float64),
            mask=labels == tid if tid is not None else np.zeros(labels.shape, dtype=bool),
            camera=self._camera,
            target=self.target,
            labels=labels,
            label_ids=self._ids,
        )
        self.renders += 1
        self._last = (key, obs)
        return obs

    def close(self) -> None:
        """Release the GL context (idempotent)."""
        r, self._renderer = getattr(self, "_renderer", None), None
        if r is not None:
            r.close()
        self._last = None


@dataclass(frozen=True)
class Lambert:
    """The shading of ``FakeSensor``'s sphere: ``gray = ambient + albedo * max(0, n . l)``.

    Attributes
    ----------
    albedo : float
        The diffuse reflectance (gray of a surface facing the light, before falloff).
    ambient : float
        Gray added on every lit or unlit point of the sphere.
    falloff : bool
        Divide the diffuse term by the squared distance (m^2) to the light.
    """

    albedo: float = 0.8
    ambient: float = 0.02
    falloff: bool = False


class FakeSensor:
    """A Lambertian sphere under a point light, computed analytically in numpy.

    Each pixel's ray (through its centre) is intersected with the sphere; a hit gives
    the depth, the mask and ``gray = ambient + albedo * max(0, n . l)`` (``n`` the unit
    normal, ``l`` the unit vector toward the light; with ``falloff`` also divided by the
    squared distance to the light, in metres). Background: gray 0, depth 0. The shading
    belongs to the surface (it does not depend on the viewpoint): brightness constancy
    holds exactly, which is what the costs assume. Nothing else in the world is drawn
    (no occlusion).

    Parameters
    ----------
    centre : (3,)
        Sphere centre (world), or use :meth:`from_world`.
    radius : float
    light : (3,)
        Light position (world).
    camera : PinholeCamera
        Scaled to ``resolution``.
    resolution : (int, int)
        Width and height (px) of the images.
    target : str
        The object name the mask is of (and, with ``world``, the object followed).
    shading : Lambert
        Albedo, ambient term and light falloff of the sphere.
    world : World, optional
        The world whose ``target`` the sphere follows over time (else it stays at
        ``centre``).
    """

    def __init__(
        self,
        centre: Array,
        radius: float,
        light: Array,
        camera: PinholeCamera,
        resolution: tuple[int, int] = DEFAULT_RESOLUTION,
        *,
        target: str = "sphere",
        shading: Lambert = Lambert(),
        world: World | None = None,
    ) -> None:
        self._camera = camera.scaled(int(resolution[0]), int(resolution[1]))
        self.centre = np.asarray(centre, dtype=np.float64)
        self.radius = float(radius)
        self.light = np.asarray(light, dtype=np.float64)
        self.target = target
        self.albedo = float(shading.albedo)
        self.ambient = float(shading.ambient)
        self.falloff = bool(shading.falloff)
        self._world = world
        x, y = pixel_grid(self._camera)
        self._rays = np.stack(np.broadcast_arrays(x[None, :], y[:, None], np.ones((1, 1))), -1)
        self._last: tuple[tuple[float, bytes], Observation] | None = None
        self.renders = 0

    @classmethod
    def from_world(
        cls,
        world: World,
        camera: PinholeCamera,
        target: str,
        resolution: tuple[int, int] = DEFAULT_RESOLUTION,
        **kw: Any,
    ) -> FakeSensor:
        """The sphere ``target`` of ``world`` (followed over time) under its first
        non-directional light."""
        shape = world.obj(target).shape
        if not isinstance(shape, SphereShape):
            raise TypeError(f"FakeSensor draws a sphere; {target!r} is a {type(shape).__name__}")
        lights = [lt for lt in world.lights if lt.kind != "directional"]
        if not lights:
            raise ValueError("FakeSensor needs a point or spot light in the world")
        return cls(
            world.pose(target, 0.0)[:3, 3],
            shape.radius,
            lights[0].position,
            camera,
            resolution,
            target=target,
            world=world,
            **kw,
        )

    @property
    def camera(self) -> PinholeCamera:
        return self._camera

    def close(self) -> None:
        self._last = None

    def render(self, T_wc: Pose, t: float = 0.0) -> Observation:
        """The analytic image (no cache)."""
        centre = self.centre if self._world is None else self._world.pose(self.target, t)[:3, 3]
        T_cw = se3.inv(np.asarray(T_wc, dtype=np.float64))
        c = T_cw[:3, :3] @ centre + T_cw[:3, 3]
        L = T_cw[:3, :3] @ self.light + T_cw[:3, 3]
        d = self._rays
        dd = np.einsum("...k,...k->...", d, d)
        dc = d @ c
        disc = dc * dc - dd * (float(c @ c) - self.radius**2)
        hit = (disc > 0.0) & (dc > 0.0)
        s = np.where(hit, (dc - np.sqrt(np.where(hit, disc, 0.0))) / dd, 0.0)
        hit &= s > 0.0
        P = s[..., None] * d
        n = (P - c) / self.radius
        to_l = L - P
        dist2 = np.einsum("...k,...k->...", to_l, to_l)
        nl = np.einsum("...k,...k->...", n, to_l) / np.sqrt(dist2)
        shade = self.albedo * np.maximum(nl, 0.0)
        if self.falloff:
            shade = shade / dist2
        gray = np.where(hit, self.ambient + shade, 0.0)
        return Observation(
            gray=gray,
            depth=np.where(hit, s, 0.0),
            mask=hit,
            camera=self._camera,
            target=self.target,
            labels=hit.astype(np.int32),
            label_ids={self.target: 1},
        )

    def observe(self, T_wc: Pose, t: float) -> Observation:
        """The view from ``T_wc`` at time ``t`` (cached for a repeated pose and time)."""
        key = _key(T_wc, t)
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        obs = self.render(T_wc, t)
        self.renders += 1
        self._last = (key, obs)
        return obs
