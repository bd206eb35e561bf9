"""``check/diff.png``: written when it has something to show."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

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


def test_failures_are_flagged_at_their_times(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A failed per-step check gets a red line at its worst time; a check without a
    time (a golden) none; no timed failure, no picture."""
    from matplotlib.figure import Figure

    import shotkit.plots._base as base
    from shotkit.check.artifacts import failures_plot
    from shotkit.check.checks.common import CheckResult

    traj = _traj({"acc_linear": np.array([np.nan, 0.0, 4.0])})
    T = np.tile(np.eye(4), (3, 1, 1))
    T[:, 0, 3] = [0.0, 1.0, 3.0]
    traj = dataclasses.replace(traj, T_wc=T)
    pop = CheckResult("motion.acc_linear", 4.0, "<= 3", False, "4 > 3 at 2 s", (), 2.0)
    golden = CheckResult("golden", None, "a golden", False, "no golden", ())
    assert failures_plot(tmp_path / "none.png", [golden], traj) is None
    drawn: list[Figure] = []
    save = base.save_figure

    def keep(fig: Figure, path: Path) -> Path:
        drawn.append(fig)
        return save(fig, path)

    monkeypatch.setattr(base, "save_figure", keep)
    out = failures_plot(tmp_path / "f.png", [pop, golden], traj)
    assert out == tmp_path / "f.png" and out.stat().st_size > 1000
    (fig,) = drawn
    for ax in fig.axes:
        reds = [ln for ln in ax.lines if ln.get_color() == "tab:red"]
        assert [ln.get_xdata()[0] for ln in reds] == [2.0]
    assert [t.get_text() for t in fig.axes[0].texts] == ["motion.acc_linear (2.00 s)"]
