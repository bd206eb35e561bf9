"""The task-priority QP law: equal to the projection law when nothing binds, priorities,
degradation without NaN, the bound polytopes, determinism."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.spatial import HalfspaceIntersection

from shotkit.tasks.control import ControlSettings, LawState, control_law
from shotkit.tasks.gain import AdaptiveGain, ConstantGain
from shotkit.tasks.qp import (
    ACCELERATION,
    BACKENDS,
    DAMPER,
    POLY_SCALE,
    VELOCITY,
    Inequalities,
    Level,
    bound_rows,
    left_jacobian,
    qp_law,
    solve_hierarchy,
)

LOCKS = [
    (True,) * 6,
    (True, False, True, True, True, False),  # corridor: vy, wz locked
    (False, False, False, True, True, True),  # tripod
]


def _problem(rng, k=8):
    L = rng.normal(size=(k, 6))
    e = rng.normal(size=k) * 0.3
    return L, e


@pytest.mark.parametrize("free", LOCKS)
@pytest.mark.parametrize("k", [2, 6, 8])
def test_equals_the_projection_law_when_nothing_binds(rng, free, k):
    for gain, smooth, ff in [
        (ConstantGain(1.5), None, 0.0),
        (AdaptiveGain(4.0, 0.5, 30.0), 2.0, 1.0),
    ]:
        s = ControlSettings(gain=gain, free_axes=free, smooth_start=smooth, feedforward=ff)
        q = replace_solver(s)
        for _ in range(5):
            L, e = _problem(rng, k)
            ds = rng.normal(size=k)
            e0 = rng.normal(size=int(sum(free)))
            ref = control_law(L, e, s, LawState(0.7, e0), None, ds)
            out = qp_law([(L, e, ds)], q, 0.02, LawState(0.7, e0), None)
            np.testing.assert_allclose(out.v, ref.v, atol=1e-9, rtol=0)
            assert out.lam == ref.lam and out.rank == ref.rank
            assert out.active == 0 and out.sacrificed == -1
            locked = ~np.asarray(free)
            assert np.all(out.v[locked] == 0.0)
            # with a secondary motion too: the last level is P v_sec, as in eq. 9
            sec = rng.normal(size=6)
            ref = control_law(L, e, s, LawState(0.7, e0), sec, ds)
            out = qp_law([(L, e, ds)], q, 0.02, LawState(0.7, e0), sec)
            np.testing.assert_allclose(out.v, ref.v, atol=1e-9, rtol=0)


def replace_solver(s: ControlSettings, **kw) -> ControlSettings:
    from dataclasses import replace

    return replace(s, solver="qp", **kw)


def test_level_two_does_not_disturb_level_one(rng):
    """Two image levels that conflict: level 1 holds exactly, level 2 is the least-squares
    optimum in its null space; also when a bound makes the solver take the QP path."""
    s = ControlSettings(gain=ConstantGain(1.0), solver="qp")
    for _ in range(10):
        L1, e1 = _problem(rng, 3)
        L2, e2 = _problem(rng, 5)
        out = qp_law([(L1, e1, None), (L2, e2, None)], s, 0.02)
        np.testing.assert_allclose(L1 @ out.v, -e1, atol=1e-9)
        # level 2: optimum over v = v1 + Z y
        Vt = np.linalg.svd(L1)[2]
        Z = Vt[3:].T
        y = np.linalg.lstsq(L2 @ Z, -e2 - L2 @ (np.linalg.pinv(L1) @ -e1), rcond=None)[0]
        np.testing.assert_allclose(out.v, np.linalg.pinv(L1) @ -e1 + Z @ y, atol=1e-9)
        # a speed bound that binds the second level only
        v1 = np.linalg.pinv(L1) @ -e1
        cap = 1.05 * max(np.linalg.norm(v1[:3]), 1e-3) / POLY_SCALE
        if np.linalg.norm(out.v[:3]) <= cap:
            continue
        b = replace_solver(s, max_linear=cap)
        out_b = qp_law([(L1, e1, None), (L2, e2, None)], b, 0.02)
        np.testing.assert_allclose(L1 @ out_b.v, -e1, atol=1e-7)
        assert np.linalg.norm(out_b.v[:3]) <= cap * (1 + 1e-9)
        assert out_b.sacrificed == 2 and out_b.active & VELOCITY


def test_infeasible_level_degrades_without_nan_and_reports_it(rng):
    """Level 1 asks for more speed than the bound: the bound holds, level 1 gives way
    (reported), nothing is NaN; the secondary level below cannot be worse off."""
    s = ControlSettings(gain=ConstantGain(50.0), max_linear=0.5, max_angular=0.3, solver="qp")
    for _ in range(10):
        L, e = _problem(rng, 6)
        out = qp_law([(L, e, None)], s, 0.02, secondary=rng.normal(size=6))
        assert np.all(np.isfinite(out.v))
        assert np.linalg.norm(out.v[:3]) <= 0.5 + 1e-9
        assert np.linalg.norm(out.v[3:]) <= 0.3 + 1e-9
        assert out.sacrificed == 1 and out.active & VELOCITY


def test_infeasible_dampers_take_the_least_slack(rng):
    """A damper that the acceleration bound cannot honour (the camera is already moving
    fast toward the obstacle): slack, reported as level 0, the acceleration kept."""
    s = ControlSettings(gain=ConstantGain(1.0), max_linear_accel=3.0, solver="qp")
    v_prev = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    G = np.zeros((1, 6))
    G[0, 2] = 1.0  # approach speed along +z at most 0.5 m/s
    ineq = Inequalities(G, np.array([0.5]))
    L, e = _problem(rng, 2)
    out = qp_law([(L, e, None)], s, 0.02, LawState(v_prev=v_prev), inequalities=[ineq])
    assert np.all(np.isfinite(out.v))
    assert out.sacrificed == 0
    assert out.active & DAMPER and out.active & ACCELERATION
    # as slow as the acceleration allows: 2 - 3 * 0.02 (to the margin of the polytope)
    assert out.v[2] == pytest.approx(2.0 - POLY_SCALE * 0.06, abs=1e-6)
    assert out.slack == pytest.approx(out.v[2] - 0.5, abs=1e-6)
    assert np.linalg.norm(left_jacobian(np.zeros(3)) @ out.v[:3] - v_prev[:3]) <= 0.06 + 1e-9


def test_acceleration_rows_bound_the_inertial_velocity_change(rng):
    """``lo <= G v <= hi`` implies ``||V_p v - V_p^T v_p|| <= a dt`` and
    ``||w - w_p|| <= alpha dt`` for every twist (checked on the polytope's vertices)."""
    dt, a, al = 0.02, 3.0, math.radians(180)
    for free in LOCKS:
        s = ControlSettings(free_axes=free, max_linear_accel=a, max_angular_accel=al, solver="qp")
        for _ in range(5):
            vp = rng.normal(size=6) * np.asarray(free)
            G, lo, hi, _, _ = bound_rows(s, vp, dt)
            assert np.all(lo <= hi)
            idx = np.flatnonzero(free)
            lin = idx[idx < 3].size
            # sample the feasible set at its boundary: solve along random directions
            for _ in range(10):
                c = rng.normal(size=idx.size)
                x = BACKENDS["daqp"](1e-6 * np.eye(idx.size), -c, G, lo, hi)
                assert x is not None
                v = np.zeros(6)
                v[idx] = x
                Vp = left_jacobian(vp[3:] * dt)
                if lin:
                    assert np.linalg.norm(Vp @ v[:3] - Vp.T @ vp[:3]) <= a * dt * (1 + 1e-6)
                if idx.size > lin:
                    assert np.linalg.norm(v[3:] - vp[3:]) <= al * dt * (1 + 1e-6)


def test_polytope_lies_in_the_unit_ball_and_touches_it():
    D = np.array([d for d in itertools.product((-1, 0, 1), repeat=3) if any(d)], dtype=float)
    D /= np.linalg.norm(D, axis=1)[:, None]
    hs = np.hstack([D, -POLY_SCALE * np.ones((len(D), 1))])
    r = np.linalg.norm(HalfspaceIntersection(hs, np.zeros(3)).intersections, axis=1)
    assert r.max() == pytest.approx(1.0, abs=1e-12)


def test_hierarchy_reports_infeasible_rows_as_none():
    G = np.array([[1.0, 0.0], [-1.0, 0.0]])
    lo = np.array([-np.inf, -np.inf])
    hi = np.array([-1.0, -1.0])  # x <= -1 and x >= 1
    res = solve_hierarchy([Level(np.eye(2), np.ones(2))], G, lo, hi, 1e-6, BACKENDS["daqp"])
    assert res.x is None


@pytest.mark.parametrize("name", sorted(BACKENDS))
def test_backends_agree(rng, name):
    pytest.importorskip(name)
    for _ in range(10):
        n, m = 6, 30
        A = rng.normal(size=(n, n))
        H = A @ A.T + 0.1 * np.eye(n)
        f = rng.normal(size=n)
        G = rng.normal(size=(m, n))
        lo, hi = -rng.uniform(0.1, 1, m), rng.uniform(0.1, 1, m)
        ref = BACKENDS["daqp"](H, f, G, lo, hi)
        x = BACKENDS[name](H, f, G, lo, hi)
        assert ref is not None and x is not None
        np.testing.assert_allclose(x, ref, atol=1e-6)


def test_speed_bounds_are_built_once_and_equal_bound_rows(rng):
    """Without acceleration bounds the rows do not depend on the previous twist: qp_law
    reuses one read-only copy, bit for bit bound_rows'; with them, they are rebuilt."""
    from shotkit.tasks.qp import _bounds

    speed = ControlSettings(max_linear=0.7, max_angular=1.1, solver="qp")
    accel = ControlSettings(max_linear=0.7, max_linear_accel=2.0, solver="qp")
    v_prev = rng.normal(size=6)
    first = _bounds(speed, LawState(), 0.02)
    assert all(
        a is b for a, b in zip(first, _bounds(speed, LawState(v_prev=v_prev), 0.02), strict=True)
    )
    for a, b in zip(first, bound_rows(speed, v_prev, 0.02), strict=True):
        assert a.tobytes() == b.tobytes() and not a.flags.writeable
    for a, b in zip(
        _bounds(accel, LawState(v_prev=v_prev), 0.02), bound_rows(accel, v_prev, 0.02), strict=True
    ):
        assert a.tobytes() == b.tobytes()
    assert (
        _bounds(accel, LawState(v_prev=v_prev), 0.02)[1].tobytes()
        != _bounds(accel, LawState(), 0.02)[1].tobytes()
    )


@pytest.mark.parametrize("zoom", [False, True])
def test_the_row_by_row_check_is_the_stacked_one(rng, zoom):
    """``qp_law`` keeps the projection law's twist when it satisfies every soft row: the
    check goes row block by row block (``_holds``, no stacking) and must decide as the
    stacked rows over the free axes do (``_soft_rows``), whatever the locks, with rows
    over the twist alone (6 columns) and rows with the zoom's column (7)."""
    from shotkit.tasks.qp import FEAS_TOL, _holds, _soft_rows
    from shotkit.tasks.zoom import ZoomSettings

    decided = {True: 0, False: 0}
    for free in itertools.product([True, False], repeat=6):
        if not any(free):
            continue
        z = ZoomSettings(50.0, -1.0, 1.0) if zoom else None
        s = ControlSettings(gain=ConstantGain(1.0), free_axes=free, solver="qp", zoom=z)
        for _ in range(4):
            blocks = [
                Inequalities(rng.normal(size=(int(m), c)), rng.normal(scale=0.5, size=int(m)))
                for m, c in zip(
                    rng.integers(0, 4, size=3),
                    [6, 7 if zoom else 6, 6],
                    strict=True,
                )
            ]
            x = rng.normal(scale=0.3, size=s.free_index.size)
            Gs, hs = _soft_rows(blocks, s)
            stacked = bool(np.all(Gs @ x <= hs + FEAS_TOL))
            assert _holds(blocks, x, s) == stacked
            decided[stacked] += 1
    assert min(decided.values()) > 20
