"""The zoom column of every feature kind, against finite differences (docs/zoom.md).

A zoomed measurement is ``z**p s(1)``; the seventh column of the interaction matrix is
``p s`` (``d s / d ln z``) and the six twist columns are ``diag(z**p) L(s / z**p)``. Both
are checked by central differences at a zoom away from 1, as the twist columns of the
other feature tests are. Independently of the exponents, the zoomed features are also
computed from the image itself, scaled by ``z`` about the principal point (points,
lines refitted, ellipse moments of a sampled contour), which is what ``p`` must match.
"""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.features.centroid import CentroidFeature
from shotkit.features.circle import CircleFeature
from shotkit.features.cylinder import CylinderFeature
from shotkit.features.depth import DepthFeature
from shotkit.features.line import LineFeature
from shotkit.features.point import PointFeature
from shotkit.features.segment import SegmentFeature
from shotkit.features.sphere import SphereFeature
from shotkit.features.zoom import zoom_powers, zoom_scale, zoomed_interaction
from shotkit.geometry import se3
from shotkit.geometry.primitives import Sphere

SEEDS = range(12)
EPS = 1e-6


def _case(fd, kind, rng):
    """(feature, camera-frame primitive) of one kind."""
    if kind == "point":
        return PointFeature(1), fd.camera_points(rng, 1)
    if kind == "points":
        return PointFeature(4), fd.camera_points(rng, 4)
    if kind == "centroid":
        return CentroidFeature(3), fd.camera_points(rng, 3)
    if kind == "segment":
        return SegmentFeature("endpoints"), fd.camera_points(rng, 2)
    if kind == "segment_polar":
        return SegmentFeature("polar"), fd.camera_points(rng, 2)
    if kind == "line":
        return LineFeature(), fd.camera_line(rng)
    if kind == "sphere":
        return SphereFeature("centre_size"), fd.camera_sphere(rng)
    if kind == "sphere_moments":
        return SphereFeature("moments"), fd.camera_sphere(rng)
    if kind == "circle":
        return CircleFeature(), fd.camera_circle(rng)
    if kind == "cylinder":
        return CylinderFeature(), fd.camera_cylinder(rng)
    assert kind == "depth"
    return DepthFeature(z_star=rng.uniform(0.5, 5.0)), fd.camera_points(rng, 1)


KINDS = [
    "point", "points", "centroid", "segment", "segment_polar", "line", "sphere",
    "sphere_moments", "circle", "cylinder", "depth",
]  # fmt: skip


def _zoomed(f, T_wc, prim, log_z):
    p = zoom_powers(f)
    return zoom_scale(p, log_z) * f.measure(se3.inv(T_wc), prim)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind", KINDS)
def test_zoom_interaction_matches_finite_differences(fd, kind, seed):
    rng = np.random.default_rng(12000 + seed)
    T_wc = fd.random_pose(rng)
    f, prim_c = _case(fd, kind, rng)
    prim = fd.to_world(T_wc, prim_c)
    log_z = rng.uniform(-0.7, 0.7)  # a zoom of 0.5x to 2x
    T_cw = se3.inv(T_wc)
    s1 = f.measure(T_cw, prim)
    p = zoom_powers(f)
    scale = zoom_scale(p, log_z)
    s = scale * s1
    L = zoomed_interaction(f.interaction(s1, f.depth(T_cw, prim)), s, scale, p)
    assert L.shape == (f.dim, 7)
    cols = []
    for i in range(6):
        xi = np.zeros(6)
        xi[i] = EPS
        sp = _zoomed(f, T_wc @ se3.exp(xi), prim, log_z)
        sm = _zoomed(f, T_wc @ se3.exp(-xi), prim, log_z)
        cols.append(f.error(sp, sm) / (2 * EPS))
    sp = _zoomed(f, T_wc, prim, log_z + EPS)
    sm = _zoomed(f, T_wc, prim, log_z - EPS)
    cols.append(f.error(sp, sm) / (2 * EPS))
    Lfd = np.stack(cols, axis=1)
    gap = float(np.max(np.abs(Lfd - L)) / max(1.0, float(np.max(np.abs(L)))))
    assert gap < fd.RTOL, f"zoomed interaction differs from finite differences by {gap:.3e}"


