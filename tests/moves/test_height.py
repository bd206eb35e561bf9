"""The height band: barrier gradient, and the qp solver's hard floor."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.errors import SpecError
from shotkit.moves.height import HeightBand
from shotkit.scene.world import World
from shotkit.tasks.qp import DAMPER

SHOTS = Path(__file__).resolve().parents[2] / "shots"


def test_gradient_matches_finite_differences(rng, make_random_pose, ctx, grad_fd):
    band = HeightBand(low=0.8, high=1.6, margin=0.3)
    world = World({})
    seen = 0
    for _ in range(60):
        T_wc = make_random_pose(rng, scale=1.5)
        z = T_wc[2, 3]
        if min(abs(z - 1.1), abs(z - 1.3)) < 1e-3:  # the barrier's kinks
            continue
        ev = band.evaluate(ctx(T_wc, world))
        seen += ev.value > 0
        np.testing.assert_allclose(ev.gradient, grad_fd(band, T_wc, world), rtol=1e-5, atol=1e-7)
        assert ev.metrics == {"height": pytest.approx(z)}
    assert seen > 10


def test_a_row_per_bound_at_every_height(make_random_pose, rng, ctx):
    """Both rows at every step, so the allowed approach speed falls continuously (a row
    appearing near a bound would ask a fast camera to brake at once)."""
    band = HeightBand(low=1.0, high=3.0)
    T = make_random_pose(rng)
    T[2, 3] = 1.2
    q = band.inequalities(ctx(T, World({})))
    assert q.G.shape == (2, 6)
    assert q.category == DAMPER  # a safety row
    np.testing.assert_allclose(q.upper, [0.5 * 0.2 / 0.5, 0.5 * 1.8 / 0.5])
    np.testing.assert_allclose(q.G[0, :3], -T[2, :3])  # -z_dot <= ...
    np.testing.assert_allclose(q.G[1, :3], T[2, :3])  # z_dot <= ...
    assert HeightBand(low=1.0).inequalities(ctx(T, World({}))).G.shape == (1, 6)


@pytest.mark.slow
def test_bad_bands_are_refused():
    with pytest.raises(ValueError):
        HeightBand()
    with pytest.raises(ValueError):
        HeightBand(low=2.0, high=1.0)
    data = yaml.safe_load((SHOTS / "positioning.yaml").read_text(encoding="utf-8"))
    data["secondary"] = [{"kind": "height_band", "low": 2.0, "high": 1.0}]
    with pytest.raises(SpecError, match=r"secondary\[0\]: high must be above low"):
        load_shot_data(data, name="band", base=SHOTS)


@pytest.mark.slow
def test_qp_keeps_the_camera_above_the_floor():
    """A pull toward the floor: the projection law's barrier gives way, the qp solver's
    damper row holds the camera at or above ``low``."""
    data = yaml.safe_load((SHOTS / "positioning.yaml").read_text(encoding="utf-8"))
    T0 = compile_shot(load_shot_data(data, name="p", base=SHOTS)).T_wc0
    low = float(T0[2, 3]) - 0.3
    data["secondary"] = [
        {"kind": "move_toward", "position": [0.0, -2.0, low - 2.0], "weight": 3.0},
        {"kind": "height_band", "low": low, "margin": 0.1},
    ]
    z = {}
    for solver in ("projection", "qp"):
        data.setdefault("control", {})["solver"] = solver
        traj = simulate(compile_shot(load_shot_data(data, name=solver, base=SHOTS)))
        z[solver] = traj.positions[:, 2].min()
    assert z["projection"] < low - 0.05
    assert z["qp"] >= low - 1e-6
