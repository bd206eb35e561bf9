"""The measure phase: per-step metrics of a simulated shot that the loop itself does not
compute, added to its Trajectory before any output is written.

``measure(traj, plan, options)`` adds

- ``acc_linear``, ``acc_angular``, ``jerk_linear``, ``jerk_angular``: how smoothly the
  camera moves (``shotkit.sim.motion``);
- ``clearance`` (m): the distance from the camera centre to the nearest obstacle
  (``shotkit.constraints.clearance``), unless an obstacle cost already reported it;
- ``focal_length_mm`` and ``focus_distance`` (m, along the optical axis) of a shot whose
  camera has a lens (``shotkit.camera.lens``): the hand-off record of the lens per step;
- ``visibility:<name>``: the measured visible fraction of each target (an object, or
  an anchor's part of it: ``object.anchor``) in the output
  frames (``shotkit.render.visibility``: two segmentation passes per frame, OpenGL),
  spread onto control steps (the smallest fraction among a step's frames, NaN for a
  step without a frame);
- the composition of the subjects :class:`~shotkit.composition.CompositionAsk` names
  (``headroom:<s>``, ``lead_room:<s>``, ``thirds:<s>``... ``balance:<a>+<b>``,
  ``shotkit.composition``), only when asked: pure numpy, per step.

The plots, the CSV, the ``.npz`` and the summary then read one Trajectory. The per-frame
fractions are kept beside it (:class:`Measured`) because the summary reports frames
(how many were under the threshold), which the per-step metric cannot tell when a step
holds several frames.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from shotkit.camera.lens import FOCAL_METRIC, FOCUS_METRIC
from shotkit.compile.plan import Plan
from shotkit.composition import CompositionAsk, composition_metrics
from shotkit.geometry.types import Array
from shotkit.scene.regions import Region
from shotkit.sim.motion import motion_metrics
from shotkit.trajectory import VISIBILITY_METRIC, Trajectory

__all__ = ["MeasureOptions", "Measured", "measure"]


@dataclass(frozen=True)
class MeasureOptions:
    """What ``measure`` adds.

    Attributes
    ----------
    clearance : bool
        Add the ``clearance`` metric (when the scene has obstacles).
    motion : bool
        Add the acceleration and jerk metrics (``shotkit.sim.motion``).
    lens : bool
        Add the lens metrics (when the camera has a lens).
    visibility : tuple of str or Region
        Objects (a string) or parts of them (:class:`~shotkit.scene.regions.Region`)
        whose visible fraction is measured in the output frames (needs OpenGL when not
        empty); the metric is ``visibility:<name>``.
    composition : CompositionAsk
        Subjects (and pairs) whose composition is measured (none: no metric added).
    """

    clearance: bool = True
    motion: bool = True
    lens: bool = True
    visibility: tuple[str | Region, ...] = ()
    composition: CompositionAsk = field(default_factory=CompositionAsk)


@dataclass(frozen=True)
class Measured:
    """The result of the measure phase.

    Attributes
    ----------
    trajectory : Trajectory
        The simulated trajectory with the measured metrics in ``metrics``.
    frame_times : (F,)
        Times (s) of the output frames the visibility was measured at (empty when no
        visibility was measured).
    visibility : dict[str, (F,)]
        Per target, its visible fraction in [0, 1] at each frame.
    """

    trajectory: Trajectory
    frame_times: Array = field(default_factory=lambda: np.zeros(0))
    visibility: Mapping[str, Array] = field(default_factory=dict)


def measure(
    traj: Trajectory,
    plan: Plan,
    options: MeasureOptions = MeasureOptions(),
    progress: Callable[[int, int], None] | None = None,
) -> Measured:
    """Measure phase: clearance and visibility of ``traj``, a new Trajectory holding them.

    Parameters
    ----------
    traj : Trajectory
        The simulated shot (not modified).
    plan : Plan
        Its plan: the world (obstacles, objects to render), the camera, the frame rate.
    options : MeasureOptions
    progress : callable, optional
        ``progress(done, total)`` per measured frame.

    Returns
    -------
    Measured

    Raises
    ------
    RenderError
        Visibility is asked for and no OpenGL context can be made.
    """
    metrics = dict(traj.metrics)
    if options.motion:
        metrics.update(motion_metrics(traj))
    if options.clearance and "clearance" not in metrics:  # the obstacle cost reports its own
        from shotkit.constraints.clearance import clearance  # start-up: scipy.spatial, ~0.4 s

        task_objects = [o for task in plan.tasks for o in task.source.objects]
        c = clearance(traj.positions, traj.t, plan.world, task_objects)
        if not np.all(np.isnan(c)):
            metrics["clearance"] = c
    if options.lens and plan.lens is not None:
        if FOCAL_METRIC not in metrics:
            if traj.fov is None:
                metrics[FOCAL_METRIC] = np.full(traj.n, plan.lens.focal_mm)
            else:  # a zoom: f = f0 tan(fov0 / 2) / tan(fov / 2), the same filmback
                half = np.tan(np.radians(traj.fov) / 2.0)
                metrics[FOCAL_METRIC] = plan.lens.focal_mm * (half[0] / half)
        focus = plan.lens.focus(plan.world, traj.T_wc, traj.t)
        if focus is not None:
            metrics[FOCUS_METRIC] = focus
    if options.composition:
        metrics.update(composition_metrics(traj, plan, options.composition))
    times: Array = np.zeros(0)
    fractions: dict[str, Array] = {}
    if options.visibility:
        from shotkit.render.visibility import (  # looked up here: tests patch measure_visibility
            measure_visibility,
            per_step,
        )

        times, fractions = measure_visibility(
            traj, plan.world, plan.camera, options.visibility, plan.fps, progress=progress
        )
        for name, f in fractions.items():
            metrics[VISIBILITY_METRIC.format(name)] = per_step(traj, times, f)
    return Measured(replace(traj, metrics=metrics), times, fractions)
