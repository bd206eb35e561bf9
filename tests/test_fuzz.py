"""Property-based fuzzing of the load -> compile -> simulate -> export pipeline.

Each example takes one of ``shots/*.yaml`` (with its scene, written next to it as a
file or inlined), applies a few mutations (extreme numbers, wrong types, dropped keys,
duplicated entries, degenerate geometry, YAML text tricks), writes it to a fresh
temporary folder and runs::

    load_shot -> compile_shot -> simulate -> write_csv, traj.save, summary/write_summary

The property: the outcome is either

- a ``ShotkitError`` with exit code 2 or 3 whose every line is located
  (``file:line:col: ...``, the file one of the example's files, the line inside it) or
  is a shot-level message naming the shot (``<shot file or name>: ...``), or
- outputs that are all finite: no ``nan``/``inf`` in trajectory.csv, summary.json
  parses with a strict parser (no ``NaN``/``Infinity``), every float array in
  trajectory.npz is finite.

Any other exception (ValueError, IndexError, OverflowError, ZeroDivisionError,
LinAlgError, QhullError, ...) and any RuntimeWarning (numpy overflow / invalid value)
fails, and so does any non-finite value in the outputs (an empty CSV field is the
contract's "no value at this step").

The lighting shots (light_sphere, teapot) need an OpenGL renderer in the loop: their
``maximize_*`` entries are dropped, which keeps their scenes (the teapot mesh) in the
fuzzed set. Every shot's ``timing.duration`` is clamped to 50 control steps before
mutating; a mutated shot asking for more than ``SHOTKIT_FUZZ_MAX_STEPS`` (400) steps is
loaded and compiled but not simulated.

Environment
-----------
SHOTKIT_FUZZ_EXAMPLES   examples (default 800: about 25 s on one core)
SHOTKIT_FUZZ_SEED       hypothesis seed (default 20000515); runs are deterministic
SHOTKIT_FUZZ_REPORT     path of a JSON report: collect mode, the run does not stop at
                        the first failure; it keeps one smallest reproduction per
                        distinct signature and fails at the end if there were any
SHOTKIT_FUZZ_WARNINGS   record (default: a RuntimeWarning is a failure, the run goes
                        on to see the outcome), error (raise at once), ignore
SHOTKIT_FUZZ_STRICT_METRICS  0: report non-finite visibility/clearance metrics apart
                        (default 1: they fail like any other non-finite output)
SHOTKIT_FUZZ_TIMEOUT    seconds per example before it counts as a hang (default 30)
SHOTKIT_FUZZ_RANGE_EXAMPLES  examples of ``test_fuzz_ranges`` (default: an eighth of
                        SHOTKIT_FUZZ_EXAMPLES, at least 100); its report is the
                        REPORT path with ``.ranges.json`` (the field-ends test's:
                        ``.ends.json``)
SHOTKIT_FUZZ_SWEEP      all: the field-ends test sets each field in every example that
                        has it, not in one (about 15 times the cases)
SHOTKIT_FUZZ_MEMORY_MB  address space (MiB) an example may add to the process (default
                        3072; 0: unbounded): a runaway allocation fails as a MemoryError

``test_fuzz_ranges`` drives every numeric field of the models to the ends of its range:
the fields and ranges are read from the JSON Schemas (``shotkit schema``) walked with each
example's documents, numbers it sets and optional numbers (or tuples) it leaves out, so a
new field is covered without a change here; each example sets one to three of them to the
field's minimum, its maximum or 5e-324 (``t_range``, also one of the pipeline's targeted
mutations). The property is the same. ``test_every_numeric_field_at_the_ends_of_its_range``
does it without chance: each field the walk finds, at each of its ends, once. A model no
example uses is reached through ``ADDITIONS`` (its smallest entry added to a copy of an
example); ``test_the_field_ends_reach_every_model_with_numbers`` fails for a model with
numeric fields that neither reaches. The lighting costs' cases are loaded and compiled
there; ``test_the_lighting_costs_at_the_ends_of_their_ranges`` (``render``) simulates them
with the renderer in the loop.

Long mode, by hand::

    SHOTKIT_FUZZ_EXAMPLES=20000 SHOTKIT_FUZZ_REPORT=/tmp/fuzz_report.json \\
        .venv/bin/pytest -q tests/test_fuzz.py -k pipeline -p no:cacheprovider
    SHOTKIT_FUZZ_RANGE_EXAMPLES=5000 SHOTKIT_FUZZ_REPORT=/tmp/fuzz_report.json \\
        .venv/bin/pytest -q tests/test_fuzz.py -k ranges -p no:cacheprovider
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import re
import shutil
import signal
import tempfile
import traceback
import warnings
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, event, given, note, seed, settings
from hypothesis import strategies as st

import shotkit
from shotkit.api import compile_shot, load_shot
from shotkit.api import simulate as api_simulate
from shotkit.cli.schema import schema_text
from shotkit.errors import ShotkitError
from shotkit.sim import simulate
from shotkit.sim.writers import clearance_summary, summary, write_csv, write_summary

#: Long work, on (mutated, clamped) example shots: the ``slow`` tier.
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[1]
PKG = Path(shotkit.__file__).resolve().parent
EXAMPLES = int(os.environ.get("SHOTKIT_FUZZ_EXAMPLES", "800"))
SEED = int(os.environ.get("SHOTKIT_FUZZ_SEED", "20000515"))
REPORT = os.environ.get("SHOTKIT_FUZZ_REPORT")
WARN_MODE = os.environ.get("SHOTKIT_FUZZ_WARNINGS", "record")
STRICT_METRICS = os.environ.get("SHOTKIT_FUZZ_STRICT_METRICS", "1") == "1"
MAX_STEPS = int(os.environ.get("SHOTKIT_FUZZ_MAX_STEPS", "400"))
TIMEOUT = float(os.environ.get("SHOTKIT_FUZZ_TIMEOUT", "30"))
RANGE_EXAMPLES = int(os.environ.get("SHOTKIT_FUZZ_RANGE_EXAMPLES", str(max(100, EXAMPLES // 8))))
MEMORY_MB = int(os.environ.get("SHOTKIT_FUZZ_MEMORY_MB", "3072"))
SWEEP_ALL = os.environ.get("SHOTKIT_FUZZ_SWEEP", "") == "all"
BASE_STEPS = 50
LIGHTING_KINDS = ("maximize_intensity", "maximize_contrast")
SKIP_SHOTS: tuple[str, ...] = ()  # lighting shots are kept, without their lighting costs
LOCATED = re.compile(r"^([^:]+):(\d+):(\d+): ")
KNOWN_METRICS = ("visibility", "clearance")  # reported apart with STRICT_METRICS=0

# ----------------------------------------------------------------------------- bases


@dataclass(frozen=True)
class Base:
    name: str
    shot: dict[str, Any]
    scene: dict[str, Any]
    files: tuple[Path, ...]  # files the scene needs next to it (meshes)


def _bases() -> list[Base]:
    out = []
    for p in sorted((ROOT / "shots").glob("*.yaml")):
        if p.stem in SKIP_SHOTS:
            continue
        shot = yaml.safe_load(p.read_text(encoding="utf-8"))
        scene_path = (p.parent / shot["scene"]).resolve()
        scene = yaml.safe_load(scene_path.read_text(encoding="utf-8"))
        shot["secondary"] = [
            s for s in shot.get("secondary", []) if s.get("kind") not in LIGHTING_KINDS
        ]
        if not shot["secondary"]:
            del shot["secondary"]
        t = shot["timing"]
        t["duration"] = min(float(t["duration"]), BASE_STEPS * float(t.get("dt", 0.01)))
        for s in shot.get("secondary", []):
            if s.get("kind") == "follow_plan" and "horizon" not in s:
                # plan the clamped shot, not the whole walk (1.5 s per example); m_drop
                # still takes the horizon out
                s["horizon"] = max(4 * float(s.get("step", 0.25)), t["duration"])
        shot["scene"] = "scene.yaml"
        files = tuple(
            (scene_path.parent / o["shape"]["path"]).resolve()
            for o in scene.get("objects", [])
            if o["shape"]["kind"] == "mesh"
        )
        if "gltf" in scene:  # a glTF scene's file goes with it
            files += ((scene_path.parent / scene["gltf"]["path"]).resolve(),)
        out.append(Base(p.stem, shot, scene, files))
    return out


BASES = _bases()

# ----------------------------------------------------------------------------- document paths

Path_ = tuple[Any, ...]


def _walk(node: Any, prefix: Path_ = ()) -> list[tuple[Path_, Any]]:
    out = [(prefix, node)]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _walk(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _walk(v, (*prefix, i))
    return out


def _get(root: Any, path: Path_) -> Any:
    for p in path:
        root = root[p]
    return root


def _set(root: Any, path: Path_, value: Any) -> None:
    _get(root, path[:-1])[path[-1]] = value


def _is_num(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _is_vec(v: Any, n: int | None = None) -> bool:
    return (
        isinstance(v, list)
        and 2 <= len(v) <= 4
        and all(_is_num(c) for c in v)
        and (n is None or len(v) == n)
    )


def _fmt_path(path: Path_) -> str:
    s = ""
    for p in path:
        s += f"[{p}]" if isinstance(p, int) else (f".{p}" if s else str(p))
    return s


def _short(v: Any) -> str:
    text = json.dumps(v, default=str)
    return text if len(text) <= 80 else text[:77] + "..."


# ----------------------------------------------------------------------------- value pools

EXTREME: list[Any] = [
    1e300, -1e300, 1e-300, -1e-300, 0, 0.0, -0.0, 1e16, -1e16, 1.8e308, -1.8e308, 5e16,
    1e150, -1e150, 1e-13, 5e-324, 1e308, 1e-10, 1e10, -1, 1, 2, 0.5, 179.99999999999997,
    16384, 16385, 2**53 + 1, 2**63, 10**400, -(10**400), 1e-7, 3,
]  # fmt: skip
WEIRD: list[Any] = [
    True, False, None, "", "x", "ghost", [], {}, [0], [1, 2], [0, 0, 0], [1, 2, 3, 4],
    "1e3", "nan", ".inf", "1.0", {"a": 1}, [[0.5, 0.5]], [None, None, None], ["a", "b", "c"],
    [True, False, True], [1e300, 1e300, 1e300], 0, 1e300,
]  # fmt: skip
KINDS = [
    "point", "points", "centroid", "segment", "line", "sphere", "circle", "cylinder", "depth",
    "move_toward", "keep_distance", "follow_curve", "level_horizon", "keep_side",
    "avoid_obstacles", "avoid_occlusions", "predict_occlusions", "box", "plane", "mesh",
    "waypoints", "circle", "line", "spline", "polyline", "pan", "track", "apex",
    "external_view", "internal_view", "directional", "spot", "smooth", "linear", "polar",
    "endpoints", "tripod", "free", "desired", "mean", "current", "left", "right", "vx", "wz",
    "xyx", "ZYX", "ghost", "a.b", "teapot.obj", "missing.obj", "scene.yaml", "../x.yaml",
]  # fmt: skip
TAGGED = [
    "!!float", "!!int", "!!str", "!!null", "!!bool", "!!map", "!!seq", "!!float ''",
    "!!binary", "!!set", "!!timestamp 2001-01-01", "!!int 0x1F", "!!float .nan", ".inf",
    "-.inf", ".NaN", "1e3", "1.0e+999", "-1.0e+999", "0b101", "0x_1", "1_000", "190:20:30",
    "~", "&a 1", "*a", "*undefined", '"\\0"', "!Local x", "! x", "{", "[", "'unterminated",
    "yes", "off", "=", "?", "!!python/object:os.system x", "2024-01-01", "!!float 1e400",
    "!!int 1.5", "!!bool maybe", "!!null x", "- a", "[1, [2, [3]]]", "{a: 1, a: 2}",
    "&x [1, 2, 3]", "<<: 1", "| \n  text",
]  # fmt: skip
SPECIAL_FILES: list[bytes] = [
    b"name: !!float\n", b"", b"\n", b"---\n", b"[]\n", b"null\n", b"1\n", b'"x"\n',
    b"---\na: 1\n---\nb: 2\n", b"name: !!float\nscene: x\n", b"\xff\xfe\x00", b"\t\n",
    b"a: &a [*a]\n", b"name: !!int\n", b"name: !!str\n", b"camera: !!float\n",
    b"scene: !!float\n", b"timing: !!map\n", b"\xef\xbb\xbfname: x\n", b"name: x\nname: y\n",
    b"? [a, b]\n: c\n", b"a: !!float\nb: !!int\n", b"name: [\n",
]  # fmt: skip


def _perp(d: np.ndarray) -> np.ndarray:
    h = (
        np.array([1.0, 0.0, 0.0])
        if abs(d[0]) < 0.9 * np.linalg.norm(d)
        else np.array([0.0, 1.0, 0.0])
    )
    p = np.cross(d, h)
    return p / np.linalg.norm(p)


# ----------------------------------------------------------------------------- mutations
# Each takes (draw, docs) and returns a description, or None when it does not apply.
# docs = {"shot": ..., "scene": ...}; scene references inside it are plain strings.


def _pick(draw: Any, items: list[Any], what: str) -> Any:
    """One of ``items`` (``what`` names the choice for a reader of the strategy)."""
    return draw(st.sampled_from(items))


def m_number(draw: Any, docs: dict) -> str | None:
    nums = [(p, v) for p, v in _walk(docs) if _is_num(v)]
    if not nums:
        return None
    path, old = _pick(draw, nums, "num path")
    how = draw(st.integers(0, 3))
    if how <= 2:
        new = _pick(draw, EXTREME, "extreme")
    else:  # a tiny offset from another number of the files
        _, other = _pick(draw, nums, "other num")
        eps = _pick(draw, [1e-13, -1e-13, 1e-16, 5e-324], "eps")
        new = float(other) + eps if math.isfinite(float(other)) else float(other)
    _set(docs, path, new)
    return f"{_fmt_path(path)}: {_short(old)} -> {_short(new)}"


def m_type(draw: Any, docs: dict) -> str | None:
    nodes = [(p, v) for p, v in _walk(docs) if len(p) >= 2]
    path, old = _pick(draw, nodes, "any path")
    new = copy.deepcopy(_pick(draw, WEIRD, "weird"))
    _set(docs, path, new)
    return f"{_fmt_path(path)}: {_short(old)} -> {_short(new)}"


def m_drop(draw: Any, docs: dict) -> str | None:
    keys = [(p, v) for p, v in _walk(docs) if len(p) >= 2 and isinstance(p[-1], str)]
    if not keys:
        return None
    path, _ = _pick(draw, keys, "drop path")
    del _get(docs, path[:-1])[path[-1]]
    return f"drop {_fmt_path(path)}"


def m_list(draw: Any, docs: dict) -> str | None:
    lists = [(p, v) for p, v in _walk(docs) if isinstance(v, list) and v and len(p) >= 2]
    if not lists:
        return None
    path, lst = _pick(draw, lists, "list path")
    i = draw(st.integers(0, len(lst) - 1))
    how = draw(st.sampled_from(["dup", "pop", "dup_all", "reverse"]))
    if how == "dup":
        lst.insert(i, copy.deepcopy(lst[i]))
    elif how == "pop":
        lst.pop(i)
    elif how == "dup_all":
        lst[:] = [copy.deepcopy(lst[i]) for _ in lst]
    else:
        lst.reverse()
    return f"{how} {_fmt_path(path)}[{i}]"


def m_vector(draw: Any, docs: dict) -> str | None:
    vecs = [(p, v) for p, v in _walk(docs) if _is_vec(v) and len(p) >= 2]
    if not vecs:
        return None
    path, old = _pick(draw, vecs, "vec path")
    n = len(old)
    same = [v for _, v in vecs if len(v) == n]
    how = draw(st.integers(0, 6))
    if how == 0:  # coincident with another vector
        new = list(map(float, _pick(draw, same, "other vec")))
    elif how == 1:  # another vector + a tiny offset
        new = [float(c) for c in _pick(draw, same, "other vec")]
        new[draw(st.integers(0, n - 1))] += _pick(draw, [1e-13, -1e-13, 1e-300], "eps")
    elif how == 2 and n == 3:  # parallel to the difference of two vectors
        a = np.array(_pick(draw, same, "a"), dtype=float)
        b = np.array(_pick(draw, same, "b"), dtype=float)
        k = _pick(draw, [1.0, -1.0, 1e-10, 1e10], "k")
        new = [float(c) for c in (a - b) * k]
    elif how == 3:
        new = [0.0] * n
        new[-1] = _pick(draw, [1e-10, 1e-300, 0.0, -1.0, 1e300], "last")
    elif how == 4:
        new = [float(c) * _pick(draw, [1e300, 1e-300, -1.0, 1e16], "scale") for c in old]
    elif how == 5:
        new = [_pick(draw, EXTREME, "extreme")] * n
    else:
        new = [*old, 0.0] if draw(st.booleans()) else list(old)[:-1]
    _set(docs, path, new)
    return f"{_fmt_path(path)}: {_short(old)} -> {_short(new)}"


def m_string(draw: Any, docs: dict) -> str | None:
    strs = [(p, v) for p, v in _walk(docs) if isinstance(v, str) and len(p) >= 2]
    if not strs:
        return None
    path, old = _pick(draw, strs, "str path")
    if draw(st.booleans()):
        new = _pick(draw, [v for _, v in strs], "other str")
    else:
        new = _pick(draw, KINDS, "kind")
    _set(docs, path, new)
    return f"{_fmt_path(path)}: {_short(old)} -> {_short(new)}"


# -- targeted, domain-specific mutations


def _camera(docs: dict) -> dict | None:
    cam = docs["shot"].get("camera")
    return cam if isinstance(cam, dict) else None


def _cam_vecs(cam: dict) -> tuple[np.ndarray, np.ndarray] | None:
    if not (_is_vec(cam.get("position"), 3) and _is_vec(cam.get("look_at"), 3)):
        return None
    return np.array(cam["position"], float), np.array(cam["look_at"], float)


def t_up_parallel(draw: Any, docs: dict) -> str | None:
    cam = _camera(docs)
    pv = cam and _cam_vecs(cam)
    if not pv:
        return None
    with np.errstate(all="ignore"):
        d = pv[1] - pv[0]
        nd = float(np.linalg.norm(d))
    if not (math.isfinite(nd) and nd > 1e-150):
        return None
    k = _pick(draw, [0.0, 1e-12, 5e-10, 1e-9, 2e-9, 1e-8, 1e-6], "perp")
    sign = _pick(draw, [1.0, -1.0], "sign")
    up = sign * d + k * nd * _perp(d)
    cam["up"] = [float(c) for c in up]
    return f"camera.up = {sign:+g} (look_at - position) + {k:g} |d| perp -> {_short(cam['up'])}"


def t_up_tiny(draw: Any, docs: dict) -> str | None:
    cam = _camera(docs)
    if cam is None:
        return None
    cam["up"] = _pick(
        draw,
        [[0, 0, 1e-10], [0, 0, 1e-300], [1e-300, 0, 0], [0, 0, 5e-324], [0, 0, -1], [0, 0, 1e300]],
        "up",
    )
    return f"camera.up = {cam['up']}"


def t_look_at_near(draw: Any, docs: dict) -> str | None:
    poses = [
        (p, v)
        for p, v in _walk(docs)
        if isinstance(v, dict) and _is_vec(v.get("position"), 3) and "look_at" in v
    ]
    if not poses:
        return None
    path, pose = _pick(draw, poses, "pose")
    pos = [float(c) for c in pose["position"]]
    eps = _pick(draw, [1e-13, 1e-300, 5e-324, 1e-16, 1e-9], "eps")
    axis = draw(st.integers(0, 3))
    la = [c + eps if (axis == 3 or i == axis) else c for i, c in enumerate(pos)]
    pose["look_at"] = la
    return f"{_fmt_path(path)}.look_at = position + {eps:g} on axis {axis} -> {la}"


def t_huge_position(draw: Any, docs: dict) -> str | None:
    poses = [
        (p, v) for p, v in _walk(docs) if isinstance(v, dict) and _is_vec(v.get("position"), 3)
    ]
    if not poses:
        return None
    path, pose = _pick(draw, poses, "pose")
    val = _pick(draw, [1e300, -1e300, 1e16, 5e16, 1.8e308, 1e150], "big")
    which = _pick(draw, ["position", "look_at", "both"], "which")
    if which in ("position", "both"):
        pose["position"] = [val, val, val]
    if which in ("look_at", "both") and "look_at" in pose:
        pose["look_at"] = [val, val, -val]
    return f"{_fmt_path(path)}.{which} = {val:g}"


def _objects(docs: dict) -> list[dict]:
    objs = docs["scene"].get("objects") if isinstance(docs["scene"], dict) else None
    return [o for o in objs if isinstance(o, dict)] if isinstance(objs, list) else []


def _secondaries(docs: dict) -> list[dict]:
    sec = docs["shot"].get("secondary")
    return [s for s in sec if isinstance(s, dict)] if isinstance(sec, list) else []


def t_giant_box(draw: Any, docs: dict) -> str | None:
    objs = _objects(docs)
    if not objs:
        return None
    named = {o.get("name"): o for o in objs}
    occ = [n for s in _secondaries(docs) for n in (s.get("occluders") or s.get("obstacles") or [])]
    pool = [n for n in occ if n in named] or list(named)
    name = _pick(draw, pool, "object")
    size = _pick(draw, [5e16, 1e16, 1e300, 1e-300, 1e150], "size")
    named[name]["shape"] = {"kind": "box", "size": [size, size, size]}
    return f"object {name}: shape box size {size:g}"


def t_influence(draw: Any, docs: dict) -> str | None:
    val = _pick(draw, [1e150, 1e300, 1e-300, 1e16, 1.8e308], "influence")
    for s in _secondaries(docs):
        if s.get("kind") == "avoid_obstacles":
            s["influence"] = val
            return f"avoid_obstacles.influence = {val:g}"
    objs = [o.get("name") for o in _objects(docs)]
    if not objs:
        return None
    docs["shot"].setdefault("secondary", [])
    if not isinstance(docs["shot"]["secondary"], list):
        return None
    docs["shot"]["secondary"].append(
        {"kind": "avoid_obstacles", "weight": 0.5, "influence": val, "targets": [objs[0]]}
    )
    return f"add avoid_obstacles influence {val:g} targets [{objs[0]}]"


def t_waypoint(draw: Any, docs: dict) -> str | None:
    wps = [
        (p, v)
        for p, v in _walk(docs)
        if isinstance(v, dict)
        and v.get("kind") == "waypoints"
        and isinstance(v.get("points"), list)
    ]
    if not wps:  # give one object a smooth waypoint motion
        objs = _objects(docs)
        if not objs:
            return None
        o = objs[0]
        o["motion"] = {
            "kind": "waypoints",
            "interp": "smooth",
            "points": [
                {"t": 0.0, "position": [0.0, 0.0, 0.0]},
                {"t": 0.2, "position": [1.0, 0.0, 0.0]},
            ],
        }
        wps = [((), o["motion"])]
    _, m = _pick(draw, wps, "motion")
    pts = [p for p in m["points"] if isinstance(p, dict) and _is_vec(p.get("position"), 3)]
    if not pts:
        return None
    j = draw(st.integers(0, len(pts) - 1))
    val = _pick(draw, [1.8e308, 1e300, -1e300, 1e16, 1e-300], "val")
    pts[j]["position"][draw(st.integers(0, 2))] = val
    m["interp"] = _pick(draw, ["smooth", "linear"], "interp")
    if draw(st.booleans()) and len(pts) > 1 and _is_num(pts[0].get("t")):
        pts[1]["t"] = float(pts[0]["t"]) + _pick(draw, [1e-13, 1e-300, 5e-324], "dt")
    times = [p.get("t") for p in pts]
    return f"waypoint {j} coordinate = {val:g}, interp {m['interp']}, times {times}"


def _features(docs: dict) -> list[dict]:
    task = docs["shot"].get("task")
    return [f for f in task if isinstance(f, dict)] if isinstance(task, list) else []


def t_desired_extreme(draw: Any, docs: dict) -> str | None:
    feats = [f for f in _features(docs) if isinstance(f.get("desired"), dict)]
    if not feats:
        return None
    f = _pick(draw, feats, "feature")
    n = len(f["points"]) if isinstance(f.get("points"), list) else 2 if "ends" in f else 1
    key = _pick(draw, ["fraction", "pixels", "normalized"], "key")
    val = _pick(draw, [1e300, -1e300, 1.8e308, 1e16, 1e-300, 0.5], "val")
    size = f["desired"].get("size")
    f["desired"] = {key: [[val, 0.5]] + [[0.5, 0.5]] * (n - 1)}
    if f.get("kind") == "sphere":
        f["desired"]["size"] = size if size is not None else 0.12
    return f"task {f.get('name')}: desired = {_short(f['desired'])}"


def t_desired_equal(draw: Any, docs: dict) -> str | None:
    feats = [f for f in _features(docs) if f.get("kind") in ("points", "centroid", "segment")]
    if not feats:
        return None
    f = _pick(draw, feats, "feature")
    n = len(f["points"]) if isinstance(f.get("points"), list) else 2
    key = _pick(draw, ["fraction", "pixels", "normalized"], "key")
    pt = _pick(draw, [[0.5, 0.5], [0.0, 0.0], [320.0, 240.0]], "pt")
    f["desired"] = {key: [list(pt) for _ in range(n)]}
    if draw(st.booleans()) and n > 1:
        f["desired"][key][1][0] += 1e-13
    return f"task {f.get('name')}: desired all equal {_short(f['desired'])}"


def t_visibility(draw: Any, docs: dict) -> str | None:
    out = docs["shot"].setdefault("output", {})
    if not isinstance(out, dict):
        return None
    out["visibility"] = _pick(draw, [["ghost"], [], ["floor", "floor"]], "vis")
    return f"output.visibility = {out['visibility']}"


def t_camera_intrinsics(draw: Any, docs: dict) -> str | None:
    cam = _camera(docs)
    if cam is None:
        return None
    choice = _pick(
        draw,
        [
            ("fov", True),
            ("fov", 1e-300),
            ("fov", 179.99999999999997),
            ("fov", 1e-13),
            ("resolution", [1, 1]),
            ("resolution", [16384, 1]),
            ("resolution", [True, 480]),
            ("intrinsics", {"fx": 1e-300, "fy": 1e300, "cx": 0, "cy": 0}),
            ("intrinsics", {"fx": 1e300, "fy": 1e300, "cx": 1e300, "cy": -1e300}),
            ("intrinsics", {"fx": 5e-324, "fy": 5e-324, "cx": 0.0, "cy": 0.0}),
        ],
        "intrinsics",
    )
    k, v = choice
    if k == "intrinsics":
        cam.pop("fov", None)
    cam[k] = copy.deepcopy(v)
    return f"camera.{k} = {_short(v)}"


def t_color(draw: Any, docs: dict) -> str | None:
    objs = _objects(docs)
    if not objs:
        return None
    o = _pick(draw, objs, "object")
    col = _pick(draw, [[2, 0, 0], [-1, 0, 0], [0, 0, 0, 2], [1e300, 0, 0], [0.5, 0.5]], "color")
    o.setdefault("material", {})
    if not isinstance(o["material"], dict):
        return None
    o["material"]["color"] = col
    return f"object {o.get('name')}: color {col}"


def t_anchor_equal(draw: Any, docs: dict) -> str | None:
    objs = [
        o for o in _objects(docs) if isinstance(o.get("anchors"), dict) and len(o["anchors"]) >= 2
    ]
    if not objs:
        return None
    o = _pick(draw, objs, "object")
    names = sorted(o["anchors"])
    a, b = names[0], names[1]
    if not _is_vec(o["anchors"][a], 3):
        return None
    eps = _pick(draw, [0.0, 1e-13, 1e-300], "eps")
    o["anchors"][b] = [float(c) for c in o["anchors"][a]]
    o["anchors"][b][draw(st.integers(0, 2))] += eps
    return f"object {o.get('name')}: anchor {b} = {a} + {eps:g}"


def t_from_camera(draw: Any, docs: dict) -> str | None:
    feats = [f for f in _features(docs) if isinstance(f.get("desired"), dict)]
    cam = _camera(docs)
    if not feats or cam is None:
        return None
    f = _pick(draw, feats, "feature")
    how = _pick(draw, ["camera", "coincide", "huge"], "how")
    if how == "camera":
        pose = {k: copy.deepcopy(v) for k, v in cam.items() if k in ("position", "look_at", "up")}
    elif how == "coincide":
        pose = {"position": [0.0, 0.0, 1.0], "look_at": [0.0, 0.0, 1.0 + 1e-13]}
    else:
        pose = {"position": [1e300, 0.0, 0.0], "look_at": [0.0, 0.0, 0.0]}
    f["desired"] = {"from_camera": pose}
    return f"task {f.get('name')}: desired.from_camera = {_short(pose)}"


def t_shape_extreme(draw: Any, docs: dict) -> str | None:
    shapes = [
        (p, v) for p, v in _walk(docs) if len(p) >= 2 and p[-1] == "shape" and isinstance(v, dict)
    ]
    if not shapes:
        return None
    path, s = _pick(draw, shapes, "shape")
    keys = [k for k, v in s.items() if k in ("radius", "height", "size", "scale")]
    if not keys:
        return None
    k = _pick(draw, keys, "key")
    val = _pick(draw, [1e-300, 1e300, 5e16, 1e-13, 1.8e308, 5e-324], "val")
    s[k] = [val] * len(s[k]) if isinstance(s[k], list) else val
    return f"{_fmt_path(path)}.{k} = {_short(s[k])}"


def t_timing(draw: Any, docs: dict) -> str | None:
    t = docs["shot"].get("timing")
    if not isinstance(t, dict):
        return None
    choice = _pick(
        draw,
        [
            {"dt": 1e-300, "duration": 1e-299},
            {"dt": 1e-13, "duration": 5e-13},
            {"dt": 5e-324, "duration": 1e-322},
            {"fps": 1e-300},
            {"fps": 1e300},
            {"dt": 0.01, "duration": 0.01},
            {"dt": 0.01, "duration": 0.01 + 1e-13},
            {"dt": 1e300, "duration": 1e300},
            {"dt": 0.5, "duration": 1.0},
            {"dt": 1e16, "duration": 5e16},
            {"duration": 1e300},
        ],
        "timing",
    )
    t.update(choice)
    return f"timing.update({choice})"


def t_control(draw: Any, docs: dict) -> str | None:
    c = docs["shot"].setdefault("control", {})
    if not isinstance(c, dict):
        return None
    choice = _pick(
        draw,
        [
            {"gain": 1e300},
            {"gain": 1e-300},
            {"gain": {"l0": 1e300, "linf": 1e-300, "slope": 1e300}},
            {"gain": {"l0": 1.0, "linf": 1.0 - 1e-13, "slope": 1e-300}},
            {"max_linear": 1e-300},
            {"max_angular": 1e300},
            {"max_angular": 1e-300},
            {"smooth_start": 1e-300},
            {"smooth_start": 1e300},
            {"feedforward": 1.0},
            {"lock": ["vx", "vy", "vz", "wx", "wy", "wz"]},
            {"lock": ["vx", "vx"]},
            {"rig": "tripod"},
            {"interaction": "desired"},
            {"interaction": "mean"},
        ],
        "control",
    )
    c.update(copy.deepcopy(choice))
    return f"control.update({choice})"


def t_stop(draw: Any, docs: dict) -> str | None:
    choice = _pick(
        draw,
        [
            {"error_below": 1e300},
            {"error_below": 1e-300},
            {"converged_below": 1e-300},
            {"converged_below": 1e300},
        ],
        "stop",
    )
    docs["shot"]["stop"] = dict(choice)
    return f"stop = {choice}"


def t_pose_orientation(draw: Any, docs: dict) -> str | None:
    poses = [
        (p, v) for p, v in _walk(docs) if isinstance(v, dict) and _is_vec(v.get("position"), 3)
    ]
    if not poses:
        return None
    path, pose = _pick(draw, poses, "pose")
    choice = _pick(
        draw,
        [
            {"quaternion": [0, 0, 0, 1e-300]},
            {"quaternion": [1e300, 0, 0, 1]},
            {"quaternion": [5e-324, 0, 0, 0]},
            {"quaternion": [1e200, 1e200, 1e200, 1e200]},
            {"theta_u": [1e300, 0, 0]},
            {"theta_u": [0, 0, 1e-300]},
            {"theta_u": [1e16, 0, 0]},
            {"euler": [1e300, 0, 0]},
            {"euler": [90, 90, 90], "euler_seq": "xyx"},
            {"euler": [0, 90, 0], "euler_seq": "XYZ", "degrees": False},
        ],
        "orientation",
    )
    for k in ("look_at", "up", "quaternion", "theta_u", "euler"):
        pose.pop(k, None)
    pose.update(copy.deepcopy(choice))
    return f"{_fmt_path(path)}: orientation {choice}"


def t_add_secondary(draw: Any, docs: dict) -> str | None:
    names = [o.get("name") for o in _objects(docs) if isinstance(o.get("name"), str)]
    if not names:
        return None
    a = _pick(draw, names, "a")
    b = _pick(draw, names, "b")
    cam = _camera(docs) or {}
    entry = _pick(
        draw,
        [
            {"kind": "avoid_occlusions", "targets": [a], "occluders": [b], "margin": 1e300},
            {
                "kind": "avoid_occlusions",
                "targets": [a],
                "occluders": [b],
                "beta": 1e300,
                "alpha": 1e300,
            },
            {"kind": "avoid_occlusions", "targets": [a, a], "inner": 1e300, "behind": True},
            {"kind": "predict_occlusions", "targets": [a], "occluders": [b], "horizon": 1e300},
            {
                "kind": "predict_occlusions",
                "targets": [a],
                "occluders": [b],
                "horizon": 1e-300,
                "samples": 1,
                "camera_radius": 1e300,
            },
            {"kind": "avoid_obstacles", "targets": [a], "influence": 1e150},
            {"kind": "avoid_obstacles", "obstacles": [b], "contact": 1e300},
            {"kind": "keep_distance", "target": a, "distance": 1e-300},
            {"kind": "keep_distance", "target": a, "distance": 1e300},
            {"kind": "move_toward", "position": cam.get("position", [0, 0, 0])},
            {"kind": "move_toward", "position": [1e300, 0, 0]},
            {"kind": "level_horizon", "weight": 1e300},
            {"kind": "keep_side", "line": [a, b], "side": "left"},
            {"kind": "keep_side", "line": [a, a], "side": "right", "margin": 1e300},
            {
                "kind": "follow_curve",
                "curve": {"kind": "spline", "points": [[0, 0, 1], [0, 0, 1]], "times": [0, 1e-13]},
            },
            {
                "kind": "follow_curve",
                "curve": {
                    "kind": "polyline",
                    "points": [[0, 0, 1], [1e300, 0, 1]],
                    "duration": 1e-300,
                },
            },
            {
                "kind": "follow_curve",
                "curve": {"kind": "circle", "radius": 1e-300, "sweep": 1e300, "duration": 1.0},
            },
            {
                "kind": "follow_curve",
                "curve": {
                    "kind": "circle",
                    "radius": 1.0,
                    "relative_to": a,
                    "angular_speed": 1e300,
                },
            },
        ],
        "secondary entry",
    )
    sec = docs["shot"].setdefault("secondary", [])
    if not isinstance(sec, list):
        return None
    sec.append(copy.deepcopy(entry))
    return f"add secondary {_short(entry)}"


def t_add_task(draw: Any, docs: dict) -> str | None:
    objs = _objects(docs)
    names = [o.get("name") for o in objs if isinstance(o.get("name"), str)]
    if not names:
        return None
    a = _pick(draw, names, "a")
    refs = names + [
        f"{o['name']}.{k}" for o in objs if isinstance(o.get("anchors"), dict) for k in o["anchors"]
    ]
    r1 = _pick(draw, refs, "r1")
    r2 = _pick(draw, refs, "r2")
    entry = _pick(
        draw,
        [
            {"kind": "point", "point": r1, "desired": {"fraction": [[0.5, 0.5]]}},
            {"kind": "depth", "point": r1, "desired": {"values": [1e-300]}},
            {"kind": "depth", "point": r1, "desired": {"values": [1e300]}},
            {"kind": "centroid", "points": [r1, r1, r2], "desired": {"fraction": [[0.5, 0.5]]}},
            {
                "kind": "segment",
                "ends": [r1, r2],
                "desired": {"fraction": [[0.4, 0.5], [0.6, 0.5]]},
            },
            {
                "kind": "segment",
                "ends": [r1, r2],
                "representation": "polar",
                "desired": {"values": [0, 0, 1e-300, 0]},
            },
            {"kind": "line", "through": [r1, r2], "desired": {"values": [0.0, 1e300]}},
            {
                "kind": "circle",
                "centre": r1,
                "normal": [0, 0, 1e-300],
                "radius": 1e300,
                "desired": {"values": [0, 0, 0, 0, 0]},
            },
            {"kind": "sphere", "object": a, "desired": {"fraction": [[0.5, 0.5]], "size": 1e-300}},
            {"kind": "cylinder", "object": a, "desired": {"values": [0, 0, 0, 0]}},
            {
                "kind": "points",
                "points": [r1, r2, r1, r2],
                "desired": {"from_camera": {"position": [0, -3, 1], "look_at": [0, 0, 1]}},
            },
        ],
        "task entry",
    )
    task = docs["shot"].setdefault("task", [])
    if not isinstance(task, list):
        return None
    task.append(copy.deepcopy(entry))
    return f"add task {_short(entry)}"


def t_move(draw: Any, docs: dict) -> str | None:
    mv = docs["shot"].get("move")
    if not isinstance(mv, dict):
        return None
    choice = _pick(
        draw,
        [
            ("at", [[0.5, 0.5], [0.5, 0.5]]),
            ("at", [[1e300, 0.5], [0.5, 0.5]]),
            ("at", [0.5, 0.5]),
            ("at", [[0.5, 0.5]]),
            ("other_at", [0.4, 0.4]),
            ("margin", 1e300),
            ("margin", 1e-300),
            ("side_weight", 1e300),
            ("line_at", [1e300, 90]),
            ("feedforward", 0.0),
        ],
        "move",
    )
    k, v = choice
    mv[k] = copy.deepcopy(v)
    if draw(st.booleans()):
        refs = [
            v for key in ("subjects", "points") if isinstance(mv.get(key), list) for v in mv[key]
        ]
        if refs:
            if "subjects" in mv and isinstance(mv["subjects"], list):
                mv["subjects"] = [refs[0]] * len(mv["subjects"])
            if "subject" in mv and "other" in mv:
                mv["other"] = mv["subject"]
            return f"move.{k} = {v}, same subjects"
    return f"move.{k} = {_short(v)}"


def t_circle_motion(draw: Any, docs: dict) -> str | None:
    objs = [
        o
        for o in _objects(docs)
        if isinstance(o.get("pose"), dict) and _is_vec(o["pose"].get("position"), 3)
    ]
    if not objs:
        return None
    o = _pick(draw, objs, "object")
    p = [float(c) for c in o["pose"]["position"]]
    choice = _pick(
        draw,
        [
            {"kind": "circle", "centre": [p[0] + 1e-13, p[1], p[2]], "speed": 1.0},
            {"kind": "circle", "centre": [p[0] + 1e-6, p[1], p[2]], "speed": 1e300},
            {"kind": "circle", "centre": [1e300, 0, 0], "speed": 1.0},
            {"kind": "line", "direction": [5e-324, 0, 0], "speed": 1.0},
            {"kind": "line", "direction": [1e300, 1e300, 0], "speed": 1e300},
            {
                "kind": "line",
                "direction": [1, 0, 0],
                "speed": 1.0,
                "start": 1e300,
                "duration": 1e-300,
            },
        ],
        "motion",
    )
    o["motion"] = copy.deepcopy(choice)
    return f"object {o.get('name')}: motion {_short(choice)}"


def t_light(draw: Any, docs: dict) -> str | None:
    lights = docs["scene"].get("lights") if isinstance(docs["scene"], dict) else None
    if not isinstance(lights, list):
        return None
    choice = _pick(
        draw,
        [
            {"kind": "spot", "position": [1.0, 1.0, 3.0], "look_at": [1.0, 1.0, 3.0]},
            {"kind": "spot", "position": [1.0, 1.0, 3.0], "look_at": [1.0, 1.0, 3.0 + 1e-13]},
            {"kind": "directional", "direction": [0.0, 0.0, 0.0]},
            {"kind": "directional", "direction": [1e-300, 0.0, 0.0]},
            {"kind": "directional", "direction": [1e300, 1e300, 0.0]},
            {"kind": "point", "position": [1e300, 0.0, 0.0], "intensity": 1e300},
            {
                "kind": "spot",
                "position": [0, 0, 0],
                "look_at": [0, 0, -1],
                "outer_cone": 90,
                "inner_cone": 89.99999999999999,
            },
        ],
        "light",
    )
    lights.append(copy.deepcopy(choice))
    return f"add light {_short(choice)}"


def t_mesh(draw: Any, docs: dict) -> str | None:
    objs = _objects(docs)
    if not objs:
        return None
    o = _pick(draw, objs, "object")
    path = _pick(
        draw,
        ["teapot.obj", "empty.obj", "garbage.obj", "flat.obj", "missing.obj", "scene.yaml", "."],
        "mesh",
    )
    scale = _pick(draw, [1.0, 1e-300, 1e300, 0.15], "scale")
    o["shape"] = {"kind": "mesh", "path": path, "scale": scale}
    return f"object {o.get('name')}: shape mesh {path} scale {scale:g}"


# -- every numeric field of the models at the ends of its range (issue 23)
#
# The fields and their ranges come from the models' JSON Schemas (``shotkit schema``), walked
# alongside the document: a number present in it, an optional number (or tuple of numbers)
# absent from an object present in it. A new field of a model is thereby driven to its
# minimum, its maximum and 5e-324 with no change here.

TINY = 5e-324
#: The JSON Schemas of shot and scene files, built once at import (not inside a strategy).
SCHEMAS: dict[str, Any] = {
    which: json.loads(schema_text(which == "scene")) for which in ("shot", "scene")
}


@dataclass(frozen=True)
class Slot:
    """A numeric field at ``path`` of a document: its schema leaf and whether it is set."""

    path: Path_
    leaf: dict[str, Any]
    present: bool
    arity: int = 0  # > 0: an absent tuple of this many numbers
    model: str = ""  # the model the field belongs to (its schema title)

    @property
    def field(self) -> str:
        """The field, without list indices, and its model: ``secondary[].beta
        (AvoidOcclusionsSpec)`` (a follow_plan's horizon is not a predict_occlusions')."""
        return re.sub(r"\[\d+\]", "[]", _fmt_path(self.path)) + f" ({self.model})"


def _resolve(node: dict[str, Any], defs: dict[str, Any]) -> dict[str, Any]:
    while "$ref" in node:
        node = {
            **defs[node["$ref"].rsplit("/", 1)[-1]],
            **{k: v for k, v in node.items() if k != "$ref"},
        }
    return node


def _is_numeric(node: dict[str, Any]) -> bool:
    return node.get("type") in ("number", "integer")


def _branches(node: dict[str, Any], value: Any, defs: dict[str, Any]) -> list[dict[str, Any]]:
    """The members of a union the value can be (a ``kind`` picks its own)."""
    members = node.get("anyOf") or node.get("oneOf")
    if members is None:
        return [node]
    disc = node.get("discriminator")
    if disc and isinstance(value, dict):
        ref = disc.get("mapping", {}).get(value.get(disc["propertyName"]))
        return [_resolve({"$ref": ref}, defs)] if ref else []
    out = []
    for m in (_resolve(m, defs) for m in members):
        for b in _branches(m, value, defs) if ("anyOf" in m or "oneOf" in m) else [m]:
            t = b.get("type")
            if (
                (t in ("number", "integer") and _is_num(value))
                or (t == "array" and isinstance(value, list))
                or (t == "object" and isinstance(value, dict))
                or (t is None and isinstance(value, dict) and "properties" in b)
            ):
                out.append(b)
    return out


def _absent(node: dict[str, Any], defs: dict[str, Any]) -> tuple[dict[str, Any], int] | None:
    """The numeric leaf of an unset field (a number, or a tuple of numbers), and its arity."""
    for b in [_resolve(m, defs) for m in node.get("anyOf") or node.get("oneOf") or [node]]:
        if _is_numeric(b):
            return b, 0
        items = b.get("prefixItems")
        if b.get("type") == "array" and items:
            leaves = [_resolve(i, defs) for i in items]
            if all(_is_numeric(i) for i in leaves):
                return leaves[0], len(leaves)
    return None


def _slots(
    value: Any, node: dict[str, Any], defs: dict[str, Any], path: Path_, model: str = ""
) -> list[Slot]:
    node = _resolve(node, defs)
    out: list[Slot] = []
    branches = _branches(node, value, defs)
    if not branches and isinstance(value, str):  # a preset (sensor: full_frame) or numbers
        found = _absent(node, defs)
        return [] if found is None else [Slot(path, found[0], False, found[1], model)]
    for b in branches:
        if _is_numeric(b) and _is_num(value):
            return [Slot(path, b, True, model=model)]
        if isinstance(value, dict) and "properties" in b:
            owner = str(b.get("title", model))
            for key, sub in b["properties"].items():
                if key in value:
                    out += _slots(value[key], sub, defs, (*path, key), owner)
                else:
                    found = _absent(_resolve(sub, defs), defs)
                    if found is not None:
                        out.append(Slot((*path, key), found[0], False, found[1], owner))
            return out
        if isinstance(value, list) and b.get("type") == "array":
            items = b.get("prefixItems")
            for i, v in enumerate(value):
                sub = items[i] if items and i < len(items) else b.get("items")
                if isinstance(sub, dict):
                    out += _slots(v, sub, defs, (*path, i), model)
            return out
    return out


def range_slots(docs: dict) -> list[Slot]:
    """Every numeric field of the example's shot and scene (schema-derived)."""
    out: list[Slot] = []
    for which in ("shot", "scene"):
        doc = docs[which]
        if isinstance(doc, dict):
            schema = SCHEMAS[which]
            out += _slots(doc, schema, schema.get("$defs", {}), (which,))
    return out


