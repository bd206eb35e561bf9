"""MaximizeIntensity: the gradient against finite differences, its sign, its metrics.

Reference for the exact checks: the FakeSensor's Lambertian sphere has a mean
intensity that can be written as an integral over the sphere (``conftest``), free of
pixels; its finite differences (1e-3 m / rad) are exact to ~1e-4. The analytic gradient
from a 320 x 240 image agrees to within 10 % on every axis that carries at least a
tenth of the gradient (measured: 1-5 %); from 160 x 120 to within 20 % on the axes that
carry a quarter (measured: 1-4 %; the small vy of the 45 deg view is 50 % off there: the
ball is 30 pixels wide).

Rendered images (pyrender, 8-bit, multisampled colour and single-sample label and
depth passes) make the measured ``h`` a staircase: one pixel entering the mask moves the
mean of ~750 pixels by ~5e-4, so a finite difference over 1e-3 m is noise (its values
scatter over +-0.3 where the gradient is ~0.05). The rendered check therefore fits a
slope to 13 samples over +-0.03 m / rad and takes its standard error from the fit;
an axis is "clearly non-zero" when its slope is over 4 standard errors and over a fifth
of the largest. There the sign must agree and the magnitude be within a factor 1.6
(measured at 160 x 120: 0.69-0.87 on vx; the analytic gradient is smaller because
pyrender's shading is not exactly Lambertian: its specular part grows at grazing
angles, along the limb where the lit crescent is), and the gradient's direction in the
null space of the focusing task (what the control uses) within 0.95 in cosine
(measured 0.98-0.998).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from shotkit.errors import ShotkitError
from shotkit.features.point import point_interaction
from shotkit.features.sphere import SphereFeature
from shotkit.geometry import se3
from shotkit.geometry.primitives import Sphere
from shotkit.geometry.rotations import look_at
from shotkit.lighting.intensity import (
    MaximizeIntensity,
    intensity_gradient,
    light_axis_distance,
)
from shotkit.render.sensor import FakeSensor, Observation, RenderSensor, pixel_grid
from shotkit.scene.world import Light, SceneObject, SphereShape, World
from shotkit.tasks.secondary import StepContext

from .conftest import CAMERA, CENTRE, LIGHT, RADIUS, orbit_pose

POSES = (130.0, 90.0, 45.0)


def fake(res: tuple[int, int]) -> FakeSensor:
    return FakeSensor(CENTRE, RADIUS, LIGHT, CAMERA, res, target="ball")


def fd_gradient(h: Callable[[np.ndarray], float], T: np.ndarray, eps: float) -> np.ndarray:
    g = np.zeros(6)
    for i in range(6):
        d = np.zeros(6)
        d[i] = eps
        g[i] = (h(T @ se3.exp(d)) - h(T @ se3.exp(-d))) / (2 * eps)
    return g


def null_space(T_wc: np.ndarray) -> np.ndarray:
    """Projector on the null space of the ball's focusing task (centre + size)."""
    feat, prim = SphereFeature(), Sphere(CENTRE, RADIUS)
    T_cw = se3.inv(T_wc)
    s = feat.measure(T_cw, prim)
    L = feat.interaction(s, feat.depth(T_cw, prim))
    return np.eye(6) - np.linalg.pinv(L) @ L


def cosine(a: np.ndarray, b: np.ndarray) -> float:
    return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))


@pytest.mark.parametrize("az", POSES)
@pytest.mark.parametrize(
    ("res", "rel", "share"), [((320, 240), 0.10, 0.2), ((160, 120), 0.2, 0.25)]
)
def test_gradient_matches_the_exact_derivative(
    az: float,
    res: tuple[int, int],
    rel: float,
    share: float,
    continuous_h: Callable[[np.ndarray], float],
) -> None:
    T = orbit_pose(az)
    obs = fake(res).observe(T, 0.0)
    mean, g, n = intensity_gradient(obs, obs.mask)
    ref = fd_gradient(continuous_h, T, 1e-3)
    assert n > 500
    assert mean == pytest.approx(-continuous_h(T), rel=0.15)
    big = np.abs(ref) >= share * np.abs(ref).max()
    assert np.all(np.sign(g[big]) == np.sign(ref[big]))
    assert np.allclose(g[big], ref[big], rtol=rel, atol=0)
    assert cosine(g, ref) > 0.99
    P = null_space(T)
    assert cosine(P @ g, P @ ref) > 0.99


def test_climbing_toward_the_light_lowers_h() -> None:
    """The sign: the orbit toward the light (in the focusing task's null space) makes
    the ball brighter, and ``g`` says so (``g . v < 0`` descends ``h``)."""
    sensor = fake((160, 120))
    T = orbit_pose(110.0)
    P = null_space(T)
    toward = T[:3, :3].T @ np.array([1.0, 0.0, 0.0])  # world +x (the light's side)
    v = P @ np.concatenate([toward, np.zeros(3)])
    obs = sensor.observe(T, 0.0)
    mean0, g, _ = intensity_gradient(obs, obs.mask)
    after = sensor.observe(T @ se3.exp(0.05 * v), 0.0)
    assert intensity_gradient(after, after.mask)[0] > mean0
    assert g @ v < 0
    # the gradient "sampling the image at moving points", -(1/n) sum (I_x Lx + I_y Ly)
    # for h = -mean, points the other way: descending it would go into the dark
    cam = obs.camera
    x, y = pixel_grid(cam)
    X, Y = np.meshgrid(x, y)
    Iy, Ix = np.gradient(obs.gray)
    m = obs.mask & np.roll(obs.mask, 1, 0) & np.roll(obs.mask, -1, 0)
    m &= np.roll(obs.mask, 1, 1) & np.roll(obs.mask, -1, 1)
    Z = obs.depth[m]
    Lx = point_interaction(X[m], Y[m], Z).reshape(-1, 2, 6)
    sampled = -(cam.fx * Ix[m] @ Lx[:, 0] + cam.fy * Iy[m] @ Lx[:, 1]) / m.sum()
    assert sampled @ v > 0


