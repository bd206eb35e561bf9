"""Lighting: image-in-the-loop secondary costs (Marchand & Courty 2000, sections 4.2, 5.4).

The camera moves to where its target is well lit, judged on the rendered image itself:

- :class:`MaximizeIntensity` (eq. 14-15): mean linear intensity of the target's pixels;
- :class:`MaximizeContrast` (eq. 16-18): shading contrast (gradient energy) over them.

Both read an image sensor injected into the simulation (``StepContext.sensor``, see
:mod:`shotkit.render.sensor`): ``RenderSensor`` renders the scene with pyrender at a
control resolution, ``FakeSensor`` computes a Lambertian sphere in numpy (tests).
``make_sensor(plan)`` creates the sensor a compiled plan needs. Shot-file entries:
``maximize_intensity`` and ``maximize_contrast`` (models in
:mod:`shotkit.shotfile.lighting`, builders in :mod:`shotkit.lighting.build`).
"""

from shotkit.lighting.build import lighting_costs, make_sensor
from shotkit.lighting.contrast import MaximizeContrast, contrast_gradient
from shotkit.lighting.intensity import (
    MaximizeIntensity,
    intensity_gradient,
    light_axis_distance,
)

__all__ = [
    "MaximizeContrast",
    "MaximizeIntensity",
    "contrast_gradient",
    "intensity_gradient",
    "light_axis_distance",
    "lighting_costs",
    "make_sensor",
]