def range_ends(leaf: dict[str, Any]) -> list[Any]:
    """The schema minimum and maximum of a numeric leaf (the nearest value inside an
    exclusive bound; a huge one where there is none) and, for a float, 5e-324."""
    integer = leaf.get("type") == "integer"
    lo, hi = leaf.get("minimum"), leaf.get("maximum")
    if lo is None and "exclusiveMinimum" in leaf:
        x = leaf["exclusiveMinimum"]
        lo = x + 1 if integer else math.nextafter(float(x), math.inf)
    if hi is None and "exclusiveMaximum" in leaf:
        x = leaf["exclusiveMaximum"]
        hi = x - 1 if integer else math.nextafter(float(x), -math.inf)
    big = 2**62 if integer else 1e300
    ends = [-big if lo is None else lo, big if hi is None else hi]
    return ends if integer else [*ends, TINY]


def t_range(draw: Any, docs: dict) -> str | None:
    """A numeric field (present or absent) at its schema minimum, maximum or 5e-324."""
    by_field: dict[str, list[Slot]] = {}
    for sl in range_slots(docs):
        by_field.setdefault(sl.field, []).append(sl)
    if not by_field:
        return None
    # each field as likely as any other (not the scene's many coordinates first)
    slot = _pick(draw, by_field[_pick(draw, sorted(by_field), "field")], "slot")
    val = _pick(draw, range_ends(slot.leaf), "end")
    new: Any = [val] * slot.arity if slot.arity else val
    parent = _get(docs, slot.path[:-1])
    if isinstance(parent, dict) or (isinstance(parent, list) and slot.path[-1] < len(parent)):
        parent[slot.path[-1]] = new
    return f"{_fmt_path(slot.path)} = {_short(new)} ({'set' if slot.present else 'added'})"