def _image_scaled(P_c, z):
    """Image points (m, 2) of camera-frame points (m, 3) under zoom ``z``."""
    return z * P_c[:, :2] / P_c[:, 2:3]


def _rho_theta(xy0, xy1, near):
    """(rho, theta) of the image line through two points, on ``near``'s branch."""
    d = xy1 - xy0
    theta = np.arctan2(d[0], -d[1])  # the normal (cos, sin) is perpendicular to d
    rho = np.cos(theta) * xy0[0] + np.sin(theta) * xy0[1]
    cand = [np.array([rho, theta]), np.array([-rho, theta + np.pi])]
    return min(cand, key=lambda c: abs(LineFeature().error(c, near)[1]))


def _circle_points(c, n, r, m=20000):
    a = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(n, a)
    t = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
    return c + r * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize(
    "kind", ["point", "points", "centroid", "segment_polar", "line", "circle", "sphere_moments"]
)
def test_exponents_match_the_zoomed_image(fd, polygon, kind, seed):
    rng = np.random.default_rng(12500 + seed)
    f, prim = _case(fd, kind, rng)  # camera frame: T_cw = I
    z = float(np.exp(rng.uniform(-0.7, 0.7)))
    want = z ** zoom_powers(f) * f.measure(np.eye(4), prim)
    if kind in ("point", "points"):
        got = _image_scaled(prim.P, z).reshape(-1)
    elif kind == "centroid":
        got = _image_scaled(prim.P, z).mean(axis=0)
    elif kind == "segment_polar":
        a, b = _image_scaled(prim.P, z)
        d = b - a
        got = np.array([*(0.5 * (a + b)), np.hypot(*d), np.arctan2(d[1], d[0])])
    elif kind == "line":
        P = np.stack([prim.p, prim.p + 0.5 * prim.d])
        a, b = _image_scaled(P, z)
        got = _rho_theta(a, b, want)
    else:
        if kind == "circle":
            c, n, r = prim.c, prim.n, prim.r
        else:  # the limb circle of the sphere: plane O.X = d^2 - R^2
            O, R = prim.c, prim.r
            d2 = float(O @ O)
            c, n, r = O * (d2 - R * R) / d2, O / np.sqrt(d2), R * np.sqrt(d2 - R * R) / np.sqrt(d2)
        got = polygon(_image_scaled(_circle_points(c, n, r), z))
        np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-7)
        return
    np.testing.assert_allclose(f.error(got, want), 0.0, atol=1e-12)


def test_depth_and_angles_do_not_zoom():
    assert tuple(zoom_powers(DepthFeature())) == (0.0,)
    assert tuple(zoom_powers(LineFeature())) == (1.0, 0.0)
    assert tuple(zoom_powers(CylinderFeature())) == (1.0, 0.0, 1.0, 0.0)
    assert tuple(zoom_powers(SegmentFeature("polar"))) == (1.0, 1.0, 1.0, 0.0)


def test_a_feature_without_exponents_cannot_zoom():
    class Plain:
        kind = "plain"

    with pytest.raises(TypeError, match="cannot be zoomed"):
        zoom_powers(Plain())  # type: ignore[arg-type]


def test_a_centred_sphere_grows_with_the_zoom():
    f = SphereFeature()
    s1 = f.measure(np.eye(4), Sphere(np.array([0.0, 0.0, 4.0]), 0.5))
    p = zoom_powers(f)
    s = zoom_scale(p, np.log(2.0)) * s1
    np.testing.assert_allclose(s, [0.0, 0.0, 2.0 * 0.5 / 4.0], atol=1e-15)
    L = zoomed_interaction(f.interaction(s1, np.array([4.0])), s, zoom_scale(p, np.log(2.0)), p)
    np.testing.assert_allclose(L[:, 6], [0.0, 0.0, 0.25], atol=1e-15)  # d a / d ln z = a
