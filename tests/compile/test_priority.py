"""``priority`` of task entries: strict levels for the qp solver, a located error otherwise."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.errors import SpecError


def _shot(p_marker: int, p_ball: int, solver: str = "qp") -> dict:
    """A marker to centre and three points to bring to a pose from which the marker is
    not centred: 8 rows over 6 degrees of freedom, the two cannot both hold."""
    return {
        "name": "levels",
        "scene": {
            "objects": [
                {"name": n, "shape": {"kind": "sphere", "radius": 0.05}, "pose": {"position": p}}
                for n, p in (("marker", [0, 0, 1]), ("a", [0.5, 0.5, 1.0]),
                             ("b", [-0.5, 0.5, 1.3]), ("c", [0.2, -0.3, 0.6]))
            ]
        },
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0.4, -3, 1.2],
                   "look_at": [0, 0, 1]},
        "timing": {"duration": 6.0, "dt": 0.02, "fps": 10},
        "task": [
            {"kind": "point", "name": "marker", "point": "marker", "priority": p_marker,
             "desired": {"fraction": [[0.5, 0.5]]}},
            {"kind": "points", "name": "pose", "points": ["a", "b", "c"], "priority": p_ball,
             "desired": {"from_camera": {"position": [1.5, -2.5, 1.6], "look_at": [0.6, 0, 0.9]}}},
        ],
        # the jerk bounds off: the shaped law under them holds a higher level only up to
        # its follower's lag while the camera accelerates (docs/shaping.md), and this
        # over-determined pair never settles (the camera swings at up to 2.6 m/s)
        "control": {"gain": 2.0, "solver": solver, "max_linear_jerk": None,
                    "max_angular_jerk": None},
    }  # fmt: skip


def test_a_higher_level_is_met_exactly_and_the_lower_in_what_is_left():
    """Both tasks on one level (the default) share the residual of an over-determined
    stack (8 rows, 6 dof); with the marker at level 1 its error goes to 0 and the pose
    task keeps the whole residual; swapping the priorities swaps the roles."""
    one = simulate(compile_shot(load_shot_data(_shot(1, 1))))
    plan = compile_shot(load_shot_data(_shot(1, 2)))
    assert plan.levels == ((0,), (1,))
    first = simulate(plan)
    second = simulate(compile_shot(load_shot_data(_shot(2, 1))))
    e_marker = lambda tr: float(np.abs(tr.e[-1, :2]).max())  # noqa: E731
    e_pose = lambda tr: float(np.linalg.norm(tr.e[-1, 2:]))  # noqa: E731
    assert e_marker(one) > 1e-3 and e_pose(one) > 1e-3  # a compromise
    assert e_marker(first) < 1e-4 < e_marker(one)
    assert e_pose(first) > e_pose(one)
    assert e_pose(second) < 1e-4 < e_pose(one)
    assert e_marker(second) > e_marker(one)


def test_priorities_under_the_projection_law_are_a_located_error():
    with pytest.raises(SpecError) as err:
        compile_shot(load_shot_data(_shot(1, 2, solver="projection")))
    assert "task[1].priority: priority levels need control.solver: qp" in str(err.value)
    # the same priority everywhere is fine under either solver
    assert compile_shot(load_shot_data(_shot(3, 3, solver="projection"))).levels == ()
