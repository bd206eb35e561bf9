"""The physical camera of a shot file: ``camera.lens`` and ``camera.shake``.

A lens gives the focal length in millimetres on a sensor (equivalent to ``fov``: with a
sensor fit, ``shotkit.geometry.lens``), the f-stop and the focus; a shake moves the
rendered camera (never the simulated one) with seeded noise and impulses
(``shotkit.camera.shake``: the spectrum). Checks that need the rest of the shot (a
focal length given with ``fov``, an impulse after the end) are
:meth:`shotkit.shotfile.shot.CameraSpec.problems`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag, model_validator
from pydantic import Strict as StrictNumber

from shotkit.geometry.lens import SensorFit
from shotkit.shotfile.common import Int, Length, Positive, Ref, Strict

__all__ = [
    "SENSORS",
    "FocusPullSpec",
    "FocusSpec",
    "ImpulseSpec",
    "LensSpec",
    "RotationNoiseSpec",
    "ShakeSpec",
    "TranslationNoiseSpec",
]

#: Named sensor (filmback) sizes, width x height in mm.
SENSORS: dict[str, tuple[float, float]] = {
    "full_frame": (36.0, 24.0),
    "super35": (24.89, 18.66),
    "aps_c": (23.6, 15.6),
    "micro_four_thirds": (17.3, 13.0),
    "super16": (12.52, 7.41),
}
SensorName = Literal["full_frame", "super35", "aps_c", "micro_four_thirds", "super16"]

#: Smallest sensor side and focal length (mm): 10 micrometres.
MIN_MILLIMETRES = 0.01
Millimetres = Annotated[float, StrictNumber(), Field(ge=MIN_MILLIMETRES, le=1e4, description="mm")]


def _sensor_form(value: object) -> str:
    return "name" if isinstance(value, str) else "size"


# A preset or a size, told apart by the value's type: a misspelt preset is reported
# once, as an unknown name (not also as "not a valid tuple").
Sensor = Annotated[
    Annotated[SensorName, Tag("name")] | Annotated[tuple[Millimetres, Millimetres], Tag("size")],
    Discriminator(_sensor_form),
]
FStop = Annotated[float, StrictNumber(), Field(ge=0.5, le=1e3)]
Hertz = Annotated[float, StrictNumber(), Field(gt=0, le=1e3, description="Hz")]
#: RMS translation (m) and rotation (degrees) of the noise, per axis.
ShakeMetres = Annotated[float, StrictNumber(), Field(ge=0, le=10, description="m")]
ShakeDegrees = Annotated[float, StrictNumber(), Field(ge=0, le=45, description="degrees")]
KickMetres = Annotated[float, StrictNumber(), Field(ge=-10, le=10, description="m")]
KickDegrees = Annotated[float, StrictNumber(), Field(ge=-45, le=45, description="degrees")]


class FocusPullSpec(Strict):
    """A focus pull: from the focus at the start to another distance or scene point."""

    to: Ref | None = Field(None, description="the scene point the focus is pulled to")
    distance: Length | None = Field(
        None, description="the distance (m, along the optical axis) the focus is pulled to"
    )
    at: Annotated[float, StrictNumber(), Field(ge=0, le=1e6)] = Field(
        description="when the pull starts (s from the start of the shot)"
    )
    over: Annotated[float, StrictNumber(), Field(ge=0.01, le=1e6)] = Field(
        1.0,
        description="how long the pull takes (s): the distance eases from one focus to"
        " the other (smoothstep)",
    )

    @model_validator(mode="after")
    def _one(self) -> FocusPullSpec:
        if (self.to is None) == (self.distance is None):
            raise ValueError("give the pull's 'to' (a scene point) or 'distance', one of them")
        return self


class FocusSpec(Strict):
    """Focus: a fixed distance, or auto-focus on a scene point (exactly one), and an
    optional pull to another."""

    distance: Length | None = Field(
        None, description="manual focus: distance along the optical axis (m), held all shot"
    )
    target: Ref | None = Field(
        None,
        description="auto-focus: the scene point kept in focus; the focus distance is its"
        " depth along the optical axis at every step and frame",
    )
    pull: FocusPullSpec | None = Field(
        None,
        description="a focus pull: at a time, the focus eases to another scene point or distance",
    )

    @model_validator(mode="after")
    def _one(self) -> FocusSpec:
        if (self.distance is None) == (self.target is None):
            raise ValueError("give the focus 'distance' or a 'target', one of them")
        return self


class LensSpec(Strict):
    """A lens on a sensor: focal length (mm), sensor size and fit, f-stop, focus."""

    focal_length: Millimetres | None = Field(
        None,
        description="focal length (mm); instead of the camera's fov or intrinsics (default:"
        " the focal length that gives them on this sensor)",
    )
    sensor: Sensor = Field(
        "full_frame",
        description="sensor (filmback) [width, height] in mm, or a preset: full_frame"
        " 36x24, super35 24.89x18.66, aps_c 23.6x15.6, micro_four_thirds 17.3x13,"
        " super16 12.52x7.41",
    )
    fit: SensorFit = Field(
        "fill",
        description="the part of the sensor the image covers when their aspects differ:"
        " fill (the largest image inside the sensor: one side spans it, the other is"
        " cropped), overscan (the sensor inside the image), horizontal (widths equal),"
        " vertical (heights equal)",
    )
    f_stop: FStop | None = Field(
        None, description="f-number N = focal length / aperture diameter (f/2.8: 2.8)"
    )
    focus: FocusSpec | None = Field(
        None, description="focus distance: manual ({distance}) or auto-focus ({target})"
    )

    def sensor_mm(self) -> tuple[float, float]:
        """The sensor's width and height (mm)."""
        return SENSORS[self.sensor] if isinstance(self.sensor, str) else self.sensor


