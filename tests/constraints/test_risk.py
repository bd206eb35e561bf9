"""Risk of occlusion: the three cases of the paper's Figure 1, behind-the-target, collisions."""

from __future__ import annotations

import math

import numpy as np
import pydantic
import pytest

from shotkit.constraints.occlusion import Bell, DepthGate
from shotkit.constraints.risk import (
    OcclusionRisk,
    Prediction,
    PredictiveOcclusionAvoidance,
    build,
    segment_distances,
    smoothstep_amplitude,
)
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, CylinderShape, SceneObject, SphereShape, World
from shotkit.shotfile.constraints import PredictOcclusionsSpec

EYE = np.array([0.0, -4.0, 1.0])
TARGET = np.array([0.0, 0.0, 1.0])
H, S = 3.0, 60  # horizon (s) and samples: dtau = 0.05 s
DTAU = H / S
CUBE = BoxShape(np.array([0.2, 0.2, 0.2]))


def _world(blocker_at, blocker_motion=None, target_motion=None, shape=CUBE):
    return World(
        {
            "hero": SceneObject(
                "hero", SphereShape(0.1), pose_from(np.eye(3), TARGET), motion=target_motion
            ),
            "blocker": SceneObject(
                "blocker", shape, pose_from(np.eye(3), blocker_at), motion=blocker_motion
            ),
        }
    )


def _line(start, direction, speed=1.0):
    return LinePath(np.asarray(start, float), np.asarray(direction, float), speed)


def _risk(world, **kw):
    return OcclusionRisk(world, ["hero"], horizon=H, samples=S, **kw)


T_WC = look_at(EYE, TARGET)  # camera x = world x, z = world y


def test_figure_1a_object_crossing_the_line_of_sight():
    start = [-2.0, -2.0, 1.0]
    world = _world(start, _line(start, [1, 0, 0]))
    rep = _risk(world).predict(T_WC, None, 0.0)
    # the cube's leading face (x + 0.1) reaches the line of sight x = 0 at t = 1.9 s
    assert rep.time_to_occlusion == pytest.approx(1.9, abs=DTAU)
    assert rep.time_to_occlusion <= 1.9 + 1e-9  # never late
    assert int(rep.steps_to_occlusion(0.01)[0]) == pytest.approx(190, abs=DTAU / 0.01)
    # half a second later it is 0.5 s closer
    rep2 = _risk(world).predict(T_WC, None, 0.5)
    assert rep2.time_to_occlusion == pytest.approx(1.4, abs=DTAU)


def test_figure_1b_target_moving_behind_an_object():
    world = _world([1.0, -2.0, 1.0], target_motion=_line(TARGET, [1, 0, 0]))
    rep = _risk(world).predict(T_WC, None, 0.0)
    # the line of sight to (tau, 0, 1) meets the cube's edge x = 0.9 at y = -1.9 when
    # 0.525 tau = 0.9
    assert rep.time_to_occlusion == pytest.approx(0.9 / 0.525, abs=DTAU)
    assert rep.time_to_occlusion <= 0.9 / 0.525 + 1e-9


