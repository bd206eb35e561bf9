"""Builders of the lighting costs, and the image sensor a compiled plan needs.

``maximize_intensity`` and ``maximize_contrast`` are named by their file models in
``shotkit.shotfile.lighting``; :func:`make_sensor` creates the sensor
(``simulate(plan, sensor=make_sensor(plan))``; close it after).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from shotkit.errors import EntryProblem
from shotkit.geometry.types import Pose
from shotkit.lighting.contrast import MaximizeContrast
from shotkit.lighting.intensity import LightingCost, MaximizeIntensity
from shotkit.render.sensor import RenderSensor
from shotkit.scene.world import World
from shotkit.shotfile.lighting import MaximizeContrastSpec, MaximizeIntensitySpec

if TYPE_CHECKING:  # the compiler imports this module's builders
    from shotkit.compile.plan import Plan

__all__ = ["lighting_costs", "make_sensor", "maximize_contrast", "maximize_intensity"]


def maximize_intensity(
    entry: MaximizeIntensitySpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> MaximizeIntensity:
    """Raises ``EntryProblem`` when ``light`` is not a light of the scene."""
    if entry.light is not None and entry.light >= len(world.lights):
        raise EntryProblem(
            ("light",),
            f"{entry.kind}: light {entry.light} does not exist"
            f" (the scene has {len(world.lights)} light(s))",
        )
    res = (int(entry.resolution[0]), int(entry.resolution[1]))
    return MaximizeIntensity(entry.target.object, name, res, entry.erode, entry.light)


def maximize_contrast(
    entry: MaximizeContrastSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> MaximizeContrast:
    res = (int(entry.resolution[0]), int(entry.resolution[1]))
    return MaximizeContrast(entry.target.object, name, res, entry.erode, entry.sigma)


def lighting_costs(plan: Plan) -> list[LightingCost]:
    """The image-in-the-loop costs among the plan's secondary costs."""
    return [wc.cost for wc in plan.secondary if isinstance(wc.cost, LightingCost)]


def make_sensor(plan: Plan) -> RenderSensor | None:
    """The RenderSensor the plan's lighting costs need, or None when it has none.

    One sensor serves every lighting cost of the plan (their targets' masks come from
    one label pass); its target is the first cost's. Opens a GL context: ``close()`` it
    once the simulation is done.

    Raises
    ------
    ValueError
        Two lighting costs ask for different resolutions.
    RenderError
        No OpenGL context could be made.
    """
    costs = lighting_costs(plan)
    if not costs:
        return None
    resolutions = {c.resolution for c in costs}
    if len(resolutions) > 1:
        raise ValueError(
            "the lighting costs ask for different control resolutions "
            f"({', '.join(f'{w}x{h}' for w, h in sorted(resolutions))}): give them one"
        )
    return RenderSensor(plan.world, plan.camera, costs[0].resolution, costs[0].target)
