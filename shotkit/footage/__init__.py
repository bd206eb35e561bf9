"""Cameras made elsewhere, measured as shots: a glTF node, a USD camera, a CSV or JSON.

A shot file's ``camera_path:`` (``shotkit.shotfile.camera_path``) names the file; the
import phase (``load.attach_path``, called by ``api.compile_shot``) reads it into a
:class:`~shotkit.geometry.camerapath.CameraPath` -- ``gltf.py`` (pygltflib), ``usd.py``
(usd-core), ``table.py`` (CSV, JSON: no extra) -- checks it against the scene and puts
it in the Plan; ``trajectory.path_trajectory`` samples it at the control steps into the
Trajectory every measure and check reads (``api.simulate`` calls it instead of the
closed loop).
"""

from shotkit.footage.keys import PathProblem
from shotkit.footage.load import attach_path, path_file, read_camera_path
from shotkit.footage.trajectory import path_trajectory

__all__ = ["PathProblem", "attach_path", "path_file", "path_trajectory", "read_camera_path"]
