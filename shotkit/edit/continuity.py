"""Continuity gates across the cuts of a sequence: pure geometry at the cut time.

A cut joins two shots at one scene time ``t``: the outgoing camera's last image and the
incoming camera's first. Each side is a :class:`CutSide` (the camera pose ``T_wc``, its
pinhole camera and its twist at ``t``), read off the shot's Trajectory by
:func:`side_at` (exact: ``T_wc[i] @ exp(v[i] (t - t[i]))``, the pose the frame at ``t``
is rendered from, ``render.sampling.pose_at``); the subjects are where the run-time
:class:`~shotkit.scene.world.World` puts them at ``t`` (:func:`subject_at`). Nothing is
rendered or simulated here.

The gates (each a function returning :class:`ContinuityResult`, rule names in
:data:`RULES`):

- ``line_of_action`` (the 180° rule, :func:`line_of_action_gate`): the line of action
  runs on the ground plane (world x, y; z up) through two subjects, or through one moving
  subject along its direction of travel. With ``n`` its unit left normal
  (``moves.side.side_normal``: walking from the first subject to the second, or along
  the travel) the camera centre ``C`` is at signed distance ``d = n . (C - A)``. Both
  sides must have ``d`` of one sign. A camera within ``tolerance`` of the line is *on
  the line* (a neutral, axial view), which may be cut to or from either side. The
  figure is ``sign(d_out d_in) min(|d_out|, |d_in|)`` (m): positive on one side,
  negative across; it passes when ``>= -tolerance``.
- ``thirty_degree`` (the 30° rule, :func:`thirty_degree_gate`): for a subject seen by
  both cameras (its centre in front of each and inside its frame), the angle between the
  directions camera centre -> subject must be ``>= min_angle`` (30°), or the shot size
  (:func:`shot_size`) must change by at least ``min_steps`` steps; otherwise the cut is a
  jump cut. The figure is the angle (deg).
- ``screen_direction`` (:func:`screen_direction_gate`): a subject moving faster than
  ``min_speed`` must cross both frames the same horizontal way. Its image-x velocity is
  ``dx/dt = (dX Z - X dZ) / Z^2`` of ``P_c = R_cw (P - C)`` with ``dP_c = R_cw v`` (the
  subject's world velocity ``v``), in frame widths per second (``fx dx/dt / width``).
  The camera is held still by default: a pan that follows a subject keeps it centred,
  yet a viewer reads its direction against the background, which is the image of the
  subject's world motion seen from the camera's orientation; ``camera_motion=True``
  subtracts the camera's own twist (``dP_c = R_cw v - v_c - w_c x P_c``) instead. A
  side slower than ``neutral`` (a subject walking to or from the camera) is neutral and
  bridges either direction. The figure is ``sign(x_out x_in) min(|x_out|, |x_in|)``;
  it passes when ``>= -neutral``.
- ``cut_spacing`` (:func:`cut_spacing_gate`): two cuts closer than ``min_frames``
  frames at ``fps`` (``(t_k - t_(k-1)) fps < min_frames``) fail; exactly ``min_frames``
  apart passes. The figure is the gap in frames.

Shot size (:data:`SHOT_SIZES`, :func:`shot_size`) is classified by ``r``, the subject's
height on screen as a fraction of the frame height, ``r = fy H / (Z h)`` (``H`` the
subject's vertical extent, its object and every part attached to it, ``Z`` the depth of
its centre along the optical axis, ``fy`` and ``h`` the focal length and the frame
height in pixels): the height of a fronto-parallel segment at the subject's depth. The
scale is the standard one of a human figure (extreme long, long, medium long or cowboy,
medium, medium close-up, close-up, extreme close-up; e.g. the film glossary
http://fotodex.ro/s/shot/, and ``docs/guide/continuity.md``): a frame showing the
body from the head down to the feet (long), mid-thighs (cowboy), waist (medium), chest
(medium close-up), shoulders (close-up), or a part of the face (extreme close-up). On
an eight-head figure a frame down to the mid-thighs holds about 5 heads (``r`` about
1.6), to the waist 3.5 (2.3), to the chest 2.5 (3.2), head and shoulders 1.5 (5.3); the
boundaries of :data:`SHOT_SIZE_BOUNDS` lie between such typical values (``r`` > 1: the
subject is taller than the frame):

==================  ==================
size                ``r``
==================  ==================
extreme_long        r < 0.35
long                0.35 <= r < 1.2
medium_long         1.2 <= r < 2.0
medium              2.0 <= r < 3.0
medium_close_up     3.0 <= r < 4.3
close_up            4.3 <= r < 7.0
extreme_close_up    r >= 7.0
==================  ==================

:func:`check_cuts` runs every gate over a list of cuts (:class:`ContinuitySettings`)
and returns the results in time order.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shotkit.geometry.composition import SHOT_SIZE_BOUNDS, SHOT_SIZES, shot_size
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.se3 import inv
from shotkit.geometry.types import Pose, Twist, Vec3
from shotkit.moves.side import side_normal
from shotkit.render.sampling import pose_at, sample_fovs, step_index
from shotkit.scene.world import World
from shotkit.trajectory import Trajectory

__all__ = [
    "RULES",
    "SHOT_SIZES",
    "SHOT_SIZE_BOUNDS",
    "ContinuityResult",
    "ContinuitySettings",
    "Cut",
    "CutSide",
    "Subject",
    "camera_at",
    "check_cuts",
    "cut_at",
    "cut_spacing_gate",
    "failures",
    "line_of_action_gate",
    "screen_direction_gate",
    "screen_height",
    "shot_size",
    "side_at",
    "subject_at",
    "thirty_degree_gate",
]

#: The gates' rule names, in the order their results are listed at one time.
RULES = ("line_of_action", "thirty_degree", "screen_direction", "cut_spacing")
#: Relative slack on a time read off a trajectory (s): a cut on the last step is inside.
_TIME_EPS = 1e-9
#: Depth (m) in front of a camera under which a point is not seen.
_NEAR = 1e-6
_RULE_TITLE = {
    "line_of_action": "180° rule",
    "thirty_degree": "30° rule",
    "screen_direction": "screen direction",
    "cut_spacing": "cut spacing",
}


@dataclass(frozen=True)
class CutSide:
    """One side of a cut: a shot's camera at the cut time.

    Attributes
    ----------
    shot : str
        The shot's name (the sequence entry's).
    T_wc : (4, 4)
        Camera pose, world-from-camera (camera x right, y down, z forward).
    camera : PinholeCamera
        The pinhole camera at the cut (a zoom's field of view at that time).
    twist : (6,)
        Camera twist at the cut, camera frame: vx vy vz (m/s), wx wy wz (rad/s).
    location : str
        Where the shot is placed in the sequence file, ``"file:line"`` (may be empty).
    """

    shot: str
    T_wc: Pose
    camera: PinholeCamera
    twist: Twist = field(default_factory=lambda: np.zeros(6))
    location: str = ""

    @property
    def centre(self) -> Vec3:
        """Camera centre (3,) in the world (m)."""
        return np.asarray(self.T_wc[:3, 3], dtype=np.float64)


@dataclass(frozen=True)
class Cut:
    """A cut at scene time ``t`` (s) from ``out`` to ``into``.

    ``location`` is where the cut is written (``"file:line"``); empty: the incoming
    side's location, else the outgoing side's.
    """

    t: float
    out: CutSide
    into: CutSide
    location: str = ""

    def __post_init__(self) -> None:
        if not self.location:
            object.__setattr__(self, "location", self.into.location or self.out.location)

    def where(self) -> str:
        """``"<location>: cut at 4.00 s from 'a' to 'b'"``, the head of every message."""
        head = f"{self.location}: " if self.location else ""
        return f"{head}cut at {self.t:.2f} s from '{self.out.shot}' to '{self.into.shot}'"


@dataclass(frozen=True)
class Subject:
    """A subject at one time: centre (3,) and world velocity (3,) in m and m/s, and its
    vertical extent ``height`` (m, the object with its attached parts)."""

    name: str
    centre: Vec3
    height: float
    velocity: Vec3


@dataclass(frozen=True)
class ContinuityResult:
    """The verdict of one gate on one cut (or one subject at a cut).

    Attributes
    ----------
    rule : str
        One of :data:`RULES`.
    ok : bool
    figure : float or None
        What was measured (units ``unit``; None when the rule did not apply).
    threshold : float
        The figure's bound (the module doc says which way for each rule).
    unit : str
    time : float
        Scene time of the cut (s).
    location : str
        ``"file:line"`` of the cut (may be empty).
    message : str
        One line saying where and why.
    shots : tuple[str, str]
        Outgoing and incoming shot.
    subject : str or None
        The subject the verdict is about (None: the cut as a whole).
    """

    rule: str
    ok: bool
    figure: float | None
    threshold: float
    unit: str
    time: float
    location: str
    message: str
    shots: tuple[str, str] = ("", "")
    subject: str | None = None

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dictionary (no NaN or infinity: a non-finite figure is null)."""
        fig = self.figure if self.figure is not None and math.isfinite(self.figure) else None
        return {
            "rule": self.rule,
            "ok": self.ok,
            "figure": fig,
            "threshold": self.threshold,
            "unit": self.unit,
            "time": self.time,
            "location": self.location,
            "message": self.message,
            "shots": list(self.shots),
            "subject": self.subject,
        }


@dataclass(frozen=True)
class ContinuitySettings:
    """The gates' settings.

    Attributes
    ----------
    line_of_action : tuple of str
        Two subjects the line runs through, or one moving subject (the line runs along
        its travel); empty: no 180° gate.
    line_tolerance : float
        Distance (m) to the line within which a camera is on it (neutral).
    subjects : tuple of str
        Subjects of the 30° and screen-direction gates; empty: the line's subjects.
    min_angle : float
        Smallest change of viewing angle (deg) of a cut on one subject.
    min_steps : int
        Smallest change of shot size (steps of :data:`SHOT_SIZES`) that makes a cut on
        one subject at a smaller angle no jump cut.
    min_speed : float
        Speed (m/s) above which a subject is moving (screen direction).
    neutral : float
        Image-x speed (frame widths/s) under which a side is neutral (screen direction).
    camera_motion : bool
        Screen direction relative to the moving camera (module doc), not the still one.
    min_frames : float
        Fewest frames between two cuts.
    """

    line_of_action: tuple[str, ...] = ()
    line_tolerance: float = 0.05
    subjects: tuple[str, ...] = ()
    min_angle: float = 30.0
    min_steps: int = 1
    min_speed: float = 0.1
    neutral: float = 0.02
    camera_motion: bool = False
    min_frames: float = 12.0

    def __post_init__(self) -> None:
        if len(self.line_of_action) > 2:
            raise ValueError(
                f"a line of action runs through one or two subjects, got {self.line_of_action}"
            )
        for name in ("line_tolerance", "min_angle", "min_speed", "neutral", "min_frames"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be a finite number >= 0, got {value}")

    @property
    def gate_subjects(self) -> tuple[str, ...]:
        """The subjects of the 30° and screen-direction gates."""
        return self.subjects or self.line_of_action


# --------------------------------------------------------------------------- inputs
def camera_at(traj: Trajectory, time: float) -> PinholeCamera:
    """The pinhole camera of ``traj`` at ``time`` (s, the trajectory's clock).

    ``traj.intrinsics`` (fx, fy, cx, cy, width, height); for a zoom (``traj.fov``) the
    vertical field of view at ``time`` (``render.sampling.sample_fovs``, as the frames).
    """
    fx, fy, cx, cy, w, h = (float(k) for k in np.asarray(traj.intrinsics).ravel()[:6])
    cam = PinholeCamera(fx, fy, cx, cy, round(w), round(h))
    if traj.fov is None:
        return cam
    return cam.with_vfov(float(sample_fovs(traj.t, traj.fov, np.array([time]))[0]))


def side_at(
    traj: Trajectory,
    time: float,
    *,
    shot: str | None = None,
    location: str = "",
    camera: PinholeCamera | None = None,
) -> CutSide:
    """The camera of ``traj`` at ``time`` (s, the trajectory's clock) as a cut side.

    The pose is exact, not the nearest step: ``T_wc[i] @ exp(v[i] (time - t[i]))`` of the
    step ``i`` holding ``time`` (the pose its frame at that time is rendered from), the
    twist ``v[i]``.

    Parameters
    ----------
    traj : Trajectory
    time : float
        Within ``[t[0], t[-1]]`` (1e-9 relative slack).
    shot : str, optional
        The shot's name (default ``traj.name``).
    location : str
        ``"file:line"`` of the shot's sequence entry.
    camera : PinholeCamera, optional
        The camera to use instead of :func:`camera_at` (a lens whose focal length moves).

    Raises
    ------
    ValueError
        ``time`` is outside the trajectory.
    """
    t = np.asarray(traj.t, dtype=np.float64)
    tol = _TIME_EPS * max(1.0, abs(time))
    if traj.n == 0 or not (t[0] - tol <= time <= t[-1] + tol):
        span = f"[{t[0]:.6g}, {t[-1]:.6g}] s" if traj.n else "empty"
        raise ValueError(f"cut at {time:.6g} s is outside shot '{traj.name}' ({span})")
    T = pose_at(t, traj.T_wc, traj.v, min(max(time, float(t[0])), float(t[-1])))
    i = int(step_index(t, np.array([time]))[0])
    return CutSide(
        shot=traj.name if shot is None else shot,
        T_wc=T,
        camera=camera_at(traj, time) if camera is None else camera,
        twist=np.asarray(traj.v[i], dtype=np.float64).copy(),
        location=location,
    )


def cut_at(
    traj_out: Trajectory,
    traj_in: Trajectory,
    t: float,
    *,
    shots: tuple[str | None, str | None] = (None, None),
    locations: tuple[str, str] = ("", ""),
    offsets: tuple[float, float] = (0.0, 0.0),
    location: str = "",
) -> Cut:
    """A cut at scene time ``t`` (s) from ``traj_out`` to ``traj_in`` (:func:`side_at`).

    Parameters
    ----------
    traj_out, traj_in : Trajectory
    t : float
        Scene time of the cut (s).
    shots : (str or None, str or None)
        Shot names (None: each trajectory's ``name``).
    locations : (str, str)
        ``"file:line"`` of each shot's sequence entry.
    offsets : (float, float)
        Scene time (s) of each trajectory's time 0: the pose is read at ``t - offset``.
    location : str
        Where the cut is written (empty: the incoming entry's location).
    """
    out = side_at(traj_out, t - offsets[0], shot=shots[0], location=locations[0])
    into = side_at(traj_in, t - offsets[1], shot=shots[1], location=locations[1])
    return Cut(float(t), out, into, location)


def subject_at(world: World, name: str, t: float) -> Subject:
    """Subject ``name`` at time ``t`` (s): the centre of the world-axis box of its shape
    and its attached parts' (their hull points), its vertical extent, and its velocity.

    Raises
    ------
    ValueError
        ``name`` is no object of ``world``.
    """
    if name not in world.objects:
        raise ValueError(f"no object '{name}' in the scene (known: {', '.join(world.objects)})")
    pts = []
    for part in world.parts_of(name):
        T = world.pose(part, t)
        P = world.obj(part).shape.hull_points(32)
        pts.append(P @ T[:3, :3].T + T[:3, 3])
    P = np.vstack(pts)
    lo, hi = P.min(axis=0), P.max(axis=0)
    velocity = np.asarray(world.velocity(name, t), dtype=np.float64)
    return Subject(name, 0.5 * (lo + hi), float(hi[2] - lo[2]), velocity)


# --------------------------------------------------------------------------- helpers
def _in_camera(side: CutSide, P: Vec3) -> Vec3:
    """World point (3,) in the camera frame of ``side`` (3,)."""
    T_cw = inv(side.T_wc)
    return np.asarray(T_cw[:3, :3] @ P + T_cw[:3, 3], dtype=np.float64)


def _seen(side: CutSide, P: Vec3) -> bool:
    """``P`` (world) in front of the camera and inside its frame."""
    X, Y, Z = _in_camera(side, P)
    if Z <= _NEAR:
        return False
    cam = side.camera
    u, v = cam.fx * X / Z + cam.cx, cam.fy * Y / Z + cam.cy
    return bool(0.0 <= u <= cam.width and 0.0 <= v <= cam.height)


def screen_height(side: CutSide, subject: Subject) -> float | None:
    """``r = fy H / (Z h)``: the subject's height as a fraction of the frame height
    (module doc); None when its centre is not in front of the camera."""
    Z = float(_in_camera(side, subject.centre)[2])
    if Z <= _NEAR:
        return None
    return side.camera.fy * subject.height / (Z * side.camera.height)


def _result(cut: Cut, rule: str, ok: bool, figure: float | None, **kw: Any) -> ContinuityResult:
    """A result of ``cut`` whose message is ``cut.where()`` + ``kw['detail']``."""
    detail = kw.pop("detail")
    return ContinuityResult(
        rule=rule,
        ok=ok,
        figure=figure,
        time=cut.t,
        location=cut.location,
        message=f"{cut.where()} {detail} ({_RULE_TITLE[rule]})",
        shots=(cut.out.shot, cut.into.shot),
        **kw,
    )


def _agreement(a: float, b: float) -> float:
    """``sign(a b) min(|a|, |b|)``: positive when ``a`` and ``b`` agree in sign."""
    return float(np.sign(a * b)) * min(abs(a), abs(b)) + 0.0  # + 0.0: no -0.0


# --------------------------------------------------------------------------- gates
def _line(world: World, names: tuple[str, ...], t: float) -> tuple[Vec3, Vec3] | str:
    """A point and the unit left normal (3,) of the line of action, or why there is none."""
    if len(names) == 2:
        a, b = (subject_at(world, n, t).centre for n in names)
        n = side_normal(a, b, "left")
        if n is None:
            return f"has no line of action ('{names[0]}' and '{names[1]}' meet on the ground)"
        return a, n
    s = subject_at(world, names[0], t)
    n = side_normal(s.centre, s.centre + s.velocity, "left")
    if n is None:
        return f"has no line of action ('{names[0]}' does not travel on the ground)"
    return s.centre, n


def line_of_action_gate(
    cut: Cut, world: World, subjects: tuple[str, ...], tolerance: float = 0.05
) -> ContinuityResult:
    """The 180° rule at ``cut`` (module doc): both camera centres on one side of the line.

    Parameters
    ----------
    cut : Cut
    world : World
        Where the subjects are at ``cut.t``.
    subjects : tuple of str
        Two subjects the line runs through, or one moving subject.
    tolerance : float
        Distance (m) from the line within which a camera is on it (passes).

    Returns
    -------
    ContinuityResult
        Figure ``sign(d_out d_in) min(|d_out|, |d_in|)`` (m), threshold ``-tolerance``; a
        line that is not defined (subjects on top of each other, a still subject) passes
        with no figure.
    """
    kw: dict[str, Any] = {"threshold": 0.0 - tolerance, "unit": "m"}
    line = _line(world, subjects, cut.t)
    if isinstance(line, str):
        return _result(cut, "line_of_action", True, None, detail=line, **kw)
    a, n = line
    d_out, d_in = (float(n @ (s.centre - a)) for s in (cut.out, cut.into))
    figure = _agreement(d_out, d_in)
    ok = figure >= -tolerance
    if not ok:
        detail = "crosses the line of action"
    elif min(abs(d_out), abs(d_in)) <= tolerance:
        detail = "has a camera on the line of action (neutral)"
    else:
        detail = "keeps the side of the line of action"
    sides = f"{d_out:+.2f} m and {d_in:+.2f} m from it"
    return _result(cut, "line_of_action", ok, figure, detail=f"{detail}: {sides}", **kw)


def thirty_degree_gate(
    cut: Cut, world: World, subject: str, min_angle: float = 30.0, min_steps: int = 1
) -> ContinuityResult:
    """The 30° rule at ``cut`` on ``subject`` (module doc).

    Returns
    -------
    ContinuityResult
        Figure: the angle (deg) between the two viewing directions, threshold
        ``min_angle``; passes too when the shot size changes by ``min_steps`` or more,
        or when ``subject`` is not seen by both cameras (no figure).
    """
    kw: dict[str, Any] = {"threshold": min_angle, "unit": "deg", "subject": subject}
    s = subject_at(world, subject, cut.t)
    if not (_seen(cut.out, s.centre) and _seen(cut.into, s.centre)):
        detail = f"does not show '{subject}' on both sides"
        return _result(cut, "thirty_degree", True, None, detail=detail, **kw)
    u, w = s.centre - cut.out.centre, s.centre - cut.into.centre
    angle = math.degrees(math.atan2(float(np.linalg.norm(np.cross(u, w))), float(u @ w)))
    sizes = []
    for side in (cut.out, cut.into):
        r = screen_height(side, s)
        assert r is not None  # seen: in front
        sizes.append(shot_size(r))
    steps = abs(SHOT_SIZES.index(sizes[1]) - SHOT_SIZES.index(sizes[0]))
    ok = angle >= min_angle or steps >= min_steps
    what = f"on '{subject}' turns {angle:.1f}° ({sizes[0]} to {sizes[1]})"
    if ok:
        detail = what
    else:
        detail = f"{what}: a jump cut, under {min_angle:g}° and no change of shot size"
    return _result(cut, "thirty_degree", ok, angle, detail=detail, **kw)


def _screen_speed(side: CutSide, P: Vec3, velocity: Vec3, camera_motion: bool) -> float:
    """Image-x speed (frame widths/s) of world point ``P`` moving at ``velocity``."""
    T_cw = inv(side.T_wc)
    Pc = T_cw[:3, :3] @ P + T_cw[:3, 3]
    dPc = T_cw[:3, :3] @ velocity
    if camera_motion:
        dPc = dPc - side.twist[:3] - np.cross(side.twist[3:], Pc)
    X, _, Z = Pc
    dx = (dPc[0] * Z - X * dPc[2]) / (Z * Z)
    return float(side.camera.fx * dx / side.camera.width)


def _way(x: float, neutral: float) -> str:
    """How an image-x speed ``x`` (frame widths/s) reads on screen."""
    if abs(x) < neutral:
        return "neither way (neutral)"
    return "left to right" if x > 0 else "right to left"


def screen_direction_gate(
    cut: Cut,
    world: World,
    subject: str,
    min_speed: float = 0.1,
    neutral: float = 0.02,
    camera_motion: bool = False,
) -> ContinuityResult:
    """Screen direction of a moving ``subject`` kept across ``cut`` (module doc).

    Returns
    -------
    ContinuityResult
        Figure ``sign(x_out x_in) min(|x_out|, |x_in|)`` (frame widths/s, the image-x
        speeds), threshold ``-neutral``; a subject slower than ``min_speed`` (m/s) or
        not seen by both cameras passes with no figure.
    """
    kw: dict[str, Any] = {"threshold": 0.0 - neutral, "unit": "frame widths/s", "subject": subject}
    s = subject_at(world, subject, cut.t)
    speed = float(np.linalg.norm(s.velocity))
    if speed < min_speed:
        detail = f"has '{subject}' still at {speed:.2f} m/s"
        return _result(cut, "screen_direction", True, None, detail=detail, **kw)
    if not (_seen(cut.out, s.centre) and _seen(cut.into, s.centre)):
        detail = f"does not show '{subject}' on both sides"
        return _result(cut, "screen_direction", True, None, detail=detail, **kw)
    x_out, x_in = (
        _screen_speed(c, s.centre, s.velocity, camera_motion) for c in (cut.out, cut.into)
    )
    figure = _agreement(x_out, x_in)
    ok = figure >= -neutral
    moves = f"'{subject}' moves {_way(x_out, neutral)} then {_way(x_in, neutral)}"
    if ok:
        detail = f"keeps the screen direction: {moves} ({x_out:+.3f}, {x_in:+.3f} widths/s)"
    else:
        detail = f"reverses the screen direction: {moves}"
    return _result(cut, "screen_direction", ok, figure, detail=detail, **kw)


def cut_spacing_gate(cuts: Sequence[Cut], fps: float, min_frames: float) -> list[ContinuityResult]:
    """No cut within ``min_frames`` frames (at ``fps``) of the one before (module doc).

    Returns
    -------
    list of ContinuityResult
        One per cut after the first in time order (ties: the order given); figure: the
        gap to the previous cut in frames, threshold ``min_frames``.
    """
    if not (math.isfinite(fps) and fps > 0.0):
        raise ValueError(f"fps must be a positive number, got {fps}")
    ordered = sorted(cuts, key=lambda c: c.t)
    out = []
    for prev, cut in itertools.pairwise(ordered):
        gap = (cut.t - prev.t) * fps
        ok = gap >= min_frames - 1e-9 * max(1.0, min_frames)
        verdict = "is" if ok else "is only"
        detail = f"{verdict} {gap:.1f} frames after the cut at {prev.t:.2f} s"
        if not ok:
            detail += f" (fewer than {min_frames:g})"
        out.append(
            _result(cut, "cut_spacing", ok, gap, threshold=min_frames, unit="frames", detail=detail)
        )
    return out


def check_cuts(
    cuts: Sequence[Cut], world: World, settings: ContinuitySettings, fps: float
) -> list[ContinuityResult]:
    """Every gate over ``cuts``, results in time order (then :data:`RULES`, subjects).

    Parameters
    ----------
    cuts : sequence of Cut
    world : World
        The scene of the sequence (where the subjects are at each cut).
    settings : ContinuitySettings
    fps : float
        Frame rate of the edit (cut spacing).
    """
    results = []
    for cut in cuts:
        if settings.line_of_action:
            results.append(
                line_of_action_gate(cut, world, settings.line_of_action, settings.line_tolerance)
            )
        for name in settings.gate_subjects:
            results.append(
                thirty_degree_gate(cut, world, name, settings.min_angle, settings.min_steps)
            )
        for name in settings.gate_subjects:
            results.append(
                screen_direction_gate(
                    cut, world, name, settings.min_speed, settings.neutral, settings.camera_motion
                )
            )
    results.extend(cut_spacing_gate(cuts, fps, settings.min_frames))
    order = {r: i for i, r in enumerate(RULES)}
    # a stable sort: within one time and rule, the subjects keep the settings' order
    return sorted(results, key=lambda r: (r.time, order[r.rule]))


def failures(results: Sequence[ContinuityResult]) -> int:
    """How many of ``results`` failed."""
    return sum(1 for r in results if not r.ok)
