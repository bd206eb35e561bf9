"""The constraints' fast paths give the general paths' figures bit for bit.

Each shortcut of the per-step cost code (straight lines from t = 0, steady velocities,
a quiet prediction step, the primitives-only dampers, the depth gate of occluders well
in front) is checked against the general computation on random inputs: the bytes of
every array, the value, the metrics and the state must be the same.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from shotkit.constraints.common import (
    MotionBatch,
    point_of,
    ref_point,
    smoothstep,
    smoothstep_slope,
)
from shotkit.constraints.risk import Prediction, PredictiveOcclusionAvoidance
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, SceneObject, SphereShape, World


def _general_positions(mb: MotionBatch, t: float) -> np.ndarray:
    """``MotionBatch.positions`` without its shortcut (every line through the clamp)."""
    tau = np.minimum(np.maximum(t - mb._t0, 0.0), mb._dur)
    return mb._start + tau[:, None] * mb._vel


def _general_velocities(mb: MotionBatch, t: float) -> np.ndarray:
    on = (t >= mb._t0) & (t <= mb._end)
    return np.where(on[:, None], mb._vel, 0.0)


def _line_world(rng, n: int, *, from_zero: bool) -> World:
    objs = {}
    for k in range(n):
        p = rng.uniform(-3.0, 3.0, 3)
        t0 = 0.0 if from_zero else float(rng.choice([0.0, 0.5, 2.0]))
        dur = None if from_zero else rng.choice([None, 1.5, 4.0])
        d = rng.normal(size=3)
        if k == 0:
            d[1] = -0.0  # a signed zero in a direction
        motion = LinePath(p, d / np.linalg.norm(d), float(rng.uniform(0.1, 2.0)), t0, dur)
        objs[f"m{k}"] = SceneObject(
            f"m{k}", BoxShape(np.ones(3)), pose_from(np.eye(3), p), motion=motion
        )
    return World(objs)


@pytest.mark.parametrize("from_zero", [True, False])
def test_motion_batch_shortcuts_equal_the_general_figures(rng, from_zero):
    world = _line_world(rng, 7, from_zero=from_zero)
    mb = MotionBatch(world, list(world.objects))
    assert mb._from_zero == from_zero
    times = [0.0, 1e-12, 0.02, 0.49, 0.5, 1.0, 1.7, 2.0, 3.33, 6.0, 123.456]
    times += [float(x) for x in rng.uniform(0.0, 10.0, 30)]
    for t in times:
        assert mb.positions(t).tobytes() == _general_positions(mb, t).tobytes()
        v = mb.velocities(t)
        assert v.tobytes() == _general_velocities(mb, t).tobytes()
        on = bool(((t >= mb._t0) & (t <= mb._end)).all())
        assert mb.steady(t) == on
        if on:  # the shared steady array is read only
            assert not v.flags.writeable
            assert v is mb.velocities(t)


def test_point_of_equals_ref_point(rng):
    world = _line_world(rng, 3, from_zero=True)
    for t in (0.0, 0.7, 3.1):
        for name in world.objects:
            assert point_of(world, name, None, t).tobytes() == ref_point(world, name, t).tobytes()


def test_the_gate_shortcut_is_smoothstep_at_and_beyond_one(rng):
    x = np.concatenate([[1.0, 1.0 + 2.3e-16, 2.0, 1e150], rng.uniform(1.0, 50.0, 100)])
    margin = 0.05
    assert smoothstep(x).tobytes() == np.ones(x.size).tobytes()
    assert (smoothstep_slope(x) / margin).tobytes() == np.zeros(x.size).tobytes()


# ----------------------------------------------------------------------------- prediction

EYE = np.array([0.0, -4.0, 1.0])
TARGET = np.array([0.0, 0.0, 1.0])


def _clutter(rng, n: int = 12) -> World:
    objs = {
        "hero": SceneObject(
            "hero",
            SphereShape(0.2),
            pose_from(np.eye(3), TARGET),
            motion=LinePath(TARGET, np.array([1.0, 0.0, 0.0]), 0.3),
        )
    }
    for k in range(n):
        p = np.r_[rng.uniform(-3.0, 3.0), rng.uniform(-3.5, 0.5), rng.uniform(0.2, 2.0)]
        motion = None
        if k % 3 == 0:
            d = rng.normal(size=3)
            motion = LinePath(p, d / np.linalg.norm(d), float(rng.uniform(0.2, 1.5)))
        R = se3.so3_exp(rng.normal(size=3)) if k % 2 else np.eye(3)
        shape = BoxShape(rng.uniform(0.1, 0.5, 3)) if k % 4 else SphereShape(0.2)
        objs[f"o{k}"] = SceneObject(f"o{k}", shape, pose_from(R, p), motion=motion)
    return World(objs)


@pytest.mark.parametrize("release", [0.0, 0.5])
def test_a_quiet_prediction_step_equals_the_full_evaluation(rng, cx, release):
    """Along random camera paths (some steps predict occlusions, most do not) the cost
    with its quiet shortcut and without it give the same value, gradient, metrics (in
    the same order) and state, the states threaded from step to step."""
    quiet_steps = predicted = 0
    for _ in range(4):
        world = _clutter(rng)
        fast = PredictiveOcclusionAvoidance(
            world, ["hero"], prediction=Prediction(1.5), release=release
        )
        slow = PredictiveOcclusionAvoidance(
            world, ["hero"], prediction=Prediction(1.5), release=release
        )
        slow._quiet_ok = False
        assert fast._quiet_ok
        eye = EYE + rng.normal(scale=0.5, size=3)
        s_fast = s_slow = None
        for k in range(40):
            t = 0.05 * k
            T_wc = look_at(
                eye + t * np.array([0.4, 0.1, 0.0]), TARGET + np.array([0.3 * t, 0.0, 0.0])
            )
            v = None if k == 0 else rng.normal(scale=0.5, size=6)
            a = fast.evaluate(replace(cx.ctx(T_wc, world, t, v), state=s_fast))
            b = slow.evaluate(replace(cx.ctx(T_wc, world, t, v), state=s_slow))
            assert a.value == b.value and a.gradient.tobytes() == b.gradient.tobytes()
            assert list(a.metrics.items()) == list(b.metrics.items())
            if release:
                assert a.state[0] == b.state[0]
                assert a.state[1].tobytes() == b.state[1].tobytes()
            else:
                assert a.state is None and b.state is None
            quiet_steps += a.metrics["time_to_occlusion"] == fast.risk.horizon
            predicted += a.metrics["occlusion_alpha"] > 0.0
            s_fast, s_slow = a.state, b.state
    assert quiet_steps > 10 and predicted > 10


def test_the_scalar_piece_cull_is_the_array_one(rng):
    """The second occlusion cull of the prediction, object by object in Python floats
    (up to ``_SCALAR_CULL`` candidates), keeps the objects its array form keeps: for
    spheres, static and moving, put at ``1 +- 1e-6`` times a piece's reach from that
    piece's line of sight (half of them; the others 1.2 to 2 times farther); neither
    drops an object with a sample hit (``_may_hit``)."""
    from shotkit.constraints import sweep

    H, samples = 2.0, 40
    dtau = H / samples
    kept = dropped = hits = 0
    for _ in range(6):
        C0 = rng.uniform(-1.0, 1.0, 3)
        T0 = C0 + np.array([rng.uniform(4.0, 8.0), rng.uniform(-1.0, 1.0), 0.3])
        Vt = rng.normal(scale=0.6, size=3)
        v_cam = rng.normal(scale=0.6, size=6)
        T_wc = look_at(C0, T0)
        Vc = T_wc[:3, :3] @ v_cam[:3]
        v_los = max(np.linalg.norm(Vc), np.linalg.norm(Vt))
        hero = LinePath(T0, Vt / np.linalg.norm(Vt), float(np.linalg.norm(Vt)))
        objs = {
            "hero": SceneObject("hero", SphereShape(0.2), pose_from(np.eye(3), T0), motion=hero)
        }
        mid = np.linspace(0.0, H, 11)
        for k in range(120):
            r = float(rng.uniform(0.05, 0.6))
            Vo = rng.normal(scale=0.5, size=3) if k % 2 else np.zeros(3)
            j = int(rng.integers(10))
            tm, hw = 0.5 * (mid[j] + mid[j + 1]), 0.5 * (mid[j + 1] - mid[j])
            C, T = C0 + tm * Vc, T0 + tm * Vt
            axis = (T - C) / np.linalg.norm(T - C)
            side = np.cross(axis, rng.normal(size=3))
            side /= np.linalg.norm(side)
            vv = v_los + np.linalg.norm(Vo)
            reach = hw * vv + r + 2.0 * (0.5 * dtau * vv)
            scale = 1.0 + rng.choice([-1e-6, 1e-6]) if k % 4 < 2 else rng.uniform(1.2, 2.0)
            at = C + rng.uniform(0.05, 0.95) * (T - C) + reach * scale * side
            start = at - tm * Vo
            motion = (
                LinePath(start, Vo / np.linalg.norm(Vo), float(np.linalg.norm(Vo)))
                if k % 2
                else None
            )
            objs[f"s{k}"] = SceneObject(
                f"s{k}", SphereShape(r), pose_from(np.eye(3), start), motion=motion
            )
        world = World(objs)
        risk = sweep.OcclusionRisk(world, ["hero"], horizon=H, samples=samples)
        calls: list = []
        real = risk._cull_pieces

        def spy(cand, *a, _c=calls, _f=real):
            _c.append(a)
            return _f(cand, *a)

        risk._cull_pieces = spy  # type: ignore[method-assign]
        risk.predict(T_wc, v_cam, 0.0)
        assert calls
        swp, vl, sp_o, m = calls[0]
        vc, vt = float(np.linalg.norm(swp.Vc)), float(np.linalg.norm(swp.Vt))
        for k in range(len(risk.names)):
            one = np.array([k])
            scalar = real(one, swp, vl, sp_o, m)
            array = risk._cull_pieces_array(one, swp, vl, sp_o, m)
            assert scalar.tolist() == array.tolist()
            hit = bool(risk._may_hit(one, swp, risk._tau, 0.5 * dtau, sp_o, vc, vt).any())
            assert scalar.size or not hit
            kept += scalar.size
            dropped += 1 - scalar.size
            hits += hit
        for size in (2, 3, sweep._SCALAR_CULL):
            group = rng.choice(len(risk.names), size, replace=False)
            assert (
                real(group, swp, vl, sp_o, m).tolist()
                == risk._cull_pieces_array(group, swp, vl, sp_o, m).tolist()
            )
    assert kept > 100 and dropped > 100 and hits > 20