GENERIC: list[Callable[..., str | None]] = [m_number, m_type, m_drop, m_list, m_vector, m_string]
TARGETED: list[Callable[..., str | None]] = [
    t_up_parallel, t_up_tiny, t_look_at_near, t_huge_position, t_giant_box, t_influence,
    t_waypoint, t_desired_extreme, t_desired_equal, t_visibility, t_camera_intrinsics, t_color,
    t_anchor_equal, t_from_camera, t_shape_extreme, t_timing, t_control, t_stop,
    t_pose_orientation, t_add_secondary, t_add_task, t_move, t_circle_motion, t_light, t_mesh,
    t_range,
]  # fmt: skip

# ----------------------------------------------------------------------------- text level

_KEY_LINE = re.compile(r"^(\s*(?:- )?[A-Za-z_][\w\-]*:)(\s.*)?$")


def x_text(draw: Any, text: str) -> tuple[str, str]:
    lines = text.splitlines()
    how = draw(st.integers(0, 5))
    if how <= 2:  # replace a value with a tagged / tricky scalar
        cand = [i for i, ln in enumerate(lines) if _KEY_LINE.match(ln)]
        if not cand:
            return text, "no key line"
        i = _pick(draw, cand, "line")
        tok = _pick(draw, TAGGED, "token")
        m = _KEY_LINE.match(lines[i])
        assert m is not None
        old = lines[i]
        lines[i] = f"{m.group(1)} {tok}"
        return "\n".join(lines) + "\n", f"line {i + 1}: {old.strip()!r} -> {lines[i].strip()!r}"
    if how == 3 and lines:  # duplicate a line (duplicate keys)
        i = draw(st.integers(0, len(lines) - 1))
        lines.insert(i, lines[i])
        return "\n".join(lines) + "\n", f"duplicate line {i + 1}: {lines[i].strip()!r}"
    if how == 4 and lines:  # delete a line
        i = draw(st.integers(0, len(lines) - 1))
        old = lines.pop(i)
        return "\n".join(lines) + "\n", f"delete line {i + 1}: {old.strip()!r}"
    cut = draw(st.integers(0, max(0, len(text) - 1)))
    return text[:cut], f"truncate at char {cut}"


