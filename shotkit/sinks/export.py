"""The ``gltf`` and ``usd`` sinks: ``camera.glb`` and ``camera.usda`` (``output.export``).

The rendered camera of every frame and the scene's objects, animated
(``shotkit.export``). The output folder is written atomically as a whole, so the files
are written there directly.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

from shotkit.sinks.base import BaseSink, RenderJob, register
from shotkit.sinks.output_plan import OutputPlan

__all__ = ["GLTF_FILE", "USD_FILE", "GltfSink", "UsdSink"]

GLTF_FILE = "camera.glb"
USD_FILE = "camera.usda"


def _write(job: RenderJob, path: Path, fmt: str) -> None:
    from shotkit.export.files import require  # start-up: for output.export only
    from shotkit.export.scene import export_scene  # start-up: as above

    require(fmt)
    scene = export_scene(job.trajectory, job.plan)
    if fmt == "gltf":
        from shotkit.export.gltf import write_glb  # start-up: as above

        write_glb(scene, path)
    else:
        from shotkit.export.usd import write_usd  # start-up: as above

        write_usd(scene, path)


class _ExportSink(BaseSink):
    """An ``output.export`` format (the sink's ``name``) written to ``file``."""

    file: ClassVar[str]

    @classmethod
    def wanted(cls, outputs: OutputPlan) -> bool:
        """``output.export.<name>``."""
        return cls.name in outputs.export

    @classmethod
    def require(cls, outputs: OutputPlan, fps: float) -> None:
        """The format's library (``shotkit[export]``)."""
        from shotkit.export.files import require  # start-up: for output.export only

        require(cls.name)

    def write(self, job: RenderJob, folder: Path) -> list[str]:
        _write(job, folder / self.file, self.name)
        return [self.file]


@register
class GltfSink(_ExportSink):
    """``camera.glb``: binary glTF 2.0 of the camera and the scene (pygltflib)."""

    name: ClassVar[str] = "gltf"
    file: ClassVar[str] = GLTF_FILE


@register
class UsdSink(_ExportSink):
    """``camera.usda``: a USD stage of the camera and the scene (usd-core)."""

    name: ClassVar[str] = "usd"
    file: ClassVar[str] = USD_FILE
