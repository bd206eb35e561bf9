"""MaximizeContrast: the stretching term, the gradient against finite differences.

The contrast ``E = sum ||grad I||^2 dA`` is a noisy function of the camera pose even
with the analytic (float) sphere: near the limb the shading's gradient is large and
every pixel that enters or leaves the region moves ``E``. The exact check therefore
uses a 640 x 480 image, a region 12 pixels off the silhouette and a 3-pixel smoothing
(the same physical scales as 160 x 120 with 3 and 0.75), and fits a slope over
+-0.01 m / rad: there the analytic gradient matches on the axes the slope resolves
(measured: within 10 % on vx and vz). Per pixel, away from the border, the predicted
``dG/dt`` matches finite differences of ``G`` (correlation > 0.9, sums within 10 %):
without the stretching term the derivative along the optical axis has the wrong sign.

Resolution matters more than for the intensity: at 160 x 120 the ball is 30 pixels
wide and the measured contrast is dominated by discretization (even with the analytic
sphere, a roll about the optical axis, which leaves the continuous energy unchanged,
moves the measured one by ~20 % per radian: central differences are anisotropic), and
the analytic gradient comes out 1.5-4x smaller than fitted slopes. The rendered check
runs at 320 x 240: signs agree on the clear axes, magnitudes within a factor 2.5
(measured 0.52-1.23 on vx, vz, vy) and the direction within 0.9 in cosine.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import ndimage

from shotkit.geometry import se3
from shotkit.lighting import _image
from shotkit.lighting.contrast import MaximizeContrast, contrast_gradient
from shotkit.render.sensor import FakeSensor, RenderSensor, pixel_grid
from shotkit.scene.world import SceneObject, SphereShape, World
from shotkit.tasks.secondary import StepContext

from .conftest import CAMERA, CENTRE, LIGHT, RADIUS, orbit_pose


def fake(res: tuple[int, int]) -> FakeSensor:
    return FakeSensor(CENTRE, RADIUS, LIGHT, CAMERA, res, target="ball")


def fit_slopes(h, T: np.ndarray, axes: tuple[int, ...], span: float, k: int):
    eps = np.linspace(-span, span, k)
    slope, se = np.zeros(6), np.full(6, np.inf)
    for i in axes:
        hs = []
        for e in eps:
            d = np.zeros(6)
            d[i] = e
            hs.append(h(T @ se3.exp(d)))
        p, cov = np.polyfit(eps, hs, 1, cov=True)
        slope[i], se[i] = p[0], math.sqrt(cov[0, 0])
    return slope, se


@pytest.mark.parametrize("az", [90.0, 45.0])
def test_gradient_matches_finite_differences_of_the_analytic_sphere(az: float) -> None:
    s = fake((640, 480))
    T = orbit_pose(az)

    def h(Tx: np.ndarray) -> float:
        o = s.observe(Tx, 0.0)
        return -contrast_gradient(o, o.mask, erode=12, sigma=3.0)[0]

    o = s.observe(T, 0.0)
    E, g, n = contrast_gradient(o, o.mask, erode=12, sigma=3.0)
    assert E > 0 and n > 4000
    axes = (0, 2, 4)
    slope, se = fit_slopes(h, T, axes, 0.01, 9)
    clear = (np.abs(slope) > 4 * se) & (np.abs(slope) > 0.2 * np.abs(slope).max())
    assert clear[2]  # the optical axis always
    assert np.all(np.sign(g[clear]) == np.sign(slope[clear]))
    assert np.allclose(g[clear], slope[clear], rtol=0.15, atol=0), (g, slope, se)


def test_stretching_term_per_pixel() -> None:
    """``dG/dt = -grad G . u - 2 (Ix^2 u1_x + Ix Iy (u1_y + u2_x) + Iy^2 u2_y)`` at
    fixed pixels deep inside the ball, against finite differences of ``G``."""
    s = fake((640, 480))
    T = orbit_pose(60.0)
    cam = s.camera
    fx, fy = cam.fx, cam.fy

    def grads(o):
        Iu, Iv = _image.central(o.gray)
        return fx * Iu, fy * Iv

    o = s.observe(T, 0.0)
    deep = ndimage.binary_erosion(o.mask, iterations=15)
    x, y = pixel_grid(cam)
    X, Y = np.meshgrid(x, y)
    rho = np.where(o.mask, 1.0 / np.where(o.mask, o.depth, 1.0), 0.0)
    ru, rv = _image.central(rho)
    rx, ry = fx * ru, fy * rv
    Ix, Iy = grads(o)
    G = Ix**2 + Iy**2
    Gu, Gv = _image.central(G)
    Gx, Gy = fx * Gu, fy * Gv
    sums = []
    for i in range(6):
        v = np.zeros(6)
        v[i] = 1.0
        u1 = -rho * v[0] + X * rho * v[2] + X * Y * v[3] - (1 + X * X) * v[4] + Y * v[5]
        u2 = -rho * v[1] + Y * rho * v[2] + (1 + Y * Y) * v[3] - X * Y * v[4] - X * v[5]
        u1x = -rx * v[0] + (rho + X * rx) * v[2] + Y * v[3] - 2 * X * v[4]
        u2y = -ry * v[1] + (rho + Y * ry) * v[2] + 2 * Y * v[3] - X * v[4]
        cross = -ry * v[0] - rx * v[1] + (X * ry + Y * rx) * v[2] + X * v[3] - Y * v[4]
        advect = -(Gx * u1 + Gy * u2)
        pred = advect - 2 * (Ix * Ix * u1x + Ix * Iy * cross + Iy * Iy * u2y)
        d = 1e-3 * v
        Gp = sum(a * a for a in grads(s.observe(T @ se3.exp(d), 0.0)))
        Gm = sum(a * a for a in grads(s.observe(T @ se3.exp(-d), 0.0)))
        fd = (Gp - Gm) / 2e-3
        if i == 5:  # a roll only moves the pattern
            assert np.corrcoef(fd[deep], pred[deep])[0, 1] > 0.7
            continue
        assert np.corrcoef(fd[deep], pred[deep])[0, 1] > 0.9
        sums.append((pred[deep].sum(), fd[deep].sum()))
        if i == 2:  # along the optical axis the advection alone has the wrong sign
            assert np.sign(advect[deep].sum()) != np.sign(fd[deep].sum())
    p, f = np.array(sums).T
    assert np.allclose(p, f, rtol=0, atol=0.1 * np.abs(f).max())


def test_evaluate_metrics_and_empty_view() -> None:
    T0 = np.eye(4)
    T0[:3, 3] = CENTRE
    world = World({"ball": SceneObject("ball", SphereShape(RADIUS), T0)})
    s = fake((160, 120))
    ev = MaximizeContrast("ball").evaluate(StepContext(0.0, orbit_pose(60.0), world, CAMERA, s))
    assert ev.metrics is not None and ev.metrics["contrast"] == pytest.approx(-ev.value)
    assert ev.value < 0
    away = orbit_pose(60.0) @ se3.exp(np.array([0, 0, 0, 0, np.pi, 0]))
    ev = MaximizeContrast("ball").evaluate(StepContext(0.0, away, world, CAMERA, s))
    assert ev.value == 0.0 and np.all(ev.gradient == 0) and math.isnan(ev.metrics["contrast"])


def test_energy_does_not_depend_on_the_resolution() -> None:
    T = orbit_pose(60.0)
    e = []
    for res, er, sig in (((320, 240), 6, 1.5), ((640, 480), 12, 3.0)):
        o = fake(res).observe(T, 0.0)
        e.append(contrast_gradient(o, o.mask, er, sig)[0])
    assert e[0] == pytest.approx(e[1], rel=0.1)


@pytest.mark.render
def test_gradient_against_rendered_finite_differences(light_sphere_world) -> None:
    """At 320 x 240 (the ball 60 pixels wide), region 4 pixels off the silhouette."""
    gs, slopes = [], []
    with RenderSensor(light_sphere_world, CAMERA, (320, 240), "ball") as s:

        def h(Tx: np.ndarray) -> float:
            o = s.observe(Tx, 0.0)
            return -contrast_gradient(o, o.mask, erode=4, sigma=1.5)[0]

        for az in (130.0, 90.0, 45.0):
            T = orbit_pose(az)
            o = s.observe(T, 0.0)
            g = contrast_gradient(o, o.mask, erode=4, sigma=1.5)[1]
            # the roll wz is left out: E is invariant under it, but the pixel grid's
            # anisotropy makes the measured E change by a few per cent per radian
            slope, se = fit_slopes(h, T, (0, 1, 2, 3, 4), 0.03, 13)
            clear = (np.abs(slope) > 4 * se) & (np.abs(slope) > 0.2 * np.abs(slope).max())
            assert clear[0]
            assert np.all(np.sign(g[clear]) == np.sign(slope[clear]))
            ratio = g[clear] / slope[clear]
            assert np.all((ratio > 1 / 2.5) & (ratio < 2.5)), (g, slope, se)
            gs.append(g[:5])
            slopes.append(slope[:5])
    a, b = np.concatenate(gs), np.concatenate(slopes)
    assert a @ b / (np.linalg.norm(a) * np.linalg.norm(b)) > 0.9
