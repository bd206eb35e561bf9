"""The control law: null-space projector, locked axes, saturation, smooth start, feed-forward."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.scene.world import BoxShape, SceneObject, World
from shotkit.tasks.control import (
    ALL_FREE,
    TRIPOD,
    ControlSettings,
    LawState,
    control_law,
    null_space_projector,
    saturate,
)
from shotkit.tasks.gain import AdaptiveGain, ConstantGain
from shotkit.tasks.secondary import KeepDistance, MoveToward, StepContext

PTS = {
    1: np.array([[0.02, -0.03, 0.0]]),
    2: np.array([[-0.1, -0.05, 0.0], [0.12, 0.08, 0.04]]),
    3: np.array([[-0.1, -0.1, 0.0], [0.1, -0.1, 0.02], [0.0, 0.12, -0.03]]),
    4: np.array([[-0.1, -0.1, 0.0], [0.1, -0.1, 0.0], [0.1, 0.1, 0.0], [-0.1, 0.1, 0.0]]),
}
RANK = {1: 2, 2: 4, 3: 6, 4: 6}
CAMERA = PinholeCamera.from_fov(60.0, 640, 480)
WORLD = World({"target": SceneObject("target", BoxShape(np.full(3, 0.2)), np.eye(4))})


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_projector_properties(rng, make_viewing_pose, point_matrices, n):
    for _ in range(20):
        _, _, L = point_matrices(make_viewing_pose(rng), PTS[n])
        P = null_space_projector(L)
        np.testing.assert_allclose(L @ P, 0.0, atol=1e-12)
        np.testing.assert_allclose(P @ P, P, atol=1e-12)
        np.testing.assert_allclose(P, P.T, atol=1e-12)
        assert np.trace(P) == pytest.approx(6 - RANK[n], abs=1e-12)
        out = control_law(L, np.zeros(L.shape[0]), ControlSettings())
        assert out.rank == RANK[n]
        np.testing.assert_allclose(out.P, P, atol=1e-12)


def test_projector_is_zero_at_full_rank(rng, make_viewing_pose, point_matrices):
    for _ in range(20):
        _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
        out = control_law(L, rng.normal(scale=0.01, size=8), ControlSettings())
        assert out.rank == 6
        np.testing.assert_allclose(out.P, np.zeros((6, 6)), atol=1e-13)
        assert out.cond == pytest.approx(np.linalg.cond(L), rel=1e-10)


def test_classic_law(rng, make_viewing_pose, point_matrices):
    for n in (1, 2, 4):
        _, _, L = point_matrices(make_viewing_pose(rng), PTS[n])
        e = rng.normal(scale=0.05, size=2 * n)
        out = control_law(L, e, ControlSettings(ConstantGain(0.7)))
        np.testing.assert_allclose(out.e1, np.linalg.pinv(L) @ e, rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(out.v, -0.7 * np.linalg.pinv(L) @ e, rtol=1e-10, atol=1e-14)
        assert out.lam == 0.7
        if n < 4:  # full row rank: the error decays exactly as e' = -lambda e
            np.testing.assert_allclose(L @ out.v, -0.7 * e, rtol=1e-10, atol=1e-14)


def test_adaptive_gain_evaluated_on_inf_norm_of_e1(rng, make_viewing_pose, point_matrices):
    gain = AdaptiveGain(4.0, 0.4, 30.0)
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    e = rng.normal(scale=0.05, size=8)
    out = control_law(L, e, ControlSettings(gain))
    e1 = np.linalg.pinv(L) @ e
    assert out.lam == pytest.approx(gain(float(np.max(np.abs(e1)))), rel=1e-12)
    np.testing.assert_allclose(out.v, -out.lam * e1, rtol=1e-10, atol=1e-14)


def _ctx(T_wc: np.ndarray) -> StepContext:
    return StepContext(0.0, T_wc, WORLD, CAMERA)


@pytest.mark.parametrize("n", [1, 2])
@pytest.mark.parametrize("kind", ["move_toward", "keep_distance"])
def test_secondary_motion_keeps_primary_features(rng, make_viewing_pose, point_matrices, n, kind):
    """A tiny step along -P g leaves s unchanged to first order and lowers h."""
    pts = PTS[n]
    eps = 1e-6
    for _ in range(10):
        T_wc = make_viewing_pose(rng)
        if kind == "move_toward":
            cost = MoveToward(rng.normal(scale=2.0, size=3))
        else:
            cost = KeepDistance("target", float(rng.uniform(2.5, 4.0)))
        ev = cost.evaluate(_ctx(T_wc))
        s, _, L = point_matrices(T_wc, pts)
        out = control_law(L, np.zeros(2 * n), ControlSettings(), secondary=ev.gradient)
        v = out.v
        np.testing.assert_allclose(v, -out.P @ ev.gradient, atol=1e-15)
        assert np.linalg.norm(v) > 1e-3 * np.linalg.norm(ev.gradient)  # not trivially 0
        np.testing.assert_allclose(L @ v, 0.0, atol=1e-13 * np.linalg.norm(ev.gradient))

        s_after, _, _ = point_matrices(T_wc @ se3.exp(eps * v), pts)
        assert np.linalg.norm(s_after - s) < 1e-4 * eps * np.linalg.norm(v)
        # for contrast, the unprojected gradient step moves them at first order
        s_raw, _, _ = point_matrices(T_wc @ se3.exp(-eps * ev.gradient), pts)
        np.testing.assert_allclose(
            (s_raw - s) / eps, -L @ ev.gradient, rtol=0, atol=1e-4 * np.linalg.norm(ev.gradient)
        )

        h_after = cost.evaluate(_ctx(T_wc @ se3.exp(eps * v))).value
        assert h_after < ev.value
        # and it decreases at the first-order rate g . v = -g' P g
        assert (h_after - ev.value) / eps == pytest.approx(ev.gradient @ v, rel=1e-4)


def test_secondary_does_not_disturb_primary_decay(rng, make_viewing_pose, point_matrices):
    """With L of full row rank, L v = -lambda e whatever the secondary gradient."""
    for _ in range(10):
        _, _, L = point_matrices(make_viewing_pose(rng), PTS[2])
        e = rng.normal(scale=0.05, size=4)
        g = rng.normal(size=6)
        out = control_law(L, e, ControlSettings(ConstantGain(1.3)), secondary=g)
        np.testing.assert_allclose(L @ out.v, -1.3 * e, rtol=1e-9, atol=1e-13)
        classic = control_law(L, e, ControlSettings(ConstantGain(1.3)))
        np.testing.assert_allclose(out.v - classic.v, -out.P @ g, atol=1e-13)


def test_secondary_ignored_at_full_rank(rng, make_viewing_pose, point_matrices):
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    e = rng.normal(scale=0.05, size=8)
    a = control_law(L, e, ControlSettings())
    b = control_law(L, e, ControlSettings(), secondary=rng.normal(size=6))
    np.testing.assert_allclose(b.v, a.v, atol=1e-13)


@pytest.mark.parametrize("n", [1, 4])
def test_tripod_locks_translation(rng, make_viewing_pose, point_matrices, n):
    settings = ControlSettings(ConstantGain(0.8), free_axes=TRIPOD)
    for _ in range(10):
        _, _, L = point_matrices(make_viewing_pose(rng), PTS[n])
        e = rng.normal(scale=0.05, size=2 * n)
        g = rng.normal(size=6)
        out = control_law(L, e, settings, secondary=g)
        np.testing.assert_array_equal(out.v[:3], np.zeros(3))  # exactly zero
        Lr = L[:, 3:]  # only the free columns are inverted
        Lr_pinv = np.linalg.pinv(Lr)
        P = np.eye(3) - Lr_pinv @ Lr
        np.testing.assert_allclose(out.e1, Lr_pinv @ e, rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(out.v[3:], -0.8 * Lr_pinv @ e - P @ g[3:], rtol=1e-9, atol=1e-13)
        assert out.rank == min(2 * n, 3)
        assert out.P.shape == (3, 3)
        np.testing.assert_allclose(Lr @ out.P, 0.0, atol=1e-13)
        # not the same as inverting all of L and dropping the translation afterwards
        full = -0.8 * np.linalg.pinv(L) @ e
        assert np.linalg.norm(out.v[3:] - full[3:]) > 1e-3 * np.linalg.norm(full[3:])


def test_single_free_axis_dolly(rng, make_viewing_pose, point_matrices):
    free = (True, False, False, False, False, False)
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    e = rng.normal(scale=0.05, size=8)
    out = control_law(L, e, ControlSettings(ConstantGain(2.0), free_axes=free))
    c = L[:, 0]
    np.testing.assert_array_equal(out.v[1:], np.zeros(5))
    assert out.v[0] == pytest.approx(-2.0 * (c @ e) / (c @ c), rel=1e-12)
    assert out.rank == 1


def test_all_free_constant():
    assert ALL_FREE == (True,) * 6
    assert TRIPOD == (False, False, False, True, True, True)


def test_saturate_known_values():
    v = np.array([3.0, 4.0, 0.0, 0.0, 0.0, 1.0])
    np.testing.assert_allclose(saturate(v, 1.0, None), [0.6, 0.8, 0.0, 0.0, 0.0, 0.2])
    np.testing.assert_allclose(saturate(v, None, 0.5), [1.5, 2.0, 0.0, 0.0, 0.0, 0.5])
    np.testing.assert_allclose(saturate(v, 1.0, 0.1), [0.3, 0.4, 0.0, 0.0, 0.0, 0.1])
    np.testing.assert_array_equal(saturate(v, 10.0, 10.0), v)
    np.testing.assert_array_equal(saturate(v, None, None), v)


def test_saturate_random_preserves_direction(rng):
    for _ in range(100):
        v = rng.normal(size=6) * rng.uniform(0.01, 5.0)
        ml, ma = rng.uniform(0.1, 2.0), rng.uniform(0.1, 2.0)
        out = saturate(v, ml, ma)
        c = (out @ v) / (v @ v)
        assert 0.0 < c <= 1.0
        np.testing.assert_allclose(out, c * v, rtol=1e-14, atol=1e-15)
        nl, na = np.linalg.norm(out[:3]), np.linalg.norm(out[3:])
        assert nl <= ml * (1 + 1e-12)
        assert na <= ma * (1 + 1e-12)
        if c < 1.0:  # one limit is reached exactly
            assert min(abs(nl - ml) / ml, abs(na - ma) / ma) < 1e-12


def test_control_law_saturates_uniformly(rng, make_viewing_pose, point_matrices):
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    e = rng.normal(scale=0.2, size=8)
    free = control_law(L, e, ControlSettings(ConstantGain(5.0)))
    lim = control_law(L, e, ControlSettings(ConstantGain(5.0), max_linear=0.05, max_angular=0.1))
    c = (lim.v @ free.v) / (free.v @ free.v)
    assert c < 1.0
    np.testing.assert_allclose(lim.v, c * free.v, rtol=1e-13, atol=1e-16)
    assert np.linalg.norm(lim.v[:3]) <= 0.05 * (1 + 1e-12)
    assert np.linalg.norm(lim.v[3:]) <= 0.1 * (1 + 1e-12)
    np.testing.assert_array_equal(lim.e1, free.e1)  # gain and e1 before saturation


@pytest.mark.parametrize("gain", [ConstantGain(1.5), AdaptiveGain(4.0, 0.4, 30.0)])
def test_smooth_start(rng, make_viewing_pose, point_matrices, gain):
    mu = 4.0
    settings = ControlSettings(gain, smooth_start=mu)
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    e = rng.normal(scale=0.05, size=8)
    e1_0 = control_law(L, e, settings).e1  # what simulate records at t = 0
    np.testing.assert_allclose(e1_0, np.linalg.pinv(L) @ e, rtol=1e-10, atol=1e-16)
    out0 = control_law(L, e, settings, LawState(0.0, e1_0))
    np.testing.assert_array_equal(out0.v, np.zeros(6))  # exactly zero at t = 0
    # later: -lambda e1 + lambda e1(0) exp(-mu t), tending to the classic law
    e_later = 0.3 * e
    classic = control_law(L, e_later, ControlSettings(gain))
    for t in (0.1, 0.5, 2.0):
        out = control_law(L, e_later, settings, LawState(t, e1_0))
        np.testing.assert_allclose(
            out.v, classic.v + out.lam * e1_0 * math.exp(-mu * t), rtol=1e-12, atol=1e-16
        )
    late = control_law(L, e_later, settings, LawState(10.0, e1_0))
    np.testing.assert_allclose(late.v, classic.v, rtol=1e-12, atol=1e-17)


def test_smooth_start_off_without_initial(rng, make_viewing_pose, point_matrices):
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    e = rng.normal(scale=0.05, size=8)
    out = control_law(L, e, ControlSettings(smooth_start=None), LawState(0.0, np.ones(6)))
    np.testing.assert_allclose(out.v, -np.linalg.pinv(L) @ e, rtol=1e-10)


@pytest.mark.parametrize("alpha", [1.0, 0.5])
def test_feedforward_term(rng, make_viewing_pose, point_matrices, alpha):
    """ds_target from a translating target: alpha = 1 makes the camera follow it."""
    for _ in range(10):
        T_wc = make_viewing_pose(rng)
        _, _, L = point_matrices(T_wc, PTS[4])
        u = rng.normal(scale=0.3, size=3)  # target velocity, world frame
        T_cw = se3.inv(T_wc)
        ds = L @ (-(se3.adjoint(T_cw) @ np.concatenate([u, np.zeros(3)])))
        out = control_law(L, np.zeros(8), ControlSettings(feedforward=alpha), ds_target=ds)
        np.testing.assert_allclose(out.v, -alpha * np.linalg.pinv(L) @ ds, rtol=1e-9, atol=1e-14)
        # sign: the camera translates with the target (camera frame) and does not rotate
        np.testing.assert_allclose(out.v[:3], alpha * T_cw[:3, :3] @ u, rtol=1e-8, atol=1e-12)
        np.testing.assert_allclose(out.v[3:], 0.0, atol=1e-12)
        if alpha == 1.0:  # image motion fully cancelled
            np.testing.assert_allclose(L @ out.v + ds, 0.0, atol=1e-12)


def test_feedforward_off_ignores_target_motion(rng, make_viewing_pose, point_matrices):
    _, _, L = point_matrices(make_viewing_pose(rng), PTS[4])
    out = control_law(L, np.zeros(8), ControlSettings(feedforward=0.0), ds_target=np.ones(8))
    np.testing.assert_array_equal(out.v, np.zeros(6))