# ----------------------------------------------------------------------------- cases


@dataclass
class Case:
    base: str
    mode: str  # 'file' or 'inline'
    shot: bytes
    scene: bytes | None
    files: tuple[Path, ...]
    steps: list[str] = field(default_factory=list)

    def describe(self) -> str:
        return f"{self.base} ({self.mode} scene): " + ("; ".join(self.steps) or "unmutated")


#: libyaml's emitter where PyYAML has it (the same text for the examples, 4 times faster:
#: a fifth of the field-ends sweep went to the pure-Python one)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def _dump(data: Any) -> str:
    return yaml.dump(data, Dumper=_DUMPER, sort_keys=False, default_flow_style=None, width=4096)


@st.composite
def cases(draw: Any) -> Case:
    base = draw(st.sampled_from(BASES))
    mode = draw(st.sampled_from(["file", "inline"]))
    docs = {"shot": copy.deepcopy(base.shot), "scene": copy.deepcopy(base.scene)}
    steps: list[str] = []
    for _ in range(draw(st.integers(0, 4))):
        targeted = draw(st.booleans())
        op = draw(st.sampled_from(TARGETED if targeted else GENERIC))
        try:
            desc = op(draw, docs)
        except (OverflowError, ValueError, TypeError, KeyError, IndexError, AttributeError):
            desc = f"{op.__name__}: partly applied"  # e.g. an int too large for a float
        if desc is not None:
            steps.append(desc)
    shot = docs["shot"]
    if mode == "inline" and isinstance(shot, dict) and shot.get("scene") == "scene.yaml":
        shot["scene"] = docs["scene"]
    shot_text = _dump(shot)
    scene_text = _dump(docs["scene"]) if mode == "file" else None
    if draw(st.integers(0, 4)) == 0:
        on_scene = scene_text is not None and draw(st.booleans())
        if on_scene:
            assert scene_text is not None
            scene_text, d = x_text(draw, scene_text)
            steps.append("scene text: " + d)
        else:
            shot_text, d = x_text(draw, shot_text)
            steps.append("shot text: " + d)
    shot_bytes = shot_text.encode("utf-8")
    if draw(st.integers(0, 39)) == 0:
        shot_bytes = draw(st.sampled_from(SPECIAL_FILES))
        steps.append(f"shot file = {shot_bytes!r}")
    return Case(
        base.name,
        mode,
        shot_bytes,
        None if scene_text is None else scene_text.encode("utf-8"),
        base.files,
        steps,
    )


