"""confine and height_band: the camera stays in its region, a follow that sinks does not."""

from __future__ import annotations

import numpy as np
import pydantic
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.constraints.confine import Confine, box_planes, polygon_planes
from shotkit.errors import SpecError
from shotkit.geometry.rotations import look_at
from shotkit.shotfile.constraints import ConfineSpec
from shotkit.tasks.qp import DAMPER


def test_planes_of_a_box_and_a_polygon():
    N, b = box_planes([0, 0, 0], [1, 2, 3])
    c = Confine(N, b)
    np.testing.assert_allclose(c.gaps(np.array([0.25, 0.5, 1.0])), [0.75, 1.5, 2, 0.25, 0.5, 1])
    # a triangle, clockwise or not, between 1 and 2 m
    tri = [[0, 0], [4, 0], [0, 4]]
    for pts in (tri, tri[::-1]):
        N, b = polygon_planes(pts, low=1.0, high=2.0)
        g = Confine(N, b).gaps(np.array([1.0, 1.0, 1.5]))
        assert sorted(np.round(g, 9)) == sorted(np.round([1, 1, 2 / np.sqrt(2), 0.5, 0.5], 9))
    with pytest.raises(ValueError, match="convex"):
        polygon_planes([[0, 0], [2, 0], [1, 0.2], [2, 2], [0, 2]])


def test_barrier_gradient_and_rows(cx):
    N, b = box_planes([-1, -1, 0.5], [1, 1, 2.0])
    cost = Confine(N, b, margin=0.4, reach=0.5, speed=0.5)
    T = look_at([0.8, -0.3, 1.8], [0, 3, 1])
    ev = cost.evaluate(cx.ctx(T, None))
    assert ev.value > 0 and ev.metrics["confine_margin"] == pytest.approx(0.2)
    fd = cx.fd_gradient(cost, T, None)
    np.testing.assert_allclose(ev.gradient, fd, atol=1e-7)
    q = cost.inequalities(cx.ctx(T, None))
    assert q.G.shape == (6, 6)  # every face, the far ones not binding
    assert q.category == DAMPER  # a safety row
    np.testing.assert_allclose(q.upper, 0.5 * cost.gaps(T[:3, 3]) / 0.5)
    np.testing.assert_allclose(q.G[:, :3], N @ T[:3, :3])


def _pull(region: dict) -> dict:
    """A camera held on a ball while a secondary pull draws it to a goal outside."""
    return {
        "name": "pull",
        "scene": {"objects": [{"name": "ball", "shape": {"kind": "sphere", "radius": 0.2},
                               "pose": {"position": [0, 3, 1]}}]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, 0, 1.2],
                   "look_at": [0, 3, 1]},
        "timing": {"duration": 6.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "ball", "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"gain": 2.0, "solver": "qp", "max_linear": 2.0, "max_angular": 90,
                    "max_linear_accel": 3.0, "max_angular_accel": 180},
        "secondary": [{"kind": "move_toward", "position": [4, -2, 0.2], "weight": 2.0},
                      {"kind": "confine", **region}],
    }  # fmt: skip


@pytest.mark.parametrize(
    "region",
    [
        {"box": [[-1, -1, 0.8], [1, 1, 2.0]]},
        {"polygon": [[-1, -1], [1, -1], [1.5, 0.5], [-1, 1]], "low": 0.8, "high": 2.0},
    ],
)
def test_the_camera_never_leaves_the_region(region):
    traj = simulate(compile_shot(load_shot_data(_pull(region))))
    m = traj.metrics["confine_margin"]
    assert np.nanmin(m) >= -1e-9, np.nanmin(m)
    assert np.nanmin(m) < 0.05  # it was pulled against a face
    assert np.nanmax(traj.metrics["qp_slack"]) == 0.0


@pytest.mark.parametrize(
    "region",
    [
        {"box": [[-1, -1, 0.8], [1, 1, 2.0]]},
        {"polygon": [[-1, -1], [1, -1], [1.5, 0.5], [-1, 1]], "low": 0.8, "high": 2.0},
    ],
)
def test_pulled_into_a_corner_the_faces_share_the_braking(region):
    """Pulled into a corner (three faces at once) nothing gives way: the faces brake at
    ``1/sqrt(3)`` of the budget each (at the whole of it the acceleration reached 3.50
    m/s^2 and the jerk 34.7 m/s^3 against 3 and 20, steps 37-65)."""
    traj = simulate(compile_shot(load_shot_data(_pull(region))))
    assert np.all(traj.metrics["qp_gave_way"] == 0)
    assert np.nanmin(traj.metrics["confine_margin"]) < 0.05


def test_outside_at_the_start_and_bad_regions_are_located():
    bad = _pull({"box": [[1, 1, 0.8], [2, 2, 2.0]]})
    with pytest.raises(SpecError, match=r"secondary\[1\]: the camera starts outside the region"):
        compile_shot(load_shot_data(bad))
    for region, msg in (
        ({"box": [[0, 0, 0], [1, -1, 1]]}, "the box is empty along y"),
        ({}, "give box or polygon"),
        ({"polygon": [[0, 0], [1, 0], [1, 1]], "low": 2.0, "high": 1.0}, "high must be above low"),
    ):
        with pytest.raises(pydantic.ValidationError, match=msg):
            ConfineSpec.model_validate({"kind": "confine", **region})


def _follow(band: bool) -> dict:
    """The corridor's follow (vy and wz locked, camera pitched down at the shoulders) in
    an open room: keeping the distance moves it along its optical axis, downwards."""
    walk = [
        {"t": 0, "position": [-4, 0, 0.75]},
        {"t": 5, "position": [1, 0, 0.75]},
        {"t": 8, "position": [3, 2.5, 0.75]},
        {"t": 11, "position": [3, 6, 0.75]},
    ]
    shot = {
        "name": "sink",
        "scene": {"objects": [
            {"name": "walker", "shape": {"kind": "cylinder", "radius": 0.2, "height": 1.5},
             "pose": {"position": [-4, 0, 0.75]},
             "anchors": {"shoulders": [0, 0, 0.5], "eyes": [0, 0, 0.85]},
             "motion": {"kind": "waypoints", "interp": "smooth", "points": walk}},
            {"name": "floor", "shape": {"kind": "plane", "size": [40, 40]},
             "pose": {"position": [0, 0, 0]}}]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": [-7.5, 0, 1.6],
                   "look_at": [-4, 0, 1.25]},
        "timing": {"duration": 11.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "walker.shoulders",
                  "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"gain": 2.0, "feedforward": 1.0, "lock": ["vy", "wz"], "max_linear": 2.0,
                    "max_angular": 90, "solver": "qp", "max_linear_accel": 3.0,
                    "max_angular_accel": 180},
        "secondary": [{"kind": "keep_distance", "target": "walker.eyes", "distance": 3.5,
                       "weight": 4.0}],
    }  # fmt: skip
    if band:
        shot["secondary"].append({"kind": "height_band", "low": 1.5, "high": 1.8})
    return shot


def test_a_follow_that_sinks_is_held_by_a_height_band():
    """Without the band the camera sinks from 1.6 m to 1.27 m; with a floor at 1.5 m
    (solver qp) it never goes below it."""
    sinks = simulate(compile_shot(load_shot_data(_follow(False))))
    z = sinks.T_wc[:, 2, 3]
    assert z[0] - z.min() > 0.3
    held = simulate(compile_shot(load_shot_data(_follow(True))))
    assert held.T_wc[:, 2, 3].min() >= 1.5 - 1e-9
