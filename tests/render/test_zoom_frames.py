"""A zooming trajectory's frames: each rendered through its own fov (sampled exactly)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from PIL import Image

from shotkit.geometry.pinhole import PinholeCamera, log_zoom
from shotkit.geometry.rotations import look_at
from shotkit.render import FrameLook, FrameWork, render_frames
from shotkit.render.sampling import sample_fovs
from shotkit.render.style import FrameStyle
from shotkit.scene.world import Light, Material, SceneObject, SphereShape, World
from shotkit.sinks.frames import PngWriter

CAM = PinholeCamera.from_fov(60.0, 160, 120)


def test_fov_samples_are_exact_under_a_constant_zoom_rate():
    # ln z grows at a constant rate: fov(t) = 2 atan(tan(30 deg) exp(-rate t))
    t = np.arange(5) * 0.1
    rate = 0.7
    fov = np.degrees(2 * np.arctan(math.tan(math.radians(30)) * np.exp(-rate * t)))
    times = np.array([0.0, 0.05, 0.13, 0.4, 0.45])
    want = np.degrees(2 * np.arctan(math.tan(math.radians(30)) * np.exp(-rate * times)))
    want[-1] = fov[-1]  # held after the last step
    np.testing.assert_allclose(sample_fovs(t, fov, times), want, rtol=1e-13)
    with pytest.raises(ValueError):
        sample_fovs(t, fov[:3], times)


@pytest.mark.render
def test_each_frame_renders_through_its_fov(tmp_path, make_pose, make_trajectory):
    world = World(
        {
            "ball": SceneObject(
                "ball", SphereShape(0.3), make_pose((0, 0, 0)), Material((0.9, 0.9, 0.9, 1.0))
            )
        },
        (Light("point", make_pose((0.0, -3.0, 1.0)), intensity=30.0),),
        ambient=(0.5, 0.5, 0.5),
    )
    T0 = look_at([0.0, -4.0, 0.0], [0.0, 0.0, 0.0])
    traj = make_trajectory(T0, np.zeros((3, 6)), 1.0)  # still camera, frames at t = 0, 1, 2
    traj = replace(traj, fov=np.array([60.0, 45.0, 30.0]))
    paths = render_frames(
        traj,
        world,
        CAM,
        tmp_path,
        fps=1.0,
        writer=PngWriter(),
        look=FrameLook(background=(0.0, 0.0, 0.0)),
    )
    areas = [
        np.count_nonzero(np.asarray(Image.open(p).convert("L"), dtype=np.int64) > 20) for p in paths
    ]
    # the ball's image area grows as z^2, z = tan(30 deg) / tan(fov / 2)
    for k, fov in enumerate((45.0, 30.0), start=1):
        z2 = math.exp(2 * log_zoom(60.0, fov))
        assert areas[k] / areas[0] == pytest.approx(z2, rel=0.05)
    # two workers: each gets its frames' fovs
    par = render_frames(
        traj, world, CAM, tmp_path / "par", fps=1.0, writer=PngWriter(),
        look=FrameLook(background=(0.0, 0.0, 0.0)), work=FrameWork(workers=2),
    )  # fmt: skip
    assert [p.read_bytes() for p in par] == [p.read_bytes() for p in paths]


@pytest.mark.render
def test_the_desired_marks_follow_the_zoom(tmp_path, make_pose, make_trajectory):
    """A ball off the centre, seen through a lens zooming 60 -> 30 deg, with its
    desired image point at its own zoomed feature: the ``desired`` cross sits on the
    ball in every frame (it drifted off the frame, converted with the zoomed fov: the
    desired features are zoomed features, ``s(z) = z s(1)``, pixels of the base camera)."""
    world = World(
        {
            "ball": SceneObject(
                "ball",
                SphereShape(0.08),
                make_pose((0.8, 0.0, 0.4)),
                Material((0.9, 0.9, 0.9, 1.0)),
            )
        },
        (Light("point", make_pose((0.0, -3.0, 1.0)), intensity=30.0),),
        ambient=(0.5, 0.5, 0.5),
    )
    T0 = look_at([0.0, -4.0, 0.0], [0.0, 0.0, 0.0])
    fovs = np.array([60.0, 45.0, 30.0])
    traj = make_trajectory(T0, np.zeros((3, 6)), 1.0)
    p_c = (np.linalg.inv(T0) @ np.array([0.8, 0.0, 0.4, 1.0]))[:3]
    x1 = p_c[:2] / p_c[2]  # normalized, focal-free
    z = np.exp([log_zoom(60.0, f) for f in fovs])
    star = (z[:, None] * x1)[:, None, :]  # (3, 1, 2): the zoomed feature at each frame
    traj = replace(traj, fov=fovs, image_points_star=star, image_labels=("ball",))
    paths = render_frames(
        traj, world, CAM, tmp_path, fps=1.0, writer=PngWriter(),
        look=FrameLook(background=(0.0, 0.0, 0.0), style=FrameStyle(overlays=("desired",))),
    )  # fmt: skip
    for k, path in enumerate(paths):
        rgb = np.asarray(Image.open(path).convert("RGB"), dtype=np.int64)
        mark = (rgb[..., 0] > 240) & (np.abs(rgb[..., 1] - 210) < 8) & (rgb[..., 2] < 30)
        assert mark.sum() > 10, f"frame {k}: no desired mark"
        ys, xs = np.nonzero(mark)
        cam = CAM.with_vfov(float(fovs[k]))
        u, v = cam.fx * x1[0] + cam.cx, cam.fy * x1[1] + cam.cy  # where the ball is
        assert abs(xs.mean() - u) < 1.0 and abs(ys.mean() - v) < 1.0, (k, xs.mean(), u)
