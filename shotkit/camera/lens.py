"""The lens of a shot's camera: focal length on a sensor, f-stop, focus.

The servo sees only the pinhole camera the lens makes (``Lens.camera``, the Plan's
``camera``); the lens itself is recorded for hand-off: per control step in the
Trajectory's metrics (``focal_length_mm``, ``focus_distance``: the measure phase), per
output frame in ``camera_rendered.csv``, and in ``summary.json``. The focal length is
constant today; a controlled zoom would give it per step (a ``focal_length_mm`` metric
that the loop reports), and every reader already takes it per step or per frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.geometry.lens import SensorFit, axial_distance, fov_deg, pixel_pitch
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array
from shotkit.scene.world import World

__all__ = ["FOCAL_METRIC", "FOCUS_METRIC", "FocusPull", "Lens"]

#: Metric (and CSV column ``metric:<name>``) of the focal length per step (mm).
FOCAL_METRIC = "focal_length_mm"
#: Metric of the focus distance per step (m, along the optical axis).
FOCUS_METRIC = "focus_distance"


@dataclass(frozen=True)
class FocusPull:
    """A focus pull: from ``at`` (s) over ``over`` (s) the focus eases (smoothstep)
    from the lens's focus to ``distance`` (m) or to the depth of ``target``."""

    at: float
    over: float
    distance: float | None = None
    target: tuple[str, str | None] | None = None

    def weight(self, times: Array) -> Array:
        """The share (n,) of the pulled-to focus at each time: 0 before, 1 after."""
        s = np.clip((np.asarray(times, dtype=np.float64) - self.at) / self.over, 0.0, 1.0)
        return s * s * (3.0 - 2.0 * s)


def _target_depth(world: World, target: tuple[str, str | None], T_wc: Array, times: Array) -> Array:
    """Depth (n,) of a scene point along the optical axis of each pose, NaN behind."""
    n = np.asarray(times).shape[0]
    name, anchor = target
    P = np.array(
        [
            world.pose(name, float(t))[:3, 3]
            if anchor is None
            else world.anchor(name, anchor, float(t))
            for t in times
        ]
    ).reshape(n, 3)
    Z = axial_distance(T_wc, P)
    return np.where(Z > 0.0, Z, np.nan)


@dataclass(frozen=True)
class Lens:
    """A physical lens on a sensor.

    Attributes
    ----------
    focal_mm : float
        Focal length (mm).
    sensor_mm : (width, height)
        Sensor (filmback) size (mm).
    fit : {"fill", "overscan", "horizontal", "vertical"}
        Which part of the sensor the image covers (``shotkit.geometry.lens``).
    f_stop : float or None
        f-number ``N = f / aperture diameter`` (None: not given).
    focus_distance : float or None
        Manual focus: the distance (m) along the optical axis, held all shot.
    focus_target : (object, anchor or None) or None
        Auto-focus: the scene point whose depth is the focus distance at each time.
    sensor_name : str or None
        The preset the sensor was named by (``full_frame``...), for the summary.
    pull : FocusPull or None
        A focus pull from the focus above to another.
    """

    focal_mm: float
    sensor_mm: tuple[float, float]
    fit: SensorFit = "fill"
    f_stop: float | None = None
    focus_distance: float | None = None
    focus_target: tuple[str, str | None] | None = None
    sensor_name: str | None = None
    pull: FocusPull | None = None

    @property
    def has_focus(self) -> bool:
        """Whether the lens has a focus (manual or auto)."""
        return self.focus_distance is not None or self.focus_target is not None

    def pitch(self, width: int, height: int) -> float:
        """Size of one pixel on the sensor (mm) at a resolution ``width x height``."""
        return pixel_pitch(self.sensor_mm, (width, height), self.fit)

    def camera(self, width: int, height: int, focal_mm: float | None = None) -> PinholeCamera:
        """The pinhole camera of this lens (square pixels, centred principal point).

        Parameters
        ----------
        width, height : int
            Resolution (pixels).
        focal_mm : float, optional
            Another focal length (mm) than the lens's (a zoom).
        """
        f = (self.focal_mm if focal_mm is None else focal_mm) / self.pitch(width, height)
        return PinholeCamera(f, f, width / 2.0, height / 2.0, int(width), int(height))

    def focus(self, world: World, T_wc: Array, times: Array) -> Array | None:
        """Focus distance (m) at each pose: the manual one, or the depth of the target.

        Parameters
        ----------
        world : World
            Where the target is at each time.
        T_wc : (n, 4, 4)
            Camera poses (world).
        times : (n,)
            Their times (s).

        Returns
        -------
        (n,) or None
            Distances along the optical axis (m); NaN where the target is not in front
            of the camera (no distance to focus at). None when the lens has no focus.
        """
        n = np.asarray(times).shape[0]
        if self.focus_distance is not None:
            d = np.full(n, float(self.focus_distance))
        elif self.focus_target is not None:
            d = _target_depth(world, self.focus_target, T_wc, times)
        else:
            return None
        pull = self.pull
        if pull is None:
            return d
        if pull.distance is not None:
            d_to = np.full(n, float(pull.distance))
        else:
            assert pull.target is not None
            d_to = _target_depth(world, pull.target, T_wc, times)
        w = pull.weight(times)
        mixed = (1.0 - w) * d + w * d_to
        return np.where(w <= 0.0, d, np.where(w >= 1.0, d_to, mixed))

    def summary(
        self, camera: PinholeCamera, focus: Array | None, focal: Array | None = None
    ) -> dict[str, Any]:
        """The ``lens`` entry of ``summary.json``.

        ``focal_length_mm`` and the fields of view are the start's; ``focal_length``
        gives the focal length over the shot (start, end, min, max, mm), which a zoom
        changes.

        Parameters
        ----------
        camera : PinholeCamera
            The shot's camera (its resolution and the fields of view it gives).
        focus : (N,) or None
            The focus distance per step (``Lens.focus`` on the trajectory).
        focal : (N,) or None
            The focal length (mm) per step (the measure phase's ``focal_length_mm``);
            None: the lens's, all along.
        """
        f = np.zeros(0) if focal is None else np.asarray(focal, dtype=np.float64)
        f = f[np.isfinite(f)]
        if not f.size:
            f = np.full(1, self.focal_mm)
        target = None
        if self.focus_target is not None:
            name, anchor = self.focus_target
            target = name if anchor is None else f"{name}.{anchor}"
        good = focus[np.isfinite(focus)] if focus is not None else np.zeros(0)
        return {
            "focal_length_mm": self.focal_mm,
            "focal_length": {
                "start_mm": float(f[0]),
                "end_mm": float(f[-1]),
                "min_mm": float(f.min()),
                "max_mm": float(f.max()),
            },
            "sensor_mm": list(self.sensor_mm),
            "sensor": self.sensor_name,
            "sensor_fit": self.fit,
            "pixel_pitch_mm": self.pitch(camera.width, camera.height),
            "vfov_deg": fov_deg(camera.fy, camera.height),
            "hfov_deg": fov_deg(camera.fx, camera.width),
            "f_stop": self.f_stop,
            "focus": None
            if focus is None
            else {
                "mode": "manual" if self.focus_distance is not None else "target",
                "target": target,
                "min": float(good.min()) if good.size else None,
                "max": float(good.max()) if good.size else None,
                "steps_without": int(np.count_nonzero(~np.isfinite(focus))),
            },
        }
