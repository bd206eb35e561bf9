"""The zoo: a seeded set of generated shots that nobody tunes (issue 24, item 7).

``python tools/zoo.py OUT/`` writes 40 shot files (8 kinds x 5) into ``OUT/``, the same
bytes on every run. ``benchmarks/bench_zoo.py`` runs them and prints the worst motion,
horizon, visibility, clearance and distance figures of each kind, and the default gates
``shotkit check`` would fail.

The shots are written from the README alone, as a user would write them: each has an
inline scene, a camera, a task, a move or secondary costs, and **no** ``control:`` and
**no** ``expect:`` block, so the defaults (the ``cinematic`` profile) decide how the
camera moves and what ``check`` holds it to. **Change the defaults, not the generated
shots**, when one fails: a tuned zoo proves nothing about the shots users write.

Kinds (:data:`KINDS`), each from ``rng = np.random.default_rng([seed, kind_index, i])``:

- ``follow_clutter``: a walker on smooth waypoints through 15-30 boxes, 1-2 movers
  crossing her path; ``keep_distance``, ``avoid_obstacles`` and an occlusion cost;
- ``walking_dialogue``: two characters walking side by side, the far one side-steps
  at a random time; ``external_view`` over the near one's shoulder;
- ``reverse_dialogue``: two standing characters, ``internal_view`` of one, who
  side-steps;
- ``group_spread``: 3-4 people spread out and regroup; a ``group`` feature;
- ``dolly``: a walker followed from a ``dolly`` rig on a random rail (auto or keyed);
- ``crane``: a walker framed from a ``crane`` rig (fixed or telescoping arm);
- ``orbit``: ``follow_curve`` on a circle about a walking subject;
- ``reveal``: the camera travels past a wall (``follow_curve``) to reveal a subject.

Durations 6-10 s, ``dt`` 0.02 s, 25 fps, 640x360. Units: metres, seconds, degrees in
the files; world z up, the floor at z = 0.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

SEED = 24
PER_KIND = 5
DT = 0.02
FPS = 25
RESOLUTION = [640, 360]
#: A person: a capsule (tip to tip) standing on the floor; anchors in its frame.
PERSON_RADIUS = 0.22
PERSON_HEIGHT = 1.75
HEAD_Z = 0.72  # the head anchor above the capsule's centre (1.595 m above the floor)
CHEST_Z = 0.4
COLOURS = (
    [0.8, 0.3, 0.25],
    [0.25, 0.45, 0.8],
    [0.3, 0.7, 0.35],
    [0.85, 0.7, 0.2],
)

Shot = dict[str, Any]


@dataclass(frozen=True)
class Generated:
    """One generated shot.

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    name : str
        ``<kind>_<i>``, also the shot's ``name`` and its file's stem.
    shot : dict
        The shot in the shot-file format (what ``load_shot_data`` takes).
    """

    kind: str
    name: str
    shot: Shot


# ---- small helpers -------------------------------------------------------------------


def _r(x: Any) -> Any:
    """``x`` with every float rounded to 3 decimals (plain Python types): stable bytes."""
    if isinstance(x, dict):
        return {k: _r(v) for k, v in x.items()}
    if isinstance(x, list | tuple | np.ndarray):
        return [_r(v) for v in x]
    if isinstance(x, bool | str) or x is None:
        return x
    if isinstance(x, int | np.integer):
        return int(x)
    v = round(float(x), 3)
    return 0.0 if v == 0 else v


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _duration(rng: np.random.Generator) -> float:
    return round(_u(rng, 6.0, 10.0), 1)


def _floor() -> dict[str, Any]:
    return {
        "name": "floor",
        "shape": {"kind": "plane", "size": [40, 40]},
        "pose": {"position": [0, 0, 0]},
        "material": {"color": [0.45, 0.45, 0.47]},
        "obstacle": False,
        "occluder": False,
    }


def _lights() -> list[dict[str, Any]]:
    return [
        {"kind": "directional", "direction": [0.3, 0.6, -1.0], "intensity": 3.0},
        {"kind": "point", "position": [0, 0, 4.0], "intensity": 30},
    ]


def _person(name: str, xy: Any, colour: list[float], motion: dict[str, Any] | None) -> dict:
    """A person standing at ``xy`` (m): capsule, anchors head, chest and the shoulders."""
    obj: dict[str, Any] = {
        "name": name,
        "shape": {"kind": "capsule", "radius": PERSON_RADIUS, "height": PERSON_HEIGHT},
        "pose": {"position": [xy[0], xy[1], PERSON_HEIGHT / 2]},
        "material": {"color": colour},
        "anchors": {
            "head": [0, 0, HEAD_Z],
            "chest": [0, 0, CHEST_Z],
        },
    }
    if motion is not None:
        obj["motion"] = motion
    return obj


def _z(xy: Any) -> list[float]:
    """A person's centre at floor position ``xy``."""
    return [float(xy[0]), float(xy[1]), PERSON_HEIGHT / 2]


