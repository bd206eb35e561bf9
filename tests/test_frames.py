"""Rendered frames of the example shots at low resolution (160x120): what the task asks for
is what the camera shows (DESIGN.md section 8, tier 3).

Each test simulates a shot, renders a few of its frames with ``shotkit.render.Renderer``
at 160x120 and finds objects by colour (hue and saturation, so shading does not matter):

- positioning: the four marker spheres (red, green, blue, yellow) are visible and each
  within 3 px of the desired image position of its corner (``plan.tasks[0].s_star``);
- follow: the red van stays near the image centre while it drives 6 m down the lane;
- focus_sphere: the orange ball is centred and its apparent radius matches the desired
  size ``a = R/d``: a sphere's image is a disc of radius ``f a / sqrt(1 - a^2)``.

Every frame is also checked for sanity: finite depth, not black, not one flat colour.
The tests are skipped, with the reason, only when no OpenGL context can be made.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.colors import rgb_to_hsv
from scipy import ndimage

from shotkit.compile.plan import Plan
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.trajectory import Trajectory

pytestmark = [pytest.mark.render, pytest.mark.shots("positioning", "follow", "focus_sphere")]

ROOT = Path(__file__).resolve().parents[1]
W, H = 160, 120

#: Hue (0..1) of each marker colour as rendered; pixels within HUE_TOL, saturated enough
#: and not too dark are taken as that colour.
HUES = {"red": 0.0, "orange": 0.075, "yellow": 0.16, "green": 0.333, "blue": 0.63}
HUE_TOL = 0.035
MIN_SAT, MIN_VAL = 0.35, 0.2


@pytest.fixture(scope="module")
def gl() -> None:
    from shotkit.render import gl as glmod

    problem = glmod.probe()
    if problem is not None:
        pytest.skip(f"no OpenGL context can be made: {problem}")


#: The shared run of the example shots (``example_runs``, tests/conftest.py), set for
#: each test of this module.
_SHARED: list[Any] = []


@pytest.fixture(autouse=True)
def _shared_run(example_runs: Any) -> None:
    _SHARED[:] = [example_runs]


def run(shot: str) -> tuple[Plan, Trajectory]:
    """The plan and trajectory of ``shots/<shot>.yaml`` (the shared run)."""
    return _SHARED[0].run(shot)


def render(plan: Plan, poses: list[np.ndarray], times: list[float]) -> list[np.ndarray]:
    """Colour frames (H, W, 3) uint8 at 160x120, each checked for sanity."""
    from shotkit.render import Renderer

    frames = []
    with Renderer(plan.world, plan.camera.scaled(W, H)) as r:
        for T, t in zip(poses, times, strict=True):
            assert np.isfinite(T).all(), f"non-finite camera pose at t={t}"
            img = r.render(T, t)
            depth = r.render_depth(T, t)
            assert img.shape == (H, W, 3) and img.dtype == np.uint8
            assert np.isfinite(depth).all(), f"NaN or inf in the depth buffer at t={t}"
            assert img.mean() > 20, f"frame at t={t} is black (mean {img.mean():.1f})"
            assert img.reshape(-1, 3).std(axis=0).max() > 10, f"frame at t={t} is one flat colour"
            frames.append(img)
    return frames


def colour_mask(img: np.ndarray, colour: str) -> np.ndarray:
    hsv = rgb_to_hsv(img.astype(np.float64) / 255.0)
    dh = np.abs(hsv[..., 0] - HUES[colour])
    dh = np.minimum(dh, 1.0 - dh)  # hue is circular
    return (dh < HUE_TOL) & (hsv[..., 1] > MIN_SAT) & (hsv[..., 2] > MIN_VAL)


def blob(mask: np.ndarray, what: str) -> tuple[np.ndarray, int]:
    """Centre (u, v) in pixel coordinates (pixel centres at +0.5) and size of the largest
    connected region of ``mask``."""
    labels, n = ndimage.label(mask)
    assert n > 0, f"{what}: not visible"
    sizes = np.bincount(labels.ravel())[1:]
    k = int(np.argmax(sizes)) + 1
    vs, us = np.nonzero(labels == k)
    return np.array([us.mean() + 0.5, vs.mean() + 0.5]), int(sizes[k - 1])


def frames_at(traj: Trajectory, plan: Plan, times: list[float]) -> tuple[list, list]:
    from shotkit.render import trajectory_frames

    ft, poses = trajectory_frames(traj.t, traj.T_wc, traj.v, plan.fps)
    idx = [int(np.argmin(np.abs(ft - t))) for t in times]
    return [poses[i] for i in idx], [float(ft[i]) for i in idx]


def test_positioning_markers_where_the_task_puts_them(gl: None) -> None:
    plan, traj = run("positioning")
    assert traj.converged
    cam: PinholeCamera = plan.camera.scaled(W, H)
    # desired image positions of board.tl, tr, br, bl: the marker spheres m_tl ... m_bl
    want = cam.to_pixels(plan.tasks[0].s_star.reshape(-1, 2))
    (img,) = render(plan, [traj.T_wc[-1]], [float(traj.t[-1])])
    for colour, uv in zip(("red", "green", "blue", "yellow"), want, strict=True):
        centre, size = blob(colour_mask(img, colour), f"{colour} marker")
        assert size >= 6, f"{colour} marker: only {size} px"
        err = float(np.linalg.norm(centre - uv))
        assert err <= 3.0, (
            f"{colour} marker at ({centre[0]:.1f}, {centre[1]:.1f}) px, the task puts it at "
            f"({uv[0]:.1f}, {uv[1]:.1f}): {err:.1f} px off"
        )


def test_follow_keeps_the_van_near_the_centre(gl: None) -> None:
    plan, traj = run("follow")
    cam = plan.camera.scaled(W, H)
    times = [1.0, 2.5, 4.0, 5.5, 7.0, 8.0]
    poses, times = frames_at(traj, plan, times)
    van_x = [float(plan.world.objects["van"].pose(t)[0, 3]) for t in times]
    assert van_x[-1] - van_x[0] > 5.0, f"the van should drive off; it goes {van_x}"
    # where the task holds the van's side: the centre of its four desired corners
    want = cam.to_pixels(plan.tasks[0].s_star.reshape(-1, 2)).mean(axis=0)
    for img, t in zip(render(plan, poses, times), times, strict=True):
        mask = colour_mask(img, "red")
        centre, size = blob(mask, f"van at t={t:.1f}s")
        assert size > 0.1 * W * H, f"t={t:.1f}s: the van covers only {size} px"
        _, us = np.nonzero(mask)
        assert us.min() > 0 and us.max() < W - 1, f"t={t:.1f}s: the van leaves the frame"
        off = float(np.linalg.norm(centre - want))
        assert off <= 4.0, (
            f"t={t:.1f}s: the van is at ({centre[0]:.1f}, {centre[1]:.1f}) px, "
            f"{off:.1f} px from where the task holds it ({want[0]:.1f}, {want[1]:.1f})"
        )
        assert np.linalg.norm(centre - [W / 2, H / 2]) <= 0.1 * W, f"t={t:.1f}s: off centre"


def test_focus_sphere_centred_at_the_desired_size(gl: None) -> None:
    plan, traj = run("focus_sphere")
    cam = plan.camera.scaled(W, H)
    x, y, a = plan.tasks[0].s_star
    want_uv = cam.to_pixels(np.array([x, y]))
    want_r = cam.fy * a / np.sqrt(1.0 - a * a)
    times = [2.0, 4.0, 6.0, 8.0]
    poses, times = frames_at(traj, plan, times)
    for img, t in zip(render(plan, poses, times), times, strict=True):
        mask = ndimage.binary_fill_holes(colour_mask(img, "orange"))  # a highlight is a hole
        centre, size = blob(mask, f"ball at t={t:.1f}s")
        off = float(np.linalg.norm(centre - want_uv))
        assert off <= 1.5, f"t={t:.1f}s: the ball is {off:.1f} px from the centre"
        r = float(np.sqrt(size / np.pi))
        assert abs(r - want_r) <= 1.0, (
            f"t={t:.1f}s: apparent radius {r:.2f} px, desired size {a} gives {want_r:.2f} px"
        )
