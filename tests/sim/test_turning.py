"""The loop's feed-forward of a turning target: the image motion the objects' full
twists cause (``v + w x p`` at each point) against finite differences of the features
over time, on one object and spread over several."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at
from shotkit.scene.motion import LinePath
from shotkit.scene.orientation import KeyedTurn
from shotkit.sim import simulate
from shotkit.sim.simulate import _target_motion
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.gain import ConstantGain

H = 1e-6


def _turning(plan):
    """The plan's objects walking +x at 0.3 m/s and turning 60 deg/s about their z
    (slerp keys, 0 to 3 s)."""
    turn = KeyedTurn.from_angles([0.0, 3.0], [[0.0, 0.0, 0.0], [math.pi, 0.0, 0.0]])
    for name, obj in list(plan.world.objects.items()):
        plan.world.objects[name] = replace(obj, turn=turn)
    return plan


@pytest.mark.parametrize("split", [False, True])
def test_feed_forward_of_a_turning_target_matches_finite_differences(
    make_positioning_plan, split: bool
) -> None:
    walk = LinePath(np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.3)
    pts = np.array([[0.3, 0.0, 0.0], [0.0, 0.2, 0.05], [-0.2, -0.1, 0.0]])
    T_wc = look_at([0.4, -1.5, 1.2], [0.0, 0.0, 0.0])
    plan = _turning(make_positioning_plan(T_wc, motion=walk, points=pts, split_objects=split))
    task = plan.tasks[0]
    f = task.feature
    T_cw = se3.inv(T_wc)
    for t in (0.4, 1.3, 2.2):
        prim = task.source.at(plan.world, t)
        L = f.interaction(f.measure(T_cw, prim), f.depth(T_cw, prim))
        ds = _target_motion(plan, task, prim, T_cw, t, L)
        sp = f.measure(T_cw, task.source.at(plan.world, t + H))
        sm = f.measure(T_cw, task.source.at(plan.world, t - H))
        np.testing.assert_allclose(ds, (sp - sm) / (2.0 * H), atol=1e-8)
        # the turn is in it: without w the image motion is another
        xi = plan.world.twist(task.source.objects[0], t)
        assert abs(xi[5] - math.pi / 3.0) < 1e-12


def test_the_feed_forward_holds_a_turning_target(make_positioning_plan, T_start) -> None:
    walk = LinePath(np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.1)
    runs = []
    for ff in (0.0, 1.0):
        plan = _turning(
            make_positioning_plan(
                T_start,
                motion=walk,
                duration=3.0,
                control=ControlSettings(ConstantGain(1.0), feedforward=ff),
            )
        )
        runs.append(simulate(plan).error_norm)
    lag, held = runs
    # once converged the feed-forward keeps the error near 0 while the target turns; a
    # lagging camera trails it (error several times larger over the last second)
    assert held[-100:].max() < 0.2 * lag[-100:].max()
