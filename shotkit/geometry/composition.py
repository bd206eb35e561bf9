"""Composition named the way directors name it: pure frame-fraction maths (issue 27).

Everything here works on camera-frame points and directions (x right, y down, z
forward) and a pinhole camera, vectorised over ``T`` steps; the measure of a run
(``shotkit.composition``) places the subjects and feeds these functions. Frame
fractions run 0..1 from the top-left corner: ``fx_ = u / width``, ``fy_ = v / height``.

- :func:`image_box`: the box ``(left, right, top, bottom)`` (frame fractions) of a
  subject's projected points;
- headroom: ``top`` of that box, the fraction of the frame height above the subject's
  image (negative: the head is cut);
- :func:`image_direction` and :func:`lead_room`: the share of the free frame width that
  lies ahead of the subject (``ahead / (ahead + behind)``: 0.5 centred, more when the
  subject leaves room in the direction it faces or moves);
- :func:`thirds_distance`: a point's distance to the nearest third line, and to the
  nearest of the four third intersections;
- :func:`screen_height` and :func:`shot_size`: the subject's height in frame heights
  and the shot size it names (:data:`SHOT_SIZES`);
- :func:`balance`: the image-weighted centre of two (or more) subjects' boxes about the
  frame centre (frame widths; 0 balanced).

A quantity that does not exist at a step (a subject behind the camera, a direction along
the line of sight) is NaN; the writers turn NaN into an empty field.
"""

from __future__ import annotations

import bisect
from typing import Literal, get_args

import numpy as np

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array

__all__ = [
    "NEAR",
    "NEUTRAL",
    "SHOT_SIZES",
    "SHOT_SIZE_BOUNDS",
    "THIRDS",
    "balance",
    "image_box",
    "image_direction",
    "lead_room",
    "screen_height",
    "shot_size",
    "shot_size_step",
    "thirds_distance",
]

#: Depth (m) in front of the camera under which a point is not seen.
NEAR = 1e-6
#: ``|image_direction|`` under which a subject faces (or moves) along the line of sight,
#: about 14.5 degrees of it: no side is ahead, lead room is not defined (NaN).
NEUTRAL = 0.25
#: The third lines, as fractions of the frame width and height.
THIRDS = (1.0 / 3.0, 2.0 / 3.0)
#: A shot size's name (the file models' type: ``expect: shot_size``).
ShotSizeName = Literal[
    "extreme_long",
    "long",
    "medium_long",
    "medium",
    "medium_close_up",
    "close_up",
    "extreme_close_up",
]
#: The shot sizes, widest first (index = step on the scale).
SHOT_SIZES: tuple[str, ...] = get_args(ShotSizeName)
#: Lower bounds of ``r`` (subject height / frame height) of each size after the first
#: (``docs/guide/composition.md``; the continuity gates use the same table).
SHOT_SIZE_BOUNDS = (0.35, 1.2, 2.0, 3.0, 4.3, 7.0)


def image_box(P_c: Array, camera: PinholeCamera) -> Array:
    """The image box of point sets, in frame fractions.

    Parameters
    ----------
    P_c : (T, N, 3)
        Per step, ``N`` points of a subject in the camera frame (m).
    camera : PinholeCamera
        The frame the fractions are of (its size and intrinsics).

    Returns
    -------
    (T, 4)
        ``(left, right, top, bottom)``: the least and largest ``u / width`` and
        ``v / height`` of the projected points (not clipped to the frame); NaN at a step
        where a point is not in front of the camera (``Z <= NEAR``).
    """
    P = np.asarray(P_c, dtype=np.float64)
    Z = P[..., 2]
    behind = np.any(Z <= NEAR, axis=1)
    Zs = np.where(Z > NEAR, Z, 1.0)
    u = (camera.fx * P[..., 0] / Zs + camera.cx) / camera.width
    v = (camera.fy * P[..., 1] / Zs + camera.cy) / camera.height
    box = np.stack([u.min(axis=1), u.max(axis=1), v.min(axis=1), v.max(axis=1)], axis=1)
    box[behind] = np.nan
    return box


def image_direction(P_c: Array, d_c: Array) -> Array:
    """The image-x rate of a direction at a point, per unit of lateral motion.

    For a point ``P = (X, Y, Z)`` moving along the unit direction ``d`` (both camera
    frame), ``dx/dt = (d_X Z - X d_Z) / Z**2`` (``x = X / Z``); times ``Z`` that is
    ``s = d_X - x d_Z``, dimensionless: ``sin`` of the angle of ``d`` from the line of
    sight in the horizontal of the image for a centred point. ``s > 0``: the subject
    faces (moves) to the right of the frame.

    Parameters
    ----------
    P_c : (T, 3)
        The point per step, camera frame (m).
    d_c : (T, 3)
        The direction per step, camera frame (unit; a zero vector gives 0).

    Returns
    -------
    (T,)
        ``s``; NaN where the point is not in front of the camera.
    """
    P = np.asarray(P_c, dtype=np.float64)
    d = np.asarray(d_c, dtype=np.float64)
    Z = P[:, 2]
    ok = Z > NEAR
    x = P[:, 0] / np.where(ok, Z, 1.0)
    return np.where(ok, d[:, 0] - x * d[:, 2], np.nan)


