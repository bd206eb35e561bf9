"""Frame sampling (no OpenGL): frame times and exact poses under a constant twist."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.render.sampling import frame_times, pose_at, sample_poses, trajectory_frames


def test_frame_times_include_the_end():
    times = frame_times(2.0, 30.0)
    assert times.shape == (61,)
    assert times[0] == 0.0
    assert times[-1] == pytest.approx(2.0)
    np.testing.assert_array_equal(times, np.arange(61) / 30.0)


def test_frame_times_rounding_of_the_end():
    # 0.1 * 3 is 0.30000000000000004: the frame at k = 3 (fps 10) still counts
    assert frame_times(0.1 * 3, 10.0).shape == (4,)
    # a hair before 1/fps does not reach the next frame
    assert frame_times(1.0 / 24.0 - 1e-6, 24.0).shape == (1,)
    assert frame_times(0.0, 24.0).shape == (1,)


def test_frame_times_start_and_empty():
    np.testing.assert_allclose(frame_times(1.0, 4.0, t_start=0.3), [0.5, 0.75, 1.0])
    assert frame_times(-1.0, 10.0).shape == (0,)
    with pytest.raises(ValueError):
        frame_times(1.0, 0.0)


def test_pose_at_step_times_is_the_stored_pose(make_trajectory, make_pose):
    rng = np.random.default_rng(3)
    v = rng.normal(scale=0.5, size=(20, 6))
    traj = make_trajectory(make_pose((0.0, 0.0, 1.0)), v, 0.05)
    for i in (0, 7, 19):
        np.testing.assert_array_equal(
            pose_at(traj.t, traj.T_wc, traj.v, float(traj.t[i])), traj.T_wc[i]
        )


def test_pose_within_a_step_is_the_exact_exponential(make_trajectory, make_pose):
    rng = np.random.default_rng(4)
    v = rng.normal(scale=0.8, size=(10, 6))
    traj = make_trajectory(make_pose((0.3, -0.2, 1.0)), v, 0.1)
    for i, tau in [(0, 0.03), (4, 0.0999), (9, 0.05)]:
        got = pose_at(traj.t, traj.T_wc, traj.v, float(traj.t[i]) + tau)
        np.testing.assert_allclose(got, traj.T_wc[i] @ se3.exp(v[i] * tau), atol=1e-12)
    # continuity at a step boundary: the end of step i is the start of step i + 1
    end = pose_at(traj.t, traj.T_wc, traj.v, float(traj.t[3]) + 0.1 - 1e-12)
    np.testing.assert_allclose(end, traj.T_wc[4], atol=1e-9)


def test_control_step_finer_than_frames(make_trajectory, make_pose):
    dt = 0.01
    v = np.tile([0.1, 0.0, 0.0, 0.0, 0.0, 0.2], (101, 1))  # constant twist over 1 s
    traj = make_trajectory(make_pose((0.0, 0.0, 0.0)), v, dt)
    times, poses = trajectory_frames(traj.t, traj.T_wc, traj.v, 24.0)
    assert times.shape == (25,)  # 0 .. 1 s at 24 fps
    for time, T in zip(times, poses, strict=True):
        np.testing.assert_allclose(T, se3.exp(v[0] * time), atol=1e-9)


def test_times_outside_the_trajectory(make_trajectory, make_pose):
    v = np.tile([0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (5, 1))
    traj = make_trajectory(make_pose((0.0, 0.0, 0.0)), v, 0.1)
    before, after = sample_poses(traj.t, traj.T_wc, traj.v, np.array([-1.0, 0.5]))
    np.testing.assert_array_equal(before, traj.T_wc[0])
    assert after[2, 3] == pytest.approx(0.5)  # last twist extrapolated


def test_bad_shapes():
    with pytest.raises(ValueError):
        sample_poses(np.zeros(3), np.zeros((2, 4, 4)), np.zeros((3, 6)), np.zeros(1))
