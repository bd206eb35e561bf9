"""Video benchmark: ``shotkit render`` with the MP4 sink against PNG frames, end to end.

Run: ``python benchmarks/bench_video.py [--shot shots/positioning.yaml] [--size 640x480]
[--rounds 3] [--quick]``. Needs the ``video`` extra (``imageio-ffmpeg``).

Each timed run is a fresh ``shotkit render SHOT --size WxH --no-plots -q --out TMP``
process (start-up, imports, simulation, CSV/npz, frames, summary), timed wall-clock
from outside, in three variants:

- **png**: the PNG frames (``frames/``), the default;
- **mp4**: ``--video mp4 --no-frames``: the frames rendered for the video only;
- **png+mp4**: ``--video mp4``: both, from one rendering pass.

The variants are interleaved (the order rotates every round); each figure is the median
wall time over ``--rounds``, with the best. Printed: wall times, the ratios to **png**,
and the bytes written (PNG frames, MP4). Nothing is asserted: the machine may be shared,
and the script always exits 0.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VARIANTS: dict[str, list[str]] = {
    "png": [],
    "mp4": ["--video", "mp4", "--no-frames", "--no-contact-sheet"],
    "png+mp4": ["--video", "mp4", "--no-contact-sheet"],
}


def _shotkit() -> str:
    """The console script next to this interpreter."""
    exe = Path(sys.executable).with_name("shotkit")
    return str(exe) if exe.exists() else "shotkit"


def run_once(shot: Path, size: str, extra: list[str], out: Path) -> float:
    """Wall time (s) of one fresh ``shotkit render`` process."""
    cmd = [_shotkit(), "render", str(shot), "--size", size, "--no-plots", "-q", "--force"]
    cmd += ["--out", str(out), *extra]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    return time.perf_counter() - t0


def sizes(out: Path) -> tuple[int, int]:
    """Bytes of the PNG frames and of the MP4 in an output folder."""
    frames = out / "frames"
    png = sum(p.stat().st_size for p in frames.iterdir()) if frames.is_dir() else 0
    mp4 = out / "video.mp4"
    return png, mp4.stat().st_size if mp4.exists() else 0


def main(argv: list[str] | None = None) -> int:
    """Parse the options, run the variants interleaved, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shot", type=Path, default=ROOT / "shots" / "positioning.yaml")
    ap.add_argument("--size", default="640x480")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="one round")
    args = ap.parse_args(argv)
    rounds = 1 if args.quick else max(1, args.rounds)
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        print("bench_video: needs the video extra: pip install -e '.[video]'")
        return 0
    names = list(VARIANTS)
    walls: dict[str, list[float]] = {n: [] for n in names}
    written: dict[str, tuple[int, int]] = {}
    tmp = Path(tempfile.mkdtemp(prefix="bench_video-"))
    try:
        for r in range(rounds):
            order = names[r % len(names) :] + names[: r % len(names)]
            for n in order:
                out = tmp / n
                walls[n].append(run_once(args.shot, args.size, VARIANTS[n], out))
                written[n] = sizes(out)
                print(f"round {r + 1}/{rounds} {n:8s} {walls[n][-1]:6.2f} s", flush=True)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    base = statistics.median(walls["png"])
    print(f"\n{args.shot.name} at {args.size}, {rounds} round(s), wall time of the command")
    print(f"{'variant':10s} {'median s':>9s} {'best s':>7s} {'ratio':>6s} {'PNG KiB':>8s}"
          f" {'MP4 KiB':>8s}")  # fmt: skip
    for n in names:
        med = statistics.median(walls[n])
        png, mp4 = written[n]
        print(f"{n:10s} {med:9.2f} {min(walls[n]):7.2f} {med / base:6.2f} {png / 1024:8.0f}"
              f" {mp4 / 1024:8.0f}")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
