"""The closed loop: convergence, exponential decay, determinism, purity, stops, errors,
moving targets with feed-forward, locked axes, saturation, smooth start, secondary costs.
"""

from __future__ import annotations

import copy
import math
from dataclasses import fields

import numpy as np
import pytest

from shotkit.compile.plan import StopSettings
from shotkit.errors import SolveError
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at
from shotkit.scene.motion import CirclePath, LinePath
from shotkit.sim import Trajectory, simulate
from shotkit.tasks.control import TRIPOD, ControlSettings
from shotkit.tasks.gain import AdaptiveGain, ConstantGain
from shotkit.tasks.secondary import MoveToward, WeightedCost

ONE_POINT = np.array([[0.0, 0.0, 0.0]])


def _array_fields(traj: Trajectory) -> dict[str, np.ndarray]:
    out = {f.name: getattr(traj, f.name) for f in fields(traj)}
    arrays = {k: v for k, v in out.items() if isinstance(v, np.ndarray)}
    for k, a in traj.costs.items():
        arrays[f"costs/{k}"] = a
    for k, a in traj.metrics.items():
        arrays[f"metrics/{k}"] = a
    for k, o in traj.objects.items():
        arrays[f"objects/{k}/path"] = o.path
        arrays[f"objects/{k}/footprint"] = o.footprint
    return arrays


# ---------------------------------------------------------------- positioning


def test_positioning_converges(make_positioning_plan, T_start, T_desired):
    plan = make_positioning_plan(T_start, lam=1.0, dt=0.01, duration=10.0)
    traj = simulate(plan)
    en = traj.error_norm
    assert traj.n == plan.n_steps + 1 == 1001
    assert en[0] > 0.1  # a large displacement
    assert np.linalg.norm(T_start[:3, 3] - T_desired[:3, 3]) > 0.8
    assert en[-1] < 1e-5
    assert en[-1] < 1e-4 * en[0]
    assert traj.converged
    assert np.all(traj.rank == 6)
    # the camera ends at the desired pose (4 coplanar points pin it down)
    np.testing.assert_allclose(se3.log(se3.inv(T_desired) @ traj.T_wc[-1]), 0.0, atol=1e-4)


def test_positioning_error_decreases_monotonically(make_positioning_plan):
    en = simulate(make_positioning_plan()).error_norm
    assert np.all(np.diff(en) < 0.0)


@pytest.mark.parametrize(("lam", "dt"), [(1.0, 0.01), (3.0, 0.02), (0.5, 0.005)])
def test_exponential_decay_rate(make_positioning_plan, lam, dt):
    """Near convergence ||e|| shrinks by exp(-lambda dt) per step (within 1%)."""
    plan = make_positioning_plan(lam=lam, dt=dt, duration=12.0 / lam)
    en = simulate(plan).error_norm
    tail = slice(int(0.8 * en.size), None)
    ratio = en[tail][1:] / en[tail][:-1]
    np.testing.assert_allclose(ratio, math.exp(-lam * dt), rtol=1e-2)
    # tighter: the discrete law gives e_{k+1} = (1 - lambda dt) e_k to first order
    np.testing.assert_allclose(ratio, 1.0 - lam * dt, rtol=1e-4)


def test_trajectory_contents(make_positioning_plan, T_start):
    plan = make_positioning_plan(T_start, dt=0.01, duration=0.5)
    traj = simulate(plan)
    n = traj.n
    assert n == 51
    np.testing.assert_array_equal(traj.t, np.arange(n) * 0.01)
    np.testing.assert_array_equal(traj.T_wc[0], T_start)
    assert traj.labels == (
        "target.x0",
        "target.y0",
        "target.x1",
        "target.y1",
        "target.x2",
        "target.y2",
        "target.x3",
        "target.y3",
    )
    assert traj.s.shape == traj.e.shape == traj.s_star.shape == (n, 8)
    np.testing.assert_array_equal(traj.e, traj.s - traj.s_star)
    np.testing.assert_array_equal(traj.s_star, np.tile(plan.tasks[0].s_star, (n, 1)))
    np.testing.assert_array_equal(traj.image_points, traj.s.reshape(n, 4, 2))
    assert traj.image_labels == ("target[0]", "target[1]", "target[2]", "target[3]")
    assert traj.v.shape == (n, 6)
    np.testing.assert_array_equal(traj.lam, np.ones(n))
    cam = plan.camera
    np.testing.assert_array_equal(
        traj.intrinsics, [cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height]
    )
    # each pose is the previous one moved by its twist for dt, exactly as documented
    for i in (0, 10, n - 2):
        np.testing.assert_allclose(
            traj.T_wc[i + 1], traj.T_wc[i] @ se3.exp(traj.v[i] * 0.01), rtol=0, atol=1e-15
        )
    assert not traj.converged  # half a second is not enough