def _waypoints(times: Any, xys: Any) -> dict[str, Any]:
    return {
        "kind": "waypoints",
        "interp": "smooth",
        "points": [{"t": t, "position": _z(p)} for t, p in zip(times, xys, strict=True)],
    }


def _head(xy: Any) -> np.ndarray:
    return np.array([xy[0], xy[1], PERSON_HEIGHT / 2 + HEAD_Z])


def _unit(v: Any) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _side(a: Any, b: Any, cam: Any) -> str:
    """Which side of the line a -> b (seen from a, from above) the camera is on."""
    d, c = np.asarray(b) - np.asarray(a), np.asarray(cam) - np.asarray(a)
    return "left" if d[0] * c[1] - d[1] * c[0] > 0 else "right"


def _base(name: str, duration: float, objects: list, camera: dict) -> Shot:
    return {
        "name": name,
        "scene": {"objects": objects, "lights": _lights(), "ambient": [0.3, 0.3, 0.3]},
        "camera": {"fov": 50, "resolution": list(RESOLUTION), **camera},
        "timing": {"duration": duration, "dt": DT, "fps": FPS},
    }


def _point_task(ref: str, at: Any) -> list[dict[str, Any]]:
    return [{"kind": "point", "name": "subject", "point": ref, "desired": {"fraction": [at]}}]


def _walk(
    rng: np.random.Generator,
    duration: float,
    start: Any,
    heading: float,
    speed: float,
    turn: float = 0.35,
) -> tuple[np.ndarray, np.ndarray]:
    """A gently curving walk: waypoint times (s) and floor positions (m); the heading
    turns by up to ``turn`` rad at each of the 4 legs."""
    n = 4
    times = np.linspace(0.0, duration, n + 1)
    pts = [np.asarray(start, dtype=float)]
    h = heading
    for k in range(n):
        h += _u(rng, -turn, turn)
        step = speed * (times[k + 1] - times[k])
        pts.append(pts[-1] + step * np.array([math.cos(h), math.sin(h)]))
    return times, np.array(pts)


# ---- the kinds -----------------------------------------------------------------------