@st.composite
def range_cases(draw: Any) -> Case:
    """An example shot with one to three numeric fields at the ends of their ranges."""
    base = draw(st.sampled_from(BASES))
    mode = draw(st.sampled_from(["file", "inline"]))
    docs = {"shot": copy.deepcopy(base.shot), "scene": copy.deepcopy(base.scene)}
    steps = [d for _ in range(draw(st.integers(1, 3))) if (d := t_range(draw, docs))]
    shot = docs["shot"]
    if mode == "inline":
        shot["scene"] = docs["scene"]
    return Case(
        base.name,
        mode,
        _dump(shot).encode("utf-8"),
        None if mode == "inline" else _dump(docs["scene"]).encode("utf-8"),
        base.files,
        steps,
    )


# ----------------------------------------------------------------------------- running one case


@dataclass
class Outcome:
    kind: str  # 'error', 'output', 'crash'
    problems: list[tuple[str, str]] = field(default_factory=list)  # (signature, detail)
    known: list[tuple[str, str]] = field(default_factory=list)  # known-defect non-finite
    label: str = ""
    msg: str = ""  # first line of the error, for reports


class _Timeout(Exception):
    pass


def _alarm(_sig: int, _frame: Any) -> None:
    raise _Timeout(f"example took more than {TIMEOUT} s")


def _innermost(tb: Any) -> str:
    """``file:line`` of the innermost frame inside the shotkit package (else the last)."""
    frames = traceback.extract_tb(tb)
    inside = [f for f in frames if Path(f.filename).resolve().is_relative_to(PKG)]
    f = (inside or frames)[-1]
    p = Path(f.filename).resolve()
    where = p.relative_to(PKG.parent) if p.is_relative_to(PKG.parent) else p.name
    return f"{where}:{f.lineno}"


def _innermost_stack(filename: str, lineno: int) -> str:
    """Where a warning was raised: the innermost shotkit frame of the current stack."""
    frames = traceback.extract_stack()
    inside = [f for f in frames if Path(f.filename).resolve().is_relative_to(PKG)]
    if inside:
        f = inside[-1]
        return f"{Path(f.filename).resolve().relative_to(PKG.parent)}:{f.lineno}"
    return f"{Path(filename).name}:{lineno}"


def _check_visibility_targets(shot: Any) -> list[tuple[str, str]]:
    """Objects whose visibility a render measures must be rendered objects.

    ``shotkit render`` measures them after the simulation and stops with exit 4 and an
    unlocated message for an unknown or invisible one (checked here without GL, as
    ``api.visibility_targets`` picks them: output.visibility, else occlusion targets).
    """
    from shotkit.api import visibility_targets

    if shot.problems:  # kept going past the load phase's problems: compile raises them
        return []
    targets = visibility_targets(shot)
    where = (
        "output.visibility"
        if shot.spec.output.visibility is not None
        else "occlusion targets (default visibility)"
    )
    objs = {o.name: o for o in shot.scene.objects}
    bad = [n for n in dict.fromkeys(targets) if n not in objs or not objs[n].visible]
    if not bad:
        return []
    return [(f"accepted unrenderable {where}", f"{bad}: load_shot accepts it, render exits 4")]


def _check_error(
    exc: ShotkitError, files: dict[Path, int], names: set[str], workdir: Path
) -> list[str]:
    bad = []
    if exc.exit_code not in (2, 3):
        bad.append(f"exit code {exc.exit_code} ({type(exc).__name__})")
    lines = exc.lines()
    if not lines:
        bad.append("no message")
    for line in lines:
        if "\n" in line or not line.strip():
            bad.append(f"multi-line or empty report line: {line!r}")
            continue
        m = LOCATED.match(line)
        if m:
            p = Path(m.group(1))
            n = files.get(p)
            if n is None and p.is_file() and workdir in p.resolve().parents:
                n = p.read_bytes().count(b"\n") + 1  # another file of the example (a mesh)
            if n is None:
                bad.append(f"located in an unknown file: {line}")
            elif not (1 <= int(m.group(2)) <= n + 1) or int(m.group(3)) < 1:
                bad.append(f"location outside the file ({n} lines): {line}")
            continue
        if not any(line.startswith(f"{nm}: ") for nm in names):
            bad.append(f"unlocated line: {line}")
    return bad


def _nonfinite_json(obj: Any, path: str = "") -> list[str]:
    if isinstance(obj, float):
        return [] if math.isfinite(obj) else [path or "<root>"]
    if isinstance(obj, dict):
        return [p for k, v in obj.items() for p in _nonfinite_json(v, f"{path}.{k}" if path else k)]
    if isinstance(obj, list | tuple):
        return [p for i, v in enumerate(obj) for p in _nonfinite_json(v, f"{path}[{i}]")]
    return []


def _strict_json(text: str) -> Any:
    def refuse(name: str) -> Any:
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def _known(field_name: str) -> bool:
    return any(k in field_name for k in KNOWN_METRICS) and not STRICT_METRICS


def _check_outputs(out: Path, base: str) -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
    problems: list[tuple[str, str]] = []
    known: list[tuple[str, str]] = []

    def nonfinite(where: str, fld: str, detail: str) -> None:
        # field names carry task labels; keep the signature to the column family
        family = re.sub(r"\[\d+\]", "[i]", fld)
        sig = f"nonfinite {where} {family} ({base})"
        (known if _known(fld) else problems).append((sig, detail))

    # trajectory.csv
    rows = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()
    header = rows[0].split(",")
    seen: set[str] = set()
    for r, row in enumerate(rows[1:], start=1):
        cells = row.split(",")
        if len(cells) != len(header):
            problems.append(
                ("csv row width", f"row {r}: {len(cells)} cells, {len(header)} columns")
            )
            continue
        for col, cell in zip(header, cells, strict=True):
            if cell == "":  # the contract: a value that does not exist at this step
                continue
            try:
                ok = math.isfinite(float(cell))
            except ValueError:
                problems.append((f"csv unparsable cell {col}", f"row {r}: {cell!r}"))
                continue
            if not ok and col not in seen:
                seen.add(col)
                nonfinite("csv", col, f"row {r} {col} = {cell}")
    # summary.json
    text = (out / "summary.json").read_text(encoding="utf-8")
    try:
        _strict_json(text)
    except ValueError as exc:
        for p in _nonfinite_json(json.loads(text)) or ["?"]:
            nonfinite("summary.json", p, str(exc))
    # trajectory.npz
    with zipfile.ZipFile(out / "trajectory.npz") as zf:
        try:
            _strict_json(zf.read("meta.json").decode("utf-8"))
        except ValueError as exc:
            for p in _nonfinite_json(json.loads(zf.read("meta.json"))) or ["?"]:
                nonfinite("npz meta.json", p, str(exc))
        for n in zf.namelist():
            if not n.endswith(".npy"):
                continue
            a = np.lib.format.read_array(io.BytesIO(zf.read(n)), allow_pickle=False)
            if np.issubdtype(a.dtype, np.floating) and not np.all(np.isfinite(a)):
                key = n[:-4]
                if key.startswith("objects/"):
                    key = "objects/*/" + key.rsplit("/", 1)[-1]
                nonfinite("npz", key, f"{n}: {int(np.count_nonzero(~np.isfinite(a)))} non-finite")
    return problems, known


#: Mesh files every example folder holds (besides the scene's own), for ``t_mesh``.
MESH_FILES = {
    "empty.obj": b"",
    "garbage.obj": b"v 1 2\nf 1 2 3 4 5\nv nan nan nan\n",
    "flat.obj": b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
}


