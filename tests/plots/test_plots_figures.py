"""What the figures show: limits, arrows, colours, pixel conversion, scales."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.collections import LineCollection
from matplotlib.patches import Polygon, Rectangle
from matplotlib.quiver import Quiver

from shotkit.plots import (
    birdseye_figure,
    birdseye_overlay_figure,
    feature_errors_figure,
    image_paths_figure,
    series_figure,
    velocities_figure,
)


def _drawn(fig):
    fig.canvas.draw()  # applies the equal aspect ratio and the layout
    return fig.axes[0]


def _inside(ax, xy):
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    xy = np.asarray(xy)[:, :2]
    return bool(np.all((xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)))


def _legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_birdseye_limits_cover_cameras_footprints_paths_and_lights(traj):
    ax = _drawn(birdseye_figure(traj))
    assert _inside(ax, traj.positions)
    for obj in traj.objects.values():
        assert _inside(ax, obj.footprint)
        assert _inside(ax, obj.path)
    assert _inside(ax, traj.lights)
    assert ax.get_aspect() == 1.0
    assert traj.name in ax.get_title()
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"


def test_birdseye_arrows_follow_the_optical_axis(traj):
    """The fixture's camera looks at the box: every arrow points toward it, along
    T_wc[:, :3, 2] projected on the ground, and has a visible length."""
    ax = _drawn(birdseye_figure(traj, n_arrows=9))
    (q,) = [c for c in ax.collections if isinstance(c, Quiver)]
    base = np.stack([q.X, q.Y], 1)
    d = np.stack([q.U, q.V], 1)
    assert base.shape[0] == 9
    idx = np.round(np.linspace(0, traj.n - 1, 9)).astype(int)
    np.testing.assert_allclose(base, traj.positions[idx, :2])
    view = traj.T_wc[idx, :2, 2]
    cos = np.einsum("ij,ij->i", d, view) / (
        np.linalg.norm(d, axis=1) * np.linalg.norm(view, axis=1)
    )
    np.testing.assert_allclose(cos, 1.0, atol=1e-9)
    to_box = -base  # the box is at the origin
    assert np.all(np.einsum("ij,ij->i", d, to_box) > 0.0)
    span = max(np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()))
    assert np.all(np.linalg.norm(d, axis=1) > 0.03 * span)
    assert _inside(ax, base + d)


def test_birdseye_objects_footprints_colours_and_moving_path(traj):
    ax = _drawn(birdseye_figure(traj))
    polys = [p for p in ax.patches if isinstance(p, Polygon)]
    assert len(polys) == len(traj.objects)
    for poly, obj in zip(polys, traj.objects.values(), strict=True):
        np.testing.assert_allclose(poly.get_xy()[: len(obj.footprint)], obj.footprint)
        np.testing.assert_allclose(poly.get_facecolor()[:3], obj.color[:3])
    ball = traj.objects["ball"]
    (walk,) = [
        c for c in ax.collections if isinstance(c, LineCollection) and c.get_linewidth()[0] < 2
    ]
    segs = np.array(walk.get_segments())
    np.testing.assert_allclose(segs[:, 0], ball.path[:-1, :2])
    np.testing.assert_allclose(segs[:, 1], ball.path[1:, :2])
    np.testing.assert_allclose(walk.get_array(), 0.5 * (traj.t[:-1] + traj.t[1:]))
    texts = _legend_texts(ax)
    assert "camera path" in texts and "box" in texts and "wall" in texts and "light" in texts
    assert any(t.startswith("ball") for t in texts)


def test_birdseye_colours_the_camera_by_time_and_names_the_walkers(traj):
    """An out-and-back dolly overlaps itself: the path, its arrows and the walkers'
    paths take the colour of their time on one colour bar, and the walkers are named on
    the map, so the order reads."""
    fig = birdseye_figure(traj, n_arrows=5)
    ax = _drawn(fig)
    (cam,) = [
        c for c in ax.collections if isinstance(c, LineCollection) and c.get_linewidth()[0] > 2
    ]
    np.testing.assert_allclose(np.array(cam.get_segments())[:, 0], traj.positions[:-1, :2])
    mid = 0.5 * (traj.t[:-1] + traj.t[1:])
    np.testing.assert_allclose(cam.get_array(), mid)
    (q,) = [c for c in ax.collections if isinstance(c, Quiver)]
    idx = np.round(np.linspace(0, traj.n - 1, 5)).astype(int)
    np.testing.assert_allclose(q.get_array(), traj.t[idx])  # each arrow at its time
    assert cam.norm.vmin == traj.t[0] and cam.norm.vmax == traj.t[-1]
    (bar,) = [a for a in fig.axes if a is not ax]
    assert bar.get_xlabel().startswith("t (s)")
    assert "ball" in [t.get_text() for t in ax.texts]


def test_birdseye_one_row_and_a_camera_looking_down(make_traj):
    tr = make_traj(n=1)
    T = tr.T_wc.copy()
    T[0, :3, :3] = np.diag([1.0, -1.0, -1.0])  # optical axis straight down
    tr = dataclasses.replace(tr, T_wc=T)
    ax = _drawn(birdseye_figure(tr))
    assert _inside(ax, tr.positions)
    (q,) = [c for c in ax.collections if isinstance(c, Quiver)]
    np.testing.assert_allclose([q.U[0], q.V[0]], 0.0, atol=1e-12)


def test_overlay_shows_every_camera_path(make_traj):
    trajs = {
        "current": make_traj(radius=4.0),
        "desired": make_traj(radius=6.5, phase=0.4),
        "mean": make_traj(radius=2.5, phase=-0.4),
    }
    ax = _drawn(birdseye_overlay_figure(trajs, title="three strategies"))
    for tr in trajs.values():
        assert _inside(ax, tr.positions)
    assert ax.get_title() == "three strategies"
    texts = _legend_texts(ax)
    assert texts[:3] == list(trajs)
    # the scene comes from the first trajectory only
    assert len([p for p in ax.patches if isinstance(p, Polygon)]) == 3
    quivers = [c for c in ax.collections if isinstance(c, Quiver)]
    assert len(quivers) == 3
    colours = {tuple(np.round(q.get_facecolor()[0], 6)) for q in quivers}
    assert len(colours) == 3


def test_image_paths_in_pixels_with_inverted_y_and_frame(traj):
    fig = image_paths_figure(traj)
    ax = _drawn(fig)
    fx, fy, cx, cy, w, h = traj.intrinsics
    assert ax.yaxis_inverted()
    (frame,) = [p for p in ax.patches if isinstance(p, Rectangle) and not p.get_fill()]
    assert (frame.get_x(), frame.get_y(), frame.get_width(), frame.get_height()) == (0, 0, w, h)
    uv = np.stack([fx * traj.image_points[..., 0] + cx, fy * traj.image_points[..., 1] + cy], -1)
    star = np.stack(
        [fx * traj.image_points_star[-1, :, 0] + cx, fy * traj.image_points_star[-1, :, 1] + cy], -1
    )
    paths = [
        ln
        for ln in ax.lines
        if ln.get_marker() in ("None", None, "") and len(ln.get_xdata()) == traj.n
    ]
    assert len(paths) == uv.shape[1]
    for j, ln in enumerate(paths):
        np.testing.assert_allclose(ln.get_xydata(), uv[:, j])
    crosses = np.array([ln.get_xydata()[0] for ln in ax.lines if ln.get_marker() == "x"])
    np.testing.assert_allclose(crosses, star)
    assert _inside(ax, uv.reshape(-1, 2)) and _inside(ax, [[0, 0], [w, h]])
    assert _legend_texts(ax)[:4] == list(traj.image_labels)


def test_image_paths_out_of_frame_points_stay_visible(make_traj):
    tr = make_traj()
    pts = tr.image_points.copy()
    pts[:5, 0, 0] = -1.2  # far left of the frame
    tr = dataclasses.replace(tr, image_points=pts)
    ax = _drawn(image_paths_figure(tr))
    fx, cx = tr.intrinsics[0], tr.intrinsics[2]
    assert ax.get_xlim()[0] < fx * -1.2 + cx


def test_feature_errors_components_and_log_norm(traj):
    fig = feature_errors_figure(traj)
    fig.canvas.draw()
    ax1, ax2 = fig.axes
    assert _legend_texts(ax1) == list(traj.labels)
    labelled = [ln for ln in ax1.lines if not ln.get_label().startswith("_")]
    for j, ln in enumerate(labelled):
        np.testing.assert_allclose(ln.get_ydata(), traj.e[:, j])
    assert ax2.get_yscale() == "log"
    np.testing.assert_allclose(ax2.lines[0].get_ydata(), traj.error_norm)
    assert ax2.get_xlabel() == "t (s)"


def test_feature_errors_zero_error_is_not_log(make_traj):
    tr = make_traj()
    tr = dataclasses.replace(tr, e=np.zeros_like(tr.e))
    fig = feature_errors_figure(tr)
    fig.canvas.draw()
    assert fig.axes[1].get_yscale() == "linear"


def test_velocities_linear_and_angular(traj):
    fig = velocities_figure(traj)
    fig.canvas.draw()
    ax1, ax2 = fig.axes
    assert "m/s" in ax1.get_ylabel() and "rad/s" in ax2.get_ylabel()
    assert _legend_texts(ax1) == ["vx", "vy", "vz"]
    assert _legend_texts(ax2) == ["wx", "wy", "wz"]
    for j in range(3):
        np.testing.assert_allclose(ax1.lines[j].get_ydata(), traj.v[:, j])
        np.testing.assert_allclose(ax2.lines[j].get_ydata(), traj.v[:, 3 + j])
        np.testing.assert_allclose(ax1.lines[j].get_xdata(), traj.t)


@pytest.mark.parametrize("key", ["clearance", "distance_to_curve"])
def test_series_reads_costs_and_metrics(traj, key):
    fig = series_figure(traj, key, "value (m)")
    fig.canvas.draw()
    (ax,) = fig.axes
    y = traj.costs.get(key, traj.metrics.get(key))
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), y)  # NaNs kept as gaps
    assert ax.get_ylabel() == "value (m)"
    assert key in ax.get_title()


def test_series_length_mismatch_is_an_error(make_traj):
    tr = dataclasses.replace(make_traj(), metrics={"short": np.zeros(3)})
    with pytest.raises(ValueError, match="3 values for 60 steps"):
        series_figure(tr, "short")


def test_birdseye_fixed_limits(traj):
    ax = _drawn(birdseye_figure(traj, limits=(-1.0, 5.0, -5.0, 1.0)))
    np.testing.assert_allclose(ax.get_xlim(), (-1.0, 5.0))
    np.testing.assert_allclose(ax.get_ylim(), (-5.0, 1.0))
