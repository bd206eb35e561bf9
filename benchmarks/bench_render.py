"""Rendering benchmark: ``shotkit render`` (1 and 2 workers) versus bare pyrender.

Run: ``python benchmarks/bench_render.py [--shot shots/positioning.yaml] [--size 640x480]
[--rounds 3] [--quick] [--no-sweeps] [--settle 30]``.

Everything comes from one run, on the same camera poses, and every timed run is a fresh
process timed wall-clock from outside, so each pays its process start, its imports and
its GL context, the way a user does:

- **shotkit w1 / w2**: ``shotkit render SHOT --out TMP --size WxH --workers 1 | 2``, the
  console script next to ``sys.executable``: start-up, imports, load, compile, simulate,
  trajectory CSV/npz, plots, frames, summary.
- **bare**: the baseline. A small script (written to a temp file, run by
  ``sys.executable``) that imports only numpy, pyrender, trimesh and Pillow, builds the
  same scene (the World's meshes from ``shotkit.render.meshes``, its materials, lights,
  ambient, background and clipping planes, saved by this process to an .npz), makes one
  ``OffscreenRenderer`` and renders + PNG-encodes (same compress level as shotkit) every
  frame pose of the shot's trajectory. The poses are computed here with
  ``load_shot / compile_shot / simulate`` and ``trajectory_frames`` and handed over as an
  .npy. No shotkit code runs in the baseline.

Runs are interleaved (the order rotates every round) and each figure is the median over
``--rounds`` (the best run is shown too). The machine may be shared: before each run
the script waits (up to ``--settle`` s) for it to be idle, and the ``others`` column gives
the cores other processes kept busy during the run (``/proc/stat`` minus the run's CPU).
CPU is the user + system time of the finished child processes (``RUSAGE_CHILDREN``,
render workers included), far less sensitive to such load than wall time; cores = CPU /
wall. The ceiling of the speed-up is ``cores x w1 wall / w2 CPU``. Targets: overhead
ratio shotkit w1 / bare <= 1.25; speed-up shotkit w1 / w2 >= 1.6.

Sweeps (``--no-sweeps`` skips them): llvmpipe rasterizer threads (``LP_NUM_THREADS``),
shotkit with ``--no-plots`` / ``--no-frames`` (where the time goes), the bare script
stopped after one frame (its fixed cost), and the PNG compress level (encode time, size).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.render.meshes import shape_mesh
from shotkit.render.renderer import DEFAULT_BACKGROUND, DEFAULT_ZFAR, DEFAULT_ZNEAR
from shotkit.render.sampling import trajectory_frames
from shotkit.scene.world import World
from shotkit.sinks.frames import PNG_COMPRESS_LEVEL, write_png

ROOT = Path(__file__).resolve().parent.parent
PLATFORM_ENV = "PYOPENGL_PLATFORM"
OVERHEAD_TARGET = 1.25
SPEEDUP_TARGET = 1.6

# ------------------------------------------------------------------ the baseline
#: The bare pyrender script: argv = scene.npz poses.npy out_dir max_frames level.
#: Prints one JSON line of its own phase timings (seconds).
BARE_SCRIPT = r"""
import time
t_start = time.perf_counter()
import json, os, sys
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
import numpy as np
import pyrender
import trimesh
from PIL import Image
t_imported = time.perf_counter()

scene_file, poses_file, out_dir, max_frames, level = sys.argv[1:6]
d = np.load(scene_file)
poses = np.load(poses_file)[: int(max_frames)]
level = int(level)
fx, fy, cx, cy, width, height, znear, zfar = d["camera"]

r = pyrender.OffscreenRenderer(int(width), int(height))
scene = pyrender.Scene(bg_color=[*d["background"], 1.0], ambient_light=list(d["ambient"]))
nodes = []
for i in range(int(d["n_objects"])):
    normals = d[f"o{i}_normals"] if f"o{i}_normals" in d else None
    tm = trimesh.Trimesh(
        vertices=d[f"o{i}_vertices"], faces=d[f"o{i}_faces"], vertex_normals=normals,
        process=False,
    )
    color = [float(c) for c in d[f"o{i}_color"]]
    metallic, roughness = d[f"o{i}_mr"]
    mat = pyrender.MetallicRoughnessMaterial(
        baseColorFactor=color, metallicFactor=float(metallic), roughnessFactor=float(roughness),
        alphaMode="BLEND" if color[3] < 1.0 else "OPAQUE",
    )
    mesh = pyrender.Mesh.from_trimesh(tm, material=mat, smooth=normals is not None)
    nodes.append(scene.add(mesh, pose=d[f"o{i}_pose"]))