def test_roll_about_a_centred_ball_changes_nothing() -> None:
    eye = np.array([0.0, 2.5, 1.0])
    T = look_at(eye, CENTRE, np.array([0.0, 0.0, 1.0]))
    obs = fake((160, 120)).observe(T, 0.0)
    _, g, _ = intensity_gradient(obs, obs.mask)
    assert abs(g[5]) < 1e-3 * np.abs(g).max()


def test_empty_view_is_flat() -> None:
    world = World({"ball": SceneObject("ball", SphereShape(RADIUS), se3.exp(np.zeros(6)))})
    sensor = fake((64, 48))
    away = look_at(np.array([0.0, 2.5, 1.0]), np.array([0.0, 5.0, 1.0]), np.array([0, 0, 1.0]))
    ev = MaximizeIntensity("ball").evaluate(StepContext(0.0, away, world, CAMERA, sensor))
    assert ev.value == 0.0 and np.all(ev.gradient == 0.0)
    assert ev.metrics is not None and math.isnan(ev.metrics["mean_intensity"])
    assert ev.metrics["target_pixels"] == 0.0
    assert math.isnan(ev.metrics["light_axis_distance"])  # no light in this world


def test_evaluate_reports_metrics_and_needs_a_sensor() -> None:
    T0 = np.eye(4)
    T0[:3, 3] = CENTRE
    world = World(
        {"ball": SceneObject("ball", SphereShape(RADIUS), T0)},
        (Light("point", _at(LIGHT)),),
    )
    T = orbit_pose(60.0)
    ev = MaximizeIntensity("ball").evaluate(StepContext(0.0, T, world, CAMERA, fake((160, 120))))
    assert ev.metrics is not None
    assert ev.metrics["mean_intensity"] == pytest.approx(-ev.value)
    assert ev.metrics["target_pixels"] > 500
    c = T[:3, 3]
    assert ev.metrics["light_axis_distance"] == pytest.approx(math.hypot(c[1], c[2] - 1.0))
    with pytest.raises(ShotkitError, match="needs an image sensor"):
        MaximizeIntensity("ball").evaluate(StepContext(0.0, T, world, CAMERA, None))


def _at(p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def test_light_axis_distance() -> None:
    point = Light("point", _at(np.array([4.0, 0.0, 0.0])))
    o = np.zeros(3)
    assert light_axis_distance(np.array([2.0, 0.0, 0.0]), o, point) == 0.0
    assert light_axis_distance(np.array([2.0, 0.5, 0.0]), o, point) == pytest.approx(0.5)
    # behind the target (dark side): distance to the target's centre
    assert light_axis_distance(np.array([-3.0, 4.0, 0.0]), o, point) == pytest.approx(5.0)
    # a directional light shining along -z of its frame: the axis is +z from the target
    sun = Light("directional", np.eye(4))
    assert light_axis_distance(np.array([0.3, 0.4, 2.0]), o, sun) == pytest.approx(0.5)


def test_observation_with_occluder_uses_the_nearer_contour() -> None:
    """An occluder in front of the target: the region's border there moves with the
    occluder (its depth), not with the target behind."""
    from shotkit.lighting import _image

    mask = np.zeros((20, 20), bool)
    mask[5:15, 5:15] = True
    depth = np.where(mask, 2.0, 0.0)
    depth[:, 15:] = 1.0  # an occluder at 1 m covers the columns right of the target
    cam = CAMERA.scaled(20, 20)
    obs = Observation(np.where(mask, 0.5, 0.0), depth, mask, cam)
    reg = _image.region(obs.mask, cam)
    kin = _image.kinematics(reg.crop(obs.depth), reg)
    c = reg.cols.start
    r = reg.rows.start
    assert kin.rho[10 - r, 15 - c] == pytest.approx(1.0)  # the occluder's side
    assert kin.rho[10 - r, 4 - c] == pytest.approx(0.5)  # background side: the target's


@pytest.mark.render
@pytest.mark.parametrize("az", POSES)
def test_gradient_matches_rendered_finite_differences(light_sphere_world, az: float) -> None:
    T = orbit_pose(az)
    eps = np.linspace(-0.03, 0.03, 13)
    with RenderSensor(light_sphere_world, CAMERA, (160, 120), "ball") as s:

        def h(Tx: np.ndarray) -> float:
            o = s.observe(Tx, 0.0)
            return -intensity_gradient(o, o.mask)[0]

        obs = s.observe(T, 0.0)
        _, g, _ = intensity_gradient(obs, obs.mask)
        slope, se = np.zeros(6), np.zeros(6)
        for i in range(6):
            hs = []
            for e in eps:
                d = np.zeros(6)
                d[i] = e
                hs.append(h(T @ se3.exp(d)))
            p, cov = np.polyfit(eps, hs, 1, cov=True)
            slope[i], se[i] = p[0], math.sqrt(cov[0, 0])
    clear = (np.abs(slope) > 4 * se) & (np.abs(slope) > 0.2 * np.abs(slope).max())
    assert clear[0]  # vx, toward the light's side, always carries the gradient
    assert np.all(np.sign(g[clear]) == np.sign(slope[clear]))
    ratio = g[clear] / slope[clear]
    assert np.all((ratio > 1 / 1.6) & (ratio < 1.6)), (g, slope, se)
    P = null_space(T)
    assert cosine(P @ g, P @ slope) > 0.95
