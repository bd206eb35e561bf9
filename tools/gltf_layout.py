"""Write ``scenes/warehouse.glb``: a production-like glTF layout for ``shots/warehouse.yaml``.

    python tools/gltf_layout.py scenes/warehouse.glb

A warehouse as a DCC tool exports it, in glTF's own frame (y up, metres; shotkit reads
``(x, y, z)`` as its ``(x, -z, y)``): a floor, four walls under a ``Walls`` empty, six
aisles (empties ``Aisle.0`` to ``Aisle.5``, the last turned 20 degrees) of four shelves
each (meshes, children of their aisle) holding six crates each (meshes, children of their
shelf) and a ``Label`` empty (an anchor of its shelf); a forklift driving down the middle
aisle (a LINEAR translation animation) with its ``Fork`` (a child mesh), a ``Seat``
empty (an anchor) and a ``Beacon`` empty bobbing up and down in STEPs (an empty moving in
its object: it becomes a marker object); a turntable (an empty turning about y, LINEAR
rotation) carrying a ``Display`` mesh round a circle. 210 nodes.

:class:`GlbWriter` is the small pygltflib writer the tests use for their own files.
Deterministic: the same bytes every run (``tests/tools/test_gltf_layout.py``).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pygltflib as g

#: Unit cube corners (8, 3) and its 12 triangles, counter-clockwise from outside.
_CORNERS = np.array(
    [[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)], dtype=np.float32
)
_QUADS = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
_FACES = np.array(
    [(a, b, c) for a, b, c, d in _QUADS] + [(a, c, d) for a, b, c, d in _QUADS], dtype=np.uint32
)


def box_mesh(size: tuple[float, float, float], centre: tuple[float, float, float] = (0, 0, 0)):
    """Vertices (8, 3) float32 and faces (12, 3) uint32 of a box (glTF frame)."""
    V = _CORNERS * np.asarray(size, dtype=np.float32) + np.asarray(centre, dtype=np.float32)
    return V.astype(np.float32), _FACES.copy()


@dataclass
class GlbWriter:
    """Nodes, meshes and animations into one GLB (one buffer, tightly packed)."""

    # the generator named, not pygltflib's default (its version would change the bytes)
    gltf: g.GLTF2 = field(
        default_factory=lambda: g.GLTF2(
            asset=g.Asset(version="2.0", generator="shotkit tools/gltf_layout.py")
        )
    )
    blob: bytearray = field(default_factory=bytearray)
    roots: list[int] = field(default_factory=list)

    def _view(self, data: bytes, target: int | None = None) -> int:
        while len(self.blob) % 4:
            self.blob.append(0)
        view = g.BufferView(buffer=0, byteOffset=len(self.blob), byteLength=len(data))
        if target is not None:
            view.target = target
        self.blob.extend(data)
        self.gltf.bufferViews.append(view)
        return len(self.gltf.bufferViews) - 1

    def accessor(self, a: np.ndarray, kind: str, target: int | None = None) -> int:
        ctype = g.FLOAT if a.dtype == np.float32 else g.UNSIGNED_INT
        view = self._view(np.ascontiguousarray(a).tobytes(), target)
        acc = g.Accessor(bufferView=view, componentType=ctype, count=int(a.shape[0]), type=kind)
        if kind == "VEC3" and ctype == g.FLOAT:
            acc.min = [float(v) for v in a.min(0)]
            acc.max = [float(v) for v in a.max(0)]
        if kind == "SCALAR" and ctype == g.FLOAT:
            acc.min, acc.max = [float(a.min())], [float(a.max())]
        self.gltf.accessors.append(acc)
        return len(self.gltf.accessors) - 1

    def material(self, color: tuple[float, float, float], roughness: float = 0.7) -> int:
        self.gltf.materials.append(
            g.Material(
                pbrMetallicRoughness=g.PbrMetallicRoughness(
                    baseColorFactor=[*color, 1.0], metallicFactor=0.0, roughnessFactor=roughness
                ),
                alphaCutoff=None,  # pygltflib < 1.16.2 writes its 0.5 default: other bytes
            )
        )
        return len(self.gltf.materials) - 1

    def mesh(self, V: np.ndarray, F: np.ndarray, material: int | None = None) -> int:
        pos = self.accessor(np.asarray(V, dtype=np.float32), "VEC3", g.ARRAY_BUFFER)
        idx = self.accessor(
            np.asarray(F, dtype=np.uint32).reshape(-1), "SCALAR", g.ELEMENT_ARRAY_BUFFER
        )
        prim = g.Primitive(attributes=g.Attributes(POSITION=pos), indices=idx, material=material)
        self.gltf.meshes.append(g.Mesh(primitives=[prim]))
        return len(self.gltf.meshes) - 1

    def node(self, name: str | None, parent: int | None = None, **kw: Any) -> int:
        """A node (``mesh``, ``translation``, ``rotation`` x-y-z-w, ``scale``, ``matrix``
        column-major), a root when ``parent`` is None."""
        self.gltf.nodes.append(g.Node(name=name, **kw))
        i = len(self.gltf.nodes) - 1
        if parent is None:
            self.roots.append(i)
        else:
            self.gltf.nodes[parent].children.append(i)
        return i

    def animation(
        self, name: str, channels: list[tuple[int, str, np.ndarray, np.ndarray, str]]
    ) -> None:
        """Channels ``(node, path, times (k,), values (k, 3|4), interpolation)``."""
        anim = g.Animation(name=name)
        for node, path, times, values, interp in channels:
            s_in = self.accessor(np.asarray(times, dtype=np.float32), "SCALAR")
            kind = "VEC4" if path == "rotation" else "VEC3"
            s_out = self.accessor(np.asarray(values, dtype=np.float32), kind)
            anim.samplers.append(g.AnimationSampler(input=s_in, output=s_out, interpolation=interp))
            anim.channels.append(
                g.AnimationChannel(
                    sampler=len(anim.samplers) - 1,
                    target=g.AnimationChannelTarget(node=node, path=path),
                )
            )
        self.gltf.animations.append(anim)

    def glb(self) -> bytes:
        """The GLB file's bytes."""
        self.gltf.scenes = [g.Scene(nodes=list(self.roots))]
        self.gltf.scene = 0
        self.gltf.buffers = [g.Buffer(byteLength=len(self.blob))]
        self.gltf.set_binary_blob(bytes(self.blob))
        return b"".join(self.gltf.save_to_bytes())

    def save(self, path: str | Path) -> None:
        Path(path).write_bytes(self.glb())


