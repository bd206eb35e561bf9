"""Cost of the film look and of the depth of field per frame, against the flat look.

Run: ``python benchmarks/bench_look.py [--shot shots/walking_dialogue.yaml]
[--size 640x480] [--frames 20] [--repeats 7]``.

One process, one shot: its frame poses (``load_shot / compile_shot / simulate`` and
``trajectory_frames``, ``--frames`` of them spread over the shot) are rendered by one
``Renderer`` per look, all made before the timing starts. Each repeat renders the same
frames with every look, the order rotating between repeats (interleaved), and each
look's figure is its time per frame (ms) over the repeats: min / median / max. The
looks:

- **flat**: ``output.look: flat``, what shotkit rendered before (no shadows, sky, grid
  or tone map; pyrender's 4x MSAA, as every colour pass);
- **film**: the default (shadows, sky, ground grid, tone map);
- **film, no shadows**: the film look without its shadow maps (what shadows cost;
  ``output.shadows: false``);
- **film + ssaa 2x**: the film look rendered at twice the size and averaged down
  (supersampling on top of the MSAA: what more anti-aliasing would cost);
- **film + dof**: the film look and the depth of field of a lens at f/2 focused on the
  shot's first object (colour and depth of one pass, then ``render.dof.defocus``);
- **dof alone**: the blur itself, on the film frames and depths rendered once.

Prints each figure, the ratio film / flat (target <= 1.5) and the machine's load
(``os.getloadavg()``) before and after; the machine may be shared, so the ratios
(same run, interleaved) mean more than the absolute times. Always exits 0.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.render.dof import FrameFocus, defocus
from shotkit.render.look import ground_grid
from shotkit.render.renderer import Renderer
from shotkit.render.sampling import trajectory_frames
from shotkit.render.style import FrameStyle, Sky, ToneMap

ROOT = Path(__file__).resolve().parent.parent
TARGET = 1.5


def _film(world, camera, shadows: bool = True) -> Renderer:  # type: ignore[no-untyped-def]
    """A Renderer of the film look, as ``output.look: film`` makes it."""
    style = FrameStyle(
        shadows=shadows, grid=ground_grid(world), tone=ToneMap(exposure=-1.0), sky=Sky()
    )
    return Renderer(world, camera, style=style, smooth_meshes=True)


def _stats(xs: list[float]) -> str:
    return f"{min(xs):7.1f} {statistics.median(xs):7.1f} {max(xs):7.1f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--shot", default=str(ROOT / "shots" / "walking_dialogue.yaml"))
    ap.add_argument("--size", default="640x480")
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    w, h = (int(x) for x in args.size.split("x"))
    load0 = os.getloadavg()

    plan = compile_shot(load_shot(args.shot))
    traj = simulate(plan)
    times, poses = trajectory_frames(traj.t, traj.T_wc, traj.v, plan.fps)
    pick = np.unique(np.linspace(0, times.size - 1, args.frames).round().astype(int))
    times, poses = times[pick], poses[pick]
    world, camera = plan.world, plan.camera.resized(w, h)
    first = next(iter(world.objects))
    focus_m = np.array(
        [
            float(np.linalg.norm(world.pose(first, t)[:3, 3] - T[:3, 3]))
            for T, t in zip(poses, times, strict=True)
        ]
    )
    focal_mm = 36.0 * camera.fy / w  # the camera as a full-frame-width lens
    focus = FrameFocus(focus_m, np.full(times.size, focal_mm), 2.0)

    flat = Renderer(world, camera, smooth_meshes=True)
    film = _film(world, camera)
    film_ns = _film(world, camera, shadows=False)
    film_ss = _film(world, camera.resized(2 * w, 2 * h))
    rgbd = [film.render_rgbd(T, float(t)) for T, t in zip(poses, times, strict=True)]

    def ssaa(T: np.ndarray, t: float) -> np.ndarray:
        big = film_ss.render(T, t).astype(np.float32)
        return big.reshape(h, 2, w, 2, 3).mean(axis=(1, 3)).round().astype(np.uint8)

    def dof(T: np.ndarray, t: float, j: int) -> np.ndarray:
        rgb, depth = film.render_rgbd(T, t)
        return defocus(rgb, depth, focus, j, camera.fy)

    looks: dict[str, Callable[[np.ndarray, float, int], object]] = {
        "flat": lambda T, t, j: flat.render(T, t),
        "film": lambda T, t, j: film.render(T, t),
        "film, no shadows": lambda T, t, j: film_ns.render(T, t),
        "film + ssaa 2x": lambda T, t, j: ssaa(T, t),
        "film + dof": dof,
        "dof alone": lambda T, t, j: defocus(*rgbd[j], focus, j, camera.fy),
    }
    names = list(looks)
    for fn in looks.values():  # warm-up: shaders compiled, caches filled
        fn(poses[0], float(times[0]), 0)
    per: dict[str, list[float]] = {n: [] for n in names}
    for rep in range(args.repeats):
        order = names[rep % len(names) :] + names[: rep % len(names)]
        for name in order:
            fn = looks[name]
            t0 = time.perf_counter()
            for j, (T, t) in enumerate(zip(poses, times, strict=True)):
                fn(T, float(t), j)
            per[name].append(1e3 * (time.perf_counter() - t0) / times.size)
    load1 = os.getloadavg()

    print(f"shot {Path(args.shot).name}, {w}x{h}, {times.size} frames x {args.repeats} repeats")
    print(
        f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f},"
        f" after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f} ({os.cpu_count()} cpus)"
    )
    print(f"{'ms per frame':<18} {'min':>7} {'median':>7} {'max':>7}   median / flat")
    base = statistics.median(per["flat"])
    for name in names:
        print(f"{name:<18} {_stats(per[name])}   {statistics.median(per[name]) / base:5.2f}x")
    ratio = statistics.median(per["film"]) / base
    verdict = "met" if ratio <= TARGET else "MISSED"
    print(f"film / flat = {ratio:.2f}x (target <= {TARGET}x: {verdict})")
    # pyrender's EGL delete terminates the display the other contexts share: the
    # first close works, the next fail; the process ends here anyway
    with contextlib.suppress(Exception):
        film.close()


if __name__ == "__main__":
    main()
