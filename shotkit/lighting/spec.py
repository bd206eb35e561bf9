"""Shot-file models of the lighting costs, their builder, and the sensor a plan needs.

Two secondary-cost entries, discriminated by ``kind`` like the other entries of a
shot's ``secondary`` list (same ``name`` and ``weight`` fields)::

    secondary:
      - kind: maximize_intensity      # or maximize_contrast
        target: ball                  # a rendered object
        weight: 4.0
        resolution: [160, 120]        # control resolution of the rendered image

:func:`build` turns a validated entry into a cost, :func:`refs` lists its object
references for the loader's check, :func:`make_sensor` creates the image sensor a
compiled plan needs (``simulate(plan, sensor=make_sensor(plan))``; close it after).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field

from shotkit.lighting.contrast import DEFAULT_ERODE, DEFAULT_SIGMA, MaximizeContrast
from shotkit.lighting.intensity import MaximizeIntensity
from shotkit.render.sensor import DEFAULT_RESOLUTION, RenderSensor
from shotkit.scene.world import World
from shotkit.spec.common import Int, Name, NonNegative, Positive, Strict

if TYPE_CHECKING:  # compile imports the shot models, which import this module
    from shotkit.compile.plan import Plan

Loc = tuple[str | int, ...]
Pixels = Annotated[Int, Field(gt=0, le=4096)]

LightingCost = MaximizeIntensity | MaximizeContrast


class _LightingBase(Strict):
    name: Name | None = None
    weight: Positive = Field(1.0, description="gain of the secondary motion (1/s)")
    target: Name = Field(description="the rendered object whose pixels are measured")
    resolution: tuple[Pixels, Pixels] = Field(
        DEFAULT_RESOLUTION, description="control resolution (width, height) of the image"
    )


class MaximizeIntensitySpec(_LightingBase):
    """Move where the target looks brightest: its mean linear intensity (eq. 14-15)."""

    kind: Literal["maximize_intensity"]
    erode: Annotated[Int, Field(ge=0, le=16)] = Field(
        0, description="pixels removed from the target's rim before averaging"
    )
    light: Annotated[Int, Field(ge=0, le=1000)] | None = Field(
        None,
        description="index of the light whose target-light axis distance is reported"
        " (default: the first point or spot light)",
    )


class MaximizeContrastSpec(_LightingBase):
    """Move where the target shows the most shading contrast (eq. 16-18)."""

    kind: Literal["maximize_contrast"]
    erode: Annotated[Int, Field(ge=0, le=16)] = Field(
        DEFAULT_ERODE,
        description="pixels kept off the silhouette (its step is not the target's contrast)",
    )
    sigma: NonNegative = Field(DEFAULT_SIGMA, description="Gaussian pre-smoothing (pixels)")


LIGHTING_SPECS = (MaximizeIntensitySpec, MaximizeContrastSpec)
LightingSpec = Annotated[MaximizeIntensitySpec | MaximizeContrastSpec, Field(discriminator="kind")]


def build(
    spec: MaximizeIntensitySpec | MaximizeContrastSpec, world: World, name: str | None = None
) -> LightingCost:
    """The cost of a validated entry (its ``weight`` is the caller's to apply).

    Raises
    ------
    ValueError
        The target is not in the scene, is not rendered (``visible: false``), or
        ``light`` is not a light of the scene.
    """
    label = name or spec.name or spec.kind
    if spec.target not in world.objects:
        raise ValueError(
            f"{spec.kind}: unknown object '{spec.target}';"
            f" scene objects: {', '.join(sorted(world.objects))}"
        )
    if not world.obj(spec.target).visible:
        raise ValueError(
            f"{spec.kind}: object '{spec.target}' is not rendered (visible: false):"
            " its pixels cannot be measured"
        )
    res = (int(spec.resolution[0]), int(spec.resolution[1]))
    if isinstance(spec, MaximizeIntensitySpec):
        if spec.light is not None and spec.light >= len(world.lights):
            raise ValueError(
                f"{spec.kind}: light {spec.light} does not exist"
                f" (the scene has {len(world.lights)} light(s))"
            )
        return MaximizeIntensity(spec.target, label, res, spec.erode, spec.light)
    return MaximizeContrast(spec.target, label, res, spec.erode, spec.sigma)


def refs(spec: MaximizeIntensitySpec | MaximizeContrastSpec) -> list[tuple[Loc, str]]:
    """Object references of an entry, ``[(("target",), name)]``, for the loader's check."""
    return [(("target",), spec.target)]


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