def run_case(case: Case, workdir: Path, lighting: bool = False) -> Outcome:
    """Run one case (``lighting``: simulate the image-in-the-loop costs too, which
    needs OpenGL; else a shot with one is loaded and compiled only)."""
    shot_path = workdir / "shot.yaml"
    shot_path.write_bytes(case.shot)
    files = {shot_path: case.shot.count(b"\n") + 1}
    if case.scene is not None:
        (workdir / "scene.yaml").write_bytes(case.scene)
        files[workdir / "scene.yaml"] = case.scene.count(b"\n") + 1
    for f in case.files:
        shutil.copy(f, workdir / f.name)
    for name, text in MESH_FILES.items():
        (workdir / name).write_bytes(text)
    names = {str(shot_path), shot_path.stem}
    caught: list[tuple[str, str]] = []  # (where, message) of RuntimeWarnings

    def hook(message: Any, category: type, filename: str, lineno: int, *_: Any) -> None:
        if WARN_MODE == "record" and issubclass(category, RuntimeWarning):
            caught.append((_innermost_stack(filename, lineno), str(message)))

    outcome = Outcome("output")
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, TIMEOUT)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            warnings.showwarning = hook
            if WARN_MODE != "ignore":
                warnings.simplefilter("error" if WARN_MODE == "error" else "always", RuntimeWarning)
            try:
                shot = load_shot(shot_path, keep_going=True)  # as validate and compile do
                names.add(shot.name)
                spec = shot.spec
                outcome.problems += _check_visibility_targets(shot)
                plan = compile_shot(shot)
                if not lighting and any(
                    getattr(s, "kind", "") in LIGHTING_KINDS for s in spec.secondary
                ):
                    outcome.label = "compiled (lighting: not simulated)"
                elif spec.timing.duration / spec.timing.dt > MAX_STEPS:
                    outcome.label = "compiled (too many steps: not simulated)"
                else:
                    # a sensor, or a measured camera: the API's simulate phase
                    traj = (api_simulate if lighting or plan.camera_path else simulate)(plan)
                    out = workdir / "out"
                    out.mkdir()
                    traj.save(out / "trajectory.npz")
                    write_csv(traj, out / "trajectory.csv")
                    size = spec.output.size or (plan.camera.width, plan.camera.height)
                    data = summary(
                        traj,
                        {
                            "shotkit_version": shotkit.__version__,
                            "source": str(shot.path),
                            "frames": 0,
                            "fps": plan.fps,
                            "size": list(size),
                            "files": ["summary.json", "trajectory.csv", "trajectory.npz"],
                            "visibility": {},
                            "clearance": clearance_summary(traj, spec.output.clearance_threshold),
                        },
                    )
                    write_summary(data, out / "summary.json")
                    bad, outcome.known = _check_outputs(out, case.base)
                    outcome.problems += bad
                    outcome.label = "output" + (" (known non-finite)" if outcome.known else "")
            except ShotkitError as exc:
                outcome.kind = "error"
                outcome.label = f"{type(exc).__name__}"
                outcome.msg = (exc.lines() or [""])[0]
                for b in _check_error(exc, files, names, workdir.resolve()):
                    sig = f"bad {type(exc).__name__} report at {_innermost(exc.__traceback__)}"
                    outcome.problems.append((sig, b))
            except Exception as exc:  # every other exception is a finding
                outcome.kind = "crash"
                outcome.label = f"crash {type(exc).__name__}"
                sig = f"{type(exc).__name__} at {_innermost(exc.__traceback__)}"
                msg = str(exc).splitlines()[0][:200] if str(exc) else ""
                outcome.problems.append((sig, f"{type(exc).__name__}: {msg}"))
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    seen_w: set[str] = set()
    for where, msg in caught:
        sig = f"RuntimeWarning at {where}"
        if sig not in seen_w:
            seen_w.add(sig)
            outcome.problems.append((sig, f"{msg} (then: {outcome.label})"))
    return outcome


# ----------------------------------------------------------------------------- collect mode


class Collector:
    def __init__(self, path: str) -> None:
        self.path = Path(path)
        self.n = 0
        self.labels: dict[str, int] = {}
        self.sigs: dict[str, dict[str, Any]] = {}
        self.known: dict[str, dict[str, Any]] = {}
        self.failed = 0

    @staticmethod
    def _add(table: dict, sig: str, detail: str, case: Case) -> None:
        size = (len(case.steps), len(case.shot) + len(case.scene or b""))
        cur = table.get(sig)
        if cur is None:
            table[sig] = cur = {"count": 0, "size": None}
        cur["count"] += 1
        if cur["size"] is None or size < tuple(cur["size"]):
            cur.update(
                size=list(size),
                detail=detail,
                case=case.describe(),
                shot_yaml=case.shot.decode("utf-8", "replace"),
                scene_yaml=None if case.scene is None else case.scene.decode("utf-8", "replace"),
            )

    def add(self, case: Case, o: Outcome) -> None:
        self.n += 1
        self.labels[o.label] = self.labels.get(o.label, 0) + 1
        if o.problems:
            self.failed += 1
        for sig, detail in o.problems:
            self._add(self.sigs, sig, detail, case)
        for sig, detail in o.known:
            self._add(self.known, sig, detail, case)

    def write(self) -> None:
        data = {
            "seed": SEED,
            "warnings": WARN_MODE,
            "examples": self.n,
            "failing_examples": self.failed,
            "outcomes": dict(sorted(self.labels.items(), key=lambda kv: -kv[1])),
            "signatures": dict(sorted(self.sigs.items(), key=lambda kv: -kv[1]["count"])),
            "known_nonfinite": dict(sorted(self.known.items(), key=lambda kv: -kv[1]["count"])),
        }
        self.path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


def _format(case: Case, o: Outcome) -> str:
    lines = [case.describe()]
    lines += [f"  {sig}: {detail}" for sig, detail in o.problems]
    lines += ["--- shot.yaml", case.shot.decode("utf-8", "replace")]
    if case.scene is not None and len(case.scene) < 4000:
        lines += ["--- scene.yaml", case.scene.decode("utf-8", "replace")]
    return "\n".join(lines)


# ----------------------------------------------------------------------------- tests


def _fuzz(strategy: Any, examples: int, report: str | None, tmp_path: Path) -> None:
    """Run ``examples`` examples of ``strategy`` through :func:`run_case` (collect mode
    with ``report``), under the address-space bound of :data:`MEMORY_MB`."""
    collector = Collector(report) if report else None

    @seed(SEED)
    @settings(
        max_examples=examples,
        deadline=None,
        database=None,
        derandomize=False,
        print_blob=False,
        suppress_health_check=list(HealthCheck),
    )
    @given(case=strategy)
    def run(case: Case) -> None:
        work = Path(tempfile.mkdtemp(dir=tmp_path))
        try:
            o = run_case(case, work)
        finally:
            shutil.rmtree(work, ignore_errors=True)
        event(o.label)
        if collector is not None:
            collector.add(case, o)
            return
        note(_format(case, o))
        assert not o.problems, _format(case, o)

    try:
        with _memory_bound():
            run()
    finally:
        if collector is not None:
            collector.write()
    if collector is not None:
        assert collector.failed == 0, (
            f"{collector.failed} of {collector.n} examples failed, "
            f"{len(collector.sigs)} signatures: see {collector.path}"
        )


@contextlib.contextmanager
def _memory_bound() -> Iterator[None]:
    """A soft address-space limit of the current size + :data:`MEMORY_MB`: a runaway
    allocation is a MemoryError (a crash signature), not the machine's memory."""
    try:
        import resource
    except ImportError:  # pragma: no cover - not on Linux/macOS
        yield
        return
    if MEMORY_MB <= 0 or not Path("/proc/self/statm").exists():
        yield
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    size = int(Path("/proc/self/statm").read_text().split()[0]) * resource.getpagesize()
    bound = size + MEMORY_MB * 2**20
    if hard != resource.RLIM_INFINITY:
        bound = min(bound, hard)
    resource.setrlimit(resource.RLIMIT_AS, (bound, hard))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def test_fuzz_pipeline(tmp_path: Path) -> None:
    _fuzz(cases(), EXAMPLES, REPORT, tmp_path)


def test_fuzz_ranges(tmp_path: Path) -> None:
    """Every numeric field of the models (the JSON Schemas: present in an example or
    absent from an object of it) at its minimum, its maximum and 5e-324."""
    report = None if REPORT is None else str(Path(REPORT).with_suffix(".ranges.json"))
    _fuzz(range_cases(), RANGE_EXAMPLES, report, tmp_path)


# ----------------------------------------------------------------------------- unused models
#
# The walk reaches a model's fields only where an example has an entry of it. For each
# model with numeric fields that no example uses, the smallest valid entry of it and
# where it goes: added to a copy of one example (an extra base of the field-ends sweep),
# the walk then drives the fields of that model like any other's.
# ``test_the_field_ends_reach_every_model_with_numbers`` fails for a model left out.

Edit = Callable[[dict[str, Any]], None]
#: What the camera of ``positioning`` sees at the end: the desired image of its features.
_FROM_END = {"from_camera": {"position": [0.0, -1.2, 1.0], "look_at": [0.0, 0.0, 1.0]}}


def _append(where: str, entry: dict[str, Any]) -> Edit:
    """Append ``entry`` to the list ``where`` (``shot.secondary``, ``scene.objects``...)."""
    which, key = where.split(".")

    def edit(docs: dict[str, Any]) -> None:
        docs[which].setdefault(key, []).append(copy.deepcopy(entry))

    return edit


def _put(path: Path_, value: Any, drop: tuple[str, ...] = ()) -> Edit:
    """Set ``path`` (its dicts made where missing) to ``value``; ``drop``: keys of the
    parent taken out (the ``fov`` that ``intrinsics`` replaces)."""

    def edit(docs: dict[str, Any]) -> None:
        node = docs
        for k in path[:-1]:
            node = node[k] if isinstance(k, int) else node.setdefault(k, {})
        for k in drop:
            node.pop(k, None)
        node[path[-1]] = copy.deepcopy(value)

    return edit


def _dolly_keys(docs: dict[str, Any]) -> None:
    dolly = next(s for s in docs["shot"]["secondary"] if s["kind"] == "dolly")
    dolly.pop("auto", None)
    dolly["keys"] = [{"t": 0.0, "at": 0.0}, {"t": 1.0, "at": 0.5}]


def _pull_to_distance(docs: dict[str, Any]) -> None:
    docs["shot"]["camera"]["lens"]["focus"]["pull"] = {"distance": 6.0, "at": 0.05, "over": 0.1}
    docs["shot"].setdefault("output", {}).update({"exposure": -0.5, "depth_of_field": True})


def _line_of_sight(docs: dict[str, Any]) -> None:
    entry = next(s for s in docs["shot"]["secondary"] if s["kind"] == "avoid_occlusions")
    entry["line_of_sight"] = {}


def _camera_path(docs: dict[str, Any]) -> None:
    """positioning's camera measured, not simulated: a CSV path of its board (absolute:
    the sweep runs in a temporary folder)."""
    docs["shot"].pop("task")
    docs["shot"]["camera_path"] = {"file": str(ROOT / "tests" / "data" / "fuzz_camera.csv"),
                                   "time_offset": 0.0}  # fmt: skip