def follow_clutter(rng: np.random.Generator, name: str) -> Shot:
    """A walker on waypoints through 15-30 boxes, 1-2 movers crossing her path."""
    dur = _duration(rng)
    speed = _u(rng, 0.8, 1.2)
    start = np.array([-speed * dur / 2, _u(rng, -1.0, 1.0)])
    times, pts = _walk(rng, dur, start, _u(rng, -0.3, 0.3), speed)
    # a dense sample of her path, to keep the boxes off it
    s = np.linspace(0, 1, 200)
    path = np.array([np.interp(s * dur, times, pts[:, j]) for j in range(2)]).T
    heading0 = _unit(pts[1] - pts[0])
    distance = round(_u(rng, 2.5, 3.5), 2)
    cam_xy = pts[0] - distance * heading0
    cam = np.array([cam_xy[0], cam_xy[1], _u(rng, 1.6, 2.0)])
    objects: list[dict[str, Any]] = [_floor()]
    lo, hi = path.min(0) - 3.0, path.max(0) + 3.0
    n_boxes = int(rng.integers(15, 31))
    placed: list[tuple[np.ndarray, float]] = []
    tries = 0
    while len(placed) < n_boxes and tries < 5000:
        tries += 1
        c = rng.uniform(lo, hi)
        size = np.array([_u(rng, 0.4, 1.2), _u(rng, 0.4, 1.2), _u(rng, 0.5, 2.2)])
        half = 0.5 * float(np.hypot(size[0], size[1]))
        if np.min(np.linalg.norm(path - c, axis=1)) < half + 0.8:
            continue
        if np.linalg.norm(cam_xy - c) < half + 1.0:
            continue
        if any(np.linalg.norm(c - q) < half + r + 0.5 for q, r in placed):
            continue
        placed.append((c, half))
        grey = _u(rng, 0.35, 0.7)
        objects.append(
            {
                "name": f"box{len(placed)}",
                "shape": {"kind": "box", "size": size.tolist()},
                "pose": {"position": [c[0], c[1], size[2] / 2]},
                "material": {"color": [grey, grey * 0.9, grey * 0.8]},
            }
        )
    for m in range(int(rng.integers(1, 3))):
        tc = _u(rng, 0.3, 0.8) * dur  # it crosses her path about then
        k = round(tc / dur * (len(path) - 1))
        cross = path[k]
        tangent = _unit(path[min(k + 1, len(path) - 1)] - path[max(k - 1, 0)])
        normal = np.array([-tangent[1], tangent[0]]) * (1 if rng.random() < 0.5 else -1)
        mspeed = _u(rng, 0.8, 1.5)
        lead = _u(rng, 0.0, 1.0)  # s: it reaches her path this long after she passed
        t_start = max(0.0, tc + lead - 4.0 / mspeed)
        c0 = cross - normal * mspeed * (tc + lead - t_start)
        objects.append(
            {
                "name": f"cart{m + 1}",
                "shape": {"kind": "box", "size": [0.9, 0.6, 1.1]},
                "pose": {"position": [c0[0], c0[1], 0.55]},
                "material": {"color": [0.7, 0.35, 0.2]},
                "motion": {
                    "kind": "line",
                    "direction": [normal[0], normal[1], 0.0],
                    "speed": mspeed,
                    "start": t_start,
                    "duration": 8.0 / mspeed,
                },
            }
        )
    objects.append(_person("walker", pts[0], COLOURS[0], _waypoints(times, pts)))
    shot = _base(name, dur, objects, {"position": cam.tolist(), "look_at": _head(pts[0]).tolist()})
    shot["task"] = _point_task("walker.head", [_u(rng, 0.45, 0.55), _u(rng, 0.35, 0.45)])
    occlusion = "predict_occlusions" if rng.random() < 0.5 else "avoid_occlusions"
    shot["secondary"] = [
        {"kind": "keep_distance", "target": "walker.head", "distance": distance},
        {"kind": "avoid_obstacles", "influence": 1.5},
        {"kind": occlusion, "targets": ["walker.chest"]},
    ]
    return shot


def walking_dialogue(rng: np.random.Generator, name: str) -> Shot:
    """Two walk side by side; over the near one's shoulder, the far one side-steps."""
    dur = _duration(rng)
    speed = _u(rng, 0.5, 1.0)
    gap = _u(rng, 1.2, 2.2)
    heading = _u(rng, -math.pi, math.pi)
    fwd = np.array([math.cos(heading), math.sin(heading)])
    left = np.array([-fwd[1], fwd[0]])
    a0 = np.zeros(2)
    b0 = a0 + gap * left
    times = np.linspace(0.0, dur, 5)
    a_pts = np.array([a0 + speed * t * fwd for t in times])
    # the far one side-steps (toward or away) over ~0.8 s at a random time
    t_step = _u(rng, 2.0, dur - 2.0)
    step = _u(rng, 0.4, 0.8) * (1 if rng.random() < 0.5 else -1)
    b_times = sorted({0.0, t_step - 0.4, t_step + 0.4, dur, *times.tolist()})
    b_times = [t for t in b_times if not (t_step - 0.4 < t < t_step + 0.4)]
    b_pts = [b0 + speed * t * fwd + (step * left if t >= t_step else 0) for t in b_times]
    # the camera behind and outside the near one's shoulder, looking at the far one
    side_sign = 1 if rng.random() < 0.5 else -1
    back = _u(rng, 0.9, 1.4)
    cam_xy = a0 - back * left + side_sign * _u(rng, 0.4, 0.7) * fwd
    cam = np.array([cam_xy[0], cam_xy[1], _u(rng, 1.6, 1.8)])
    objects = [
        _floor(),
        _person("alice", a0, COLOURS[0], _waypoints(times, a_pts)),
        _person("bob", b0, COLOURS[1], _waypoints(b_times, b_pts)),
    ]
    look = 0.6 * _head(b0) + 0.4 * _head(a0)
    shot = _base(name, dur, objects, {"position": cam.tolist(), "look_at": look.tolist()})
    side = _side(_head(b0), _head(a0), cam)
    shot["move"] = {
        "kind": "external_view",
        "subject": "bob.head",
        "other": "alice.chest",
        "side": side,
        "at": [0.6 if side_sign > 0 else 0.4, 0.4],
        "other_at": [0.2 if side_sign > 0 else 0.8, 0.6],
    }
    return shot


