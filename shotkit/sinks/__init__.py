"""Output sinks: what a run writes, one module per kind, registered by ``name``.

Importing this package registers every sink: ``frames`` (PNG), ``plots``, ``csv``,
``npz``, ``camera`` (``camera_rendered.csv``), ``gltf``, ``usd``, ``summary``, and the
frame sinks fed by ``frames``: ``video`` (MP4, GIF) and ``contact_sheet``. A new output
kind is one module with a class decorated by :func:`register` that says when it is
wanted (``wanted(outputs)``), imported here; the import order is the running order
within a stage (``sinks.base.sink_classes``).
"""

# isort: off
from shotkit.sinks import frames, video, plots, tables  # noqa: F401  (registers the sinks)
from shotkit.sinks import camera_csv, export, summary  # noqa: F401

# isort: on
from shotkit.sinks.base import (
    PNG_COMPRESS_LEVEL,
    BaseSink,
    Progress,
    RenderJob,
    Sink,
    known_sinks,
    register,
    sink_class,
    sink_classes,
    write_outputs,
)
from shotkit.sinks.frames import PngWriter, write_png
from shotkit.sinks.output_plan import OutputFlags, OutputPlan, check_outputs, resolve_outputs
from shotkit.sinks.summary import shot_summary

__all__ = [
    "PNG_COMPRESS_LEVEL",
    "BaseSink",
    "OutputFlags",
    "OutputPlan",
    "PngWriter",
    "Progress",
    "RenderJob",
    "Sink",
    "check_outputs",
    "known_sinks",
    "register",
    "resolve_outputs",
    "shot_summary",
    "sink_class",
    "sink_classes",
    "write_outputs",
    "write_png",
]
