"""Maximize the mean intensity of a target's pixels (Marchand & Courty, eq. 14-15).

The cost, over the region ``Omega`` (the target's visible pixels, optionally eroded by
``erode`` pixels), ``n = |Omega|``::

    h = -(1/n) sum_Omega I(x, y)          (I: linear intensity, see sensor.py)

The sign is negative because the control law *descends* secondary costs
(``v = ... - P (w g)``): descending ``h`` raises the mean intensity. The positive mean is
reported as the metric ``mean_intensity``.

Gradient (``dh/dt = g . v``, camera twist ``v``). Assumption, **brightness constancy**:
the intensity belongs to the surface point and moves with the point's image. True for
a Lambertian surface under fixed lights (its shading ``n . l`` does not depend on where
the camera is), so a camera motion changes the image only through *what it sees and
where*: ``I(x, t + dt) = I(x - u dt, t)`` with ``u = (Lx v, Ly v)`` the motion field of
each pixel's surface point at its depth-buffer depth (point interaction rows), hence
``dI/dt = -(I_x Lx + I_y Ly) v`` at a fixed pixel. (pyrender's PBR shading adds a small
view-dependent specular part, strongest at grazing angles near the limb: that part is
what the assumption misses.) The region moves with the same field: its border is the
target's silhouette, whose normal velocity is the normal motion of the contour's
surface points, even for a smooth occluding contour such as a sphere's limb (the point
that grazes the ray slides along the ray). Differentiating the sum and the count over
the moving region, ``W`` the indicator of ``Omega``::

    d/dt sum I W = -sum grad(I W) . u,        d n/dt = -sum grad(W) . u
    d/dt mean    = -(1/n) sum grad F . u,     F = (I - mean) W

    g = (1/n) sum (F_x Lx + F_y Ly)           F_x = fx dF/du, F_y = fy dF/dv

Inside the region ``grad F = grad I``: the paper's ``sum (I_x Lx + I_y Ly)`` term. The
steps of ``F`` on the border (``I - mean`` to 0) are the pixels gained or lost as the
silhouette moves, and the change of ``n``. The sum is a finite-volume one over pixel
faces, with the silhouette's depth on the border (``_image``): near a limb the motion
field has a square-root singularity that central differences at pixel centres miss.

Sign: the paper writes ``dh/dr = +(1/n) sum (I_x Lx + I_y Ly)`` for ``h = +mean``,
the derivative of the *current image sampled at moving points*. With brightness
constancy the image content moves instead, and the sign flips (a camera circling
toward the light sees the surface points move away from the light's side of the
image, while the lit part grows). Finite differences of rendered and analytic images
(tests/lighting) confirm the sign used here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.errors import ShotkitError
from shotkit.geometry.types import Array, Pose, Vec3
from shotkit.lighting import _image
from shotkit.render.sensor import DEFAULT_RESOLUTION, Observation, Sensor
from shotkit.scene.world import Light, World
from shotkit.tasks.secondary import CostEval, StepContext

#: Fewer region pixels than this: the cost is flat (value 0, gradient 0, metrics NaN).
MIN_PIXELS = 16


def observation(ctx: StepContext, cost_name: str) -> Observation:
    """The sensor's view at this step (shared by the costs of one step: the sensor caches)."""
    sensor: Sensor | None = ctx.sensor
    if sensor is None:
        raise ShotkitError(
            f"secondary cost '{cost_name}' needs an image sensor: run the simulation with"
            " simulate(plan, sensor=shotkit.lighting.make_sensor(plan))"
        )
    return sensor.observe(ctx.T_wc, ctx.t)


def light_axis_distance(camera_centre: Vec3, target_centre: Vec3, light: Light) -> float:
    """Distance (m) from the camera centre to the half-line from the target toward a light.

    The half-line starts at the target's centre and goes toward the light's position
    (point, spot) or against the light's travel direction (directional lights shine
    along their frame's -z). Behind the target (the dark side), the distance is to the
    target's centre.
    """
    o = np.asarray(target_centre, dtype=np.float64)
    if light.kind == "directional":
        d = np.asarray(light.T_wl[:3, 2], dtype=np.float64)
    else:
        d = np.asarray(light.position, dtype=np.float64) - o
    nd = float(np.linalg.norm(d))
    rel = np.asarray(camera_centre, dtype=np.float64) - o
    if nd < 1e-12:
        return float(np.linalg.norm(rel))
    d = d / nd
    s = max(0.0, float(rel @ d))
    return float(np.linalg.norm(rel - s * d))


