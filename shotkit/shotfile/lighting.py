"""``secondary`` entries of the lighting costs: image-in-the-loop, on rendered pixels.

::

    secondary:
      - kind: maximize_intensity      # or maximize_contrast
        target: ball                  # a rendered object
        weight: 4.0
        resolution: [160, 120]        # control resolution of the rendered image

Builders are in ``shotkit.lighting.build`` (paper eq. 14-18).
"""

from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

from pydantic import Field

from shotkit.shotfile.common import Float, Int, ObjectRef
from shotkit.shotfile.registry import SecondaryEntry

Loc = tuple[str | int, ...]
Pixels = Annotated[Int, Field(gt=0, le=4096)]

#: Control resolution of the lighting costs (width, height).
DEFAULT_RESOLUTION = (160, 120)
#: Default Gaussian pre-smoothing (pixels) of the contrast cost.
DEFAULT_SIGMA = 1.0
#: Largest Gaussian pre-smoothing (pixels): scipy's kernel, truncated at 4 sigma, has
#: ``2 round(4 sigma) + 1`` taps (513 at 64: each step filters the image with it, and a
#: wider one only blurs the control image flat).
MAX_SIGMA = 64.0
#: Default erosion (pixels) of the target's mask for the contrast cost.
DEFAULT_ERODE = 2


class _LightingBase(SecondaryEntry):
    target: ObjectRef = Field(description="the rendered object whose pixels are measured")
    resolution: tuple[Pixels, Pixels] = Field(
        DEFAULT_RESOLUTION, description="control resolution (width, height) of the image"
    )

    def check(self, objects: dict[str, Any]) -> list[tuple[Loc, str]]:
        if not objects[self.target.object].visible:
            return [
                (
                    ("target",),
                    f"object '{self.target}' is not rendered (visible: false):"
                    " its pixels cannot be measured",
                )
            ]
        return []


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
    builder: ClassVar[str] = "shotkit.lighting.build:maximize_intensity"


class MaximizeContrastSpec(_LightingBase):
    """Move where the target shows the most shading contrast (eq. 16-18)."""

    kind: Literal["maximize_contrast"]
    erode: Annotated[Int, Field(ge=0, le=16)] = Field(
        DEFAULT_ERODE,
        description="pixels kept off the silhouette (its step is not the target's contrast)",
    )
    sigma: Annotated[Float, Field(ge=0.0, le=MAX_SIGMA)] = Field(
        DEFAULT_SIGMA,
        description="Gaussian pre-smoothing of the image (pixels, 0 to 64: a kernel of at"
        " most 513 taps)",
    )
    builder: ClassVar[str] = "shotkit.lighting.build:maximize_contrast"
