"""The cluttered room of ``shots/clutter_follow.yaml``: a deterministic scene generator.

``python tools/clutter_room.py scenes/clutter_room.yaml`` writes the scene; the output
is deterministic (fixed seed, same bytes), and ``tests/tools/test_clutter_room.py``
regenerates it to check.

The room is 14 m x 10 m (x from -7 to 7, y from -5 to 5), walls 3 m high. A walker goes
12 m along a gentle S from the south-west corner to the north-east one, easing in and
out (waypoints on a natural spline, the first and last ones close together). 26 static
obstacles stand around her path: 10 pillars (3 m), 10 crates (0.8-1.2 m, they hide her
legs) and 6 shelves (about 2 m, they hide her whole). Each is placed by rejection from a
seeded generator: at least 0.9 m from her path and 0.7 m from every other obstacle, so
that a camera can always pass between two of them. A cart crosses her path at t = 6.6 s,
right behind her, pushed from the south at 0.9 m/s.

Units: metres, seconds; world z up, the floor on z = 0.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

SEED = 11
ROOM = (7.0, 5.0)  # half sizes x, y (m)
WALL_HEIGHT = 3.0
#: The walker's waypoints: (t s, x m, y m).
WALK = (
    (0.0, -5.6, -3.2),
    (1.5, -5.2, -3.0),
    (4.0, -3.3, -2.0),
    (7.0, -0.6, -0.6),
    (10.0, 2.0, 0.9),
    (13.0, 4.3, 2.4),
    (15.0, 5.2, 3.0),
)
PATH_CLEAR = 0.9  # obstacle footprint to the walker's path (m)
GAP = 0.7  # between two obstacle footprints (m)
#: The cart: footprint centre at the start (x, y), size (m), speed (m/s, along +y),
#: start time and duration (s).
CART = ((-1.9, -4.2), (0.8, 1.2, 1.1), 0.9, 4.0, 9.0)


def _walk_path(n: int = 600) -> np.ndarray:
    """Points (n, 2) of the walker's path (the same natural spline as the scene's)."""
    from scipy.interpolate import CubicSpline

    w = np.asarray(WALK)
    s = CubicSpline(w[:, 0], w[:, 1:], bc_type="natural")
    return np.asarray(s(np.linspace(w[0, 0], w[-1, 0], n)))


def _footprint_distance(kind: str, c: np.ndarray, size: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Distance (n,) from points ``q`` (n, 2) to a footprint centred at ``c`` (2,)."""
    if kind == "cylinder":
        return np.maximum(np.linalg.norm(q - c, axis=1) - size[0], 0.0)
    d = np.maximum(np.abs(q - c) - size[:2] / 2.0, 0.0)
    return np.linalg.norm(d, axis=1)


def _boundary(kind: str, c: np.ndarray, size: np.ndarray) -> np.ndarray:
    """Points (m, 2) around a footprint (its corners and edge midpoints, or a ring)."""
    if kind == "cylinder":
        a = np.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
        return c + size[0] * np.stack([np.cos(a), np.sin(a)], 1)
    h = size[:2] / 2.0
    u = np.array([-1.0, 0.0, 1.0])
    g = np.array([(x, y) for x in u for y in u if (x, y) != (0.0, 0.0)])
    return c + g * h


def obstacles(rng: np.random.Generator) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
    """``(name, kind, centre (3,), size)`` of the 26 obstacles, placed by rejection."""
    path = _walk_path()
    (cx, cy), (sx, sy, _), speed, _, duration = CART
    ys = np.linspace(cy - sy / 2, cy + sy / 2 + speed * duration, 60)
    lane = np.concatenate([np.stack([np.full(60, x), ys], 1) for x in (cx - sx / 2, cx + sx / 2)])
    kinds = [("shelf", "box")] * 6 + [("crate", "box")] * 10 + [("pillar", "cylinder")] * 10
    placed: list[tuple[str, str, np.ndarray, np.ndarray]] = []
    counts: dict[str, int] = {}
    for label, kind in kinds:
        for _ in range(10000):
            if label == "pillar":
                size = np.array([rng.uniform(0.18, 0.3), 3.0])
            elif label == "crate":
                size = np.array([*rng.uniform(0.6, 1.0, 2), rng.uniform(0.8, 1.2)])
            else:
                long, deep = rng.uniform(1.6, 2.4), rng.uniform(0.4, 0.5)
                size = np.array(
                    [long, deep, rng.uniform(1.8, 2.2)]
                    if rng.uniform() < 0.5
                    else [deep, long, rng.uniform(1.8, 2.2)]
                )
            c = rng.uniform(-1.0, 1.0, 2) * (np.array(ROOM) - 0.9)
            if _footprint_distance(kind, c, size, path).min() < PATH_CLEAR:
                continue
            if _footprint_distance(kind, c, size, lane).min() < GAP:
                continue
            ok = all(
                _footprint_distance(k2, c2[:2], s2, _boundary(kind, c, size)).min() > GAP
                and _footprint_distance(kind, c, size, _boundary(k2, c2[:2], s2)).min() > GAP
                for _, k2, c2, s2 in placed
            )
            if ok:
                break
        else:  # pragma: no cover - the seed is fixed
            raise RuntimeError(f"could not place {label}")
        counts[label] = counts.get(label, 0) + 1
        height = size[-1]
        placed.append((f"{label}_{counts[label]}", kind, np.array([*c, height / 2.0]), size))
    return placed


