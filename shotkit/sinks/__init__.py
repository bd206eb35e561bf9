"""Output sinks: what a run writes, one module per kind, registered by ``name``.

Importing this package registers every sink: ``frames`` (PNG), ``plots``, ``csv``,
``npz``, ``camera`` (``camera_rendered.csv``), ``gltf``, ``usd``, ``summary``, and the
frame sinks fed by ``frames``: ``video`` (MP4, GIF) and ``contact_sheet``. A new output
kind is one module with a class decorated by :func:`register`, imported here.
"""

from shotkit.sinks import (  # noqa: F401  (registers the sinks)
    camera_csv,
    export,
    frames,
    plots,
    summary,
    tables,
    video,
)
from shotkit.sinks.base import (
    PNG_COMPRESS_LEVEL,
    BaseSink,
    Progress,
    RenderJob,
    Sink,
    known_sinks,
    register,
    sink_class,
    write_outputs,
)
from shotkit.sinks.frames import PngWriter, write_png
from shotkit.sinks.summary import shot_summary

__all__ = [
    "PNG_COMPRESS_LEVEL",
    "BaseSink",
    "PngWriter",
    "Progress",
    "RenderJob",
    "Sink",
    "known_sinks",
    "register",
    "shot_summary",
    "sink_class",
    "write_outputs",
    "write_png",
]
