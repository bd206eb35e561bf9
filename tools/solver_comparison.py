"""Draw the README's side-by-side of the two control laws: the camera speed and acceleration
of museum_full and corridor under the paper's projection law and the task-priority QP.

    python tools/solver_comparison.py docs/images/solvers.png

Simulates ``shots/<shot>_paper.yaml`` (``solver: projection``) and ``shots/<shot>.yaml``
(``solver: qp``) and plots, per shot, the world-frame linear speed of the camera centre
and its acceleration (``shotkit.sim.motion``), with the chatter count in the legend.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from shotkit.api import compile_shot, load_shot, simulate  # noqa: E402
from shotkit.sim.motion import motion_metrics, motion_summary, world_velocities  # noqa: E402

SHOTS = ("museum_full", "corridor")


def main(out: str) -> None:
    fig = Figure(figsize=(11, 6.5), dpi=100, layout="constrained")
    axes = fig.subplots(2, 2, sharex="col")
    for col, shot in enumerate(SHOTS):
        for variant, color in ((f"{shot}_paper", "C3"), (shot, "C0")):
            traj = simulate(compile_shot(load_shot(ROOT / "shots" / f"{variant}.yaml")))
            lin, _ = world_velocities(traj)
            m = motion_summary(traj)
            law = "projection (paper)" if variant.endswith("_paper") else "qp"
            label = (
                f"{law}: acc max {m['acc_linear']['max']:.3g} m/s², chatter"
                f" {m['chatter']['per_s']:.2g}/s"
            )
            t = traj.t[:-1]
            axes[0, col].plot(t, np.linalg.norm(lin, axis=1), color=color, lw=1.2, label=label)
            axes[1, col].plot(traj.t, motion_metrics(traj)["acc_linear"], color=color, lw=1.0)
        axes[0, col].set_title(shot)
        axes[0, col].legend(fontsize=8, loc="upper right")
        axes[0, col].set_ylabel("camera speed (m/s)")
        axes[1, col].set_ylabel("acceleration (m/s²)")
        axes[1, col].set_yscale("log")
        axes[1, col].axhline(3.0, color="0.4", ls="--", lw=0.8)
        axes[1, col].set_xlabel("t (s)")
    fig.savefig(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/images/solvers.png")
