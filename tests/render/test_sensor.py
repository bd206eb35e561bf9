"""Sensors: conventions of the observation, the analytic sphere, caching, rendering."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.render.sensor import (
    DISPLAY_GAMMA,
    FakeSensor,
    Observation,
    RenderSensor,
    linear_gray,
    pixel_grid,
)

from ..lighting.conftest import CAMERA, CENTRE, LIGHT, RADIUS, orbit_pose


def fake(res: tuple[int, int] = (160, 120)) -> FakeSensor:
    return FakeSensor(CENTRE, RADIUS, LIGHT, CAMERA, res, target="ball")


def test_linear_gray_undoes_the_display_gamma() -> None:
    rgb = np.zeros((2, 3, 3), dtype=np.uint8)
    rgb[0, 0] = 255
    rgb[0, 1] = 128
    rgb[1, 2] = (255, 0, 0)
    g = linear_gray(rgb)
    assert g.shape == (2, 3)
    assert g[0, 0] == pytest.approx(1.0)
    assert g[0, 1] == pytest.approx((128 / 255) ** DISPLAY_GAMMA)
    assert g[1, 2] == pytest.approx(0.2126)
    assert g[1, 0] == 0.0


def test_pixel_grid_samples_pixel_centres() -> None:
    cam = CAMERA.scaled(160, 120)
    x, y = pixel_grid(cam)
    assert x.shape == (160,) and y.shape == (120,)
    # the principal point (cx, cy) = (80, 60) lies between pixels 79 and 80
    assert x[79] == pytest.approx(-0.5 / cam.fx) and x[80] == pytest.approx(0.5 / cam.fx)
    assert y[59] == pytest.approx(-0.5 / cam.fy)


def test_fake_sensor_geometry_is_exact() -> None:
    s = fake((320, 240))
    T = orbit_pose(90.0)
    obs = s.observe(T, 0.0)
    assert obs.gray.shape == obs.depth.shape == obs.mask.shape == (240, 320)
    assert obs.camera.width == 320
    # every hit pixel's 3-D point lies on the sphere
    x, y = pixel_grid(obs.camera)
    X, Y = np.meshgrid(x, y)
    Z = obs.depth[obs.mask]
    P_c = np.stack([X[obs.mask] * Z, Y[obs.mask] * Z, Z], 1)
    P_w = P_c @ T[:3, :3].T + T[:3, 3]
    assert np.allclose(np.linalg.norm(P_w - CENTRE, axis=1), RADIUS, atol=1e-9)
    # the disk's area is the cone's: pi a^2 / (1 - a^2) normalized units (a = R / d, on axis)
    d = np.linalg.norm(T[:3, 3] - CENTRE)
    area = obs.mask.sum() / (obs.camera.fx * obs.camera.fy)
    a2 = (RADIUS / d) ** 2
    assert area == pytest.approx(np.pi * a2 / (1 - a2), rel=0.03)
    assert np.all(obs.gray[~obs.mask] == 0.0) and np.all(obs.depth[~obs.mask] == 0.0)
    assert obs.gray.max() <= 0.8 + 0.02 + 1e-12


def test_fake_sensor_caches_the_last_view() -> None:
    s = fake()
    T = orbit_pose(60.0)
    a = s.observe(T, 0.0)
    assert s.observe(T.copy(), 0.0) is a
    assert s.renders == 1
    s.observe(T, 0.04)
    s.observe(T @ se3.exp(np.array([1e-9, 0, 0, 0, 0, 0])), 0.04)
    assert s.renders == 3


def test_observation_masks_by_name() -> None:
    obs = fake().observe(orbit_pose(60.0), 0.0)
    assert obs.mask_of("ball") is obs.mask
    with pytest.raises(KeyError, match="does not draw"):
        obs.mask_of("teapot")


@pytest.mark.render
def test_render_sensor_observation(light_sphere_world) -> None:
    T = orbit_pose(45.0)
    with RenderSensor(light_sphere_world, CAMERA, (160, 120), "ball") as s:
        obs = s.observe(T, 0.0)
        assert isinstance(obs, Observation)
        assert obs.gray.shape == obs.depth.shape == obs.mask.shape == (120, 160)
        assert obs.camera == CAMERA.scaled(160, 120)
        assert 0.0 <= obs.gray.min() and obs.gray.max() <= 1.0
        m = obs.mask
        assert 600 < m.sum() < 900  # a 0.3 m ball 2.5 m away
        inner = m & np.roll(m, 1, 0) & np.roll(m, -1, 0) & np.roll(m, 1, 1) & np.roll(m, -1, 1)
        # depth of the ball's pixels: between the nearest point and the limb
        d = np.linalg.norm(T[:3, 3] - CENTRE)
        assert np.all(obs.depth[inner] > d - RADIUS - 1e-3)
        assert np.all(obs.depth[inner] < d + 1e-3)
        # pixel centres: the mask's centroid is the projection of the centre (0.1 px)
        ii, jj = np.nonzero(m)
        c = se3.inv(T) @ np.append(CENTRE, 1.0)
        cam = obs.camera
        u, v = cam.fx * c[0] / c[2] + cam.cx, cam.fy * c[1] / c[2] + cam.cy
        assert jj.mean() + 0.5 == pytest.approx(u, abs=0.15)
        assert ii.mean() + 0.5 == pytest.approx(v, abs=0.15)
        # lit side brighter than the dark side: the light is at +x of the world
        assert obs.gray[m].max() > 0.5
        # caching: one rendering per (t, pose)
        assert s.observe(T, 0.0) is obs and s.renders == 1
        s.observe(T, 0.5)
        assert s.renders == 2
    s.close()  # idempotent


@pytest.mark.render
def test_render_sensor_rejects_an_unknown_target(light_sphere_world) -> None:
    with pytest.raises(KeyError, match="not a rendered object"):
        RenderSensor(light_sphere_world, CAMERA, (32, 24), "nothing")
