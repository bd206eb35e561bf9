"""Load time of glTF scenes against their node count (issue 15, items 3-4).

    python benchmarks/bench_gltf.py [200 10000 ...]

Writes a GLB of N nodes (a tenth of them empties, the meshes shared, one animated node
per hundred) with ``tools/gltf_layout.py``'s writer and times ``load_scene`` +
``build_world`` on it, best of three. Prints figures; asserts nothing.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

from gltf_layout import GlbWriter, box_mesh  # noqa: E402

from shotkit.compile.world import build_world  # noqa: E402
from shotkit.shotfile.load import load_scene  # noqa: E402


def write(n: int, folder: Path) -> Path:
    w = GlbWriter()
    cube = w.mesh(*box_mesh((0.5, 0.5, 0.5)))
    side = int(np.ceil(np.sqrt(n / 10)))
    made, anim = 0, []
    for g in range(n // 10):
        group = w.node(f"Group.{g}", translation=[2.0 * (g % side), 0.0, 2.0 * (g // side)])
        made += 1
        for k in range(9):
            if made >= n:
                break
            node = w.node(f"Item.{g}.{k}", group, mesh=cube, translation=[0.0, 0.6 * k, 0.0])
            made += 1
            if made % 100 == 0:
                anim.append(
                    (
                        node,
                        "translation",
                        np.array([0.0, 1.0]),
                        np.array([[0, 0.6 * k, 0], [1, 0.6 * k, 0]]),
                        "LINEAR",
                    )
                )
    if anim:
        w.animation("Move", anim)
    path = folder / f"n{n}.glb"
    w.save(path)
    (folder / f"n{n}.yaml").write_text(f"gltf: {{path: {path.name}}}\n", encoding="utf-8")
    return folder / f"n{n}.yaml"


def main(argv: list[str]) -> None:
    sizes = [int(a) for a in argv] or [200, 10_000]
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            scene_file = write(n, Path(tmp))
            best = np.inf
            for _ in range(3):
                t0 = time.perf_counter()
                scene, _, meshes = load_scene(scene_file)
                world = build_world(scene, meshes)
                best = min(best, time.perf_counter() - t0)
            print(
                f"{n:>7} nodes: {len(world.objects):>6} objects, load + build {best * 1e3:8.1f} ms"
                f" ({best / n * 1e6:.0f} us a node)"
            )


if __name__ == "__main__":
    main(sys.argv[1:])
