"""Group framing: exact sphere extents, interaction rows against finite differences,
and the hard rows' rates."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.group import GroupFeature, GroupLimits, extent_rows, extents
from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.rotations import look_at

CAM = PinholeCamera.from_fov(50.0, 640, 360)


def test_extents_are_the_sphere_images_extremes(rng):
    for _ in range(5):
        P = rng.uniform([-1, -1, 3], [1, 1, 6], size=(1, 3))
        r = rng.uniform(0.1, 0.8, size=1)
        # brute force: X/Z and Y/Z over many points of the sphere
        u = rng.normal(size=(200000, 3))
        S = P + r[:, None] * u / np.linalg.norm(u, axis=1, keepdims=True)
        x, y = S[:, 0] / S[:, 2], S[:, 1] / S[:, 2]
        xl, xh, yl, yh = extents(P, r)
        assert xl[0] == pytest.approx(x.min(), abs=2e-4) and xh[0] == pytest.approx(
            x.max(), abs=2e-4
        )
        assert yl[0] == pytest.approx(y.min(), abs=2e-4) and yh[0] == pytest.approx(
            y.max(), abs=2e-4
        )
        assert xl[0] <= x.min() + 1e-12 and xh[0] >= x.max() - 1e-12  # never inside


def _group(rng):
    P = rng.uniform([-2, -1, 0.5], [2, 1, 2.0], size=(3, 3))
    r = np.array([0.15, 0.0, 0.3])
    return PointSet(P), r


def test_interaction_and_extent_rows_match_finite_differences(rng):
    for _ in range(6):
        prim, r = _group(rng)
        feat = GroupFeature(r, CAM.fx / CAM.width, CAM.fy / CAM.height)
        T_wc = look_at(rng.uniform([-1, -7, 1], [1, -5, 2]), prim.P.mean(axis=0))
        T_cw = se3.inv(T_wc)
        s = feat.measure(T_cw, prim)
        L = feat.interaction(s, feat.depth(T_cw, prim))
        h = 1e-6
        P = feat.depth(T_cw, prim)
        rows = extent_rows(P, r)
        for i in range(6):
            d = np.zeros(6)
            d[i] = h
            Tp, Tm = se3.inv(T_wc @ se3.exp(d)), se3.inv(T_wc @ se3.exp(-d))
            fd = (feat.measure(Tp, prim) - feat.measure(Tm, prim)) / (2 * h)
            np.testing.assert_allclose(L[:, i], fd, atol=1e-6)
            ep, em = extents(feat.depth(Tp, prim), r), extents(feat.depth(Tm, prim), r)
            for k in range(4):
                np.testing.assert_allclose(rows[k][:, i], (ep[k] - em[k]) / (2 * h), atol=1e-6)


def _edge_gaps(T_wc, P_w, r, margin=0.02):
    """Distances (normalized units, >= 0 inside) of the spheres' image extents to the
    frame's edges less ``margin``, seen from ``T_wc``: left, right, top, bottom (4n,)."""
    lo_x, hi_x = ((np.array([margin, 1 - margin]) * CAM.width - CAM.cx) / CAM.fx).tolist()
    lo_y, hi_y = ((np.array([margin, 1 - margin]) * CAM.height - CAM.cy) / CAM.fy).tolist()
    T_cw = se3.inv(T_wc)
    xl, xh, yl, yh = extents(P_w @ T_cw[:3, :3].T + T_cw[:3, 3], r)
    return np.concatenate([xl - lo_x, hi_x - xh, yl - lo_y, hi_y - yh])


def test_limit_rows_are_the_gap_rates(rng):
    """Each row says ``-d gap/dt <= rate gap``: ``-d gap/dt = G v + c`` with ``c`` the
    targets' own motion, so ``G v + (rate gap - upper)`` is ``-d gap/dt``: against
    central differences with the targets and the camera moving."""
    prim, r = _group(rng)
    feat = GroupFeature(r, CAM.fx / CAM.width, CAM.fy / CAM.height)
    lim = GroupLimits(feat, CAM, margin=0.02, distance=(2.0, 9.0), speed=0.5, reach=0.05)
    T_wc = look_at([0.3, -6.0, 1.5], prim.P.mean(axis=0))
    vel = rng.normal(size=(3, 3)) * 0.5  # world velocities of the targets
    v = rng.normal(size=6) * 0.3

    def gaps(T_wc_, P_w):
        dist = np.linalg.norm(T_wc_[:3, 3] - P_w.mean(axis=0))
        return np.concatenate([_edge_gaps(T_wc_, P_w, r), [9.0 - dist, dist - 2.0]])

    T_cw = se3.inv(T_wc)
    G, upper = lim.rows(T_cw, prim, vel @ T_cw[:3, :3].T)
    g0 = gaps(T_wc, prim.P)
    rx = 0.5 / 0.05  # speed / reach: the same in normalized units on both axes
    rate = np.concatenate([np.full(6, rx), np.full(6, rx), [2.0, 2.0]])
    h = 1e-6
    fd = (
        gaps(T_wc @ se3.exp(v * h), prim.P + vel * h)
        - gaps(T_wc @ se3.exp(-v * h), prim.P - vel * h)
    ) / (2 * h)
    np.testing.assert_allclose(G @ v + (rate * g0 - upper), -fd, atol=1e-6)


def test_preview_rows_frame_the_targets_ahead_to_first_order(rng):
    """A preview row of the targets ``tau`` s ahead says ``gap + tau d gap/dt >= 0``
    with the camera's part of ``d gap/dt`` only: ``G v - upper`` is
    ``-(gap / tau + d gap/dt)``, against central differences of the gaps of those
    targets with the camera moving along ``v``. The present rows come first, unchanged,
    and a target that will be behind the camera has no row."""
    prim, r = _group(rng)
    feat = GroupFeature(r, CAM.fx / CAM.width, CAM.fy / CAM.height)
    lim = GroupLimits(feat, CAM, margin=0.02, preview=2.0)
    assert lim.preview_times() == (1.0, 2.0)
    assert GroupLimits(feat, CAM).preview_times() == ()
    T_wc = look_at([0.3, -6.0, 1.5], prim.P.mean(axis=0))
    T_cw = se3.inv(T_wc)
    ahead_P = prim.P + np.array([[6.0, 0.0, 0.0], [-1.0, 0.0, 0.3], [0.0, 1.0, 0.0]])
    v = rng.normal(size=6) * 0.3

    def gaps(T_wc_, P_w):
        return _edge_gaps(T_wc_, P_w, r)

    G_now, up_now = lim.rows(T_cw, prim, None)
    G, upper = lim.rows(T_cw, prim, None, ahead=[(1.5, PointSet(ahead_P))])
    n = G_now.shape[0]
    np.testing.assert_array_equal(G[:n], G_now)
    np.testing.assert_array_equal(upper[:n], up_now)
    g0 = gaps(T_wc, ahead_P)
    assert (g0 < 0).any()  # the first target will be outside the frame the camera has now
    h = 1e-6
    fd = (gaps(T_wc @ se3.exp(v * h), ahead_P) - gaps(T_wc @ se3.exp(-v * h), ahead_P)) / (2 * h)
    np.testing.assert_allclose(G[n:] @ v - upper[n:], -(g0 / 1.5 + fd), atol=1e-6)
    # a target behind the camera then: rows for the two others only
    behind = ahead_P.copy()
    behind[1] = T_wc[:3, 3] - 2.0 * T_wc[:3, 2]
    G_b, _ = lim.rows(T_cw, prim, None, ahead=[(1.5, PointSet(behind))])
    assert G_b.shape[0] == n + 4 * 2