def quat_y(deg: float) -> list[float]:
    """Quaternion x-y-z-w of a rotation of ``deg`` degrees about glTF's y (shotkit's z)."""
    a = math.radians(deg) / 2.0
    return [0.0, math.sin(a), 0.0, math.cos(a)]


#: The forklift's keys: times (s) and positions (glTF frame) of its LINEAR translation.
FORKLIFT_TIMES = (0.0, 4.0, 6.0, 10.0)
FORKLIFT_KEYS = ((-8.0, 0.5, 1.0), (0.0, 0.5, 1.0), (2.0, 0.5, 3.0), (8.0, 0.5, 3.0))
#: The turntable: its centre (glTF frame), turns per second and the Display's offset.
TURNTABLE = (10.0, 0.0, -6.0)
TURN_DEG_PER_S = 36.0
DISPLAY_OFFSET = (1.5, 0.6, 0.0)


def layout() -> GlbWriter:
    """The warehouse (see the module's docstring)."""
    w = GlbWriter()
    grey, wall, shelf_c, crate_c = (
        w.material((0.55, 0.55, 0.52), 0.9),
        w.material((0.8, 0.78, 0.72)),
        w.material((0.3, 0.4, 0.6)),
        w.material((0.72, 0.55, 0.32)),
    )
    w.node("Floor", mesh=w.mesh(*box_mesh((30.0, 0.1, 20.0)), grey), translation=[0, -0.05, 0])
    walls = w.node("Walls")
    wall_x = w.mesh(*box_mesh((30.0, 3.0, 0.2)), wall)
    wall_z = w.mesh(*box_mesh((0.2, 3.0, 20.0)), wall)
    for name, mesh, t in (
        ("Wall.N", wall_x, [0.0, 1.5, -10.0]),
        ("Wall.S", wall_x, [0.0, 1.5, 10.0]),
        ("Wall.E", wall_z, [15.0, 1.5, 0.0]),
        ("Wall.W", wall_z, [-15.0, 1.5, 0.0]),
    ):
        w.node(name, walls, mesh=mesh, translation=t)
    shelf = w.mesh(*box_mesh((2.0, 2.0, 0.6), (0.0, 1.0, 0.0)), shelf_c)  # origin on the floor
    crate = w.mesh(*box_mesh((0.4, 0.35, 0.4)), crate_c)
    for a in range(6):
        x = -10.0 + 3.5 * a
        aisle = w.node(
            f"Aisle.{a}",
            translation=[x, 0.0, -4.0],
            **({"rotation": quat_y(20.0)} if a == 5 else {}),
        )
        for s in range(4):
            sh = w.node(f"Shelf.{a}.{s}", aisle, mesh=shelf, translation=[0.0, 0.0, -2.2 * s])
            for c in range(6):
                kw: dict[str, Any] = {
                    "mesh": crate,
                    "translation": [-0.6 + 0.6 * (c % 3), 0.2 + 1.0 * (c // 3) + 0.175, 0.55],
                }
                if c == 5:
                    kw["scale"] = [1.0, 1.0, 1.2]
                w.node(f"Crate.{a}.{s}.{c}", sh, **kw)
            w.node(f"Label.{a}.{s}", sh, translation=[0.0, 1.8, 0.31])
    body = w.mesh(*box_mesh((1.2, 1.0, 2.0)), w.material((0.9, 0.7, 0.1), 0.5))
    forklift = w.node("Forklift", mesh=body, translation=list(FORKLIFT_KEYS[0]))
    w.node("Fork", forklift, mesh=w.mesh(*box_mesh((1.0, 0.08, 1.0))), translation=[0, -0.4, 1.5])
    w.node("Seat", forklift, translation=[0.0, 0.7, -0.3])
    beacon = w.node("Beacon", forklift, translation=[0.0, 1.2, 0.0])
    table = w.node("Turntable", translation=list(TURNTABLE))
    w.node(
        "Display",
        table,
        mesh=w.mesh(*box_mesh((0.5, 1.2, 0.5)), w.material((0.8, 0.2, 0.25), 0.4)),
        translation=list(DISPLAY_OFFSET),
    )
    w.animation(
        "Drive",
        [
            (forklift, "translation", np.array(FORKLIFT_TIMES), np.array(FORKLIFT_KEYS), "LINEAR"),
            (
                beacon,
                "translation",
                np.array([0.0, 1.0, 2.0, 3.0]),
                np.array([[0, 1.2, 0], [0, 1.4, 0], [0, 1.2, 0], [0, 1.4, 0]]),
                "STEP",
            ),
        ],
    )
    turn_t = np.linspace(0.0, 10.0, 11)
    w.animation(
        "Turn",
        [
            (
                table,
                "rotation",
                turn_t,
                np.array([quat_y(TURN_DEG_PER_S * t) for t in turn_t]),
                "LINEAR",
            )
        ],
    )
    return w


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    layout().save(argv[0])
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
