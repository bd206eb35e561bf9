"""A USD camera's time samples as a :class:`CameraPath` (usd-core, ``pxr``).

The prim is chosen by path (default: the stage's only ``UsdGeom.Camera``). Its pose is
its local-to-world transform (every xformOp of it and of its ancestors) at each time code
where any of them, or the camera's ``focalLength`` or ``verticalAperture``, has a sample
(the stage's start time code when none has); positions are interpolated linearly and
rotations by slerp between them. The vertical field of view is
``2 atan(verticalAperture / (2 focalLength))``; the aspect ``horizontalAperture /
verticalAperture``. Time codes are seconds times ``timeCodesPerSecond``; translations
are scaled by ``metersPerUnit``; a ``Y`` up axis is turned to shotkit's z up. A USD camera
looks down its -z with +y up: the pose is ``W M(t) F``.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from shotkit.footage.keys import PathProblem, checked_times, checked_values, keyed_node
from shotkit.geometry.animation import Chain
from shotkit.geometry.camerapath import CameraPath, ScalarKeys, orthonormal
from shotkit.geometry.interchange import CV_TO_GL, Z_UP_TO_Y_UP, pose_to_trs
from shotkit.safeio import fd2_to

__all__ = ["read_usd_path"]


def _stage(path: Path) -> object:
    from pxr import Tf, Usd  # optional: shotkit[export]

    try:
        with tempfile.TemporaryFile() as scratch, fd2_to(scratch):  # USD's prints: dropped
            stage = Usd.Stage.Open(str(path))
    except Tf.ErrorException as exc:
        lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
        raise PathProblem(
            f"not a readable USD file ({(lines[-1] if lines else '')[:200]})"
        ) from None
    if stage is None:
        raise PathProblem("not a readable USD file")
    return stage


def _camera_prim(stage: object, prim: str | None) -> object:
    from pxr import Sdf, UsdGeom  # optional: shotkit[export]

    cams = [p for p in stage.Traverse() if p.IsA(UsdGeom.Camera)]  # type: ignore[attr-defined]
    names = ", ".join(repr(str(p.GetPath())) for p in cams) or "none"
    if prim is not None:
        if not Sdf.Path.IsValidPathString(prim):
            raise PathProblem(f"{prim!r} is not a prim path (cameras: {names})")
        found = stage.GetPrimAtPath(prim)  # type: ignore[attr-defined]
        if not found or not found.IsValid():
            raise PathProblem(f"no prim {prim!r} (cameras: {names})")
        if not found.IsA(UsdGeom.Camera):
            raise PathProblem(f"prim {prim!r} is not a UsdGeom.Camera (cameras: {names})")
        return found
    if not cams:
        raise PathProblem("has no UsdGeom.Camera")
    if len(cams) > 1:
        raise PathProblem(f"has {len(cams)} cameras: choose one with prim: {names}")
    return cams[0]


def _codes(prim: object, ucam: object) -> list[float]:
    """Every time code where the camera's pose or field of view has a sample."""
    from pxr import UsdGeom  # optional: shotkit[export]

    codes: set[float] = set()
    p = prim
    while p and p.IsValid():  # type: ignore[attr-defined]
        xf = UsdGeom.Xformable(p)
        if xf:
            codes.update(xf.GetTimeSamples())
        p = p.GetParent()  # type: ignore[attr-defined]
    for attr in (ucam.GetFocalLengthAttr(), ucam.GetVerticalApertureAttr()):  # type: ignore[attr-defined]
        codes.update(attr.GetTimeSamples())
    return sorted(codes)


def read_usd_path(path: Path, prim: str | None) -> CameraPath:
    """The camera path of a USD stage's camera (module docstring).

    Raises
    ------
    PathProblem
        The stage, the prim or a sample cannot be used (one message).
    """
    from pxr import Usd, UsdGeom  # optional: shotkit[export]

    stage = _stage(path)
    found = _camera_prim(stage, prim)
    ucam = UsdGeom.Camera(found)
    tcps = float(stage.GetTimeCodesPerSecond())  # type: ignore[attr-defined]
    if not (math.isfinite(tcps) and tcps > 0.0):
        raise PathProblem(f"timeCodesPerSecond {tcps!r} is not a positive number")
    codes = _codes(found, ucam) or [float(stage.GetStartTimeCode())]  # type: ignore[attr-defined]
    where = f"camera {str(found.GetPath())!r}"  # type: ignore[attr-defined]
    times = checked_times(np.array(codes) / tcps, where)
    xf = UsdGeom.Xformable(found)
    M = np.array(
        [np.array(xf.ComputeLocalToWorldTransform(Usd.TimeCode(c))).T for c in codes]
    ).reshape(-1, 4, 4)
    M = checked_values(M, 16, len(codes), f"{where} transform").reshape(-1, 4, 4)
    focal = np.array([ucam.GetFocalLengthAttr().Get(Usd.TimeCode(c)) or np.nan for c in codes])
    vap = np.array([ucam.GetVerticalApertureAttr().Get(Usd.TimeCode(c)) or np.nan for c in codes])
    hap = ucam.GetHorizontalApertureAttr().Get(Usd.TimeCode(codes[0]))
    checked_values(np.c_[focal, vap], 2, len(codes), f"{where} focalLength, verticalAperture")
    if np.any(focal <= 0.0) or np.any(vap <= 0.0):
        raise PathProblem(f"{where}: a focalLength or verticalAperture that is not positive")
    vfov = np.degrees(2.0 * np.arctan2(vap / 2.0, focal))
    if np.linalg.det(M[:, :3, :3]).min() <= 0.0:
        raise PathProblem(f"{where}: a transform that is singular or mirrors")
    t, q = pose_to_trs(orthonormal(M))
    up = UsdGeom.GetStageUpAxis(stage)
    return CameraPath(
        chain=Chain((keyed_node(times, t, q),)),
        world_from_source=Z_UP_TO_Y_UP.T.copy() if up == UsdGeom.Tokens.y else np.eye(4),
        camera_from_node=CV_TO_GL.copy(),
        fov=ScalarKeys(times, vfov),
        units=float(UsdGeom.GetStageMetersPerUnit(stage)),
        source=where,
        aspect=float(hap) / float(vap[0]) if hap else None,
    )