class _NoiseSpec(Strict):
    """Band-limited noise per camera axis (x right, y down, z forward)."""

    amplitude: float | tuple[float, float, float]  # narrowed by each kind of noise
    frequency: Hertz | tuple[Hertz, Hertz, Hertz] = Field(
        description="centre (dominant) frequency (Hz) of the noise band, one number or"
        " per axis; the band spans an octave either side"
    )

    def per_axis(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """``(amplitude, frequency)``, each per camera axis x, y, z."""
        return _three(self.amplitude), _three(self.frequency)


def _three(v: float | tuple[float, float, float]) -> tuple[float, float, float]:
    return v if isinstance(v, tuple) else (v, v, v)


class TranslationNoiseSpec(_NoiseSpec):
    """Noise of the camera's position, camera frame."""

    amplitude: ShakeMetres | tuple[ShakeMetres, ShakeMetres, ShakeMetres] = Field(
        description="RMS amplitude (m) per camera axis x, y, z (one number: the same on each)"
    )


class RotationNoiseSpec(_NoiseSpec):
    """Noise of the camera's orientation, camera frame."""

    amplitude: ShakeDegrees | tuple[ShakeDegrees, ShakeDegrees, ShakeDegrees] = Field(
        description="RMS angle (degrees) about each camera axis: x (tilt), y (pan), z (roll);"
        " one number: the same on each"
    )


class ImpulseSpec(Strict):
    """A bump at one time: ``A e^(-(t - t0) / decay) sin(2 pi frequency (t - t0))`` per axis."""

    t: Annotated[float, StrictNumber(), Field(ge=0, le=1e6)] = Field(
        description="when it starts (s from the start of the shot, within the duration)"
    )
    translation: tuple[KickMetres, KickMetres, KickMetres] | None = Field(
        None, description="envelope amplitude (m) along camera x, y, z"
    )
    rotation: tuple[KickDegrees, KickDegrees, KickDegrees] | None = Field(
        None, description="envelope amplitude (degrees) about camera x, y, z"
    )
    decay: Positive = Field(0.2, description="time constant of the envelope (s)")
    frequency: Hertz = Field(4.0, description="oscillation frequency (Hz)")

    @model_validator(mode="after")
    def _some(self) -> ImpulseSpec:
        if self.translation is None and self.rotation is None:
            raise ValueError("an impulse needs a 'translation' or a 'rotation' amplitude")
        return self


class ShakeSpec(Strict):
    """Handheld shake of the rendered camera: seeded noise, and impulses."""

    seed: Annotated[Int, Field(ge=0, le=2**32 - 1)] = Field(
        0, description="draws the noise's phases: the same seed gives the same shake"
    )
    translation: TranslationNoiseSpec | None = Field(
        None, description="noise of the camera's position (m, camera frame)"
    )
    rotation: RotationNoiseSpec | None = Field(
        None, description="noise of the camera's orientation (degrees, camera frame)"
    )
    impulses: list[ImpulseSpec] = Field(
        default_factory=list, description="bumps at given times (footsteps, hits)"
    )