#: model -> (the example it goes in, the edit that adds the smallest entry of it).
ADDITIONS: dict[str, tuple[str, Edit]] = {
    "AdaptiveGainSpec": (
        "positioning", _put(("shot", "control", "gain"), {"l0": 4.0, "linf": 1.0, "slope": 20.0})
    ),
    "IntrinsicsSpec": (
        "positioning",
        _put(
            ("shot", "camera", "intrinsics"),
            {"fx": 415.7, "fy": 415.7, "cx": 320.0, "cy": 240.0},
            drop=("fov",),
        ),
    ),
    "GridSpec": ("positioning", _put(("shot", "output", "grid"), {})),
    "CameraPathSpec": ("positioning", _camera_path),
    # focus_pull.yaml pulls to a scene point at 1 s, after the sweep's clamped end; this
    # one to a distance within it, with the film look's exposure and the depth of field
    "FocusPullSpec": ("focus_pull", _pull_to_distance),
    "BeatSpec": (
        "positioning",
        _put(
            ("shot", "beats"),
            [{"at": 0.1, "over": 0.05, "desired": {"markers": {"from_camera": {
                "position": [0.0, -1.4, 1.0], "look_at": [0.0, 0.0, 1.0]}}}}],
        ),
    ),
    "RegionSpec": (
        "positioning",
        _put(
            ("shot", "beats"),
            [{"when": {"enters": {"center": [0.0, 0.0, 1.0], "radius": 0.5}, "subject": "board"},
              "desired": {"markers": {"from_camera": {
                  "position": [0.0, -1.4, 1.0], "look_at": [0.0, 0.0, 1.0]}}}}],
        ),
    ),
    "HorizonExpect": ("positioning", _put(("shot", "expect", "horizon"), {"max": 1.0})),
    "VantageExpect": ("positioning", _put(("shot", "expect", "vantage"), {"within_deg": 10.0})),
    "VantageSpec": (  # the board faces +x: the camera starts near its -60 deg
        "positioning",
        _append(
            "shot.secondary",
            {"kind": "vantage", "subject": "board", "azimuth_deg": -60.0, "elevation_deg": 15.0,
             "distance": 2.5},
        ),
    ),
    "VantageValue": (
        "positioning",
        _append(
            "shot.secondary",
            {"kind": "vantage", "subject": "board", "from": {"vantage": "profile_right"},
             "to": {"azimuth_deg": -30.0, "elevation_deg": 20.0, "distance": 2.0},
             "start": 0.1, "duration": 0.3},
        ),
    ),
    "VantageKey": (
        "positioning",
        _append(
            "shot.secondary",
            {"kind": "vantage", "subject": "board.tl", "way": "decreasing", "keys": [
                {"at": 0.0, "vantage": "three_quarter_front_right"},
                {"at": 0.2, "azimuth_deg": -120.0, "elevation_deg": -10.0, "distance": 3.0}]},
        ),
    ),
    "HoldExpect": ("deadzone_follow", _put(("shot", "expect", "hold"), {"task": "head"})),
    "HeadroomExpect": (
        "positioning", _put(("shot", "expect", "headroom"), {"subject": "board", "min": -1.0})
    ),
    "LeadRoomExpect": (
        "positioning", _put(("shot", "expect", "lead_room"), {"subject": "board", "max": 2.0})
    ),
    "ThirdsExpect": (
        "positioning", _put(("shot", "expect", "thirds"), {"subject": "board", "within": 1.0})
    ),
    "ShotSizeExpect": (
        "positioning",
        _put(("shot", "expect", "shot_size"),
             {"subject": "board", "range": ["extreme_long", "extreme_close_up"]}),
    ),
    "BalanceExpect": (
        "positioning",
        _put(("shot", "expect", "balance"), {"subjects": ["board", "easel"], "within": 1.0}),
    ),
    "GradientSpec": (
        "positioning",
        _put(("shot", "output", "background"), {"top": [0.2, 0.3, 0.5], "bottom": [0.9, 0.9, 0.9]}),
    ),
    "CentroidFeatureSpec": (
        "positioning",
        _append(
            "shot.task",
            {"kind": "centroid", "points": ["board.tl", "board.br"], "desired": _FROM_END,
             "rows": [0]},
        ),
    ),
    "CircleFeatureSpec": (
        "positioning",
        _append(
            "shot.task",
            {
                "kind": "circle",
                "centre": "board",
                "normal": [0.0, -1.0, 0.0],
                "radius": 0.2,
                "desired": _FROM_END,
                "rows": [0],
            },
        ),
    ),
    "CylinderFeatureSpec": (
        "positioning",
        _append(
            "shot.task", {"kind": "cylinder", "object": "easel", "desired": _FROM_END, "rows": [0]}
        ),
    ),
    "ConfineSpec": (
        "positioning",
        _append("shot.secondary", {"kind": "confine", "box": [[-5.0, -5.0, 0.2], [5.0, 5.0, 4.0]]}),
    ),
    "CraneSpec": (  # the camera starts 1.9 m from the pivot, inside the telescoping arm
        "positioning",
        _append("shot.secondary", {"kind": "crane", "base": [0.0, -2.2, 0.5], "arm": [1.0, 3.0]}),
    ),
    "KeepInFrameSpec": (
        "positioning", _append("shot.secondary", {"kind": "keep_in_frame", "targets": ["board"]})
    ),
    "KeepSideSpec": (  # the camera starts on the right of m_tl -> m_br (at y < 0)
        "positioning",
        _append("shot.secondary", {"kind": "keep_side", "line": ["m_tl", "m_br"], "side": "right"}),
    ),
    "PolylineCurveSpec": (
        "positioning",
        _append(
            "shot.secondary",
            {
                "kind": "follow_curve",
                "curve": {
                    "kind": "polyline",
                    "points": [[1.3, -2.2, 1.9], [0.0, -1.2, 1.0]],
                    "duration": 5.0,
                },
            },
        ),
    ),
    "CircleCurveSpec": (
        "positioning",
        _append(
            "shot.secondary",
            {
                "kind": "follow_curve",
                "curve": {
                    "kind": "circle",
                    "centre": [0.0, 0.0, 1.9],
                    "radius": 2.5,
                    "angular_speed": 10.0,
                },
            },
        ),
    ),
    "CapsuleShapeSpec": (
        "positioning",
        _append(
            "scene.objects",
            {
                "name": "capsule",
                "shape": {"kind": "capsule", "radius": 0.05, "height": 0.3},
                "pose": {"position": [1.0, 1.0, 0.3]},
            },
        ),
    ),
    "CircleMotion": (
        "positioning",
        _append(
            "scene.objects",
            {
                "name": "orbiter",
                "shape": {"kind": "sphere", "radius": 0.05},
                "pose": {"position": [1.5, 1.0, 0.3]},
                "motion": {"kind": "circle", "centre": [1.0, 1.0, 0.3], "speed": 0.5},
            },
        ),
    ),
    "TurnKeySpec": (
        "positioning",
        _append(
            "scene.objects",
            {
                "name": "spinner",
                "shape": {"kind": "box", "size": [0.1, 0.05, 0.2]},
                "pose": {"position": [1.0, 1.5, 0.3]},
                "turn": {
                    "kind": "keys",
                    "interp": "smooth",
                    "keys": [{"t": 0.0, "yaw": 0.0}, {"t": 1.0, "yaw": 90.0, "pitch": 10.0}],
                },
            },
        ),
    ),
    "FaceTravelSpec": (
        "positioning",
        _append(
            "scene.objects",
            {
                "name": "traveller",
                "shape": {"kind": "capsule", "radius": 0.05, "height": 0.3},
                "pose": {"position": [1.5, 1.0, 0.3]},
                "motion": {"kind": "circle", "centre": [1.0, 1.0, 0.3], "speed": 0.5},
                "turn": {"kind": "face_travel", "max_rate": 90.0, "min_speed": 0.01},
            },
        ),
    ),
    "LookAtTurnSpec": (
        "positioning",
        _append(
            "scene.objects",
            {
                "name": "watcher",
                "shape": {"kind": "sphere", "radius": 0.05},
                "pose": {"position": [1.5, 1.5, 0.3]},
                "turn": {"kind": "look_at", "target": "board", "start": 0.1, "max_rate": 90.0},
            },
        ),
    ),
    "SpotLightSpec": (
        "positioning",
        _append(
            "scene.lights",
            {"kind": "spot", "position": [0.0, -2.0, 2.5], "look_at": [0.0, 0.0, 1.0]},
        ),
    ),
    "DollyKeySpec": ("rail_dolly", _dolly_keys),
    "ImageDamperSpec": ("museum_static", _line_of_sight),
    # image in the loop (OpenGL): loaded and compiled, not simulated (run_case)
    "MaximizeIntensitySpec": (
        "light_sphere", _append("shot.secondary", {"kind": "maximize_intensity", "target": "ball"})
    ),
    "MaximizeContrastSpec": (
        "light_sphere", _append("shot.secondary", {"kind": "maximize_contrast", "target": "ball"})
    ),
}  # fmt: skip


def _desired(form: dict[str, Any]) -> Edit:
    return _put(("shot", "task", 0, "desired"), form)


#: ``model:form`` -> (example, edit): other forms of an entry, for the fields its smallest
#: entry leaves out or cannot take (a confine box has no low and high, an arc a sweep).
FORMS: dict[str, tuple[str, Edit]] = {
    "ConfineSpec:polygon": (
        "positioning",
        _append(
            "shot.secondary",
            {
                "kind": "confine",
                "polygon": [[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]],
                "low": 0.2,
                "high": 4.0,
            },
        ),
    ),
    "CircleCurveSpec:arc": (
        "positioning",
        _append(
            "shot.secondary",
            {
                "kind": "follow_curve",
                "curve": {
                    "kind": "circle",
                    "centre": [0.0, 0.0, 1.9],
                    "radius": 2.5,
                    "sweep": 90.0,
                    "duration": 5.0,
                },
            },
        ),
    ),
    "PolylineCurveSpec:times": (
        "positioning",
        _append(
            "shot.secondary",
            {
                "kind": "follow_curve",
                "curve": {
                    "kind": "polyline",
                    "points": [[1.3, -2.2, 1.9], [0.0, -1.2, 1.0]],
                    "times": [0.0, 5.0],
                },
            },
        ),
    ),
    "CraneSpec:ranges": (  # a fixed arm: the camera starts 1.9105 m from the pivot
        "positioning",
        _append(
            "shot.secondary",
            {
                "kind": "crane",
                "base": [0.0, -2.2, 0.5],
                "arm": 1.9105,
                "yaw": [-90.0, 90.0],
                "pitch": [0.0, 80.0],
            },
        ),
    ),
    "DesiredSpec:pixels": (
        "positioning",
        _desired({"pixels": [[220.0, 140.0], [420.0, 140.0], [420.0, 340.0], [220.0, 340.0]]}),
    ),
    "DesiredSpec:normalized": (
        "positioning",
        _desired({"normalized": [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]}),
    ),
}


#: Control steps of an extra base (a range bites in the first steps; the 240 cases of 50
#: steps took 2.4 s).
EXTRA_STEPS = 20


def _rows(kind: str) -> tuple[str, Edit]:
    """The first example with a ``kind`` feature, that feature keeping its first row."""
    base = next(b for b in BASES if any(t.get("kind") == kind for t in b.shot.get("task", [])))

    def edit(docs: dict[str, Any]) -> None:
        next(t for t in docs["shot"]["task"] if t["kind"] == kind)["rows"] = [0]

    return base.name, edit


def _spline_times(docs: dict[str, Any]) -> None:
    curve = next(s for s in docs["shot"]["secondary"] if s["kind"] == "follow_curve")["curve"]
    n = len(curve["points"])
    for k in ("duration", "start"):
        curve.pop(k, None)
    curve["times"] = [float(i) for i in range(n)]


FORMS.update(
    {
        f"{kind.capitalize()}FeatureSpec:rows": _rows(kind)
        for kind in ("depth", "group", "line", "point", "points", "segment", "sphere")
    }
)
FORMS["SplineCurveSpec:times"] = ("tower_line", _spline_times)


def _extra_bases() -> list[Base]:
    """A copy of its example per entry of :data:`ADDITIONS` and :data:`FORMS`, the entry
    added, clamped to :data:`EXTRA_STEPS`."""
    by_name = {b.name: b for b in BASES}
    out = []
    for model, (name, edit) in [*ADDITIONS.items(), *FORMS.items()]:
        b = by_name[name]
        docs = {"shot": copy.deepcopy(b.shot), "scene": copy.deepcopy(b.scene)}
        # an addition drives its own model on the example's scene and camera, under the
        # default profile: the paper profile (positioning's) refuses the qp-only kinds
        control = docs["shot"].get("control")
        if isinstance(control, dict):
            control.pop("profile", None)
        edit(docs)
        t = docs["shot"]["timing"]
        t["duration"] = min(float(t["duration"]), EXTRA_STEPS * float(t.get("dt", 0.01)))
        out.append(Base(f"{name}+{model}", docs["shot"], docs["scene"], b.files))
    return out


EXTRA_BASES = _extra_bases()


def _places(bases: list[Base]) -> dict[str, list[tuple[Base, Slot]]]:
    where: dict[str, list[tuple[Base, Slot]]] = {}
    for b in bases:
        seen: set[str] = set()
        for sl in range_slots({"shot": b.shot, "scene": b.scene}):
            if sl.field not in seen:
                seen.add(sl.field)
                where.setdefault(sl.field, []).append((b, sl))
    return where


