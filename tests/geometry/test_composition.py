"""Composition maths on hand-made cases: a 200 x 100 frame of 90 degrees vertical
field of view (``fx = fy = 50`` px, principal point at the centre)."""

from __future__ import annotations

from typing import get_args

import numpy as np
import pytest

from shotkit.geometry import composition as geo
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.shotfile.expect import ShotSizeName

CAM = PinholeCamera.from_fov(90.0, 200, 100)


def test_the_frame_is_the_one_the_numbers_below_assume() -> None:
    assert CAM.fx == pytest.approx(50.0) and CAM.fy == pytest.approx(50.0)
    assert (CAM.cx, CAM.cy) == (100.0, 50.0)


def test_image_box_of_a_segment_at_known_depth() -> None:
    # a vertical segment 2 m tall centred on the axis, 4 m ahead: y = -1/4 .. 1/4
    P = np.array([[[0.0, -1.0, 4.0], [0.0, 1.0, 4.0], [0.4, 0.0, 4.0]]])
    left, right, top, bottom = geo.image_box(P, CAM)[0]
    assert top == pytest.approx((50 - 50 * 0.25) / 100)  # 0.375: the headroom
    assert bottom == pytest.approx(0.625)
    assert left == pytest.approx(0.5) and right == pytest.approx((100 + 50 * 0.1) / 200)


def test_a_point_behind_the_camera_makes_the_box_unknown() -> None:
    P = np.array([[[0.0, 0.0, 4.0], [0.0, 0.0, -1.0]], [[0.0, 0.0, 4.0], [0.1, 0.0, 4.0]]])
    box = geo.image_box(P, CAM)
    assert np.all(np.isnan(box[0])) and np.all(np.isfinite(box[1]))


def test_image_direction_sideways_along_the_sight_line_and_behind() -> None:
    P = np.array([[0.0, 0.0, 4.0], [0.0, 0.0, 4.0], [0.0, 0.0, 4.0], [2.0, 0.0, 4.0], [0, 0, -1]])
    d = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 0, 1.0], [0, 0, 1.0], [1.0, 0, 0]])
    s = geo.image_direction(P, d)
    # walking straight away from the camera at x = 1/2 still drifts to the left: -x dZ
    assert s[:4] == pytest.approx([1.0, -1.0, 0.0, -0.5])
    assert np.isnan(s[4])


def test_lead_room_is_the_share_ahead_of_the_free_width() -> None:
    box = np.array([[0.2, 0.3, 0.0, 1.0]] * 4)  # a thin subject about the left third
    s = np.array([1.0, -1.0, 0.1, np.nan])
    lead = geo.lead_room(box, s)
    assert lead[0] == pytest.approx(0.7 / 0.9)  # facing right: the room on the right
    assert lead[1] == pytest.approx(0.2 / 0.9)  # facing left: against the near edge
    assert np.isnan(lead[2]) and np.isnan(lead[3])  # along the sight line, unknown


def test_lead_room_of_a_subject_as_wide_as_the_frame_is_unknown() -> None:
    assert np.isnan(geo.lead_room(np.array([[-0.1, 1.1, 0, 1]]), np.array([1.0]))[0])


def test_thirds_distance_to_lines_and_intersections() -> None:
    line, point = geo.thirds_distance(np.array([[1 / 3, 0.5], [0.5, 0.4], [2 / 3, 1 / 3]]))
    assert line == pytest.approx([0.0, 0.4 - 1 / 3, 0.0])
    assert point == pytest.approx([1 / 6, np.hypot(1 / 6, 0.4 - 1 / 3), 0.0])


def test_screen_height_and_the_shot_size_it_names() -> None:
    r = geo.screen_height(np.array([2.0, 2.0, 2.0]), np.array([4.0, 0.5, 0.0]), CAM)
    assert r[0] == pytest.approx(50 * 2 / (4 * 100))  # 0.25
    assert r[1] == pytest.approx(2.0)
    assert np.isnan(r[2])
    assert geo.shot_size(0.25) == "extreme_long"
    assert geo.shot_size(0.35) == "long"  # a bound belongs to the tighter size
    assert geo.shot_size(2.0) == "medium"
    assert geo.shot_size(6.9) == "close_up"
    assert geo.shot_size(7.0) == "extreme_close_up"
    assert geo.shot_size_step(0.1) == 0 and geo.shot_size_step(100.0) == 6


def test_balance_weighs_each_subject_by_its_area_in_frame() -> None:
    a = np.array([[0.2, 0.3, 0.4, 0.6]])  # centre 0.25, area 0.02
    b = np.array([[0.7, 0.8, 0.4, 0.6]])  # centre 0.75, area 0.02
    big = np.array([[0.65, 0.85, 0.4, 0.6]])  # centre 0.75, area 0.04
    assert geo.balance(np.stack([a, b]))[0] == pytest.approx(0.0)
    assert geo.balance(np.stack([a, big]))[0] == pytest.approx((0.02 * -0.25 + 0.04 * 0.25) / 0.06)
    # only the part inside the frame weighs: a box half out counts its inner half
    half_out = np.array([[-0.1, 0.1, 0.4, 0.6]])
    assert geo.balance(np.stack([half_out, half_out]))[0] == pytest.approx(0.05 - 0.5)
    assert np.isnan(geo.balance(np.stack([a * np.nan, b]))[0])


def test_the_shot_size_names_are_the_file_models() -> None:
    assert get_args(ShotSizeName) == geo.SHOT_SIZES
