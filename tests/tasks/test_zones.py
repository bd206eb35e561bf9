"""Screen-space zones: the shaping law, the dead zone's stillness, the hard limits, the
continuity at the boundaries, and the located errors."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.api import compile_shot, load_shot_data, load_shot_text, simulate
from shotkit.errors import SpecError
from shotkit.tasks.zones import Zones


def _zones(d: float, s: float, h: float = np.inf) -> Zones:
    one = np.ones(1)
    return Zones(d * one, s * one, h * one, 0.1 * one, one)


def test_shaping_is_zero_inside_c1_across_and_full_beyond():
    z = _zones(0.1, 0.3)
    e = np.linspace(-0.6, 0.6, 2401)
    phi = np.array([z.shape(np.array([x]))[0][0] for x in e])
    slope = np.array([z.shape(np.array([x]))[1][0] for x in e])
    assert np.all(phi[np.abs(e) <= 0.1] == 0.0)
    np.testing.assert_allclose(phi[e > 0.3], e[e > 0.3] - 0.2)  # e - (s + d) / 2
    # the slope is the derivative (central differences) and continuous at d and s
    h = 1e-7
    for x in (0.1, 0.3, -0.1, -0.3, 0.2, 0.45):
        p = lambda v: z.shape(np.array([v]))[0][0]  # noqa: E731
        fd = (p(x + h) - p(x - h)) / (2 * h)
        assert z.shape(np.array([x]))[1][0] == pytest.approx(fd, abs=1e-6)
    assert np.abs(np.diff(phi)).max() <= (e[1] - e[0]) * (1 + 1e-9)  # 1-Lipschitz
    assert np.abs(np.diff(slope)).max() < 0.01  # no jump of the slope
    # no zone at all: the identity
    e = np.array([-0.3, 0.0, 1e-12, 0.7])
    phi0, sl0 = _zones(0.0, 0.0).shape(e)
    assert np.array_equal(phi0, e) and np.array_equal(sl0, np.ones(4))


def _follow(
    zone: dict | None,
    speed: float,
    wander: bool = False,
    solver: str = "qp",
    gain: float = 2.0,
    feedforward: float = 1.0,
) -> dict:
    """A camera keeping a walker at the frame centre, with a zone on the walker's image."""
    if wander:  # small back-and-forth steps, within a dead zone of 0.1 of the frame
        motion = {
            "kind": "waypoints",
            "interp": "smooth",
            "points": [
                {"t": 0, "position": [0, 0, 1.0]},
                {"t": 1, "position": [0.25, 0, 1.05]},
                {"t": 2, "position": [-0.2, 0, 0.95]},
                {"t": 3, "position": [0.1, 0, 1.0]},
            ],
        }
    else:
        motion = {"kind": "line", "direction": [1, 0, 0], "speed": speed}
    task = {"kind": "point", "point": "walker", "desired": {"fraction": [[0.5, 0.5]]}}
    if zone is not None:
        task["zone"] = zone
    control = {
        "gain": gain,
        "solver": solver,
        "feedforward": feedforward,
        "max_linear": 2.0,
        "max_angular": 90,
    }
    if solver == "qp":
        control |= {"max_linear_accel": 3.0, "max_angular_accel": 180}
    return {
        "name": "zones",
        "scene": {"objects": [{"name": "walker", "shape": {"kind": "sphere", "radius": 0.1},
                               "pose": {"position": [0, 0, 1.0]}, "motion": motion}]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, -4, 1.0],
                   "look_at": [0, 0, 1.0]},
        "timing": {"duration": 3.0, "dt": 0.02, "fps": 10},
        "task": [task],
        "control": control,
    }  # fmt: skip


def _frac_x(traj) -> np.ndarray:
    """The walker's horizontal image position in fractions of the frame."""
    fx, _, cx, _, w, _ = traj.intrinsics
    return (fx * traj.s[:, 0] + cx) / w


@pytest.mark.parametrize("solver", ["qp", "projection"])
def test_a_subject_wandering_inside_the_dead_zone_moves_the_camera_not_at_all(solver):
    """It wanders 0.25 m (0.05 of the frame at 4 m) with feed-forward on: every twist is
    0 and every pose the start pose, bit for bit; without the zone the camera follows."""
    zone = {"dead": [0.1, 0.1], "soft": [0.2, 0.2]}
    still = simulate(compile_shot(load_shot_data(_follow(zone, 0, wander=True, solver=solver))))
    assert np.abs(_frac_x(still) - 0.5).max() > 0.03  # it did wander in the image
    assert np.all(still.v == 0.0)
    assert np.all(still.T_wc == still.T_wc[0])
    assert still.converged  # the task is met inside its dead zone
    moving = simulate(compile_shot(load_shot_data(_follow(None, 0, wander=True, solver=solver))))
    assert np.abs(moving.v).max() > 0.05


def test_a_subject_pushed_towards_the_edge_never_crosses_the_hard_limit():
    """A walker running off at 1.5 m/s followed by a lazy camera (gain 0.5, no
    feed-forward): with hard limits at 0.3 of the frame (solver qp) it stays within them
    on every step; without them it drifts past 0.3."""
    lazy = {"gain": 0.5, "feedforward": 0.0}
    zone = {"dead": [0.1, 0.1], "soft": [0.25, 0.25], "hard": [0.3, 0.3]}
    hard = simulate(compile_shot(load_shot_data(_follow(zone, 1.5, **lazy))))
    off = np.abs(_frac_x(hard) - 0.5)
    assert off.max() <= 0.3 + 1e-9, off.max()
    assert off.max() > 0.25  # it was pushed into the soft zone and held at the limit
    soft = {"dead": [0.1, 0.1], "soft": [0.25, 0.25]}
    free = simulate(compile_shot(load_shot_data(_follow(soft, 1.5, **lazy))))
    assert np.abs(_frac_x(free) - 0.5).max() > 0.3


