"""Camera and scene export for DCC tools and engines: glTF 2.0 (.glb) and USD.

``scene.export_scene(traj, plan)`` gathers what both formats write (pure numpy): the
rendered camera of every output frame and the scene's objects with their poses at
those times. ``gltf.write_glb`` and ``usd.write_usd`` turn it into a file;
``files.write_export`` writes any of them safely (never over a file shotkit did not
write; a temporary name renamed into place). pygltflib and usd-core are the optional
extra ``shotkit[export]``, imported only when a file of their format is written.
"""

from shotkit.export.files import EXPORT_FORMATS, ExportFormat, require, write_export
from shotkit.export.scene import ExportCamera, ExportObject, ExportScene, export_scene

__all__ = [
    "EXPORT_FORMATS",
    "ExportCamera",
    "ExportFormat",
    "ExportObject",
    "ExportScene",
    "export_scene",
    "require",
    "write_export",
]
