"""How written frames look: background, sky, ground grid, shadows, tone map, depth of
field and overlays (no OpenGL).

A :class:`FrameStyle` is what a shot's ``output`` section asks of its frames. The
dataclass's default is the flat look, exactly what shotkit always rendered: a flat
background of ``DEFAULT_BACKGROUND``, no grid, no shadows, no tone map, no overlays.
A shot's default is the film look (``output.look: film``, resolved by
``sinks.output_plan.frame_style``): shadows, a sky, a ground grid and a filmic tone
map (``shotkit.render.look``). The style is for written frames only: images in the
loop (the lighting sensor) and the visibility measurement never get it.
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
class ToneMap:
    """Exposure and filmic tone curve of the colour image (``shotkit.render.look``).

    Attributes
    ----------
    exposure : float
        Exposure in stops (EV): the scene's light is multiplied by ``2 ** exposure``
        before the curve.
    headroom : float
        Lights and ambient are divided by this before pyrender's 8-bit clamp, so
        linear values up to ``headroom`` (1: the flat look's white) keep their detail.
    """

    exposure: float = 0.0
    headroom: float = 4.0


@dataclass(frozen=True)
class Sky:
    """A sky by ray elevation where nothing is drawn: display colours in [0, 1].

    Attributes
    ----------
    zenith, horizon : (3,) float
        Colour straight up and at the horizon.
    ground : (3,) float
        Haze below the horizon (seen where no floor is).
    """

    zenith: RGB = (0.33, 0.48, 0.72)
    horizon: RGB = (0.74, 0.79, 0.85)
    ground: RGB = (0.56, 0.56, 0.57)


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
    tone : ToneMap or None
        Exposure and filmic tone map; None: pyrender's clamped output as it is.
    sky : Sky or None
        A sky where nothing is drawn (in place of ``background`` and ``gradient``).
    depth_of_field : bool
        Blur by the lens's circle of confusion (``shotkit.render.dof``); the frames
        then need each frame's focus (``FrameLook.focus``).
    """

    background: RGB = DEFAULT_BACKGROUND
    gradient: tuple[RGB, RGB] | None = None
    shadows: bool = False
    grid: GridLines | None = None
    overlays: tuple[str, ...] = ()
    tone: ToneMap | None = None
    sky: Sky | None = None
    depth_of_field: bool = False

    def __post_init__(self) -> None:
        unknown = [o for o in self.overlays if o not in OVERLAYS]
        if unknown:
            raise ValueError(f"unknown overlays {unknown} (known: {', '.join(OVERLAYS)})")

    @classmethod
    def with_gradient(cls, top: RGB, bottom: RGB, **kw: object) -> FrameStyle:
        """A style whose background runs from ``top`` to ``bottom``."""
        mid = tuple(0.5 * (a + b) for a, b in zip(top, bottom, strict=True))
        return cls(background=mid, gradient=(top, bottom), **kw)  # type: ignore[arg-type]
