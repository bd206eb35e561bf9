"""The composition of a run's frames, measured from its Trajectory and Plan alone (issue 27).

:func:`composition_metrics` places each asked-for subject (an object and every part
attached to it) where the plan's world puts it at each step's time, sees it from the
step's camera pose ``T_wc`` (and the step's ``fov`` when the shot zooms) in the frame the
shot writes, and returns per step (``docs/guide/composition.md``):

- ``headroom:<s>``: the fraction of the frame height between the top of the subject's
  image (its projected hull points) and the frame top (negative: the head is cut);
- ``lead_room:<s>``: of the frame width left free beside the subject's image, the share
  ahead of it, in the image direction of its heading (``scene.facing.heading``, ``auto``:
  its travel when it moves, else its facing); empty where it faces along the line of
  sight;
- ``thirds:<s>`` and ``thirds_point:<s>``: the distance (frame fractions) of its eyes (its
  anchor ``eyes``, else the point at :data:`EYES_HEIGHT` of its height above the bottom of
  its box, over the box's centre) to the nearest third line, and to the nearest third
  intersection;
- ``screen_height:<s>``: its height in frame heights (``r = fy H / (Z h)``), and
  ``shot_size:<s>`` the index of the size it names in
  ``geometry.composition.SHOT_SIZES`` (0 extreme long ... 6 extreme close-up);
- ``balance:<a>+<b>``: the image-weighted centre of two subjects about the frame centre
  (frame widths).

Nothing reads the controller's state: a camera made elsewhere measures the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.geometry import composition as geo
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.se3 import inv
from shotkit.geometry.types import Array
from shotkit.scene.facing import heading
from shotkit.scene.world import World
from shotkit.trajectory import Trajectory

__all__ = [
    "BALANCE_METRIC",
    "EYES_ANCHOR",
    "EYES_HEIGHT",
    "HEADROOM_METRIC",
    "LEAD_ROOM_METRIC",
    "SCREEN_HEIGHT_METRIC",
    "SHOT_SIZE_METRIC",
    "SUBJECT_METRICS",
    "THIRDS_METRIC",
    "THIRDS_POINT_METRIC",
    "CompositionAsk",
    "SubjectView",
    "composition_metrics",
    "subject_views",
]

HEADROOM_METRIC = "headroom:{}"
LEAD_ROOM_METRIC = "lead_room:{}"
THIRDS_METRIC = "thirds:{}"
THIRDS_POINT_METRIC = "thirds_point:{}"
SCREEN_HEIGHT_METRIC = "screen_height:{}"
SHOT_SIZE_METRIC = "shot_size:{}"
#: ``balance:<a>+<b>`` (object names hold no ``+``).
BALANCE_METRIC = "balance:{}+{}"
#: The per-subject metrics, in the order they are made.
SUBJECT_METRICS = (
    HEADROOM_METRIC,
    LEAD_ROOM_METRIC,
    THIRDS_METRIC,
    THIRDS_POINT_METRIC,
    SCREEN_HEIGHT_METRIC,
    SHOT_SIZE_METRIC,
)
#: The anchor that marks a subject's eyes.
EYES_ANCHOR = "eyes"
#: Without that anchor, the eyes' height above the bottom of the subject, in its heights.
EYES_HEIGHT = 0.9
#: Points per circle of a round shape's hull (``Shape.hull_points``).
_HULL_CIRCLE = 32


@dataclass(frozen=True)
class CompositionAsk:
    """Which subjects a run's composition is measured of, and in which frame.

    Attributes
    ----------
    subjects : tuple of str
        Objects whose per-subject metrics are measured.
    pairs : tuple of (str, str)
        Pairs whose ``balance`` is measured.
    size : (width, height) or None
        The frame (pixels) of the fractions: the camera re-derived at this size (same
        vertical field of view, square pixels, as the frames); None: the camera's own.
    """

    subjects: tuple[str, ...] = ()
    pairs: tuple[tuple[str, str], ...] = ()
    size: tuple[int, int] | None = None

    def __bool__(self) -> bool:
        return bool(self.subjects or self.pairs)


@dataclass(frozen=True)
class SubjectView:
    """One subject seen from every step of a run (camera frame, zoom applied).

    Attributes
    ----------
    points : (T, N, 3)
        Its hull points (all parts) per step, camera frame (m), ``X`` and ``Y`` scaled by
        the step's zoom so that the frame's base camera projects them.
    centre : (T, 3)
        Centre of its world-axis box, camera frame (zoom-scaled likewise).
    height : (T,)
        Its vertical extent (m), times the step's zoom.
    eyes : (T, 3)
        Its eyes point, camera frame (zoom-scaled).
    direction : (T,)
        ``geometry.composition.image_direction`` of its heading
        (``scene.facing.heading``, ``auto``) at its centre: > 0 it faces or moves to the
        frame's right.
    """

    points: Array
    centre: Array
    height: Array
    eyes: Array
    direction: Array


def _frame(plan: Plan, size: tuple[int, int] | None) -> PinholeCamera:
    return plan.camera if size is None else plan.camera.resized(*size)


def _zooms(traj: Trajectory, camera: PinholeCamera) -> Array:
    """``z = tan(vfov0 / 2) / tan(vfov_t / 2)`` per step (1 for a fixed lens) (T,)."""
    if traj.fov is None:
        return np.ones(traj.n)
    return math.tan(0.5 * camera.vfov) / np.tan(np.radians(np.asarray(traj.fov)) / 2.0)


def _world_view(world: World, name: str, t: float) -> tuple[Array, Array, float, Array]:
    """Subject ``name`` at ``t``: hull points (N, 3), box centre (3,), height, eyes (3,),
    world frame."""
    pts = []
    for part in world.parts_of(name):
        T = world.pose(part, t)
        pts.append(world.obj(part).shape.hull_points(_HULL_CIRCLE) @ T[:3, :3].T + T[:3, 3])
    P = np.vstack(pts)
    lo, hi = P.min(axis=0), P.max(axis=0)
    centre = 0.5 * (lo + hi)
    H = float(hi[2] - lo[2])
    if EYES_ANCHOR in world.obj(name).anchors:
        eyes = world.anchor(name, EYES_ANCHOR, t)
    else:
        eyes = np.array([centre[0], centre[1], lo[2] + EYES_HEIGHT * H])
    return P, centre, H, eyes


def subject_views(
    traj: Trajectory, plan: Plan, name: str, size: tuple[int, int] | None = None
) -> SubjectView:
    """Subject ``name`` seen from every step of ``traj`` (:class:`SubjectView`)."""
    z = _zooms(traj, _frame(plan, size))
    pts, centres, heights, eyes, heads = [], [], [], [], []
    for i in range(traj.n):
        t = float(traj.t[i])
        T_cw = inv(traj.T_wc[i])
        R, p = T_cw[:3, :3], T_cw[:3, 3]
        P, c, H, e = _world_view(plan.world, name, t)
        pts.append(P @ R.T + p)
        centres.append(R @ c + p)
        eyes.append(R @ e + p)
        heights.append(H * z[i])
        heads.append(R @ heading(plan.world, name, t))
    scale = np.stack([z, z, np.ones_like(z)], axis=1)
    centre = np.stack(centres)
    return SubjectView(
        np.stack(pts) * scale[:, None, :],
        centre * scale,
        np.asarray(heights),
        np.stack(eyes) * scale,
        geo.image_direction(centre, np.stack(heads)),
    )


def _fractions(P_c: Array, camera: PinholeCamera) -> Array:
    """Frame fractions (T, 2) of camera-frame points (T, 3); NaN behind the camera."""
    Z = P_c[:, 2]
    ok = Z > geo.NEAR
    Zs = np.where(ok, Z, 1.0)
    u = (camera.fx * P_c[:, 0] / Zs + camera.cx) / camera.width
    v = (camera.fy * P_c[:, 1] / Zs + camera.cy) / camera.height
    out = np.stack([u, v], axis=1)
    out[~ok] = np.nan
    return out


def _subject_metrics(view: SubjectView, camera: PinholeCamera, name: str) -> dict[str, Array]:
    box = geo.image_box(view.points, camera)
    line, point = geo.thirds_distance(_fractions(view.eyes, camera))
    r = geo.screen_height(view.height, view.centre[:, 2], camera)
    size = np.array([geo.shot_size_step(x) if np.isfinite(x) else np.nan for x in r])
    return {
        HEADROOM_METRIC.format(name): box[:, 2],
        LEAD_ROOM_METRIC.format(name): geo.lead_room(box, view.direction),
        THIRDS_METRIC.format(name): line,
        THIRDS_POINT_METRIC.format(name): point,
        SCREEN_HEIGHT_METRIC.format(name): r,
        SHOT_SIZE_METRIC.format(name): size.astype(np.float64),
    }


def composition_metrics(traj: Trajectory, plan: Plan, ask: CompositionAsk) -> dict[str, Array]:
    """The composition metrics (T,) of ``ask`` over the steps of ``traj`` (module doc).

    Parameters
    ----------
    traj : Trajectory
        The run: its ``t``, ``T_wc`` and (a zoom) ``fov`` only.
    plan : Plan
        Its world (the subjects at any time) and camera.
    ask : CompositionAsk

    Returns
    -------
    dict of str to (T,)
        Per subject its :data:`SUBJECT_METRICS`, then per pair its ``balance``; NaN where
        a figure does not exist at a step.
    """
    camera = _frame(plan, ask.size)
    names = list(dict.fromkeys([*ask.subjects, *(n for p in ask.pairs for n in p)]))
    views = {n: subject_views(traj, plan, n, ask.size) for n in names}
    out: dict[str, Array] = {}
    for n in ask.subjects:
        out.update(_subject_metrics(views[n], camera, n))
    for a, b in ask.pairs:
        boxes = np.stack([geo.image_box(views[n].points, camera) for n in (a, b)])
        out[BALANCE_METRIC.format(a, b)] = geo.balance(boxes)
    return out