def test_recorded_twist_is_the_classic_law(make_positioning_plan, point_matrices, square):
    traj = simulate(make_positioning_plan(lam=1.0, duration=1.0))
    for i in (0, 37, traj.n - 1):
        s, _, L = point_matrices(traj.T_wc[i], square)
        np.testing.assert_allclose(s, traj.s[i], rtol=0, atol=1e-15)
        np.testing.assert_allclose(traj.v[i], -np.linalg.pinv(L) @ traj.e[i], rtol=1e-9)


@pytest.mark.parametrize("mode", ["desired", "mean"])
def test_other_interaction_modes_converge(make_positioning_plan, mode):
    plan = make_positioning_plan(control=ControlSettings(ConstantGain(1.0), interaction=mode))
    en = simulate(plan).error_norm
    assert en[-1] < 1e-4
    assert en[-1] < 1e-3 * en[0]


def test_adaptive_gain_converges_and_is_recorded(make_positioning_plan):
    gain = AdaptiveGain(4.0, 0.4, 30.0)
    traj = simulate(make_positioning_plan(control=ControlSettings(gain), duration=6.0))
    assert traj.error_norm[-1] < 1e-7
    assert traj.lam[0] == pytest.approx(0.4, abs=1e-3)  # far away lambda -> linf
    e1_inf = [float(np.max(np.abs(v))) / lam for v, lam in zip(traj.v, traj.lam, strict=True)]
    np.testing.assert_allclose(traj.lam, [gain(x) for x in e1_inf], rtol=1e-12)
    assert traj.lam[-1] == pytest.approx(4.0, rel=1e-4)  # near convergence lambda -> l0


# ---------------------------------------------------------------- determinism, purity


