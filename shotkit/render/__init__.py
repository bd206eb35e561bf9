"""Rendering: pyrender scene building, offscreen renderer, frame sampling and sinks.

Importing this package does not load OpenGL: only ``shotkit.render.gl`` imports
pyrender / PyOpenGL, inside its functions.
"""

from shotkit.render.frames import PNG_COMPRESS_LEVEL, render_frames, write_png
from shotkit.render.gl import context_created, cv_to_gl, ensure_platform
from shotkit.render.renderer import Renderer, Visibility
from shotkit.render.sampling import frame_times, pose_at, sample_poses, trajectory_frames

__all__ = [
    "PNG_COMPRESS_LEVEL",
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
    "write_png",
]
