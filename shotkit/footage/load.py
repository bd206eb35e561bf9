"""The import phase of a ``camera_path:`` shot: read its camera file, check it against the
scene, and put it in the Plan (``api.compile_shot`` calls :func:`attach_path`).

Every problem is one located line: the shot file's ``camera_path`` entry, then the
camera file and where in it (``shot.yaml:12:9: camera_path.file: cam.glb: no node
'cam' (camera nodes: 'Camera')``), raised as a ``SpecError`` (exit 2) before any output
folder is made. A missing optional library (pygltflib, usd-core) is a ``UsageError``.
"""

from __future__ import annotations

import errno
import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.errors import SpecError, UsageError
from shotkit.footage.keys import PathProblem
from shotkit.footage.table import read_csv_path, read_json_path
from shotkit.geometry.camerapath import CameraPath
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array
from shotkit.limits import Limits
from shotkit.render.sampling import frame_times
from shotkit.safeio import ENVIRONMENT_ERRNOS, NotRegular, open_regular
from shotkit.scene.ground import is_floor_plane
from shotkit.shotfile.camera_path import CameraPathSpec
from shotkit.shotfile.load import LoadedShot

__all__ = ["attach_path", "path_file", "read_camera_path", "sees_something"]

_NEEDS = {"gltf": ("pygltflib", "pygltflib"), "usd": ("pxr", "usd-core")}
_HINT = "install shotkit[export] (pip install 'shotkit[export]')"


def path_file(loaded: LoadedShot) -> Path | None:
    """The camera file a ``camera_path:`` shot reads (None: a simulated shot)."""
    spec = loaded.spec.camera_path
    return None if spec is None else loaded.path.parent / spec.file


def _read_bytes(path: Path, what: str, max_bytes: int) -> bytes:
    """The bytes of a regular file, or :class:`PathProblem` (missing, too large...)."""
    try:
        with open_regular(path) as fh:
            data = fh.read(max_bytes + 1)
    except NotRegular:
        raise PathProblem(
            f"{what.removeprefix('the file') or 'it'} is not a regular file".strip()
        ) from None
    except OSError as exc:
        if exc.errno == errno.ENOENT:
            raise PathProblem("not found" if what == "the file" else f"{what} not found") from None
        why = ENVIRONMENT_ERRNOS.get(exc.errno or 0, exc.strerror or str(exc))
        raise PathProblem(f"{what} cannot be read: {why}") from None
    if len(data) > max_bytes:
        raise PathProblem(f"{what} is over {max_bytes / 2**20:.3g} MiB (--max-mesh-mb)")
    return data


def _require(fmt: str) -> None:
    module, dist = _NEEDS[fmt]
    try:
        __import__(module)
    except ImportError:
        raise UsageError(f"reading a {fmt} camera needs {dist}: {_HINT}") from None


def read_camera_path(path: Path, spec: CameraPathSpec, limits: Limits | None = None) -> CameraPath:
    """The camera path of the file ``path`` as ``spec`` says (format, node, prim, offset).

    Raises
    ------
    PathProblem
        The file cannot be read or used: its message names the place in it.
    UsageError
        The format's optional library is missing.
    """
    limits = limits or Limits()
    fmt = spec.resolved_format()
    assert fmt is not None  # the model refuses a file it cannot tell
    if fmt in _NEEDS:
        _require(fmt)
    if fmt == "usd":
        from shotkit.footage.usd import read_usd_path  # optional: pxr, a USD camera only

        _read_bytes(path, "the file", limits.max_mesh_bytes)  # a missing or odd file: ours
        found = read_usd_path(path, spec.prim)
    else:
        data = _read_bytes(path, "the file", limits.max_mesh_bytes)
        if fmt == "gltf":
            from shotkit.footage.gltf import read_gltf_path  # optional: pygltflib, glTF only

            found = read_gltf_path(
                data, path.parent, spec.node, lambda p, w: _read_bytes(p, w, limits.max_mesh_bytes)
            )
        else:
            try:
                text = data.decode("utf-8")
            except UnicodeDecodeError:
                raise PathProblem("is not UTF-8 text") from None
            found = read_csv_path(text) if fmt == "csv" else read_json_path(text)
    return replace(
        found, time_offset=float(spec.time_offset), source=f"{path.name}: {found.source}"
    )