def reverse_dialogue(rng: np.random.Generator, name: str) -> Shot:
    """Two standing; the reverse shot (``internal_view``) of one, who side-steps."""
    dur = _duration(rng)
    gap = _u(rng, 1.5, 2.5)
    heading = _u(rng, -math.pi, math.pi)
    fwd = np.array([math.cos(heading), math.sin(heading)])  # from bob to alice
    left = np.array([-fwd[1], fwd[0]])
    b0 = np.zeros(2)
    a0 = b0 + gap * fwd
    t_step = _u(rng, 1.5, dur - 2.0)
    step = _u(rng, 0.4, 0.9) * (1 if rng.random() < 0.5 else -1)
    a_times = [0.0, t_step, t_step + _u(rng, 0.6, 1.0), dur]
    a_pts = [a0, a0, a0 + step * left, a0 + step * left]
    side_sign = 1 if rng.random() < 0.5 else -1
    cam_xy = b0 - _u(rng, 0.3, 0.6) * fwd + side_sign * _u(rng, 0.3, 0.5) * left
    cam = np.array([cam_xy[0], cam_xy[1], _u(rng, 1.55, 1.75)])
    objects = [
        _floor(),
        _person("alice", a0, COLOURS[0], _waypoints(a_times, a_pts)),
        _person("bob", b0, COLOURS[1], None),
    ]
    shot = _base(name, dur, objects, {"position": cam.tolist(), "look_at": _head(a0).tolist()})
    shot["move"] = {
        "kind": "internal_view",
        "subject": "alice.head",
        "other": "bob.head",
        "side": _side(_head(a0), _head(b0), cam),
        "at": [0.5, 0.4],
    }
    return shot


#: Radius (m) of a group's huddle, and the least distance (m) between two people's axes
#: (capsules of radius 0.22 m: 0.2 m between their shoulders).
HUDDLE_RADIUS, PERSON_GAP = 0.6, 0.64


def _apart(angles: np.ndarray, radius: float, gap: float) -> np.ndarray:
    """Sorted angles (rad) on a circle of ``radius`` moved toward even spacing, by the
    least of ten steps, until neighbours are ``gap`` (m) apart: people drawn at random
    on a huddle's circle stood inside each other. No draw of the generator is used."""
    n = angles.size
    least = 2.0 * math.asin(min(gap / (2.0 * radius), 1.0))
    even = angles[0] + 2.0 * math.pi * np.arange(n) / n
    for w in np.linspace(0.0, 1.0, 11):
        a = (1.0 - w) * angles + w * even
        gaps = np.diff(np.append(a, a[0] + 2.0 * math.pi))
        if gaps.min() >= least - 1e-12:
            return np.asarray(a)
    return np.asarray(even)