def test_figure_1c_camera_moving_behind_an_object():
    world = _world([-1.0, -2.0, 1.0])
    v_cam = np.array([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # camera frame: world -x at 1 m/s
    rep = _risk(world).predict(T_WC, v_cam, 0.0)
    assert rep.time_to_occlusion == pytest.approx(0.9 / 0.525, abs=DTAU)
    # a camera at rest sees no occlusion coming
    assert _risk(world).predict(T_WC, None, 0.0).time_to_occlusion == math.inf
    # the camera's rotation does not move its centre
    spin = np.array([-1.0, 0.0, 0.0, 0.3, -0.2, 0.5])
    assert _risk(world).predict(T_WC, spin, 0.0).time_to_occlusion == rep.time_to_occlusion


def test_sphere_bounds_and_cylinders():
    start = [-2.0, -2.0, 1.0]
    world = _world(start, _line(start, [1, 0, 0]), shape=SphereShape(0.25))
    rep = _risk(world).predict(T_WC, None, 0.0)
    assert rep.time_to_occlusion == pytest.approx(1.75, abs=DTAU)
    world = _world(start, _line(start, [1, 0, 0]), shape=CylinderShape(0.15, 1.0))
    assert _risk(world).predict(T_WC, None, 0.0).time_to_occlusion == pytest.approx(1.85, abs=DTAU)


def test_object_crossing_behind_the_target_gives_no_reaction(cx):
    start = [-2.0, 2.0, 1.0]  # crosses x = 0 at y = 2, 2 m behind the target
    world = _world(start, _line(start, [1, 0, 0]))
    rep = _risk(world).predict(T_WC, None, 0.0)
    assert rep.time_to_occlusion == math.inf
    cost = PredictiveOcclusionAvoidance(world, ["hero"], prediction=Prediction(H, S))
    for t in (1.0, 1.9, 2.0, 2.5):  # even while it is right behind the target
        ev = cost.evaluate(cx.ctx(T_WC, world, t))
        assert ev.value == 0.0 and not ev.gradient.any()
        assert ev.metrics["occlusion_alpha"] == 0.0
    # the same crossing in front of the target is predicted and reacted to
    front = _world([-2.0, -2.0, 1.0], _line([-2.0, -2.0, 1.0], [1, 0, 0]))
    cost_front = PredictiveOcclusionAvoidance(front, ["hero"], prediction=Prediction(H, S))
    ev = cost_front.evaluate(cx.ctx(T_WC, front, 1.5))
    assert 0.0 < ev.metrics["time_to_occlusion"] < 0.5
    assert ev.metrics["occlusion_alpha"] > 0.5 and ev.value > 0.0 and ev.gradient.any()


def test_amplitude_law():
    t = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 3.0, np.inf])
    a = smoothstep_amplitude(t, 2.0, 4.0)
    np.testing.assert_allclose(a, [4.0, 4.0 * 0.84375, 2.0, 4.0 * 0.15625, 0.0, 0.0, 0.0])
    assert np.all(np.diff(a) <= 0)
    # C^1: the slope vanishes at both ends
    h = 1e-6
    for t0 in (1e-3, 2.0 - 1e-3):
        slope = (
            smoothstep_amplitude(t0 + h, 2.0, 4.0) - smoothstep_amplitude(t0 - h, 2.0, 4.0)
        ) / (2 * h)
        assert abs(float(slope)) < 0.02


def test_moving_away_object_is_not_avoided(cx):
    """An object just beside the line of sight moving away: the reactive cost reacts, the
    predictive one does not (nothing is coming)."""
    start = [0.3, -2.0, 1.0]
    world = _world(start, _line(start, [1, 0, 0]))
    from shotkit.constraints.occlusion import OcclusionAvoidance

    ev = OcclusionAvoidance(world, ["hero"]).evaluate(cx.ctx(T_WC, world))
    assert ev.value > 0.0
    ev = PredictiveOcclusionAvoidance(world, ["hero"], prediction=Prediction(H, S)).evaluate(
        cx.ctx(T_WC, world)
    )
    assert ev.value == 0.0 and ev.metrics["time_to_occlusion"] == H
    # coming back toward the line of sight: predicted at (0.3 - 0.1) / 1 = 0.2 s
    world = _world(start, _line(start, [-1, 0, 0]))
    ev = PredictiveOcclusionAvoidance(world, ["hero"], prediction=Prediction(H, S)).evaluate(
        cx.ctx(T_WC, world)
    )
    assert ev.metrics["time_to_occlusion"] == pytest.approx(0.2, abs=DTAU)
    assert ev.value > 0.0