def _camera(loaded: LoadedShot, path: CameraPath, plan: Plan) -> tuple[PinholeCamera, bool]:
    """The output camera: the shot's when it gives its field of view (fov, intrinsics or a
    lens's focal length), else the path's at time 0 (its frame's aspect when the shot
    gives no resolution); and whether the path's field of view is followed per step."""
    cam = loaded.spec.camera
    own = cam.fov is not None or cam.intrinsics is not None
    own = own or (cam.lens is not None and cam.lens.focal_length is not None)
    if own or path.fov is None:
        return plan.camera, False
    w, h = cam.resolution
    if "resolution" not in cam.model_fields_set and path.aspect is not None:
        h = max(1, round(w / path.aspect))
    f0 = path.vfov(np.zeros(1))
    assert f0 is not None
    zooms = bool(np.ptp(path.fov.values) > 0.0)
    return PinholeCamera.from_fov(float(f0[0]), w, h), zooms


def sees_something(plan: Plan, T_wc: Array, vfov: Array, times: Array) -> bool:
    """Whether any visible object but a floor is in the camera's view cone at some time.

    ``T_wc`` (n, 4, 4) and ``vfov`` (n,) degrees at ``times`` (n,) s; each object by its
    bounding sphere, the cone by the frame's half diagonal (a generous test: it only
    finds a camera that looks away from everything).
    """
    cam = plan.camera
    world = plan.world
    aspect = cam.width / cam.height
    half_v = np.tan(np.radians(vfov) / 2.0)
    cone = np.arctan(half_v * math.sqrt(1.0 + aspect * aspect))
    for name, obj in world.objects.items():
        if not obj.visible or is_floor_plane(obj.shape, world.pose(name, 0.0)):
            continue
        b = obj.shape.bounds()
        radius = float(b.half[0]) if b.sphere else float(np.linalg.norm(b.half))
        for k, t in enumerate(times):
            T_wo = world.pose(name, float(t))
            c = T_wo[:3, :3] @ b.centre + T_wo[:3, 3]
            p = T_wc[k, :3, :3].T @ (c - T_wc[k, :3, 3])
            d = float(np.linalg.norm(p))
            if d <= radius:
                return True
            off = math.acos(max(-1.0, min(1.0, p[2] / d))) - math.asin(min(1.0, radius / d))
            if off <= cone[k]:
                return True
    return False


def attach_path(loaded: LoadedShot, plan: Plan, limits: Limits | None = None) -> Plan:
    """``plan`` with the shot's camera path (``Plan.camera_path``), its first pose as
    ``T_wc0`` and the output camera the path gives (:func:`_camera`); ``plan`` itself
    when the shot has no ``camera_path:``.

    Raises
    ------
    SpecError
        The camera file cannot be read or used, or the camera never sees the scene (one
        located line).
    UsageError
        The format's optional library is missing.
    """
    spec = loaded.spec.camera_path
    file = path_file(loaded)
    if spec is None or file is None:
        return plan
    where = ("camera_path", "file")
    try:
        path = read_camera_path(file, spec, limits)
    except PathProblem as exc:
        raise SpecError(loaded.shot_src.problem(where, f"{spec.file}: {exc}")) from None
    camera, zooms = _camera(loaded, path, plan)
    if not zooms:  # a fixed field of view (the shot's own, or the path's): the camera's
        path = replace(path, fov=None)
    plan = replace(plan, camera=camera, camera_path=path, T_wc0=path.poses(np.zeros(1))[0])
    times = frame_times(plan.stop.duration, plan.fps)
    T = path.poses(times)
    vfov = path.vfov(times)
    if vfov is None:
        vfov = np.full(times.size, math.degrees(2.0 * math.atan(camera.height / (2.0 * camera.fy))))
    if not sees_something(plan, T, vfov, times):
        raise SpecError(
            loaded.shot_src.problem(
                where,
                f"{spec.file}: the camera never sees the scene: no object is in its view"
                f" at any of the {times.size} frames from 0 to {plan.stop.duration:g} s"
                " (a camera in another place or its axes read wrongly?)",
            )
        )
    return plan
