"""The ``plots`` sink: ``plots/*.png``, every plot of the Trajectory (``plots.plot_all``)."""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from shotkit.sinks.base import BaseSink, RenderJob, register
from shotkit.sinks.output_plan import OutputPlan


@register
class PlotsSink(BaseSink):
    """Matplotlib figures of the Trajectory alone; runs beside the frames (CPU, no GL)."""

    name: ClassVar[str] = "plots"

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """``output.plots`` (``--no-plots``: not)."""
        return outputs.plots

    background: ClassVar[bool] = True

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        from shotkit import plots  # looked up here: matplotlib loads on first use

        return [f"plots/{p.name}" for p in plots.plot_all(job.trajectory, folder / "plots")]