def _separated(points: list[np.ndarray], gap: float) -> list[np.ndarray]:
    """Points (2,) m pushed apart in pairs, symmetrically, until every two are ``gap``
    apart (a few sweeps: the pairs are few and far from each other)."""
    pts = [np.asarray(p, dtype=np.float64).copy() for p in points]
    for _ in range(20):
        moved = False
        for i in range(len(pts)):
            for j in range(i + 1, len(pts)):
                d = pts[j] - pts[i]
                r = float(np.linalg.norm(d))
                if r < gap:
                    u = d / r if r > 1e-9 else np.array([1.0, 0.0])
                    push = 0.5 * (gap - r) * u
                    pts[i], pts[j] = pts[i] - push, pts[j] + push
                    moved = True
        if not moved:
            break
    return pts


def group_spread(rng: np.random.Generator, name: str) -> Shot:
    """3-4 people spread out from a huddle and regroup, framed as a group."""
    dur = _duration(rng)
    n = int(rng.integers(3, 5))
    centre = np.zeros(2)
    angles = _apart(np.sort(rng.uniform(0, 2 * math.pi, n)), HUDDLE_RADIUS, PERSON_GAP)
    near = [centre + HUDDLE_RADIUS * np.array([math.cos(a), math.sin(a)]) for a in angles]
    far = [
        centre
        + _u(rng, 1.5, 3.0) * np.array([math.cos(a), math.sin(a)])
        + rng.uniform(-0.5, 0.5, 2)
        for a in angles
    ]
    far = _separated(far, PERSON_GAP)
    t_out, t_back = _u(rng, 0.3, 0.45) * dur, _u(rng, 0.6, 0.75) * dur
    objects: list[dict[str, Any]] = [_floor()]
    names = ["ann", "ben", "cal", "dee"][:n]
    for k, who in enumerate(names):
        times = [0.0, _u(rng, 0.5, 1.5), t_out, t_back, dur]
        pts = [near[k], near[k], far[k], 0.5 * (near[k] + far[k]), near[k]]
        objects.append(_person(who, near[k], COLOURS[k], _waypoints(times, pts)))
    bearing = _u(rng, -math.pi, math.pi)
    dist = _u(rng, 5.0, 7.0)
    cam = np.array([dist * math.cos(bearing), dist * math.sin(bearing), _u(rng, 1.8, 2.6)])
    shot = _base(name, dur, objects, {"position": cam.tolist(), "look_at": [0.0, 0.0, 1.3]})
    shot["task"] = [
        {
            "kind": "group",
            "name": "group",
            "targets": [{"at": f"{w}.head", "radius": 0.15} for w in names],
            "desired": {"fraction": [[0.5, 0.45]], "size": _u(rng, 0.4, 0.6)},
            "margin": 0.02,
        }
    ]
    if rng.random() < 0.5:  # as the user asked
        shot["secondary"] = [{"kind": "level_horizon"}]
    return shot


def dolly(rng: np.random.Generator, name: str) -> Shot:
    """A walker followed from a dolly on a random rail (auto, or keyed along it)."""
    dur = _duration(rng)
    speed = _u(rng, 0.6, 1.1)
    start = np.array([-speed * dur / 2, 0.0])
    times, pts = _walk(rng, dur, start, _u(rng, -0.3, 0.3), speed, turn=0.12)
    offset = _u(rng, 2.5, 4.0) * (1 if rng.random() < 0.5 else -1)
    height = _u(rng, 1.2, 1.8)
    rail = []  # beside her path, abreast of her start, a little wavy
    for k in np.linspace(0, len(pts) - 1, int(rng.integers(3, 6))):
        j = min(int(k), len(pts) - 2)
        p = pts[j] + (k - j) * (pts[j + 1] - pts[j])
        along = _unit(pts[j + 1] - pts[j])
        side = np.array([-along[1], along[0]])
        q = p + (offset + _u(rng, -0.4, 0.4) * (k > 0)) * side
        rail.append([q[0], q[1], height + _u(rng, -0.2, 0.2) * (k > 0)])
    objects = [_floor(), _person("walker", pts[0], COLOURS[0], _waypoints(times, pts))]
    shot = _base(name, dur, objects, {"position": rail[0], "look_at": _head(pts[0]).tolist()})
    shot["task"] = _point_task("walker.head", [_u(rng, 0.4, 0.6), 0.4])
    rig: dict[str, Any] = {"kind": "dolly", "rail": rail, "smooth": bool(rng.random() < 0.7)}
    if rng.random() < 0.5:
        rig["auto"] = "walker"
    else:
        rig["by"] = "fraction"
        rig["keys"] = [{"t": 0.0, "at": 0.0}, {"t": dur, "at": _u(rng, 0.7, 1.0)}]
    shot["secondary"] = [rig]
    return shot


