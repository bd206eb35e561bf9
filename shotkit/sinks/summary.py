"""The ``summary`` sink: ``summary.json``, the facts of a run (``shot_summary``)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, ClassVar

from shotkit import __version__
from shotkit.camera.lens import FOCAL_METRIC, FOCUS_METRIC
from shotkit.geometry.types import Array
from shotkit.planning.follow import stall_summary
from shotkit.sim.motion import MOTION_METRICS, motion_summary
from shotkit.sim.rendered import rendered_camera
from shotkit.sim.writers import (
    clearance_summary,
    gave_way_summary,
    summary,
    visibility_summary,
    write_summary,
)
from shotkit.sinks.base import BaseSink, RenderJob, register
from shotkit.sinks.frames import FRAMES_DIR
from shotkit.sinks.stream import frame_count
from shotkit.sinks.video import video_name
from shotkit.trajectory import Trajectory

SUMMARY = "summary.json"


def _motion_metrics(traj: Trajectory) -> dict[str, Array] | None:
    """The motion metrics the measure phase put in ``traj``, if it did."""
    if all(k in traj.metrics for k in MOTION_METRICS):
        return {k: traj.metrics[k] for k in MOTION_METRICS}
    return None


def shot_summary(job: RenderJob) -> dict[str, Any]:
    """What ``summary.json`` holds for ``job``: ``sim.export.summary`` of the trajectory,
    the run's facts, the visibility over its measured frames and the clearance, and,
    when a cost follows a planned guide (``follow_plan``), ``stall``: whether the camera
    fell behind it (``planning.follow.stall_summary``), and under ``control.plan: auto``
    the reactive stalls and the spans of lost sight (``sim.stall.stall_extras``); when
    the camera has a lens,
    ``lens`` (``Lens.summary``: focal length, sensor, fit, fields of view, f-stop, focus
    range over the steps); under ``control.safety_first``, ``gave_way``: which row
    categories gave way where (``sim.export.gave_way_summary``); when it has a shake,
    ``shake`` (``Shake.summary``: its settings and the RMS and largest offsets over the
    frames). ``profile`` is the shot's resolved control profile (``cinematic`` or
    ``paper``).

    ``files`` lists ``job.written`` (the frames as one ``frames/`` entry) and the summary
    itself; ``frames`` counts the frames written in any form: every frame when a video
    holds them, else the PNGs.
    """
    prefix = f"{FRAMES_DIR}/"
    n_png = sum(1 for f in job.written if f.startswith(prefix))
    files = {f for f in job.written if not f.startswith(prefix)} | {SUMMARY}
    if n_png:
        files.add(prefix)
    video = job.outputs.video is not None and video_name(job.outputs.video) in job.written
    n_frames = frame_count(job) if video else n_png  # a video holds every frame
    extra: dict[str, Any] = {}
    stall = stall_summary(job.plan.secondary, job.trajectory)
    if job.plan.control.plan_auto:  # the reactive and lost-sight reports (opt-in)
        from shotkit.sim.stall import stall_extras  # start-up: for plan: auto only

        stall = {"stalled": False, "guides": {}} if stall is None else stall
        stall.update(
            stall_extras(
                job.plan,
                job.trajectory,
                job.frame_times,
                job.visibility,
                job.outputs.visibility_threshold,
            )
        )
    if stall is not None:
        extra["stall"] = stall
    gave_way = gave_way_summary(job.trajectory)
    if gave_way is not None:
        extra["gave_way"] = gave_way
    plan = job.plan
    if plan.lens is not None:
        focus = job.trajectory.metrics.get(FOCUS_METRIC)
        focal = job.trajectory.metrics.get(FOCAL_METRIC)
        extra["lens"] = plan.lens.summary(plan.camera, focus, focal)
    if plan.shake is not None:
        extra["shake"] = plan.shake.summary(rendered_camera(job.trajectory, plan).offsets)
    if plan.camera_path is not None:  # a measured camera: what was read, its keys' span
        path = plan.camera_path
        extra["camera_path"] = {"source": path.source, "keys": [path.start, path.end]}
    horizon = plan.control.horizon
    return summary(
        job.trajectory,
        {
            "shotkit_version": __version__,
            "source": job.source,
            "frames": n_frames,
            "fps": job.plan.fps,
            "size": list(job.outputs.size),
            "files": sorted(files),
            "visibility": visibility_summary(job.visibility, job.outputs.visibility_threshold),
            "clearance": clearance_summary(job.trajectory, job.outputs.clearance_threshold),
            "profile": plan.profile,
            "motion": motion_summary(
                job.trajectory,
                _motion_metrics(job.trajectory),
                horizon=None if horizon is None else math.degrees(horizon),
            ),
            **extra,
        },
    )


@register
class SummarySink(BaseSink):
    """Runs after the other sinks (stage 1): it lists their files."""

    name: ClassVar[str] = "summary"
    stage: ClassVar[int] = 1

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        write_summary(shot_summary(job), folder / SUMMARY)
        return [SUMMARY]
