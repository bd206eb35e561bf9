"""What an export holds: the rendered camera per output frame and the scene's objects.

Frames are at ``k / fps`` (``shotkit.render.sampling``), the camera of each one is the
rendered camera (``shotkit.sim.rendered``: the simulated pose sampled exactly, the
shake on top when the shot has one, the lens's focal length and focus), so an exported
shot shows what the frames show. Objects are posed at the same times
(``World.pose``, attachments composed), in shotkit's world (z up, metres).

Sensor (aperture) rule. With a ``camera.lens`` the apertures are the part of the sensor
the image covers, ``W p x H p`` mm (``p`` the pixel pitch of the lens's sensor fit: the
sensor itself when the frame has its aspect) and the focal length is the lens's.
Without a lens they are those of a 36 x 24 mm (full-frame) sensor under the ``fill``
fit, ``p = min(36 / W, 24 / H)``, and the focal length is ``f = fy p`` mm (``fy`` the
focal length in pixels; a zoom's per frame from its vertical field of view), so
``2 atan(H p / (2 f))`` is always the frame's vertical field of view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.geometry.lens import pixel_pitch
from shotkit.geometry.types import Array
from shotkit.scene.shapes import TriMesh
from shotkit.scene.world import Material
from shotkit.sim.rendered import rendered_camera
from shotkit.trajectory import Trajectory

__all__ = ["FULL_FRAME_MM", "ZFAR", "ZNEAR", "ExportCamera", "ExportObject", "ExportScene"]

#: The sensor of the 36x24-equivalent apertures of a shot without a lens (mm).
FULL_FRAME_MM = (36.0, 24.0)
#: Clipping range (m) the frames are rendered with (``shotkit.render.renderer``).
ZNEAR, ZFAR = 0.05, 500.0


@dataclass(frozen=True)
class ExportCamera:
    """The camera of every output frame.

    Attributes
    ----------
    T_wc : (F, 4, 4)
        Camera poses (world z up; camera x right, y down, z forward).
    vfov_deg : (F,)
        Vertical field of view (degrees).
    aspect : float
        Width / height of the frame.
    focal_mm : (F,)
        Focal length (mm) on the apertures below.
    aperture_mm : (horizontal, vertical)
        Film apertures (mm): the module docstring's rule.
    focus : (F,) or None
        Focus distance (m; NaN where there is none); None without a lens focus.
    f_stop : float or None
    lens : bool
        Whether the shot has a ``camera.lens`` (else the apertures are 36x24-equivalent).
    znear, zfar : float
        Clipping range (m).
    """

    T_wc: Array
    vfov_deg: Array
    aspect: float
    focal_mm: Array
    aperture_mm: tuple[float, float]
    focus: Array | None
    f_stop: float | None
    lens: bool
    znear: float = ZNEAR
    zfar: float = ZFAR

    @property
    def zooms(self) -> bool:
        """Whether the field of view changes along the shot."""
        return bool(np.ptp(self.vfov_deg) > 0.0) if self.vfov_deg.size else False


@dataclass(frozen=True)
class ExportObject:
    """One scene object: its mesh (object frame), material and pose per frame.

    Attributes
    ----------
    name : str
    mesh : TriMesh
    material : Material
    T_wo : (F, 4, 4)
        Poses at the frame times (world).
    moving : bool
        Whether ``T_wo`` changes (else every row is the same).
    visible : bool
        Rendered in the frames; the writers skip hidden objects.
    """

    name: str
    mesh: TriMesh
    material: Material
    T_wo: Array
    moving: bool
    visible: bool = True


@dataclass(frozen=True)
class ExportScene:
    """A shot as exported: frame times (F,) at ``fps``, the camera and the objects."""

    name: str
    fps: float
    times: Array
    camera: ExportCamera
    objects: tuple[ExportObject, ...]

    @property
    def frames(self) -> int:
        return int(self.times.shape[0])


def export_scene(traj: Trajectory, plan: Plan) -> ExportScene:
    """The export of a simulated shot (module docstring: frames, camera, apertures).

    Parameters
    ----------
    traj : Trajectory
        The simulated shot (measured or not: the lens's focal length and focus are taken
        from the plan and the trajectory's ``focal_length_mm`` metric when the loop
        reported one).
    plan : Plan
        Its plan: ``world``, ``camera``, ``lens``, ``shake``, ``fps``.
    """
    cam = rendered_camera(traj, plan)
    pc = plan.camera
    W, H = pc.width, pc.height
    if plan.lens is not None:
        p = plan.lens.pitch(W, H)
        focal = cam.focal_mm if cam.focal_mm is not None else np.full(cam.n, plan.lens.focal_mm)
    else:
        p = pixel_pitch(FULL_FRAME_MM, (W, H), "fill")
        half = np.tan(np.radians(cam.vfov_deg) / 2.0)
        focal = (H * p / 2.0) / half
    camera = ExportCamera(
        T_wc=cam.T_wc,
        vfov_deg=np.asarray(cam.vfov_deg, dtype=np.float64),
        aspect=W / H,
        focal_mm=np.asarray(focal, dtype=np.float64),
        aperture_mm=(W * p, H * p),
        focus=cam.focus,
        f_stop=plan.lens.f_stop if plan.lens is not None else None,
        lens=plan.lens is not None,
    )
    world = plan.world
    objects = []
    for name, obj in world.objects.items():
        poses = np.array([world.pose(name, float(t)) for t in cam.times]).reshape(-1, 4, 4)
        objects.append(
            ExportObject(
                name=name,
                mesh=obj.shape.mesh(),
                material=obj.material,
                T_wo=poses,
                moving=world.is_moving(name),
                visible=obj.visible,
            )
        )
    return ExportScene(plan.name, float(plan.fps), cam.times, camera, tuple(objects))


def vfov_of(focal_mm: float, vertical_aperture_mm: float) -> float:
    """Vertical field of view (degrees) of a focal length on an aperture (both mm)."""
    return math.degrees(2.0 * math.atan2(vertical_aperture_mm / 2.0, focal_mm))