def crane(rng: np.random.Generator, name: str) -> Shot:
    """A walker framed from a crane: the camera at the end of a (telescoping) arm."""
    dur = _duration(rng)
    speed = _u(rng, 0.4, 0.9)
    heading = _u(rng, -math.pi, math.pi)
    start = -0.5 * speed * dur * np.array([math.cos(heading), math.sin(heading)])
    times, pts = _walk(rng, dur, start, heading, speed)
    bearing = heading + math.pi / 2 * (1 if rng.random() < 0.5 else -1)
    base = np.array([5.0 * math.cos(bearing), 5.0 * math.sin(bearing), _u(rng, 1.0, 1.5)])
    arm = _u(rng, 2.0, 3.5)
    yaw0 = bearing + math.pi + _u(rng, -0.6, 0.6)  # the arm reaches toward her
    pitch0 = _u(rng, 0.0, 0.6)
    cam = base + arm * np.array(
        [math.cos(pitch0) * math.cos(yaw0), math.cos(pitch0) * math.sin(yaw0), math.sin(pitch0)]
    )
    objects = [_floor(), _person("walker", pts[0], COLOURS[0], _waypoints(times, pts))]
    shot = _base(name, dur, objects, {"position": cam.tolist(), "look_at": _head(pts[0]).tolist()})
    shot["task"] = _point_task("walker.head", [0.5, _u(rng, 0.35, 0.5)])
    yaw_deg = math.degrees(math.atan2(math.sin(yaw0), math.cos(yaw0)))
    rig: dict[str, Any] = {
        "kind": "crane",
        "base": base.tolist(),
        "arm": arm if rng.random() < 0.5 else [arm - 0.5, arm + 1.0],
        "yaw": [yaw_deg - 80, yaw_deg + 80],
        "pitch": [-10, 60],
    }
    shot["secondary"] = [rig]
    return shot


def orbit(rng: np.random.Generator, name: str) -> Shot:
    """``follow_curve`` on a circle about a subject walking slowly."""
    dur = _duration(rng)
    speed = _u(rng, 0.0, 0.6)
    heading = _u(rng, -math.pi, math.pi)
    d = np.array([math.cos(heading), math.sin(heading)])
    start = -0.5 * speed * dur * d
    motion = (
        {"kind": "line", "direction": [d[0], d[1], 0.0], "speed": speed, "start": 0.5}
        if speed > 0.1
        else None
    )
    radius = _u(rng, 2.5, 4.0)
    height = _u(rng, 0.6, 1.6)  # above the capsule's centre
    a0 = _u(rng, -180, 180)
    w = _u(rng, 15, 40) * (1 if rng.random() < 0.5 else -1)
    cam = np.array(
        [
            start[0] + radius * math.cos(math.radians(a0)),
            start[1] + radius * math.sin(math.radians(a0)),
            PERSON_HEIGHT / 2 + height,
        ]
    )
    objects = [_floor(), _person("walker", start, COLOURS[1], motion)]
    shot = _base(name, dur, objects, {"position": cam.tolist(), "look_at": _head(start).tolist()})
    shot["task"] = _point_task("walker.head", [0.5, 0.4])
    shot["secondary"] = [
        {
            "kind": "follow_curve",
            "weight": _u(rng, 1.0, 2.0),
            "curve": {
                "kind": "circle",
                "radius": radius,
                "height": height,
                "start_angle": a0,
                "angular_speed": w,
                "relative_to": "walker",
                "axes": "world",
            },
        }
    ]
    return shot


