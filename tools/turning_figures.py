"""Draw the figures of docs/guide/turning.md from the example shots/turning/.

    shotkit render shots/turning/turning.yaml -o /tmp/turn_out
    python tools/turning_figures.py /tmp/turn_out docs/images/turning

Writes ``frames.png`` (six frames of the render, side by side in two rows) and
``heading.png`` (the walker's heading and turn rate over time, from the run-time World:
``World.heading`` and ``World.angular_velocity``, beside its speed).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
from matplotlib.figure import Figure

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shotkit.api import compile_shot, load_shot  # noqa: E402

FRAMES = (25, 75, 100, 110, 120, 190)


def main(run: str, out: str) -> None:
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    ims = [iio.imread(Path(run) / "frames" / f"frame_{k:05d}.png")[::2, ::2, :3] for k in FRAMES]
    sheet = np.concatenate([np.concatenate(ims[:3], 1), np.concatenate(ims[3:], 1)], 0)
    iio.imwrite(folder / "frames.png", sheet)
    world = compile_shot(load_shot(ROOT / "shots" / "turning" / "turning.yaml")).world
    ts = np.linspace(0.0, 9.0, 901)
    heading = np.unwrap([world.heading("walker", float(t)) for t in ts])
    rate = [world.angular_velocity("walker", float(t))[2] for t in ts]
    speed = [np.linalg.norm(world.velocity("walker", float(t))) for t in ts]
    fig = Figure(figsize=(8, 4.5), dpi=100, layout="constrained")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(ts, np.degrees(heading), label="heading (deg)")
    ax1.set_ylabel("heading (deg)")
    ax1.set_title("walker: face_travel, max_rate 120 deg/s (frames at " + ", ".join(
        f"{k / 25:g}" for k in FRAMES) + " s)")  # fmt: skip
    ax2.plot(ts, np.degrees(rate), label="turn rate w_z (deg/s)")
    ax2.plot(ts, 100.0 * np.asarray(speed), label="speed (cm/s)")
    ax2.set_xlabel("t (s)")
    ax2.legend(loc="upper right")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
        for k in FRAMES:
            ax.axvline(k / 25.0, color="0.8", lw=0.8)
    fig.savefig(folder / "heading.png")
    print(f"max turn rate {max(abs(r) for r in rate) * 180 / math.pi:.1f} deg/s")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