def _f(x: float) -> str:
    return f"{round(float(x), 3):g}"


def _v(xs: np.ndarray | tuple[float, ...]) -> str:
    return "[" + ", ".join(_f(x) for x in xs) + "]"


COLOURS = {
    "pillar": "[0.7, 0.7, 0.72]",
    "crate": "[0.62, 0.45, 0.28]",
    "shelf": "[0.35, 0.42, 0.5]",
}


def scene_text() -> str:
    """The scene file's text."""
    rng = np.random.default_rng(SEED)
    obs = obstacles(rng)
    hx, hy = ROOM
    lines = [
        "# yaml-language-server: $schema=../schemas/scene.schema.json",
        "# Written by tools/clutter_room.py (do not edit; run"
        " `python tools/clutter_room.py scenes/clutter_room.yaml`).",
        "# A 14 m x 10 m room with 26 obstacles (10 pillars, 10 crates, 6 shelves) around a",
        "# walker's 12 m path, south-west to north-east, and a cart that crosses her path",
        "# right behind her at t = 6.6 s. See the generator's docstring.",
        "objects:",
        "  - name: walker",
        "    shape: {kind: cylinder, radius: 0.2, height: 1.5}",
        f"    pose: {{position: [{_f(WALK[0][1])}, {_f(WALK[0][2])}, 0.75]}}",
        "    material: {color: [0.2, 0.45, 0.8]}",
        "    anchors: {chest: [0.0, 0.0, 0.35], top: [0.0, 0.0, 0.6], bottom: [0.0, 0.0, -0.5]}",
        "    motion:",
        "      kind: waypoints",
        "      interp: smooth",
        "      points:",
    ]
    lines += [f"        - {{t: {_f(t)}, position: [{_f(x)}, {_f(y)}, 0.75]}}" for t, x, y in WALK]
    lines += [
        "  - name: walker_head",
        "    shape: {kind: sphere, radius: 0.13}",
        "    pose: {position: [0.0, 0.0, 0.88]}",
        "    attached_to: walker",
        "    material: {color: [0.95, 0.8, 0.65]}",
        "  - name: cart",
        f"    shape: {{kind: box, size: {_v(CART[1])}}}",
        f"    pose: {{position: {_v((*CART[0], CART[1][2] / 2))}}}",
        "    material: {color: [0.8, 0.25, 0.2]}",
        f"    motion: {{kind: line, direction: [0.0, 1.0, 0.0], speed: {_f(CART[2])},"
        f" start: {_f(CART[3])}, duration: {_f(CART[4])}}}",
    ]
    for name, kind, c, size in obs:
        label = name.split("_")[0]
        shape = (
            f"{{kind: cylinder, radius: {_f(size[0])}, height: {_f(size[1])}}}"
            if kind == "cylinder"
            else f"{{kind: box, size: {_v(size)}}}"
        )
        lines.append(
            f"  - {{name: {name}, shape: {shape}, pose: {{position: {_v(c)}}},"
            f" material: {{color: {COLOURS[label]}}}}}"
        )
    walls = (
        ("wall_north", (2 * hx + 0.4, 0.2, WALL_HEIGHT), (0.0, hy + 0.1)),
        ("wall_south", (2 * hx + 0.4, 0.2, WALL_HEIGHT), (0.0, -hy - 0.1)),
        ("wall_west", (0.2, 2 * hy, WALL_HEIGHT), (-hx - 0.1, 0.0)),
        ("wall_east", (0.2, 2 * hy, WALL_HEIGHT), (hx + 0.1, 0.0)),
    )
    for name, size, (x, y) in walls:
        lines.append(
            f"  - {{name: {name}, shape: {{kind: box, size: {_v(size)}}},"
            f" pose: {{position: {_v((x, y, WALL_HEIGHT / 2))}}},"
            " material: {color: [0.8, 0.78, 0.72]}}"
        )
    lines += [
        "  - name: floor",
        f"    shape: {{kind: plane, size: {_v((2 * hx, 2 * hy))}}}",
        "    pose: {position: [0.0, 0.0, 0.0]}",
        "    material: {color: [0.62, 0.55, 0.45], roughness: 0.9}",
        "lights:",
        "  - {kind: point, position: [-3.5, -2.0, 2.9], intensity: 25.0}",
        "  - {kind: point, position: [3.5, 2.0, 2.9], intensity: 25.0}",
        "  - {kind: directional, direction: [0.3, 0.6, -1.0], intensity: 2.0}",
        "ambient: [0.35, 0.35, 0.35]",
    ]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path, help="scene file to write (YAML)")
    args = ap.parse_args(argv)
    args.out.write_text(scene_text(), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