def test_the_correction_is_continuous_across_the_zone_boundaries():
    """A walker leaving the dead zone at 0.6 m/s, a camera without feed-forward: the
    twist changes by at most 0.02 m/s or rad/s per step (dt 0.02 s) as the walker
    crosses into the soft zone and beyond, with no acceleration bound to smooth it
    (solver projection)."""
    zone = {"dead": [0.05, 0.05], "soft": [0.15, 0.15]}
    lazy = {"gain": 1.0, "feedforward": 0.0}
    traj = simulate(compile_shot(load_shot_data(_follow(zone, 0.6, solver="projection", **lazy))))
    x = np.abs(_frac_x(traj) - 0.5)
    assert x.max() > 0.15  # it crossed both boundaries
    first = int(np.argmax(np.abs(traj.v).max(axis=1) > 0))
    assert x[first - 1] <= 0.05 + 1e-9  # no motion before it left the dead zone
    dv = np.abs(np.diff(traj.v, axis=0)).max()
    assert dv <= 0.02, dv


BAD = """\
name: bad
scene:
  objects:
    - {{name: walker, shape: {{kind: sphere, radius: 0.1}}, pose: {{position: [0, 0, 1]}}}}
camera: {{fov: 60, position: [0, -4, 1], look_at: [0, 0, 1]}}
timing: {{duration: 1.0}}
task:
  - kind: {kind}
    {what}
    desired: {desired}
    zone: {zone}
control: {{solver: {solver}}}
"""


PT, FR = "point: walker", "{fraction: [[0.5, 0.5]]}"
CASES = [
    (PT, FR, "{dead: [0.2, 0.1], soft: [0.1, 0.2]}", "qp",
     "bad:11:11: task[0].zone: the dead zone is larger than the soft zone on x: 0.2 > 0.1"),
    (PT, FR, "{soft: [0.2, 0.3], hard: [0.3, 0.2]}", "qp",
     "bad:11:11: task[0].zone: the soft zone is larger than the hard limits on y: 0.3 > 0.2"),
    (PT, FR, "{hard: [0.3, 0.3]}", "projection",
     "bad:11:18: task[0].zone.hard: hard limits need control.solver: qp"),
]  # fmt: skip


@pytest.mark.parametrize(("what", "desired", "zone", "solver", "message"), CASES)
def test_bad_zones_are_located(what, desired, zone, solver, message):
    text = BAD.format(kind="point", what=what, desired=desired, zone=zone, solver=solver)
    with pytest.raises(SpecError) as err:
        compile_shot(load_shot_text(text, name="bad"))
    assert message in str(err.value)


def test_a_zone_on_a_feature_without_image_positions_is_located():
    text = BAD.format(
        kind="depth", what="point: walker", desired="{values: [4.0]}",
        zone="{dead: [0.1, 0.1]}", solver="qp",
    )  # fmt: skip
    with pytest.raises(SpecError) as err:
        compile_shot(load_shot_text(text, name="bad"))
    assert (
        "bad:11:11: task[0].zone: a zone needs image positions (x/y rows);"
        " a depth feature has none" in str(err.value)
    )


def test_the_hard_limit_is_a_braking_curve_the_camera_can_follow():
    """Under the cinematic profile's jerk bound the hard limit is an image-space braking
    curve: the walker pushed towards the edge is held at the limit with nothing giving
    way (the linear damper ``speed gap / reach`` gave way on steps 62-119 and let it to
    0.3266); under the paper profile the rows are the linear damper, as they were."""
    lazy = {"gain": 0.5, "feedforward": 0.0}
    zone = {"dead": [0.1, 0.1], "soft": [0.25, 0.25], "hard": [0.3, 0.3]}
    traj = simulate(compile_shot(load_shot_data(_follow(zone, 1.5, **lazy))))
    assert np.all(traj.metrics["qp_gave_way"] == 0)
    assert np.nanmax(traj.metrics["qp_slack"]) == 0.0
    assert np.abs(_frac_x(traj) - 0.5).max() > 0.299  # held at the limit, not short of it


def test_braking_rows_of_a_hard_limit():
    """The braking rows: none beyond the reach where the image still stops, within it the
    viable speed of the gap (less the drift); without a braking, the linear damper."""
    from shotkit.tasks.braking import ImageBraking, viable_speed

    z = Zones(np.zeros(1), np.zeros(1), np.full(1, 0.3), np.full(1, 0.1), np.ones(1))
    L = np.array([[0.0, 0.0, 0.0, 0.0, -1.0, 0.0]])  # x_dot = -w_y
    ib = ImageBraking(2.25, 2.0, 15.0, 20.0, 0.02)
    assert z.rows(np.array([0.0]), L, None, ib, np.zeros(6)).G.shape[0] == 0
    q = z.rows(np.array([0.25]), L, np.array([0.1]), ib, np.array([0, 0, 0, 0, -0.2, 0.0]))
    want = viable_speed(np.array([0.05]), np.array([0.3]), 2.0, 20.0, 0.02)[0] - 0.1
    assert q.upper[0] == pytest.approx(want)
    lin = z.rows(np.array([0.25]), L, np.array([0.1]))
    assert lin.upper[0] == pytest.approx(1.0 * 0.05 / 0.1 - 0.1)