def lead_room(box: Array, s: Array, neutral: float = NEUTRAL) -> Array:
    """The share of the free frame width ahead of a subject.

    Parameters
    ----------
    box : (T, 4)
        :func:`image_box` of the subject (frame fractions).
    s : (T,)
        :func:`image_direction` of its facing or travel.
    neutral : float
        ``|s|`` under which no side is ahead.

    Returns
    -------
    (T,)
        ``ahead / (ahead + behind)``, with ``ahead = 1 - right`` and
        ``behind = left`` for ``s > 0`` (the other way round for ``s < 0``): 0.5
        centred, 2/3 for a thin subject on the third behind it, negative when the frame
        cuts it on the side ahead. NaN when ``|s| < neutral``, when the subject is as
        wide as the frame (``ahead + behind <= 0``) or not measured.
    """
    box = np.asarray(box, dtype=np.float64)
    s = np.asarray(s, dtype=np.float64)
    left, right = box[:, 0], 1.0 - box[:, 1]
    with np.errstate(invalid="ignore"):
        ahead = np.where(s > 0, right, left)
        free = left + right
        ok = (np.abs(s) >= neutral) & (free > 0)
    return np.where(ok, ahead / np.where(ok, free, 1.0), np.nan)


def thirds_distance(xy: Array) -> tuple[Array, Array]:
    """Distances of frame points to the rule of thirds.

    Parameters
    ----------
    xy : (T, 2)
        Points in frame fractions (``u / width``, ``v / height``).

    Returns
    -------
    line : (T,)
        Distance to the nearest of the four third lines: the least of
        ``|x - 1/3|``, ``|x - 2/3|`` (frame widths) and ``|y - 1/3|``, ``|y - 2/3|``
        (frame heights).
    point : (T,)
        Distance to the nearest of the four intersections,
        ``sqrt(dx**2 + dy**2)`` in frame fractions.
    """
    xy = np.asarray(xy, dtype=np.float64)
    third = np.asarray(THIRDS)
    dx = np.min(np.abs(xy[:, 0:1] - third), axis=1)
    dy = np.min(np.abs(xy[:, 1:2] - third), axis=1)
    return np.minimum(dx, dy), np.hypot(dx, dy)


def screen_height(height: Array, depth: Array, camera: PinholeCamera) -> Array:
    """``r = fy H / (Z h)``: a subject's height in frame heights.

    Parameters
    ----------
    height : (T,)
        The subject's vertical extent ``H`` (m).
    depth : (T,)
        Depth ``Z`` of its centre along the optical axis (m).
    camera : PinholeCamera

    Returns
    -------
    (T,)
        The height of a fronto-parallel segment of length ``H`` at depth ``Z`` as a
        fraction of the frame height (more than 1: taller than the frame); NaN where
        ``Z <= NEAR``.
    """
    H = np.asarray(height, dtype=np.float64)
    Z = np.asarray(depth, dtype=np.float64)
    ok = Z > NEAR
    return np.where(ok, camera.fy * H / (np.where(ok, Z, 1.0) * camera.height), np.nan)


def shot_size_step(r: float) -> int:
    """The index in :data:`SHOT_SIZES` of a screen height ``r`` (frame heights)."""
    return bisect.bisect_right(SHOT_SIZE_BOUNDS, r)


def shot_size(r: float) -> str:
    """The shot size (:data:`SHOT_SIZES`) of a screen height ``r`` (frame heights)."""
    return SHOT_SIZES[shot_size_step(r)]


def balance(boxes: Array) -> Array:
    """The image-weighted horizontal centre of subjects about the frame centre.

    Each subject weighs its box's area inside the frame (frame fractions squared); the
    figure is ``sum(w_i (x_i - 0.5)) / sum(w_i)`` with ``x_i`` the centre of the part of
    its box inside the frame.

    Parameters
    ----------
    boxes : (K, T, 4)
        :func:`image_box` of ``K`` subjects.

    Returns
    -------
    (T,)
        Frame widths, negative left-heavy, positive right-heavy, 0 balanced; NaN where
        a subject is not measured or no subject is in the frame.
    """
    b = np.clip(np.asarray(boxes, dtype=np.float64), 0.0, 1.0)
    w = (b[..., 1] - b[..., 0]) * (b[..., 3] - b[..., 2])
    x = 0.5 * (b[..., 0] + b[..., 1]) - 0.5
    total = w.sum(axis=0)
    with np.errstate(invalid="ignore"):
        ok = total > 0
    return np.where(ok, (w * x).sum(axis=0) / np.where(ok, total, 1.0), np.nan)
