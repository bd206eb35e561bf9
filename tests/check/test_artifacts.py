"""``check/diff.png``: written when it has something to show."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shotkit.check.artifacts import diff_plot
from shotkit.trajectory import Trajectory


def _traj(metrics: dict[str, np.ndarray]) -> Trajectory:
    n = 3
    z = np.zeros((n, 0))
    return Trajectory(
        name="t", dt=1.0, t=np.arange(n, dtype=float), T_wc=np.tile(np.eye(4), (n, 1, 1)),
        s=z, s_star=z, e=z, v=np.zeros((n, 6)), lam=np.zeros(n),
        rank=np.zeros(n, dtype=np.int64), cond=np.zeros(n), labels=(), costs={},
        metrics=metrics, image_points=np.zeros((n, 0, 2)),
        image_points_star=np.zeros((n, 0, 2)), image_labels=(), intrinsics=np.zeros(6),
    )  # fmt: skip


def test_no_golden_and_no_visibility_writes_no_diff(tmp_path: Path) -> None:
    """Nothing to compare and nothing measured: no picture of two empty panels."""
    path = np.zeros((3, 9))
    assert diff_plot(tmp_path / "diff.png", path, None, _traj({}), "t") is None
    assert not (tmp_path / "diff.png").exists()


def test_no_golden_with_visibility_draws_the_visibility(tmp_path: Path) -> None:
    path = np.zeros((3, 9))
    traj = _traj({"visibility:ball": np.array([1.0, 0.4, np.nan])})
    assert diff_plot(tmp_path / "diff.png", path, None, traj, "t") == tmp_path / "diff.png"
    assert (tmp_path / "diff.png").stat().st_size > 1000