for kind, color, (intensity, inner, outer), pose in zip(
    d["light_kind"], d["light_color"], d["light_params"], d["light_pose"]
):
    if kind == 0:
        light = pyrender.PointLight(color=color, intensity=intensity)
    elif kind == 1:
        light = pyrender.DirectionalLight(color=color, intensity=intensity)
    else:
        light = pyrender.SpotLight(
            color=color, intensity=intensity, innerConeAngle=inner, outerConeAngle=outer
        )
    scene.add(light, pose=pose)
cam = scene.add(pyrender.IntrinsicsCamera(fx, fy, cx, cy, znear, zfar), pose=np.eye(4))
moving = [nodes[int(i)] for i in d["moving"]]
moving_poses = d["moving_poses"]
flip = np.diag([1.0, -1.0, -1.0, 1.0])  # CV camera frame -> OpenGL camera frame
t_setup = time.perf_counter()

t_render = t_encode = t_first = 0.0
for k, T in enumerate(poses):
    t0 = time.perf_counter()
    scene.set_pose(cam, T @ flip)
    for node, P in zip(moving, moving_poses[k]):
        scene.set_pose(node, P)
    color, _ = r.render(scene)
    t1 = time.perf_counter()
    Image.fromarray(color).save(
        os.path.join(out_dir, f"frame_{k:05d}.png"), format="PNG", compress_level=level
    )
    t2 = time.perf_counter()
    if k == 0:
        t_first = t1 - t0
    t_render += t1 - t0
    t_encode += t2 - t1
r.delete()
t_end = time.perf_counter()
print(json.dumps({
    "imports": t_imported - t_start, "setup": t_setup - t_imported, "first": t_first,
    "render": t_render, "encode": t_encode, "frames": len(poses), "total": t_end - t_start,
}))
"""

_LIGHT_KIND = {"point": 0, "directional": 1, "spot": 2}


def save_scene(world: World, camera: PinholeCamera, frame_times: np.ndarray, path: Path) -> None:
    """Everything the bare script needs to build the scene shotkit renders, as an .npz.

    Same meshes (``shape_mesh``), materials, lights, ambient, background and clipping
    planes as ``shotkit.render.gl.build_scene``; the poses of moving objects per frame.
    """
    data: dict[str, np.ndarray] = {
        "camera": np.array(
            [
                camera.fx,
                camera.fy,
                camera.cx,
                camera.cy,
                camera.width,
                camera.height,
                DEFAULT_ZNEAR,
                DEFAULT_ZFAR,
            ],
            dtype=np.float64,
        ),
        "background": np.array(DEFAULT_BACKGROUND, dtype=np.float64),
        "ambient": np.array(world.ambient, dtype=np.float64),
    }
    moving: list[int] = []
    moving_names: list[str] = []
    i = 0
    for name, obj in world.objects.items():
        if not obj.visible:
            continue
        m = shape_mesh(obj.shape)
        data[f"o{i}_vertices"] = m.vertices
        data[f"o{i}_faces"] = m.faces
        if m.normals is not None:
            data[f"o{i}_normals"] = m.normals
        data[f"o{i}_color"] = np.array(obj.material.color, dtype=np.float64)
        data[f"o{i}_mr"] = np.array([obj.material.metallic, obj.material.roughness])
        data[f"o{i}_pose"] = np.asarray(world.pose(name, 0.0), dtype=np.float64)
        if world.is_moving(name):
            moving.append(i)
            moving_names.append(name)
        i += 1
    data["n_objects"] = np.array(i)
    data["moving"] = np.array(moving, dtype=np.int64)
    data["moving_poses"] = np.array(
        [[world.pose(name, float(t)) for name in moving_names] for t in frame_times]
    ).reshape(len(frame_times), len(moving_names), 4, 4)
    lights = world.lights
    data["light_kind"] = np.array([_LIGHT_KIND[li.kind] for li in lights], dtype=np.int64)
    data["light_color"] = np.array([li.color for li in lights], dtype=np.float64).reshape(-1, 3)
    data["light_params"] = np.array(
        [[li.intensity, li.inner_cone, li.outer_cone] for li in lights], dtype=np.float64
    ).reshape(-1, 3)
    data["light_pose"] = np.array([li.T_wl for li in lights], dtype=np.float64).reshape(-1, 4, 4)
    np.savez(path, **data)


# --------------------------------------------------------------------- the runs
@dataclass
class Run:
    """One benchmarked command: argv, extra environment, output folder to clear."""

    argv: list[str]
    out: Path
    env: dict[str, str] = field(default_factory=dict)
    frames: int = 0  # frames it renders (for the per-frame column)
    secs: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    info: list[dict[str, float]] = field(default_factory=list)
    others: list[float] = field(default_factory=list)  # cores busy with other work
    bare: bool = False  # the bare script writes into an existing folder


def children_cpu() -> float:
    """CPU seconds (user + system) of all waited-for descendants so far."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def machine_busy() -> float:
    """CPU seconds the whole machine has been busy (``/proc/stat``; NaN elsewhere)."""
    try:
        with open("/proc/stat") as f:
            fields = [int(x) for x in f.readline().split()[1:]]
    except (OSError, ValueError):
        return float("nan")
    user, nice, system, _idle, _iowait, irq, softirq, steal = (fields + [0] * 8)[:8]
    return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")


