"""``composition.png`` (``plots/composition.py``): drawn from the composition metrics a
Trajectory holds, only when it holds some; those metrics get no ``metric_*.png``."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from shotkit.plots import plot_all
from shotkit.plots.composition import (
    composition,
    composition_figure,
    composition_metrics_of,
    composition_subjects,
)
from tests.plots.conftest import make_trajectory


def _with_composition(pairs: bool = True):
    traj = make_trajectory(n=20)
    t = traj.t
    metrics = dict(traj.metrics)
    for k in ("headroom", "lead_room", "thirds", "thirds_point", "screen_height", "shot_size"):
        metrics[f"{k}:walker"] = 0.3 + 0.1 * np.sin(t)
    metrics["lead_room:walker"][5:8] = np.nan  # along the sight line
    if pairs:
        metrics["balance:walker+friend"] = 0.05 * np.cos(t)
    return replace(traj, metrics=metrics)


def test_the_subjects_and_pairs_are_read_off_the_metric_names() -> None:
    traj = _with_composition()
    assert composition_subjects(traj) == (["walker"], ["walker+friend"])
    assert len(composition_metrics_of(traj)) == 7
    assert composition_metrics_of(make_trajectory(n=20)) == []


def test_the_figure_has_a_balance_panel_only_with_a_pair() -> None:
    assert len(composition_figure(_with_composition()).axes) == 3
    assert len(composition_figure(_with_composition(pairs=False)).axes) == 2


def test_plot_all_draws_composition_png_instead_of_series(tmp_path) -> None:
    names = {p.name for p in plot_all(_with_composition(), tmp_path / "a")}
    assert "composition.png" in names
    assert not any(
        n.startswith(("metric_headroom", "metric_balance", "metric_lead")) for n in names
    )
    plain = {p.name for p in plot_all(make_trajectory(n=20), tmp_path / "b")}
    assert "composition.png" not in plain


def test_same_trajectory_same_bytes(tmp_path) -> None:
    a = composition(_with_composition(), tmp_path / "a.png").read_bytes()
    assert a == composition(_with_composition(), tmp_path / "b.png").read_bytes()
