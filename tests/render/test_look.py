"""The film look's maths: the ACES curve by hand, the tone map's headroom (no clipping
of what the flat look clips), the sky by ray elevation, the grid on the floor."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.rotations import look_at
from shotkit.render.look import (
    GRID_LIFT,
    aces,
    display_level,
    ground_grid,
    sky_image,
    source_level,
    tone_lut,
)
from shotkit.render.style import Sky, ToneMap
from shotkit.scene.world import BoxShape, PlaneShape, SceneObject, World


def test_the_aces_fit_by_hand() -> None:
    # x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)
    assert aces(0.0) == 0.0
    assert aces(1.0) == pytest.approx(2.54 / 3.16, abs=1e-12)
    assert aces(0.13) == pytest.approx(0.046319 / 0.257767, abs=1e-6)  # 18 % grey stays
    assert aces(100.0) == 1.0  # clipped to 1 far up
    assert np.all(np.diff(aces(np.linspace(0, 7, 200))) > 0)  # rising until 1 at 7.24


def test_the_tone_map_keeps_the_flat_white_off_255() -> None:
    lut = tone_lut(ToneMap(exposure=-1.0))
    assert lut.shape == (256,) and lut.dtype == np.uint8
    assert lut[0] == 0 and np.all(np.diff(lut.astype(int)) >= 0)
    # level 255 is linear 1 of the scaled lights: 4 (headroom) x the flat look's white,
    # x 0.72 x 2^-1 = 1.44 before the curve: aces(1.44) ** (1 / 2.2)
    x = 1.44
    by_hand = (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)) ** (1 / 2.2)
    assert lut[255] == round(by_hand * 255) == 239
    # an 18 % grey of the flat look's scale, at 0 EV, shows as 18 %
    level = 255 * (0.18 / 4.0) ** (1 / 2.2)
    assert display_level(ToneMap(0.0), level) == pytest.approx(0.18 ** (1 / 2.2), abs=0.01)


def test_source_levels_come_out_as_asked() -> None:
    tone = ToneMap(exposure=-1.0)
    want = np.array([0.2, 0.5, 0.8])
    got = display_level(tone, source_level(tone, want) * 255.0)
    np.testing.assert_allclose(got, want, atol=0.01)


def test_the_sky_by_elevation() -> None:
    sky = Sky(zenith=(0.0, 0.0, 1.0), horizon=(1.0, 1.0, 1.0), ground=(0.0, 1.0, 0.0))
    cam = PinholeCamera.from_fov(60.0, 64, 48)
    level = sky_image(cam, look_at([0, 0, 1], [0, 5, 1]), sky)  # looking along the horizon
    assert level.shape == (48, 64, 3) and level.dtype == np.uint8
    mid = level[23:25, 32]  # rows around the horizon: nearly white
    assert np.all(mid >= 200)
    assert level[0, 32, 2] == 255 and level[0, 32, 0] < level[23, 32, 0]  # bluer upward
    assert tuple(level[47, 32]) == (0, 255, 0)  # well below: the ground haze
    up = sky_image(cam, look_at([0, 0, 1], [0, 0.001, 6]), sky)  # straight up
    assert tuple(up[24, 32]) == (0, 0, 255)


def test_the_grid_lies_on_the_largest_floor() -> None:
    T = np.eye(4)
    T[2, 3] = 0.3
    objs = {
        "floor": SceneObject("floor", PlaneShape(np.array([8.0, 5.0])), T),
        "rug": SceneObject("rug", PlaneShape(np.array([1.0, 1.0])), np.eye(4)),
        "box": SceneObject("box", BoxShape(np.array([20.0, 20.0, 1.0])), np.eye(4)),
    }
    g = ground_grid(World(objs, ()), spacing=0.5)
    assert (g.z, g.extent, g.spacing) == (0.3 + GRID_LIFT, 2.5, 0.5)  # on the 8 x 5 floor
    bare = ground_grid(World({"box": objs["box"]}, ()))
    assert (bare.z, bare.extent) == (GRID_LIFT, 10.0)
    # at most 401 lines an axis
    huge = {"floor": SceneObject("floor", PlaneShape(np.array([5000.0, 6000.0])), np.eye(4))}
    assert ground_grid(World(huge, ())).extent == 200.0
