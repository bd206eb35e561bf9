"""Closed loop: a sphere focusing task (3 dof) plus camera moves in its null space.

The primary task keeps the sphere centred at a fixed apparent size, i.e. the camera on
the sphere of radius ``d*`` around the ball, looking at it. A circle around the ball on
that sphere is reachable without disturbing the primary task; the camera follows it and,
with LevelHorizon, keeps the horizon level (the roll about the optical axis is the third
null-space direction).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.compile.plan import FeatureTask, Plan, StopSettings
from shotkit.features import SphereFeature
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.primitives import Sphere
from shotkit.geometry.rotations import look_at
from shotkit.moves.curves import CircleCurve
from shotkit.moves.follow import TrajectoryFollowing
from shotkit.moves.horizon import LevelHorizon, horizon_roll
from shotkit.scene.world import SceneObject, Source, SphereShape, World
from shotkit.sim.simulate import simulate
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.secondary import WeightedCost
from shotkit.trajectory import Trajectory

RADIUS = 0.25  # ball
R_CIRCLE, HEIGHT = 1.5, 0.5
D_STAR = math.hypot(R_CIRCLE, HEIGHT)  # the circle lies on the sphere of radius d*
T_START = look_at([0.4, -2.0, 0.9], [0.05, 0.05, 0.0], [0.3, 0.0, 1.0])  # off the curve, rolled
W_FOLLOW, W_HORIZON = 3.0, 2.0


def _run(curve: CircleCurve, *, horizon: bool, feedforward: bool = False, duration: float = 30.0):
    world = World({"ball": SceneObject("ball", SphereShape(RADIUS), np.eye(4))})
    task = FeatureTask(
        "ball",
        SphereFeature(),
        Source((("ball", Sphere(np.zeros(3), RADIUS)),)),
        np.array([0.0, 0.0, RADIUS / D_STAR]),
    )
    # simulate adds the cost's de2/dt (its ``rate``) unweighted: eq. 7's -P (w e2 + de2/dt)
    follow = TrajectoryFollowing(curve, feedforward=1.0 if feedforward else 0.0)
    secondary = [WeightedCost(follow, W_FOLLOW)]
    if horizon:
        secondary.append(WeightedCost(LevelHorizon(), W_HORIZON))
    plan = Plan(
        "orbit",
        PinholeCamera.from_fov(60.0, 640, 480),
        T_START.copy(),
        0.02,
        world,
        (task,),
        ControlSettings(ConstantGain(1.0)),
        StopSettings(duration),
        secondary=tuple(secondary),
    )
    return simulate(plan)


def _assert_primary_undisturbed(traj: Trajectory) -> None:
    """The sphere task converges as if alone: ``||e(t)|| <= ||e(0)|| exp(-lambda t)``.

    The moves live in the null space of the primary task; they reach it only at second
    order (finite step), far below this bound.
    """
    err = np.linalg.norm(traj.e, axis=1)
    assert np.all(err <= err[0] * np.exp(-1.0 * traj.t) * (1.0 + 1e-9) + 1e-12)
    assert err[-1] < 1e-9


@pytest.mark.parametrize("horizon", [False, True])
def test_camera_follows_an_arc_with_the_sphere_centred(horizon):
    arc = CircleCurve.arc(np.zeros(3), R_CIRCLE, math.pi / 2, 10.0, -math.pi / 2, HEIGHT)
    traj = _run(arc, horizon=horizon, duration=25.0)
    dist = traj.metrics["curve_distance"]
    assert dist[0] > 0.5  # starts well off the curve
    assert dist[-1] < 1e-3  # and ends on it
    np.testing.assert_allclose(traj.T_wc[-1][:3, 3], [R_CIRCLE, 0.0, HEIGHT], atol=1e-3)
    _assert_primary_undisturbed(traj)
    roll0, roll = horizon_roll(T_START), horizon_roll(traj.T_wc[-1])
    assert abs(roll0) > 0.2
    if horizon:
        assert abs(roll) < 1e-3
        assert abs(traj.metrics["horizon_roll"][-1]) < 1e-3
    else:
        assert abs(roll) > 0.1  # nothing levels it: the null space lets the camera roll


def _orbit_lag_prediction(feedforward: bool) -> float:
    """Steady lag behind the orbit (m).

    The curve's velocity (tangent, in the image plane) projected by ``P`` onto the
    null-space direction ``(t, -t x z / d)`` keeps the fraction ``k = d^2 / (1 + d^2)``:
    ``d/dt lag = -k w lag + k ff |dV| - |dV|``, so ``lag = (1 - k ff) |dV| / (k w)``.
    """
    k = D_STAR**2 / (1.0 + D_STAR**2)
    speed = R_CIRCLE * 0.15
    return (1.0 - k * float(feedforward)) * speed / (k * W_FOLLOW)


@pytest.mark.parametrize("feedforward", [False, True])
def test_orbit_lag_and_the_feedforward_term(feedforward):
    orbit = CircleCurve(np.zeros(3), R_CIRCLE, 0.15, -math.pi / 2, HEIGHT)
    traj = _run(orbit, horizon=False, feedforward=feedforward)
    lag = traj.metrics["curve_distance"][traj.t >= 20.0]
    assert np.ptp(lag) < 1e-3  # steady
    assert lag[-1] == pytest.approx(_orbit_lag_prediction(feedforward), rel=0.01)
    _assert_primary_undisturbed(traj)


@pytest.mark.parametrize("horizon", [False, True])
def test_orbit_roll_with_and_without_level_horizon(horizon):
    # orbiting turns the camera about its own y axis, which (looking down) rolls it:
    # without LevelHorizon the roll drifts, with it the roll stays small and steady
    orbit = CircleCurve(np.zeros(3), R_CIRCLE, 0.15, -math.pi / 2, HEIGHT)
    traj = _run(orbit, horizon=horizon, feedforward=True)
    late = traj.t >= 20.0
    roll = np.abs([horizon_roll(T) for T in traj.T_wc[late]])
    if horizon:
        assert roll.max() < 0.03 and np.ptp(roll) < 1e-3
        np.testing.assert_allclose(np.abs(traj.metrics["horizon_roll"][late]), roll, atol=1e-15)
    else:
        assert roll[-1] > 0.3