def _rich_plan(make_positioning_plan):
    """A moving target, feed-forward, a secondary cost, a 2-point (rank-4) task."""
    m = CirclePath(np.zeros(3), radius=0.3, speed=0.2)
    pts = np.array([[-0.1, 0.0, 0.0], [0.1, 0.05, 0.0]])
    return make_positioning_plan(
        look_at([0.3, -0.2, 1.2], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        points=pts,
        motion=m,
        duration=2.0,
        control=ControlSettings(ConstantGain(1.5), feedforward=1.0),
        secondary=(WeightedCost(MoveToward(np.array([0.5, 0.5, 1.5])), 0.8),),
    )


@pytest.mark.parametrize("rich", [False, True])
def test_deterministic_bit_identical(make_positioning_plan, rich):
    plan = _rich_plan(make_positioning_plan) if rich else make_positioning_plan()
    a, b = simulate(plan), simulate(plan)
    fa, fb = _array_fields(a), _array_fields(b)
    assert fa.keys() == fb.keys()
    for k in fa:
        assert fa[k].dtype == fb[k].dtype, k
        assert fa[k].shape == fb[k].shape, k
        assert fa[k].tobytes() == fb[k].tobytes(), k
    assert (a.labels, a.image_labels, a.converged) == (b.labels, b.image_labels, b.converged)


@pytest.mark.parametrize("rich", [False, True])
def test_simulate_does_not_mutate_plan(make_positioning_plan, rich):
    plan = _rich_plan(make_positioning_plan) if rich else make_positioning_plan()
    task = plan.tasks[0]
    obj = plan.world.obj("target")
    before = {
        "T_wc0": plan.T_wc0.copy(),
        "s_star": task.s_star.copy(),
        "depth_star": task.depth_star.copy(),
        "P": task.source.parts[0][1].P.copy(),
        "T_wo": obj.T_wo.copy(),
    }
    secondary_goal = [wc.cost.goal.copy() for wc in plan.secondary]
    control = copy.deepcopy(plan.control)
    traj = simulate(plan)
    after = {
        "T_wc0": plan.T_wc0,
        "s_star": task.s_star,
        "depth_star": task.depth_star,
        "P": task.source.parts[0][1].P,
        "T_wo": obj.T_wo,
    }
    for k in before:
        np.testing.assert_array_equal(after[k], before[k], err_msg=k)
    for wc, g in zip(plan.secondary, secondary_goal, strict=True):
        np.testing.assert_array_equal(wc.cost.goal, g)
    assert plan.control == control
    # and the trajectory owns its arrays
    assert not np.shares_memory(traj.T_wc, plan.T_wc0)
    traj.T_wc[0, 0, 3] += 1.0
    np.testing.assert_array_equal(plan.T_wc0, before["T_wc0"])


# ---------------------------------------------------------------- stops and errors


def test_stop_on_error_below(make_positioning_plan):
    plan = make_positioning_plan(stop=StopSettings(10.0, error_below=1e-2))
    traj = simulate(plan)
    en = traj.error_norm
    assert traj.n < plan.n_steps + 1
    assert en[-1] < 1e-2 <= en[-2]
    assert traj.converged  # error_below stopped it: the stop test and "converged" agree
    full = simulate(make_positioning_plan())
    np.testing.assert_array_equal(traj.T_wc, full.T_wc[: traj.n])  # same path, cut short


def test_converged_threshold(make_positioning_plan):
    plan = make_positioning_plan(stop=StopSettings(10.0, error_below=1e-2, converged_below=0.02))
    assert simulate(plan).converged


def test_solve_error_target_behind_camera_at_start(make_positioning_plan):
    T0 = look_at([0.0, 0.0, 1.0], [0.0, 0.0, 3.0], [0.0, 1.0, 0.0])  # looking away, up
    with pytest.raises(SolveError, match=r"t=0\.000s.*behind the camera"):
        simulate(make_positioning_plan(T0))


def test_solve_error_target_goes_behind_camera(make_positioning_plan):
    # lambda dt = 2.5: the first step overshoots through the target plane
    with pytest.raises(SolveError, match=r"t=0\.010s.*behind the camera") as info:
        simulate(make_positioning_plan(lam=250.0, dt=0.01, duration=1.0))
    assert info.value.exit_code == 3


def test_desired_mode_needs_desired_depth(make_positioning_plan):
    import dataclasses

    plan = make_positioning_plan(control=ControlSettings(interaction="desired"))
    task = dataclasses.replace(plan.tasks[0], depth_star=None)
    plan = dataclasses.replace(plan, tasks=(task,))
    with pytest.raises(SolveError, match="no desired depth"):
        simulate(plan)


def test_progress_callback(make_positioning_plan):
    calls: list[tuple[int, int]] = []
    plan = make_positioning_plan(duration=1.0)
    simulate(plan, progress=lambda done, total: calls.append((done, total)))
    assert calls[0] == (1, 101)
    assert calls[-1] == (101, 101)
    assert all(total == 101 for _, total in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)


# ---------------------------------------------------------------- moving target


def _target_image_motion(T_wc, points, u, point_matrices):
    _, _, L = point_matrices(T_wc, points)
    return L @ (-(se3.adjoint(se3.inv(T_wc)) @ np.concatenate([u, np.zeros(3)])))


@pytest.mark.parametrize("split", [False, True], ids=["one_object", "point_per_object"])
def test_feedforward_cancels_tracking_lag(
    make_positioning_plan, point_matrices, square, T_desired, split
):
    u = np.array([0.1, 0.05, 0.0])  # m/s
    motion = LinePath(np.zeros(3), u, float(np.linalg.norm(u)))
    lam = 1.0

    def run(alpha):
        plan = make_positioning_plan(
            T_desired,
            duration=6.0,
            motion=motion,
            split_objects=split,
            control=ControlSettings(ConstantGain(lam), feedforward=alpha),
        )
        return simulate(plan)

    lag, ff = run(0.0), run(1.0)
    last = slice(lag.n // 2, None)
    e_lag = float(lag.error_norm[last].mean())
    e_ff = float(ff.error_norm[last].mean())
    assert e_ff < e_lag / 10.0
    # without feed-forward the steady lag is the target's image motion over lambda
    ds = _target_image_motion(T_desired, square, u, point_matrices)
    assert lag.error_norm[-1] == pytest.approx(np.linalg.norm(ds) / lam, rel=0.02)
    assert e_ff < 1e-4 * e_lag
    # the camera kept up: it moved with the target
    np.testing.assert_allclose(ff.positions[-1] - ff.positions[0], u * ff.t[-1], atol=1e-4)


def test_feedforward_exact_for_a_rigid_target(make_positioning_plan, T_desired):
    """Starting on target, the exact feed-forward keeps e at round-off level."""
    motion = LinePath(np.zeros(3), np.array([1.0, 0.5, 0.0]), 0.1)
    plan = make_positioning_plan(
        T_desired,
        duration=3.0,
        motion=motion,
        control=ControlSettings(ConstantGain(1.0), feedforward=1.0),
    )
    assert simulate(plan).error_norm.max() < 1e-12


def test_moving_object_track_recorded(make_positioning_plan, T_desired):
    motion = LinePath(np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.2)
    traj = simulate(make_positioning_plan(T_desired, duration=1.0, motion=motion))
    track = traj.objects["target"]
    assert track.moving
    assert track.path.shape == (traj.n, 3)
    np.testing.assert_allclose(track.path[:, 0], 0.2 * traj.t, atol=1e-15)


# ---------------------------------------------------------------- rig, limits, smooth start


def test_tripod_pans_and_tilts_only(make_positioning_plan):
    T0 = look_at([0.4, -0.3, 1.5], [0.15, 0.1, 0.0], [0.0, 1.0, 0.0])
    T_des = look_at([0.4, -0.3, 1.5], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    plan = make_positioning_plan(
        T0,
        points=ONE_POINT,
        T_desired=T_des,
        duration=8.0,
        control=ControlSettings(ConstantGain(1.0), free_axes=TRIPOD),
    )
    traj = simulate(plan)
    np.testing.assert_array_equal(traj.v[:, :3], np.zeros((traj.n, 3)))
    np.testing.assert_array_equal(traj.positions, np.tile(T0[:3, 3], (traj.n, 1)))
    assert traj.error_norm[-1] < 1e-3 * traj.error_norm[0]
    assert np.all(traj.rank == 2)


def test_velocity_limits_respected(make_positioning_plan, point_matrices, square):
    plan = make_positioning_plan(
        duration=14.0,
        control=ControlSettings(ConstantGain(3.0), max_linear=0.1, max_angular=0.15),
    )
    traj = simulate(plan)
    lin = np.linalg.norm(traj.v[:, :3], axis=1)
    ang = np.linalg.norm(traj.v[:, 3:], axis=1)
    assert np.all(lin <= 0.1 * (1 + 1e-12))
    assert np.all(ang <= 0.15 * (1 + 1e-12))
    # at the start the limit is active (one of the norms is at its bound)
    assert max(lin[0] / 0.1, ang[0] / 0.15) == pytest.approx(1.0, rel=1e-12)
    assert traj.error_norm[-1] < 1e-7
    # saturation only rescales: the recorded twist is parallel to the unsaturated law
    _, _, L = point_matrices(traj.T_wc[0], square)
    unsat = -3.0 * np.linalg.pinv(L) @ traj.e[0]
    c = (traj.v[0] @ unsat) / (unsat @ unsat)
    assert 0.0 < c < 1.0
    np.testing.assert_allclose(traj.v[0], c * unsat, rtol=1e-9, atol=1e-15)


def test_smooth_start_zero_initial_velocity(make_positioning_plan):
    """Smooth start: v(0) = 0 exactly (Mansard & Chaumette), then the classic law."""
    plan = make_positioning_plan(
        duration=4.0, control=ControlSettings(ConstantGain(1.0), smooth_start=5.0)
    )
    traj = simulate(plan)
    np.testing.assert_array_equal(traj.v[0], np.zeros(6))
    assert np.linalg.norm(traj.v[1]) < 0.1 * np.linalg.norm(traj.v[20])


def test_smooth_start_tends_to_classic_law(make_positioning_plan, point_matrices, square):
    plan = make_positioning_plan(
        duration=6.0, control=ControlSettings(ConstantGain(1.0), smooth_start=5.0)
    )
    traj = simulate(plan)
    for i in (400, 500, traj.n - 1):  # exp(-5 t) < 2e-9
        _, _, L = point_matrices(traj.T_wc[i], square)
        classic = -np.linalg.pinv(L) @ traj.e[i]
        np.testing.assert_allclose(traj.v[i], classic, rtol=1e-6, atol=1e-9)
    assert traj.error_norm[-1] < 1e-2 * traj.error_norm[0]


# ---------------------------------------------------------------- secondary costs


def test_secondary_cost_column_recorded(make_positioning_plan):
    goal = np.array([0.4, 0.3, 0.9])
    T0 = look_at([-0.3, -0.4, 1.4], [0.05, 0.0, 0.0], [0.0, 1.0, 0.0])
    T_des = look_at([0.0, 0.0, 1.3], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    plan = make_positioning_plan(
        T0,
        points=ONE_POINT,
        T_desired=T_des,
        duration=8.0,
        secondary=(WeightedCost(MoveToward(goal), 0.5),),
    )
    traj = simulate(plan)
    assert set(traj.costs) == {"move_toward"}
    h = traj.costs["move_toward"]
    assert h.shape == (traj.n,)
    d = traj.positions - goal
    np.testing.assert_allclose(h, 0.5 * np.einsum("ij,ij->i", d, d), rtol=1e-15)
    assert h[-1] < 0.1 * h[0]  # the camera went toward the goal
    assert traj.error_norm[-1] < 1e-3 * traj.error_norm[0]  # without spoiling the point
    assert np.all(traj.rank == 2)


def test_zone_inside_records_the_steps_inside_the_dead_zone() -> None:
    """``zone_inside:<task>`` is 1 exactly where every zoned row's shaped error is 0 (the
    subject inside the dead zone), for a walker that leaves it; no metric without zones."""
    from shotkit.api import compile_shot, load_shot_data
    from shotkit.sim.simulate import simulate as run

    walker = {
        "name": "walker",
        "shape": {"kind": "sphere", "radius": 0.1},
        "pose": {"position": [0, 0, 1.0]},
        "motion": {"kind": "line", "direction": [1, 0, 0], "speed": 0.8},
    }
    task = {
        "kind": "point",
        "name": "subject",
        "point": "walker",
        "desired": {"fraction": [[0.5, 0.5]]},
        "zone": {"dead": [0.05, 0.05], "soft": [0.15, 0.15]},
    }
    data = {
        "name": "zones",
        "scene": {"objects": [walker]},
        "camera": {"fov": 60, "resolution": [320, 240], "position": [0, -4, 1.0],
                   "look_at": [0, 0, 1.0]},
        "timing": {"duration": 2.0, "dt": 0.02, "fps": 10},
        "task": [task],
        "control": {"gain": 2.0, "solver": "projection", "max_linear": 2.0, "max_angular": 90},
    }  # fmt: skip
    traj = run(compile_shot(load_shot_data(data)))
    inside = traj.metrics["zone_inside:subject"]
    expected = np.all(traj.e == 0.0, axis=1).astype(float)
    assert np.array_equal(inside, expected)
    assert inside[0] == 1.0 and 0.0 in inside  # it starts inside and leaves
    del task["zone"]
    bare = run(compile_shot(load_shot_data(data)))
    assert not any(k.startswith("zone_inside") for k in bare.metrics)