def reveal(rng: np.random.Generator, name: str) -> Shot:
    """The camera travels sideways past a wall and reveals the subject behind it."""
    dur = _duration(rng)
    heading = _u(rng, -math.pi, math.pi)
    fwd = np.array([math.cos(heading), math.sin(heading)])  # camera -> subject
    left = np.array([-fwd[1], fwd[0]])
    subject = np.zeros(2)
    dist = _u(rng, 5.0, 7.0)
    wall_at = _u(rng, 0.35, 0.55) * dist  # from the camera's line
    width = _u(rng, 1.5, 2.5)
    sign = 1 if rng.random() < 0.5 else -1
    cam0 = subject - dist * fwd
    travel = _u(rng, 2.5, 4.0)
    cam1 = cam0 + sign * travel * left
    wall_c = cam0 + wall_at * fwd - sign * 0.2 * left  # in front of the start
    height = _u(rng, 1.4, 1.8)
    objects: list[dict[str, Any]] = [
        _floor(),
        {
            "name": "wall",
            "shape": {"kind": "box", "size": [0.3, width, 2.6]},
            "pose": {
                "position": [wall_c[0], wall_c[1], 1.3],
                "euler": [0, 0, math.degrees(heading)],
            },
            "material": {"color": [0.6, 0.58, 0.55]},
        },
        _person("hero", subject, COLOURS[3], None),
    ]
    shot = _base(
        name,
        dur,
        objects,
        {"position": [*cam0.tolist(), height], "look_at": _head(subject).tolist()},
    )
    shot["task"] = _point_task("hero.head", [_u(rng, 0.4, 0.6), 0.4])
    shot["secondary"] = [
        {
            "kind": "follow_curve",
            "weight": 1.5,
            "curve": {
                "kind": "polyline",
                "points": [[*cam0.tolist(), height], [*cam1.tolist(), height]],
                "duration": _u(rng, 0.6, 0.9) * dur,
            },
        }
    ]
    return shot


#: The kinds, in their index order (the second word of each shot's seed).
KINDS: dict[str, Callable[[np.random.Generator, str], Shot]] = {
    "follow_clutter": follow_clutter,
    "walking_dialogue": walking_dialogue,
    "reverse_dialogue": reverse_dialogue,
    "group_spread": group_spread,
    "dolly": dolly,
    "crane": crane,
    "orbit": orbit,
    "reveal": reveal,
}

#: The index per kind of :func:`zoo_subset`: fixed, so the slow test's shots never move.
SUBSET_INDEX = 0


def generate(seed: int = SEED, per_kind: int = PER_KIND) -> list[Generated]:
    """The zoo: ``per_kind`` shots of every kind of :data:`KINDS`, in kind order.

    Shot ``i`` of kind ``k`` (its index in :data:`KINDS`) draws everything from
    ``np.random.default_rng([seed, k, i])``: a shot does not change when others are
    added or ``per_kind`` grows.
    """
    out = []
    for k, (kind, build) in enumerate(KINDS.items()):
        for i in range(per_kind):
            name = f"{kind}_{i}"
            shot = _r(build(np.random.default_rng([seed, k, i]), name))
            out.append(Generated(kind, name, shot))
    return out


def zoo_subset(seed: int = SEED) -> list[Generated]:
    """One fixed shot per kind (index :data:`SUBSET_INDEX`): the 8 shots the ``slow``
    test runs and asserts the default gates on, once the defaults hold them."""
    return [g for g in generate(seed, SUBSET_INDEX + 1) if g.name.endswith(f"_{SUBSET_INDEX}")]


def shot_text(g: Generated) -> str:
    """The YAML file of ``g`` (deterministic bytes)."""
    head = f"# generated by tools/zoo.py ({g.kind}); change the defaults, not this shot\n"
    return head + yaml.safe_dump(g.shot, sort_keys=False, default_flow_style=None, width=100)


def write(out: Path, seed: int = SEED, per_kind: int = PER_KIND) -> list[Path]:
    """Write every generated shot as ``out/<name>.yaml``; returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for g in generate(seed, per_kind):
        p = out / f"{g.name}.yaml"
        p.write_text(shot_text(g), encoding="utf-8")
        paths.append(p)
    return paths


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="folder to write the shot files into")
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--per-kind", type=int, default=PER_KIND)
    args = ap.parse_args(argv)
    paths = write(args.out, args.seed, args.per_kind)
    print(f"wrote {len(paths)} shots into {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