def test_predictive_gradient_is_the_occlusion_gradient_at_frozen_amplitudes(cx):
    start = [-0.6, -2.0, 1.05]
    world = _world(start, _line(start, [1, 0, 0]))
    cost = PredictiveOcclusionAvoidance(world, ["hero"], prediction=Prediction(H, S))
    ctx = cx.ctx(T_WC, world, 0.2)
    ev = cost.evaluate(ctx)
    alphas = cost.risk.amplitudes(cost.risk.predict(T_WC, None, 0.2), cost.alpha)
    assert 0.0 < alphas[0] < cost.alpha

    class Frozen:
        name = "frozen"

        def evaluate(self, c):
            return cost.occlusion.evaluate_with(c, alphas)

    assert Frozen().evaluate(ctx).value == pytest.approx(ev.value)
    np.testing.assert_allclose(ev.gradient, Frozen().evaluate(ctx).gradient)
    fd = cx.fd_gradient(Frozen(), T_WC, world, 0.2)
    np.testing.assert_allclose(ev.gradient, fd, atol=1e-5 * np.abs(fd).max())


def test_v_prev_from_the_step_context_feeds_the_prediction(cx):
    world = _world([-1.0, -2.0, 1.0])
    cost = PredictiveOcclusionAvoidance(world, ["hero"], prediction=Prediction(H, S))
    rest = cost.evaluate(cx.ctx(T_WC, world))
    moving = cost.evaluate(cx.ctx(T_WC, world, v_prev=np.array([-1.0, 0, 0, 0, 0, 0])))
    assert rest.metrics["time_to_occlusion"] == H
    assert moving.metrics["time_to_occlusion"] == pytest.approx(0.9 / 0.525, abs=DTAU)
    # a plain StepContext (no v_prev field) works: the camera is taken at rest
    from shotkit.tasks.secondary import StepContext

    plain = cost.evaluate(StepContext(0.0, T_WC, world, cx.camera))
    assert plain.metrics["time_to_occlusion"] == H


def test_no_tunnelling_between_samples():
    """A thin, fast object crossing between two samples is still predicted."""
    thin = BoxShape(np.array([0.02, 0.02, 0.5]))
    start = [-6.15, -2.0, 1.0]  # crosses x = 0 at t = (6.15 - 0.01) / 5 = 1.228 s
    world = _world(start, _line(start, [1, 0, 0], 5.0), shape=thin)
    risk = OcclusionRisk(world, ["hero"], horizon=2.0, samples=4)  # samples every 0.5 s
    t = risk.predict(T_WC, None, 0.0).time_to_occlusion
    assert 1.228 - 0.25 - 1e-9 <= t <= 1.228 + 1e-9


def test_collision_prediction():
    world = _world([0.0, -2.0, 1.0], shape=SphereShape(0.3))
    risk = _risk(world, camera_radius=0.2)
    v = np.array([0.0, 0.0, 1.0, 0, 0, 0])  # forward, 1 m/s
    rep = risk.predict(T_WC, v, 0.0)
    assert rep.time_to_collision == pytest.approx(2.0 - 0.5, abs=1e-12)
    assert rep.time_to_occlusion == 0.0  # it is on the line of sight already
    assert risk.predict(T_WC, -v, 0.0).time_to_collision == math.inf
    world = _world([0.0, -2.0, 1.0])  # the cube: half 0.1, inflated by 0.2
    rep = _risk(world, camera_radius=0.2).predict(T_WC, v, 0.0)
    assert rep.time_to_collision == pytest.approx(2.0 - 0.3, abs=1e-12)
    # a moving obstacle coming at a resting camera
    world = _world([0.0, -1.0, 1.0], _line([0.0, -1.0, 1.0], [0, -1, 0], 2.0), shape=CUBE)
    rep = _risk(world, camera_radius=0.1).predict(T_WC, None, 0.0)
    assert rep.time_to_collision == pytest.approx((3.0 - 0.2) / 2.0, abs=1e-12)


def test_segment_distances_against_sampling(rng):
    P0, P1, Q0, Q1 = (rng.normal(size=(50, 3)) for _ in range(4))
    P1[:5] = P0[:5]  # points
    Q1[5:10] = Q0[5:10]
    Q1[10:15] = Q0[10:15] + 2.0 * (P1[10:15] - P0[10:15])  # parallel
    d = segment_distances(P0, P1, Q0, Q1)
    u = np.linspace(0, 1, 401)
    for i in range(50):
        A = P0[i] + u[:, None] * (P1[i] - P0[i])
        B = Q0[i] + u[:, None] * (Q1[i] - Q0[i])
        brute = np.sqrt(((A[:, None] - B[None]) ** 2).sum(-1)).min()
        assert d[i] <= brute + 1e-12
        assert d[i] == pytest.approx(brute, abs=5e-3)


