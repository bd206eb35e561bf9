"""keep_in_frame: edge distances and rates against finite differences, the barrier's
gradient, and a subject pushed towards the edge that never crosses it under qp."""

from __future__ import annotations

import numpy as np
import pydantic
import pytest

from shotkit.api import compile_shot, load_shot_data, simulate
from shotkit.constraints.frame import KeepInFrame, build
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.scene.motion import LinePath
from shotkit.scene.world import SceneObject, SphereShape, World
from shotkit.shotfile.constraints import KeepInFrameSpec
from shotkit.tasks.qp import FRAMING

BALL = np.array([0.0, 0.0, 1.0])


def _world(moving: bool) -> World:
    motion = LinePath(BALL, np.array([1.0, 0.3, 0.2]), 0.7) if moving else None
    return World(
        {"ball": SceneObject("ball", SphereShape(0.1), pose_from(np.eye(3), BALL), motion=motion)}
    )


def _d(cost, T_wc, t, world, cx):
    ((d, _, _),) = cost._edges(cx.ctx(T_wc, world, t))
    return d


@pytest.mark.parametrize("moving", [False, True])
def test_edge_rates_match_finite_differences(moving, rng, cx):
    world = _world(moving)
    # the ball off-centre, near the right and top edges
    cost = KeepInFrame(world, ["ball"], (0.1, 0.1, 0.9, 0.9), margin=0.4)
    T_wc = look_at([-1.2, -3.0, 1.6], BALL + np.array([-0.9, 0.0, -0.6]))
    t, h = 0.2, 1e-6
    ctx = cx.ctx(T_wc, world, t)
    ((d, J, c),) = cost._edges(ctx)
    q = cost.inequalities(ctx)
    assert q.category == FRAMING  # gives way last under safety_first
    near = d < cost.margin
    assert 0 < near.sum() < 4 and q.G.shape == (near.sum(), 6)
    for _ in range(4):
        v = rng.normal(size=6) * np.r_[0.5, 0.5, 0.5, 0.2, 0.2, 0.2]
        fd = (_d(cost, T_wc @ se3.exp(v * h), t + h, world, cx)
              - _d(cost, T_wc @ se3.exp(-v * h), t - h, world, cx)) / (2 * h)  # fmt: skip
        np.testing.assert_allclose(J @ v + c, fd, rtol=1e-5, atol=1e-8)
    # rows: -J v <= speed d / margin + c for the near edges
    np.testing.assert_allclose(q.G, -J[near])
    np.testing.assert_allclose(q.upper, cost.speed * d[near] / cost.margin + c[near])
    assert (np.abs(c) > 0).all() if moving else (c == 0).all()


def test_barrier_gradient_matches_finite_differences(cx):
    world = _world(False)
    cost = KeepInFrame(world, ["ball"], (0.1, 0.1, 0.9, 0.9), margin=0.4)
    T_wc = look_at([-1.2, -3.0, 1.6], BALL + np.array([-0.9, 0.0, -0.6]))
    ev = cost.evaluate(cx.ctx(T_wc, world))
    assert ev.value > 0.0 and 0.0 < ev.metrics["frame_margin"] < 0.4
    fd = cx.fd_gradient(cost, T_wc, world)
    np.testing.assert_allclose(ev.gradient, fd, atol=1e-6 * np.abs(fd).max())
    # centred: no cost, no rows
    T_c = look_at([0.0, -3.0, 1.0], BALL)
    ev = cost.evaluate(cx.ctx(T_c, world))
    assert ev.value == 0.0 and ev.metrics["frame_margin"] == pytest.approx(0.4)
    assert cost.inequalities(cx.ctx(T_c, world)).G.shape == (0, 6)


def test_spec_errors():
    with pytest.raises(pydantic.ValidationError, match="empty rectangle"):
        KeepInFrameSpec.model_validate(
            {"kind": "keep_in_frame", "targets": ["ball"], "inside": [0.6, 0.1, 0.4, 0.9]}
        )
    with pytest.raises(pydantic.ValidationError):
        KeepInFrameSpec.model_validate(
            {"kind": "keep_in_frame", "targets": ["ball"], "inside": [0.1, 0.1, 1.2, 0.9]}
        )
    spec = KeepInFrameSpec.model_validate({"kind": "keep_in_frame", "targets": ["ball"]})
    assert build(spec, _world(False)).inside == (0.05, 0.05, 0.95, 0.95)
    with pytest.raises(ValueError, match="unknown object"):
        build(
            KeepInFrameSpec.model_validate({"kind": "keep_in_frame", "targets": ["x"]}),
            _world(False),
        )


def _push_shot(solver: str) -> dict:
    """The camera holds a marker at the centre while a ball runs off to the right."""
    return {
        "name": "push",
        "scene": {
            "objects": [
                {"name": "marker", "shape": {"kind": "sphere", "radius": 0.1},
                 "pose": {"position": [0, 0, 1.0]}},
                {"name": "ball", "shape": {"kind": "sphere", "radius": 0.1},
                 "pose": {"position": [0.3, 0, 1.0]},
                 "motion": {"kind": "line", "direction": [1, 0, 0], "speed": 0.5}},
            ]
        },
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, -4, 1.0],
                   "look_at": [0, 0, 1.0]},
        "timing": {"duration": 6.0, "dt": 0.02, "fps": 10},
        "task": [{"kind": "point", "point": "marker", "desired": {"fraction": [[0.5, 0.5]]}}],
        "control": {"gain": 2.0, "solver": solver, "max_linear": 2.0, "max_angular": 90,
                    "max_linear_accel": 3.0, "max_angular_accel": 180} if solver == "qp"
        else {"gain": 2.0, "solver": solver, "max_linear": 2.0, "max_angular": 90},
        "secondary": [{"kind": "keep_in_frame", "targets": ["ball"],
                       "inside": [0.1, 0.1, 0.9, 0.9], "margin": 0.1}],
    }  # fmt: skip


def test_a_ball_pushed_towards_the_edge_never_crosses_it():
    """Solver qp: the ball stays inside [0.1, 0.9] on every step, smoothly, and the
    marker stays centred: the camera backs away and turns (4.0 -> 4.88 m), the
    secondary level giving way (reported as sacrificed). The projection law's barrier
    is a cost like the others: the ball leaves the rectangle (by 0.128 of the frame)."""
    from shotkit.sim.motion import motion_summary

    qp = simulate(compile_shot(load_shot_data(_push_shot("qp"))))
    m = qp.metrics["frame_margin"]
    assert np.nanmin(m) >= -1e-6, np.nanmin(m)
    # The marker stays centred within a pixel (fx 277 px): under the cinematic jerk rows
    # it lags up to 2.3e-3 (0.65 px) at 4.4 s while the camera backs off (1.3e-4 without).
    assert np.abs(qp.e).max() < 1.0 / 277.0
    assert np.linalg.norm(qp.T_wc[-1][:3, 3] - [0, 0, 1]) > 4.5  # by backing away
    assert np.nanmax(qp.metrics["qp_sacrificed"]) == 2  # the secondary level gave way
    ms = motion_summary(qp)
    assert ms["chatter"]["per_s"] == 0.0
    assert ms["zigzag"]["linear"] == ms["zigzag"]["angular"] == 0
    assert ms["acc_linear"]["max"] <= 3.0 + 1e-9
    proj = simulate(compile_shot(load_shot_data(_push_shot("projection"))))
    assert np.nanmin(proj.metrics["frame_margin"]) < -0.02