def field_places() -> dict[str, list[tuple[Base, Slot]]]:
    """Each numeric field the walk finds and its first place in each example that has it;
    a field no example has, in the extra bases (:data:`ADDITIONS`)."""
    where = _places(BASES)
    for name, places in _places(EXTRA_BASES).items():  # where it is set, if it is anywhere
        where.setdefault(name, [p for p in places if p[1].present] or places)
    return where


def _has_number(node: dict[str, Any]) -> bool:
    """A number, or numbers in a tuple, list or union (not through another model)."""
    if "$ref" in node:
        return False
    if _is_numeric(node):
        return True
    subs = [*(node.get("anyOf") or []), *(node.get("oneOf") or []), *node.get("prefixItems", [])]
    if isinstance(node.get("items"), dict):
        subs.append(node["items"])
    return any(_has_number(n) for n in subs)


def _model(title: str) -> str:
    """A model's name: the scene file's schema is a shot's inline scene's (SceneSpec)."""
    return "SceneSpec" if title == SCHEMAS["scene"].get("title") else title


def models_with_numbers() -> dict[str, set[str]]:
    """Every model of the shot and scene schemas with numeric fields: its fields."""
    out: dict[str, set[str]] = {}
    for schema in SCHEMAS.values():
        for key, node in [("", schema), *schema.get("$defs", {}).items()]:
            fields = {k for k, v in node.get("properties", {}).items() if _has_number(v)}
            if fields:
                out.setdefault(_model(str(node.get("title", key))), set()).update(fields)
    return out


def reached_fields() -> dict[str, set[str]]:
    """The fields of each model the field-ends sweep sets."""
    out: dict[str, set[str]] = {}
    for places in field_places().values():
        for _, sl in places[:1]:
            key = next(k for k in reversed(sl.path) if isinstance(k, str))
            out.setdefault(_model(sl.model), set()).add(key)
    return out


def field_end_cases(every_base: bool = SWEEP_ALL) -> list[Case]:
    """Each numeric field of the examples at each end of its range (:func:`range_ends`),
    set at the field's first place in an example that has it: the k-th end in the k-th
    such example (``every_base``: in each of them)."""
    where = field_places()
    out = []
    for name in sorted(where):
        places = where[name]
        for k, end in enumerate(range_ends(places[0][1].leaf)):
            for b, sl in places if every_base else [places[k % len(places)]]:
                docs = {"shot": copy.deepcopy(b.shot), "scene": copy.deepcopy(b.scene)}
                new: Any = [end] * sl.arity if sl.arity else end
                _get(docs, sl.path[:-1])[sl.path[-1]] = new
                mode = "inline" if k % 2 else "file"
                shot = docs["shot"]
                if mode == "inline":
                    shot["scene"] = docs["scene"]
                out.append(
                    Case(
                        b.name,
                        mode,
                        _dump(shot).encode("utf-8"),
                        None if mode == "inline" else _dump(docs["scene"]).encode("utf-8"),
                        b.files,
                        [f"{_fmt_path(sl.path)} = {_short(new)}"],
                    )
                )
    return out


def test_every_numeric_field_at_the_ends_of_its_range(tmp_path: Path) -> None:
    """Not random: every field the walk finds, at its minimum, maximum and 5e-324."""
    cases_ = field_end_cases()
    collector = Collector(str(Path(REPORT).with_suffix(".ends.json"))) if REPORT else None
    failed = []
    with _memory_bound():
        for i, case in enumerate(cases_):
            work = tmp_path / str(i)
            work.mkdir()
            try:
                o = run_case(case, work)
            finally:
                shutil.rmtree(work, ignore_errors=True)
            if collector is not None:
                collector.add(case, o)
            if o.problems:
                failed.append(_format(case, o))
    if collector is not None:
        collector.write()
    assert len(cases_) > 300  # every field, two or three ends each
    assert not failed, f"{len(failed)} of {len(cases_)} failed:\n" + "\n".join(failed[:5])


def test_the_field_ends_reach_every_model_with_numbers(tmp_path: Path) -> None:
    """Every model with a numeric field is in the sweep: a model no example uses needs an
    entry in :data:`ADDITIONS` (else its fields are never driven to their ends)."""
    models = models_with_numbers()
    reached = reached_fields()
    missing = sorted(set(models) - set(reached))
    assert not missing, f"no example or ADDITIONS entry has these models: {missing}"
    assert len(models) > 70  # the walk of the schemas finds the models
    assert {b.name.split("+")[1].split(":")[0] for b in EXTRA_BASES} <= set(reached)
    # each addition is valid as it is: the sweep moves one field of a working shot
    for i, base in enumerate(EXTRA_BASES):
        work = tmp_path / str(i)
        work.mkdir()
        shot, scene = _dump(base.shot).encode(), _dump(base.scene).encode()
        case = Case(base.name, "file", shot, scene, base.files)
        o = run_case(case, work)
        assert o.kind == "output" or o.label.startswith("compiled (lighting"), _format(case, o)
        assert not o.problems, _format(case, o)


#: Control steps of a lighting case, and the most control-image pixels it renders: a
#: larger image (the 4096 x 4096 end of ``resolution``: 3 to 5 s a step) is simulated
#: for one step with SHOTKIT_FUZZ_SWEEP=all, else left to the sweep's load and compile.
LIGHTING_STEPS, LIGHTING_PIXELS = 2, 5 * 10**6


@pytest.mark.render
def test_the_lighting_costs_at_the_ends_of_their_ranges(tmp_path: Path) -> None:
    """The field-ends cases of the image-in-the-loop costs (compiled only by the sweep),
    simulated with the renderer in the loop over :data:`LIGHTING_STEPS` steps (a large
    control image: see :data:`LIGHTING_PIXELS`): those that compile (the sweep checks
    the refusals), every other one (a renderer each: 0.35 s), or all with
    SHOTKIT_FUZZ_SWEEP=all."""
    models = tuple(m for m in ADDITIONS if ADDITIONS[m][0] == "light_sphere")
    accepted = []
    for i, case in enumerate(c for c in field_end_cases() if c.base.split("+")[-1] in models):
        shot = yaml.safe_load(case.shot)
        w, h = next(e for e in shot["secondary"] if e["kind"] in LIGHTING_KINDS).get(
            "resolution", (160, 120)
        )
        steps = min(LIGHTING_STEPS, LIGHTING_PIXELS // (w * h))
        if steps < 1 and not SWEEP_ALL:
            continue
        shot["timing"]["duration"] = max(1, steps) * float(shot["timing"].get("dt", 0.01))
        case.shot = _dump(shot).encode("utf-8")
        work = tmp_path / f"load{i}"
        work.mkdir()
        (work / "shot.yaml").write_bytes(case.shot)
        if case.scene is not None:
            (work / "scene.yaml").write_bytes(case.scene)
        with contextlib.suppress(ShotkitError):
            compile_shot(load_shot(work / "shot.yaml"))
            accepted.append(case)
    assert len(accepted) > 10
    failed = []
    with _memory_bound():
        for i, case in enumerate(accepted if SWEEP_ALL else accepted[1::2]):
            work = tmp_path / str(i)
            work.mkdir()
            o = run_case(case, work, lighting=True)
            assert o.kind == "output", _format(case, o)
            if o.problems:
                failed.append(_format(case, o))
    assert not failed, f"{len(failed)} failed:\n" + "\n".join(failed[:5])


def test_every_example_exposes_its_numeric_fields() -> None:
    """The walk finds the numbers of every example, and of fields it does not set."""
    for b in BASES:
        docs = {"shot": copy.deepcopy(b.shot), "scene": copy.deepcopy(b.scene)}
        slots = range_slots(docs)
        fields = {s.field for s in slots}
        timing = {f"shot.timing.{k} (TimingSpec)" for k in ("duration", "dt", "fps")}
        assert timing <= fields, b.name
        # set, or absent (its default) and driven as a tuple
        resolution = {
            "shot.camera.resolution (CameraSpec)",
            "shot.camera.resolution[] (CameraSpec)",
        }
        assert resolution & fields, b.name
        for slot in slots:
            if slot.present:
                assert _is_num(_get(docs, slot.path)), (b.name, slot)
    follow = next(b for b in BASES if b.name == "clutter_follow")
    docs = {"shot": copy.deepcopy(follow.shot), "scene": copy.deepcopy(follow.scene)}
    plan = {s.path[-1]: s for s in range_slots(docs) if s.path[:3] == ("shot", "secondary", 0)}
    assert plan["angles"].field == "shot.secondary[].angles (FollowPlanSpec)"
    assert not plan["angles"].present  # not in the file, still driven
    assert range_ends(plan["angles"].leaf) == [8, 720]
    assert range_ends(plan["horizon"].leaf) == [1e-12, 1e6, TINY]


# Known cases, each a mutation of one example shot (checked with the same property).
def _known_case(base: str, edit: Callable[[dict, dict], None], mode: str = "file") -> Case:
    b = next(x for x in BASES if x.name == base)
    shot, scene = copy.deepcopy(b.shot), copy.deepcopy(b.scene)
    edit(shot, scene)
    if mode == "inline":
        shot["scene"] = scene
    return Case(
        base,
        mode,
        _dump(shot).encode(),
        None if mode == "inline" else _dump(scene).encode(),
        b.files,
    )


def _obj(scene: dict, name: str) -> dict:
    return next(o for o in scene["objects"] if o["name"] == name)


def _set_up_nearly_parallel(shot: dict, _scene: dict) -> None:
    c = shot["camera"]
    d = np.subtract(c["look_at"], c["position"])
    c["up"] = [float(x) for x in d + 2e-9 * np.linalg.norm(d) * _perp(d)]


KNOWN_CASES: dict[str, Callable[[], Case]] = {
    "up_nearly_parallel": lambda: _known_case("positioning", _set_up_nearly_parallel),
    "up_1e-10": lambda: _known_case(
        "positioning", lambda s, _: s["camera"].update(up=[0, 0, 1e-10])
    ),
    "look_at_1e-13": lambda: _known_case(
        "positioning",
        lambda s, _: s["camera"].update(
            look_at=[s["camera"]["position"][0] + 1e-13, *s["camera"]["position"][1:]]
        ),
    ),
    "position_1e300": lambda: _known_case(
        "focus_sphere", lambda s, _: s["camera"].update(position=[1e300, 1e300, 1e300])
    ),
    "occluder_box_5e16": lambda: _known_case(
        "museum_static",
        lambda _, sc: _obj(sc, "bench").update(shape={"kind": "box", "size": [5e16, 5e16, 5e16]}),
    ),
    "influence_1e150": lambda: _known_case(
        "corridor", lambda s, _: s["secondary"][1].update(influence=1e150)
    ),
    "waypoint_1.8e308": lambda: _known_case(
        "museum_focus",
        lambda _, sc: _obj(sc, "visitor")["motion"]["points"][1].update(
            position=[1.8e308, 2.4, 0.75]
        ),
    ),
    "desired_fraction_1e300": lambda: _known_case(
        "corridor", lambda s, _: s["task"][0].update(desired={"fraction": [[1e300, 0.5]]})
    ),
    "fov_true": lambda: _known_case("positioning", lambda s, _: s["camera"].update(fov=True)),
    "colour_2": lambda: _known_case(
        "positioning", lambda _, sc: _obj(sc, "board")["material"].update(color=[2, 0, 0])
    ),
    "desired_four_equal": lambda: _known_case(
        "positioning", lambda s, _: s["task"][0].update(desired={"pixels": [[320, 240]] * 4})
    ),
    "visibility_ghost": lambda: _known_case(
        "positioning", lambda s, _: s.setdefault("output", {}).update(visibility=["ghost"])
    ),
}


@pytest.mark.parametrize("name", sorted(KNOWN_CASES))
def test_known_case(name: str, tmp_path: Path) -> None:
    case = KNOWN_CASES[name]()
    case.steps.append(name)
    o = run_case(case, tmp_path)
    assert not o.problems, _format(case, o)


def test_only_name_float(tmp_path: Path) -> None:
    case = Case(
        "positioning", "file", b"name: !!float\n", None, (), ["file holds only name: !!float"]
    )
    o = run_case(case, tmp_path)
    assert o.kind == "error" and not o.problems, _format(case, o)