def _axis_metric(world: World, target: str, light: int | None, T_wc: Pose, t: float) -> float:
    if not world.lights:
        return math.nan
    if light is None:
        pick = [lt for lt in world.lights if lt.kind != "directional"] or list(world.lights)
        lt = pick[0]
    else:
        lt = world.lights[light]
    return light_axis_distance(T_wc[:3, 3], world.pose(target, t)[:3, 3], lt)


def intensity_gradient(
    obs: Observation, mask: np.ndarray, erode: int = 0
) -> tuple[float, Array, int]:
    """``(mean intensity, g, n)``: the positive mean over the region and the gradient ``g``
    (6,) of ``h = -mean`` (see the module docstring); ``n = 0`` for an empty region."""
    reg = _image.region(mask, obs.camera, erode)
    if reg.n == 0:
        return math.nan, np.zeros(6), 0
    W = reg.inside
    I = reg.crop(obs.gray)
    mean = float(I[W].mean())
    F = np.where(W, I - mean, 0.0)
    kin = _image.kinematics(reg.crop(obs.depth), reg, reg.crop(mask))
    g = _image.face_flow_gradient(F, reg, kin) / reg.n
    return mean, g, reg.n


@dataclass(frozen=True)
class LightingCost:
    """A secondary cost read on the rendered image of a target's visible pixels: the
    value and gradient a subclass measures (:meth:`measure`), descended as ``-value``;
    flat (0, zero gradient) when fewer than ``MIN_PIXELS`` pixels are seen.

    Attributes
    ----------
    target : str
        Object whose visible pixels are measured.
    name : str
        Column label.
    resolution : (width, height)
        Control resolution of the sensor (``make_sensor`` reads it).
    erode : int
        Pixels removed from the target's rim before measuring.
    """

    target: str
    name: str = "lighting"
    resolution: tuple[int, int] = DEFAULT_RESOLUTION
    erode: int = 0

    def measure(self, obs: Observation, mask: np.ndarray) -> tuple[float, Array, int]:
        """``(value, g, n)``: the figure over the region, the gradient (6,) of
        ``h = -value`` and the region's pixel count."""
        raise NotImplementedError

    def metrics(self, value: float, n: int, ctx: StepContext) -> dict[str, float]:
        """The step's metrics; ``value`` is NaN when fewer than ``MIN_PIXELS`` are seen."""
        raise NotImplementedError

    def evaluate(self, ctx: StepContext) -> CostEval:
        obs = observation(ctx, self.name)
        value, g, n = self.measure(obs, obs.mask_of(self.target))
        metrics = self.metrics(value if n >= MIN_PIXELS else math.nan, n, ctx)
        if n < MIN_PIXELS:
            return CostEval(0.0, np.zeros(6), metrics)
        return CostEval(-value, g, metrics)


@dataclass(frozen=True)
class MaximizeIntensity(LightingCost):
    """Secondary cost: move where the target looks brightest (image in the loop).

    Attributes
    ----------
    target, name, resolution, erode
        As :class:`LightingCost`'s (``target``: the object whose visible pixels are
        averaged).
    light : int or None
        Index into ``world.lights`` of the light whose target-light axis distance is
        reported as ``light_axis_distance`` (None: the first point or spot light, else
        the first light).

    Metrics: ``mean_intensity`` (the positive mean, NaN when fewer than ``MIN_PIXELS``
    pixels are seen), ``target_pixels`` (region size), ``light_axis_distance`` (m, see
    :func:`light_axis_distance`).
    """

    name: str = "maximize_intensity"
    light: int | None = None

    def measure(self, obs: Observation, mask: np.ndarray) -> tuple[float, Array, int]:
        return intensity_gradient(obs, mask, self.erode)

    def metrics(self, value: float, n: int, ctx: StepContext) -> dict[str, float]:
        return {
            "mean_intensity": value,
            "target_pixels": float(n),
            "light_axis_distance": _axis_metric(
                ctx.world, self.target, self.light, ctx.T_wc, ctx.t
            ),
        }