def wait_idle(max_wait: float, threshold: float = 0.15, sample: float = 0.5) -> float:
    """Wait (at most ``max_wait`` s) until other work keeps < ``threshold`` cores busy.

    Returns the seconds waited. The machine may be shared; this only lowers the odds
    that a run overlaps someone else's, the ``others`` column tells what happened.
    """
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < max_wait:
        b0 = machine_busy()
        time.sleep(sample)
        busy = (machine_busy() - b0) / sample
        if not busy >= threshold:  # NaN (no /proc/stat): do not wait
            break
    return time.perf_counter() - t0


def execute(run: Run) -> None:
    """Run once from a clean output folder; record wall and CPU seconds."""
    shutil.rmtree(run.out, ignore_errors=True)
    if run.bare:
        run.out.mkdir(parents=True)
    env = {**os.environ, **run.env}
    c0, m0 = children_cpu(), machine_busy()
    t0 = time.perf_counter()
    res = subprocess.run(run.argv, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    cpu = children_cpu() - c0
    run.others.append(max(0.0, machine_busy() - m0 - cpu) / wall)
    if res.returncode != 0:
        sys.stderr.write(res.stdout + res.stderr)
        raise SystemExit(f"benchmark run failed ({res.returncode}): {' '.join(run.argv)}")
    run.secs.append(wall)
    run.cpu.append(cpu)
    if res.stdout.startswith("{"):
        run.info.append(json.loads(res.stdout))


def med(xs: list[float]) -> float:
    return statistics.median(xs)


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def same_frames(a: Path, b: Path, n: int) -> bool:
    pa = sorted(a.glob("frame_*.png"))
    return len(pa) == n and all(
        (b / p.name).is_file() and (b / p.name).read_bytes() == p.read_bytes() for p in pa
    )


def png_sweep(rgbs: list[np.ndarray], tmp: Path, repeat: int = 3) -> list[tuple[int, float, int]]:
    """(level, ms per encode + write, mean bytes) for PNG levels 0-9 over a few frames."""
    out = []
    for level in range(10):
        paths = [tmp / f"png{level}_{i}.png" for i in range(len(rgbs))]
        best = float("inf")
        for _ in range(repeat):
            t0 = time.perf_counter()
            for p, rgb in zip(paths, rgbs, strict=True):
                write_png(p, rgb, level)
            best = min(best, time.perf_counter() - t0)
        size = sum(p.stat().st_size for p in paths) / len(rgbs)
        out.append((level, 1000.0 * best / len(rgbs), int(size)))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("--shot", type=Path, default=ROOT / "shots" / "positioning.yaml")
    ap.add_argument("--size", default="640x480", help="frame size WIDTHxHEIGHT")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds (median)")
    ap.add_argument("--quick", action="store_true", help="one round")
    ap.add_argument("--no-sweeps", action="store_true", help="only bare / w1 / w2")
    ap.add_argument(
        "--settle",
        type=float,
        default=30.0,
        help="before each run, wait up to this many seconds for the machine to be idle",
    )
    args = ap.parse_args(argv)
    rounds = 1 if args.quick else max(1, args.rounds)
    width, height = (int(x) for x in args.size.lower().split("x"))
    level = PNG_COMPRESS_LEVEL

    cli = Path(sys.executable).parent / "shotkit"
    if not cli.is_file():
        found = shutil.which("shotkit")
        if found is None:
            raise SystemExit("no shotkit console script next to sys.executable nor on PATH")
        cli = Path(found)

    # --- the frame poses, as shotkit computes them (timed: part of every shotkit run)
    t0 = time.perf_counter()
    shot = load_shot(args.shot)
    t1 = time.perf_counter()
    plan = compile_shot(shot)
    t2 = time.perf_counter()
    traj = simulate(plan)
    t3 = time.perf_counter()
    times, poses = trajectory_frames(traj.t, traj.T_wc, traj.v, plan.fps)
    t4 = time.perf_counter()
    n = poses.shape[0]
    camera = plan.camera.scaled(width, height)

    tmp = Path(tempfile.mkdtemp(prefix="bench_render_"))
    script = tmp / "bare_pyrender.py"
    script.write_text(BARE_SCRIPT)
    scene_npz, poses_npy = tmp / "scene.npz", tmp / "poses.npy"
    save_scene(plan.world, camera, times, scene_npz)
    np.save(poses_npy, poses)

    def bare(name: str, frames: int = n, env: dict[str, str] | None = None) -> Run:
        out = tmp / name
        argv = [sys.executable, str(script), str(scene_npz), str(poses_npy), str(out)]
        return Run([*argv, str(frames), str(level)], out, env or {}, frames, bare=True)

    def ours(name: str, *flags: str, env: dict[str, str] | None = None) -> Run:
        out = tmp / name
        argv = [str(cli), "render", str(args.shot), "--out", str(out), "--size", args.size]
        frames = 0 if "--no-frames" in flags else n
        return Run([*argv, *flags], out, env or {}, frames)

    runs: dict[str, Run] = {
        "bare pyrender": bare("bare"),
        "shotkit w1": ours("w1", "--workers", "1"),
        "shotkit w2": ours("w2", "--workers", "2"),
    }
    if not args.no_sweeps:
        runs |= {
            "bare LP=0 (serial raster)": bare("bare_lp0", env={"LP_NUM_THREADS": "0"}),
            "bare, 1st frame only": bare("bare_1", frames=1),
            "shotkit w1 --no-plots": ours("w1np", "--workers", "1", "--no-plots"),
            "shotkit w2 --no-plots": ours("w2np", "--workers", "2", "--no-plots"),
            "shotkit w2 LP=2": ours("w2lp2", "--workers", "2", env={"LP_NUM_THREADS": "2"}),
            "shotkit --no-frames": ours("nf", "--no-frames"),
            "shotkit --no-frames --no-plots": ours("nfnp", "--no-frames", "--no-plots"),
        }

    lp = os.environ.get("LP_NUM_THREADS", "(unset)")
    print(
        f"shot {args.shot.relative_to(ROOT) if args.shot.is_relative_to(ROOT) else args.shot}: "
        f"{len(traj.t)} steps, {n} frames at {plan.fps:g} fps, {width}x{height}, "
        f"PNG level {level}\n"
        f"{os.cpu_count()} CPUs, {PLATFORM_ENV}={os.environ.get(PLATFORM_ENV, '(unset: egl)')}, "
        f"LP_NUM_THREADS={lp}, {rounds} round(s), "
        f"load average {os.getloadavg()[0]:.2f} at the start"
    )
    print(
        f"in this process: load {1000 * (t1 - t0):.0f} ms, compile {1000 * (t2 - t1):.0f} ms, "
        f"simulate {1000 * (t3 - t2):.0f} ms, frame poses {1000 * (t4 - t3):.0f} ms",
        flush=True,
    )

    # warm the page cache (imports of both sides), untimed
    subprocess.run(
        [sys.executable, "-c", "import pyrender, trimesh, PIL.Image, matplotlib, shotkit.cli"],
        env={**os.environ, PLATFORM_ENV: os.environ.get(PLATFORM_ENV, "egl")},
        capture_output=True,
        check=False,
    )

    names = list(runs)
    waited = 0.0
    for r in range(rounds):
        k = r % len(names)
        for name in names[k:] + names[:k]:
            waited += wait_idle(args.settle)
            execute(runs[name])
        main3 = ", ".join(f"{k} {runs[k].secs[-1]:.2f} s" for k in names[:3])
        print(f"round {r + 1}/{rounds}: {main3}", flush=True)
    load_end = os.getloadavg()[0]

    bare_run, w1, w2 = runs["bare pyrender"], runs["shotkit w1"], runs["shotkit w2"]
    ok_bare = same_frames(bare_run.out, w1.out / "frames", n)
    ok_w2 = same_frames(w1.out / "frames", w2.out / "frames", n)

    # --- the table
    print(
        f"\n| run ({n} frames, {width}x{height}, median of {rounds}) | wall s | ms/frame "
        "| best s | CPU s | cores busy | others |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, run in runs.items():
        wall, cpu = med(run.secs), med(run.cpu)
        per = f"{1000 * wall / run.frames:.1f}" if run.frames > 1 else "-"
        print(
            f"| {name} | {wall:.2f} | {per} | {min(run.secs):.2f} | {cpu:.2f} "
            f"| {cpu / wall:.2f} | {med(run.others):.2f} |"
        )
    overhead = med(w1.secs) / med(bare_run.secs)
    speedup = med(w1.secs) / med(w2.secs)
    print(
        f"\n- overhead ratio shotkit w1 / bare = **{overhead:.2f}** "
        f"(target <= {OVERHEAD_TARGET}): {verdict(overhead <= OVERHEAD_TARGET)}"
    )
    print(
        f"- speed-up shotkit w1 / w2 = **{speedup:.2f}** "
        f"(target >= {SPEEDUP_TARGET}): {verdict(speedup >= SPEEDUP_TARGET)}"
    )
    cpus = os.cpu_count() or 1
    print(
        f"  ceiling here: {cpus} cores x best w1 wall / w2 CPU = "
        f"{cpus * min(w1.secs) / med(w2.cpu):.2f} (w2 keeping every core busy); "
        f"best w1 / best w2 = {min(w1.secs) / min(w2.secs):.2f}"
    )
    print(f"- CPU ratio shotkit w1 / bare = {med(w1.cpu) / med(bare_run.cpu):.2f}")
    print(f"- frames byte-identical: bare = shotkit w1: {ok_bare}; w1 = w2: {ok_w2}")
    print(
        f"- load average {load_end:.2f} at the end; waited {waited:.0f} s in all for an idle"
        " machine before runs; 'others': cores busy with processes not of the run"
        " (/proc/stat minus the run's CPU), median; above ~0.1 they skew times"
    )

    info = bare_run.info
    if info:
        f = {k: med([d[k] for d in info]) for k in info[0]}
        print(
            f"- inside bare (median s): imports {f['imports']:.2f}, context + scene "
            f"{f['setup']:.2f}, first frame {f['first']:.2f}, render {f['render']:.2f} "
            f"({1000 * f['render'] / n:.1f} ms/frame), PNG encode {f['encode']:.2f} "
            f"({1000 * f['encode'] / n:.1f} ms/frame); process start and exit "
            f"{med(bare_run.secs) - f['total']:.2f}"
        )
    if not args.no_sweeps:

        def sp(a: str, b: str) -> float:
            return med(runs[a].secs) / med(runs[b].secs)

        frames_only = med(runs["shotkit w1 --no-plots"].secs) - med(
            runs["shotkit --no-frames --no-plots"].secs
        )
        print(
            f"- shotkit without frames: {med(runs['shotkit --no-frames'].secs):.2f} s "
            f"({med(runs['shotkit --no-frames --no-plots'].secs):.2f} s without plots too); "
            f"the frames of w1 add {frames_only:.2f} s "
            f"({1000 * frames_only / n:.1f} ms/frame)"
        )
        print(
            f"- speed-up w1 / w2 with --no-plots: "
            f"{sp('shotkit w1 --no-plots', 'shotkit w2 --no-plots'):.2f}; "
            f"w1 / (w2 LP=2): {sp('shotkit w1', 'shotkit w2 LP=2'):.2f}; "
            f"bare serial raster / bare: {sp('bare LP=0 (serial raster)', 'bare pyrender'):.2f}"
        )
        from PIL import Image

        ref = sorted((w1.out / "frames").glob("frame_*.png"))
        rgbs = [np.asarray(Image.open(p).convert("RGB")) for p in ref[:: max(1, len(ref) // 5)]]
        print(
            f"\nPNG encode + write of one {width}x{height} frame ({len(rgbs)} frames, best of 3):"
        )
        print("| level | ms | KiB |\n|---:|---:|---:|")
        for lv, ms, size in png_sweep(rgbs, tmp):
            mark = " (shotkit)" if lv == level else ""
            print(f"| {lv}{mark} | {ms:.2f} | {size / 1024:.1f} |")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
