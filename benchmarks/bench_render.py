"""Rendering benchmark: bare pyrender versus shotkit's render_frames (1 and 2 workers).

Run: ``python benchmarks/bench_render.py [--frames 150] [--rounds 3]``.

All figures come from one run, on the same camera poses at 640 x 480:

- **bare**: pyrender used directly (scene of trimesh boxes built once, one
  ``OffscreenRenderer``), per frame ``render`` + Pillow PNG encode with the same
  compress level as shotkit. The baseline.
- **ours w1 / w2**: ``render_frames(..., workers=1 | 2)``.
- Sweeps: llvmpipe rasterizer threads (``LP_NUM_THREADS``) for workers=2, worker start
  method (fork / spawn), PNG compress level (encode time and size).

The timed runs execute in forked child processes (bare, w1) or as children of this
process (w2), so this process never makes a GL context and can fork workers every
round; each figure is the median over ``--rounds`` interleaved rounds (the machine may
be busy with other work). Every timing includes the context and scene set-up, the
first frame's shader compilation and, for workers, process start-up: what a user pays.
Targets: overhead ratio ours w1 / bare <= 1.25; speed-up w1 / w2 >= 1.6. The CPU
column tells how many cores a run kept busy: ``render_frames`` with one worker already
overlaps PNG encoding (a writer thread) with llvmpipe's own rasterizer threads, so on a
2-core machine the room left for a second worker is small.

For now the trajectory is built by hand: a camera orbiting a few boxes.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import shutil
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from shotkit.geometry import se3
from shotkit.geometry.camera import PinholeCamera
from shotkit.geometry.rotations import look_at
from shotkit.render import gl
from shotkit.render.frames import PNG_COMPRESS_LEVEL, render_frames, write_png
from shotkit.render.renderer import DEFAULT_BACKGROUND
from shotkit.render.sampling import trajectory_frames
from shotkit.scene.world import BoxShape, Light, Material, SceneObject, World
from shotkit.sim.trajectory import Trajectory

WIDTH, HEIGHT = 640, 480
FPS = 30.0


# ------------------------------------------------------------------ scene and shot
def _pose(p: tuple[float, float, float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def make_world() -> World:
    """Five boxes on a ground slab, a sun and a point light."""
    colors = [(0.8, 0.3, 0.2), (0.2, 0.6, 0.8), (0.3, 0.8, 0.3), (0.8, 0.8, 0.2), (0.6, 0.3, 0.8)]
    spots = [(0.0, 0.0), (1.2, 0.4), (-1.0, 0.9), (0.5, -1.3), (-1.1, -0.8)]
    sizes = [0.8, 0.5, 0.6, 0.4, 0.7]
    objects = {
        "ground": SceneObject(
            "ground",
            BoxShape(np.array([6.0, 6.0, 0.1])),
            _pose((0, 0, -0.05)),
            Material((0.6, 0.6, 0.6, 1.0)),
        )
    }
    for i, ((x, y), s, c) in enumerate(zip(spots, sizes, colors, strict=True)):
        objects[f"box{i}"] = SceneObject(
            f"box{i}", BoxShape(np.array([s, s, s])), _pose((x, y, s / 2)), Material((*c, 1.0))
        )
    sun = look_at([2.0, -3.0, 5.0], [0.0, 0.0, 0.0]) @ np.diag([1.0, -1.0, -1.0, 1.0])
    lights = (
        Light("directional", sun, intensity=3.0),
        Light("point", _pose((-1.0, -1.0, 3.0)), intensity=8.0),
    )
    return World(objects, lights, ambient=(0.15, 0.15, 0.15))


def make_trajectory(n_frames: int, dt: float = 0.01) -> Trajectory:
    """A camera orbiting the origin at 4 m, 2 m high: one constant twist, exact steps."""
    duration = (n_frames - 1) / FPS
    n = round(duration / dt) + 1
    T0 = look_at([0.0, -4.0, 2.0], [0.0, 0.0, 0.3])
    target = np.array([0.0, 0.0, 0.3])
    w = T0[:3, :3].T @ np.array([0.0, 0.0, 2.0 * np.pi / 8.0])  # 1/8 turn per second
    c = T0[:3, :3].T @ (target - T0[:3, 3])
    twist = np.concatenate([-np.cross(w, c), w])
    T = np.empty((n, 4, 4))
    T[0] = T0
    step = se3.exp(twist * dt)
    for i in range(n - 1):
        T[i + 1] = T[i] @ step
    z = np.zeros((n, 0))
    return Trajectory(
        "orbit",
        dt,
        np.arange(n) * dt,
        T,
        z,
        z,
        z,
        np.tile(twist, (n, 1)),
        np.zeros(n),
        np.zeros(n, dtype=np.int64),
        np.zeros(n),
        (),
        {},
        {},
        np.zeros((n, 0, 2)),
        np.zeros((n, 0, 2)),
        (),
        np.zeros(6),
    )


# --------------------------------------------------------------------- the runs
def bare_pyrender(
    world: World, camera: PinholeCamera, poses: np.ndarray, out: Path, level: int
) -> None:
    """The baseline: pyrender and Pillow straight, no shotkit in the loop."""
    gl.ensure_platform()
    import pyrender
    import trimesh
    from PIL import Image

    r = pyrender.OffscreenRenderer(camera.width, camera.height)
    scene = pyrender.Scene(bg_color=[*DEFAULT_BACKGROUND, 1.0], ambient_light=list(world.ambient))
    for obj in world.objects.values():
        box = trimesh.creation.box(extents=obj.shape.extents)
        mat = pyrender.MetallicRoughnessMaterial(
            baseColorFactor=list(obj.material.color),
            metallicFactor=obj.material.metallic,
            roughnessFactor=obj.material.roughness,
        )
        scene.add(pyrender.Mesh.from_trimesh(box, material=mat, smooth=False), pose=obj.T_wo)
    for light in world.lights:
        cls = pyrender.DirectionalLight if light.kind == "directional" else pyrender.PointLight
        scene.add(cls(color=np.array(light.color), intensity=light.intensity), pose=light.T_wl)
    cam = pyrender.IntrinsicsCamera(camera.fx, camera.fy, camera.cx, camera.cy, 0.05, 500.0)
    node = scene.add(cam, pose=np.eye(4))
    flip = np.diag([1.0, -1.0, -1.0, 1.0])
    for k, T in enumerate(poses):
        scene.set_pose(node, T @ flip)
        color, _ = r.render(scene)
        Image.fromarray(color).save(out / f"frame_{k:05d}.png", format="PNG", compress_level=level)
    r.delete()


def _timed_child(fn: Callable[[], None], q: mp.Queue) -> None:
    t0 = time.perf_counter()
    fn()
    q.put(time.perf_counter() - t0)


def in_fork(fn: Callable[[], None]) -> float:
    """Seconds ``fn`` takes in a forked child (the parent makes no GL context)."""
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_timed_child, args=(fn, q))
    p.start()
    secs = q.get()
    p.join()
    if p.exitcode != 0:
        raise SystemExit(f"benchmark child failed ({p.exitcode})")
    return secs


def timed(fn: Callable[[], None]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def children_cpu() -> float:
    """CPU seconds (user + system) of the waited-for child processes so far."""
    t = os.times()
    return t.children_user + t.children_system


class _Keep:
    """No-op context manager."""

    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> None:
        return None


class LPThreads:
    """Temporarily set (or unset, with None) LP_NUM_THREADS for children."""

    def __init__(self, value: str | None) -> None:
        self.value = value

    def __enter__(self) -> None:
        self.old = os.environ.get("LP_NUM_THREADS")
        if self.value is None:
            os.environ.pop("LP_NUM_THREADS", None)
        else:
            os.environ["LP_NUM_THREADS"] = self.value

    def __exit__(self, *exc: object) -> None:
        if self.old is None:
            os.environ.pop("LP_NUM_THREADS", None)
        else:
            os.environ["LP_NUM_THREADS"] = self.old


def png_sweep(rgbs: list[np.ndarray], tmp: Path, repeat: int = 5) -> list[tuple[int, float, int]]:
    """(level, ms per encode and write, mean bytes) for levels 0-9 over a few frames."""
    out = []
    for level in range(10):
        paths = [tmp / f"png{level}_{i}.png" for i in range(len(rgbs))]

        def encode(lv: int = level, paths: list[Path] = paths) -> None:
            for path, rgb in zip(paths, rgbs, strict=True):
                write_png(path, rgb, lv)

        best = min(timed(encode) for _ in range(repeat)) / len(rgbs)
        size = sum(p.stat().st_size for p in paths) / len(rgbs)
        out.append((level, 1000.0 * best, int(size)))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=150, help="frames of the orbit")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (median)")
    ap.add_argument("--no-sweeps", action="store_true", help="only bare / w1 / w2")
    args = ap.parse_args(argv)

    gl.ensure_platform()
    import pyrender  # noqa: F401  (imported once here, shared by forked children)

    world = make_world()
    camera = PinholeCamera.from_fov(60.0, WIDTH, HEIGHT)
    traj = make_trajectory(args.frames)
    _, poses = trajectory_frames(traj.t, traj.T_wc, traj.v, FPS)
    n = poses.shape[0]
    tmp = Path(tempfile.mkdtemp(prefix="bench_render_"))
    level = PNG_COMPRESS_LEVEL
    print(
        f"{n} frames {WIDTH}x{HEIGHT}, PNG level {level}, {os.cpu_count()} CPUs, "
        f"{gl.PLATFORM_ENV}={os.environ[gl.PLATFORM_ENV]}, "
        f"LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', '(unset)')}, "
        f"load average {os.getloadavg()[0]:.2f} (other work on the machine skews timings)"
    )

    def fresh(name: str) -> Path:
        d = tmp / name
        shutil.rmtree(d, ignore_errors=True)
        d.mkdir()
        return d

    def bare(lp: str | None = None) -> Callable[[], float]:
        def run() -> float:
            d = fresh("bare")
            with LPThreads(lp) if lp is not None else _Keep():
                return in_fork(lambda: bare_pyrender(world, camera, poses, d, level))

        return run

    def ours(workers: int, method: str | None = None, lp: str | None = None) -> Callable[[], float]:
        def run() -> float:
            d = fresh(f"w{workers}" if method is None and lp is None else "sweep")
            with LPThreads(lp) if lp is not None else _Keep():
                if workers == 1:
                    return in_fork(lambda: render_frames(traj, world, camera, d, FPS))
                return timed(
                    lambda: render_frames(
                        traj, world, camera, d, FPS, workers=workers, start_method=method
                    )
                )

        return run

    runs: dict[str, Callable[[], float]] = {
        "bare": bare(),
        "ours w1": ours(1),
        "ours w2": ours(2),
    }
    if not args.no_sweeps:
        runs["bare LP=0 (serial)"] = bare("0")
        runs["ours w2 spawn"] = ours(2, "spawn")
        for lp in ("0", "1", "2"):
            runs[f"ours w2 LP={lp}"] = ours(2, lp=lp)

    secs: dict[str, list[float]] = {k: [] for k in runs}
    cpus: dict[str, list[float]] = {k: [] for k in runs}
    for r in range(args.rounds):
        for name, fn in runs.items():
            c0 = children_cpu()
            secs[name].append(fn())
            cpus[name].append(children_cpu() - c0)
        line = ", ".join(f"{k} {1000 * v[-1] / n:.1f}" for k, v in secs.items())
        print(f"round {r + 1}/{args.rounds} (ms/frame): {line}", flush=True)
    ms = {k: 1000.0 * statistics.median(v) / n for k, v in secs.items()}
    cpu_ms = {k: 1000.0 * statistics.median(v) / n for k, v in cpus.items()}

    # same bytes from every path through shotkit
    ref = sorted((tmp / "w1").glob("*.png"))
    same = len(ref) == n and all((tmp / "w2" / p.name).read_bytes() == p.read_bytes() for p in ref)

    print("\nper frame, median of rounds (includes set-up and start-up):")
    print(f"  {'':20s} {'wall ms':>8s} {'CPU ms':>8s} {'cores':>6s}")
    for k, v in ms.items():
        print(f"  {k:20s} {v:8.2f} {cpu_ms[k]:8.2f} {cpu_ms[k] / v:6.2f}")
    print(f"  (load average at the end: {os.getloadavg()[0]:.2f})")
    overhead = ms["ours w1"] / ms["bare"]
    speedup = ms["ours w1"] / ms["ours w2"]
    print(f"\noverhead ratio ours w1 / bare = {overhead:.3f}   (target <= 1.25)")
    print(f"  same in CPU time             {cpu_ms['ours w1'] / cpu_ms['bare']:.3f}")
    print(f"speed-up ours w1 / ours w2  = {speedup:.3f}   (target >= 1.6)")
    print(f"speed-up bare / ours w2     = {ms['bare'] / ms['ours w2']:.3f}")
    print(f"w1 and w2 frames byte-identical: {same}")
    if not args.no_sweeps:
        serial = ms["bare LP=0 (serial)"]
        print(f"speed-up serial bare / ours w2 = {serial / ms['ours w2']:.3f}")
        for lp in ("0", "1", "2"):
            sp = ms["ours w1"] / ms[f"ours w2 LP={lp}"]
            print(f"  w1 / w2 with LP_NUM_THREADS={lp} in the workers: {sp:.3f}")
        print(f"  w2 fork vs spawn: {ms['ours w2']:.2f} vs {ms['ours w2 spawn']:.2f} ms/frame")
        from PIL import Image

        rgbs = [np.asarray(Image.open(p).convert("RGB")) for p in ref[:: max(1, len(ref) // 5)]]
        print(f"\nPNG encode + write of a 640x480 frame (mean of {len(rgbs)} frames, best of 5):")
        for lv, t, size in png_sweep(rgbs, tmp):
            print(f"  level {lv}  {t:6.2f} ms  {size / 1024:7.1f} KiB")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
