"""The ``csv`` and ``npz`` sinks: ``trajectory.csv`` (``sim.export.write_csv``) and
``trajectory.npz`` (``Trajectory.save``, read back with ``Trajectory.load``)."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from shotkit.sim.writers import write_csv
from shotkit.sinks.base import BaseSink, RenderJob, register


@register
class CsvSink(BaseSink):
    """One row per control step, floats that read back bit for bit."""

    name: ClassVar[str] = "csv"

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        write_csv(job.trajectory, folder / "trajectory.csv")
        return ["trajectory.csv"]


@register
class NpzSink(BaseSink):
    """The whole Trajectory, deterministic bytes."""

    name: ClassVar[str] = "npz"

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        job.trajectory.save(folder / "trajectory.npz")
        return ["trajectory.npz"]
