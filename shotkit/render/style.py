"""How written frames look: background, ground grid, shadows and overlays (no OpenGL).

A :class:`FrameStyle` is what a shot's ``output`` section asks of its frames. The
default style renders exactly what shotkit always rendered: a flat background of
``DEFAULT_BACKGROUND``, no grid, no shadows, no overlays. The style is for written
frames only: images in the loop (the lighting sensor) and the visibility measurement
never get it.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Background colour (linear RGB in [0, 1]) of rendered frames.
DEFAULT_BACKGROUND = (0.12, 0.12, 0.14)

#: Overlay names, in the order they are drawn.
OVERLAYS = ("thirds", "safe_frame", "desired", "burn_in")

RGB = tuple[float, float, float]


@dataclass(frozen=True)
class GridLines:
    """A ground grid: lines along x and y every ``spacing`` (m) on the plane ``z``.

    Attributes
    ----------
    spacing : float
        Distance between lines (m).
    extent : float
        Half side of the grid (m), around the world origin.
    color : (3,) float
        Linear RGB in [0, 1]; the lines are one pixel wide and unlit (seen whatever
        the lighting).
    z : float
        Height of the plane (m); the lines are drawn 5 mm above it.
    """

    spacing: float = 1.0
    extent: float = 10.0
    color: RGB = (0.45, 0.45, 0.5)
    z: float = 0.0


@dataclass(frozen=True)
class FrameStyle:
    """The look of written frames.

    Attributes
    ----------
    background : (3,) float
        Clear colour, linear RGB in [0, 1] (with a gradient: the colour of partly
        covered edge pixels, the mean of the gradient's ends).
    gradient : ((3,) float, (3,) float) or None
        A vertical background gradient, top colour then bottom colour.
    shadows : bool
        Directional and spot lights cast shadows.
    grid : GridLines or None
        A ground grid.
    overlays : tuple of str
        Names from ``OVERLAYS``: rule-of-thirds lines, safe-frame rectangles (action
        90%, title 80%), the desired feature positions, a burn-in of shot name, frame
        and time.
    """

    background: RGB = DEFAULT_BACKGROUND
    gradient: tuple[RGB, RGB] | None = None
    shadows: bool = False
    grid: GridLines | None = None
    overlays: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        unknown = [o for o in self.overlays if o not in OVERLAYS]
        if unknown:
            raise ValueError(f"unknown overlays {unknown} (known: {', '.join(OVERLAYS)})")

    @classmethod
    def with_gradient(cls, top: RGB, bottom: RGB, **kw: object) -> FrameStyle:
        """A style whose background runs from ``top`` to ``bottom``."""
        mid = tuple(0.5 * (a + b) for a, b in zip(top, bottom, strict=True))
        return cls(background=mid, gradient=(top, bottom), **kw)  # type: ignore[arg-type]
