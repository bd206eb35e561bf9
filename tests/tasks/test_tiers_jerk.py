"""The safety_first tiers with the jerk rows: jerk gives way before acceleration."""

from __future__ import annotations

import numpy as np

from shotkit.tasks.control import ControlSettings, LawState
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.qp import ACCELERATION, DAMPER, JERK, Inequalities, qp_law


def _run(damper_speed: float):
    s = ControlSettings(
        gain=ConstantGain(1.0), solver="qp", max_linear=3.0, max_angular=2.0,
        max_linear_accel=3.0, max_angular_accel=3.0, max_linear_jerk=20.0,
        max_angular_jerk=20.0, safety_first=True,
    )  # fmt: skip
    v = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])  # cruising at 2 m/s, no acceleration
    G = np.zeros((1, 6))
    G[0, 2] = 1.0
    rows = [Inequalities(G, np.array([damper_speed]), DAMPER)]
    L = np.eye(6)[:2]
    out = qp_law([(L, np.zeros(2), None)], s, 0.02, LawState(1.0, v_prev=v, v_prev2=v), None, rows)
    return out


def test_jerk_gives_way_first_then_the_acceleration():
    # 0.04 m/s less in one step: within the acceleration (0.053), beyond the jerk (0.008)
    out = _run(1.96)
    assert out.v[2] <= 1.96 + 1e-8 and out.gave_way == JERK
    assert np.linalg.norm(out.v[:3] - [0, 0, 2.0]) <= 0.06 + 1e-9  # the acceleration held
    # 1.5 m/s less: beyond both; the damper still holds
    out = _run(0.5)
    assert out.v[2] <= 0.5 + 1e-8
    assert out.gave_way == JERK | ACCELERATION and np.all(np.isfinite(out.v))