def test_spec_and_build():
    world = _world([-1.0, -2.0, 1.0])
    spec = PredictOcclusionsSpec.model_validate(
        {"kind": "predict_occlusions", "targets": ["hero"], "horizon": 1.5, "alpha": 3}
    )
    cost = build(spec, world)
    assert cost.name == "predict_occlusions" and cost.risk.horizon == 1.5 and cost.alpha == 3.0
    assert cost.occlusion.occluders == ("blocker",) == cost.risk.names
    with pytest.raises(pydantic.ValidationError):
        PredictOcclusionsSpec.model_validate(
            {"kind": "predict_occlusions", "targets": ["hero"], "samples": 0}
        )


def test_predictive_cost_forwards_the_occlusion_options():
    world = _world(np.array([0.0, -2.0, 1.0]))
    cost = PredictiveOcclusionAvoidance(
        world,
        ["hero"],
        prediction=Prediction(H, S),
        bell=Bell(alpha=2.5, beta=12.0, inner=0.0),
        gate=DepthGate(margin=0.2),
    )
    occ = cost.occlusion
    assert (occ.alpha, occ.beta, occ.inner, occ.margin) == (2.5, 12.0, 0.0, 0.2)
    assert cost.alpha == 2.5 and occ.name == cost.name == "predict_occlusions"
    with pytest.raises(TypeError):
        PredictiveOcclusionAvoidance(world, ["hero"], prediction=Prediction(H), bogus=1.0)


def test_release_lets_an_amplitude_fall_no_faster_than_alpha_per_release(cx):
    """Once a predicted occlusion clears, the amplitude falls linearly over ``release``
    seconds (the previous amplitudes come back as the step context's state); with
    ``release: 0`` it drops at once (the paper's law) and the cost keeps no state."""
    from dataclasses import replace

    start = [0.3, -2.0, 1.0]  # coming toward the line of sight: predicted at 0.2 s
    coming = _world(start, _line(start, [-1, 0, 0]))
    going = _world(start, _line(start, [1, 0, 0]))  # moving away: nothing predicted
    paper = PredictiveOcclusionAvoidance(coming, ["hero"], prediction=Prediction(H, S))
    assert not paper.stateful and paper.evaluate(cx.ctx(T_WC, coming)).state is None
    cost = PredictiveOcclusionAvoidance(coming, ["hero"], prediction=Prediction(H, S), release=0.5)
    assert cost.stateful
    first = cost.evaluate(cx.ctx(T_WC, coming))
    a0 = first.metrics["occlusion_alpha"]
    assert a0 > 0.0 and first.state[0] == 0.0
    # the prediction clears (the object turned away): 0.1 s later the amplitude has
    # fallen by alpha * 0.1 / 0.5, not to 0; 0.5 s later it is 0
    later = cost.evaluate(replace(cx.ctx(T_WC, going, 0.1), state=first.state))
    assert later.metrics["occlusion_alpha"] == pytest.approx(max(a0 - cost.alpha * 0.2, 0.0))
    assert later.value > 0.0
    gone = cost.evaluate(replace(cx.ctx(T_WC, going, 0.6), state=first.state))
    assert gone.metrics["occlusion_alpha"] == 0.0
    # without a state (the first step) the amplitude is the prediction's
    assert cost.evaluate(cx.ctx(T_WC, going, 0.1)).metrics["occlusion_alpha"] == 0.0
    # the same inputs give the same outputs: the cost itself keeps nothing
    again = cost.evaluate(replace(cx.ctx(T_WC, going, 0.1), state=first.state))
    assert again.metrics == later.metrics
    with pytest.raises(ValueError, match="release"):
        PredictiveOcclusionAvoidance(coming, ["hero"], prediction=Prediction(H), release=-1.0)
