"""Rendering: pyrender scene building, offscreen renderer, frame sampling, the image sensor.

Importing this package does not load OpenGL: only ``shotkit.render.gl`` imports
pyrender / PyOpenGL, inside its functions. The files of a run (PNG frames included) are
written by the sinks of ``shotkit.sinks``.
"""

from shotkit.glplatform import context_created, ensure_platform
from shotkit.render.dof import FrameFocus
from shotkit.render.frames import FrameLook, FrameWork, FrameWriter, render_frames
from shotkit.render.gl import cv_to_gl
from shotkit.render.renderer import Renderer, Visibility
from shotkit.render.sampling import frame_times, pose_at, sample_poses, trajectory_frames

__all__ = [
    "FrameFocus",
    "FrameLook",
    "FrameWork",
    "FrameWriter",
    "Renderer",
    "Visibility",
    "context_created",
    "cv_to_gl",
    "ensure_platform",
    "frame_times",
    "pose_at",
    "render_frames",
    "sample_poses",
    "trajectory_frames",
]
