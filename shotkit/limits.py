"""Bounds on the work, memory and input size a shot may ask for.

Each is checked before the work starts and refused with a located error (exit 2); each
can be raised where a user may need more (the CLI's ``--max-*`` options).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["MAX_FRAME_SIDE", "Limits"]

#: Largest frame side (pixels) rendered: Mesa llvmpipe's framebuffer limit is 16384, and a
#: 16384 x 16384 frame fails there for memory; 8192 x 8192 renders.
MAX_FRAME_SIDE = 8192


@dataclass(frozen=True)
class Limits:
    """Bounds checked by the load phase.

    Attributes
    ----------
    max_steps : int
        Control steps (``timing.duration / timing.dt``).
    max_frames : int
        Output frames (``timing.duration * timing.fps``); 100,000 is over an hour at 25 fps.
    max_yaml_bytes : int
        Size of a shot or scene file.
    max_mesh_bytes : int
        Size of one mesh file.
    """

    max_steps: int = 1_000_000
    max_frames: int = 100_000
    max_yaml_bytes: int = 16 * 2**20
    max_mesh_bytes: int = 512 * 2**20
