"""Plot files: written, valid PNGs of the expected size, byte-identical across runs."""

from __future__ import annotations

import copy
import dataclasses

import matplotlib as mpl
import numpy as np
import pytest
from PIL import Image

from shotkit.plots import (
    DPI,
    birdseye,
    birdseye_overlay,
    feature_errors,
    image_paths,
    plot_all,
    series,
    velocities,
)
from shotkit.plots._base import SIZE_IMAGE, SIZE_MAP, SIZE_SERIES

EXPECTED = {
    "birdseye.png": SIZE_MAP,
    "errors.png": SIZE_SERIES,
    "velocities.png": SIZE_SERIES,
    "motion.png": SIZE_SERIES,
    "image_paths.png": SIZE_IMAGE,
    "cost_clearance.png": SIZE_SERIES,
    "metric_distance_to_curve.png": SIZE_SERIES,
    "metric_visibility.png": SIZE_SERIES,
}


def _pixels(size: tuple[float, float]) -> tuple[int, int]:
    return round(size[0] * DPI), round(size[1] * DPI)


def test_plot_all_writes_valid_pngs_of_the_expected_size(traj, tmp_path, png_size):
    out = tmp_path / "deep" / "plots"
    paths = plot_all(traj, out)
    assert [p.name for p in paths] == list(EXPECTED)
    assert sorted(p.name for p in out.iterdir()) == sorted(EXPECTED)
    for p in paths:
        assert p.parent == out
        assert png_size(p) == _pixels(EXPECTED[p.name]), p.name
        with Image.open(p) as im:
            im.verify()
        with Image.open(p) as im:
            assert im.size == _pixels(EXPECTED[p.name])
            # not a blank canvas
            assert len(np.unique(np.asarray(im.convert("L")))) > 10, p.name


def test_single_plot_functions_return_the_path(traj, tmp_path, png_size):
    for fn, name in [
        (birdseye, "b.png"),
        (feature_errors, "e.png"),
        (velocities, "v.png"),
        (image_paths, "i.png"),
    ]:
        p = fn(traj, tmp_path / name)
        assert p == tmp_path / name
        assert png_size(p)[0] > 100
    p = series(traj, "visibility", tmp_path / "s.png", ylabel="visible fraction")
    assert png_size(p) == _pixels(SIZE_SERIES)
    p = birdseye_overlay({"a": traj}, tmp_path / "o.png")
    assert png_size(p) == _pixels(SIZE_MAP)


def test_same_trajectory_same_bytes(make_traj, tmp_path):
    a = plot_all(make_traj(), tmp_path / "a")
    b = plot_all(make_traj(), tmp_path / "b")
    for pa, pb in zip(a, b, strict=True):
        assert pa.read_bytes() == pb.read_bytes(), pa.name
    o1 = birdseye_overlay({"x": make_traj(), "y": make_traj(radius=5.0)}, tmp_path / "o1.png")
    o2 = birdseye_overlay({"x": make_traj(), "y": make_traj(radius=5.0)}, tmp_path / "o2.png")
    assert o1.read_bytes() == o2.read_bytes()


def test_png_has_no_software_or_date_metadata(traj, tmp_path):
    data = birdseye(traj, tmp_path / "b.png").read_bytes()
    for word in (b"Software", b"matplotlib", b"Creation", b"tIME"):
        assert word not in data


def test_user_rcparams_do_not_change_the_output(traj, tmp_path):
    ref = velocities(traj, tmp_path / "ref.png").read_bytes()
    with mpl.rc_context({"lines.linewidth": 6.0, "font.size": 20.0, "axes.facecolor": "red"}):
        other = velocities(traj, tmp_path / "other.png").read_bytes()
        assert mpl.rcParams["lines.linewidth"] == 6.0  # the caller's settings are restored
    assert ref == other


def test_different_trajectories_give_different_bytes(make_traj, tmp_path):
    a = birdseye(make_traj(), tmp_path / "a.png").read_bytes()
    b = birdseye(make_traj(radius=5.0), tmp_path / "b.png").read_bytes()
    assert a != b


def _freeze(traj):
    """Make every array of ``traj`` read-only, so an in-place write raises."""
    for f in dataclasses.fields(traj):
        val = getattr(traj, f.name)
        if isinstance(val, np.ndarray):
            val.flags.writeable = False
        elif isinstance(val, dict):
            for v in val.values():
                if isinstance(v, np.ndarray):
                    v.flags.writeable = False
                else:  # ObjectTrack
                    v.footprint.flags.writeable = False
                    v.path.flags.writeable = False


def _assert_same(a, b):
    for f in dataclasses.fields(a):
        va, vb = getattr(a, f.name), getattr(b, f.name)
        if isinstance(va, np.ndarray):
            np.testing.assert_array_equal(va, vb)
            assert va.dtype == vb.dtype and va.shape == vb.shape
        elif f.name == "objects":
            assert list(va) == list(vb)
            for k in va:
                np.testing.assert_array_equal(va[k].footprint, vb[k].footprint)
                np.testing.assert_array_equal(va[k].path, vb[k].path)
                assert (va[k].moving, va[k].color) == (vb[k].moving, vb[k].color)
        elif isinstance(va, dict):
            assert list(va) == list(vb)
            for k in va:
                np.testing.assert_array_equal(va[k], vb[k])
        else:
            assert va == vb


def test_plotting_does_not_mutate_the_trajectory(traj, tmp_path):
    before = copy.deepcopy(traj)
    _freeze(traj)
    plot_all(traj, tmp_path)
    birdseye_overlay({"a": traj, "b": traj}, tmp_path / "o.png")
    _assert_same(before, traj)


@pytest.mark.parametrize(
    "kw",
    [
        {"n": 1},
        {"m": 0},
        {"n": 1, "m": 0},
        {"n": 2},
        {"m": 1},
        {"m": 12},
    ],
    ids=["one-row", "no-image-points", "one-row-no-points", "two-rows", "one-point", "many-points"],
)
def test_edge_cases_still_write_every_plot(make_traj, tmp_path, png_size, kw):
    paths = plot_all(make_traj(**kw), tmp_path)
    assert [p.name for p in paths] == list(EXPECTED)
    for p in paths:
        assert png_size(p) == _pixels(EXPECTED[p.name])


def test_nan_and_degenerate_data(make_traj, tmp_path, png_size):
    tr = make_traj()
    n = tr.n
    pts = tr.image_points.copy()
    pts[10:20, 1] = np.nan  # a point lost for a while
    tr = dataclasses.replace(
        tr,
        metrics={
            "all_nan": np.full(n, np.nan),
            "sparse": np.where(np.arange(n) % 7 == 0, 1.0, np.nan),
        },
        costs={},
        e=np.zeros_like(tr.e),  # converged exactly: ||e|| = 0 cannot go on a log scale
        image_points=pts,
        objects={},
        lights=np.zeros((0, 3)),
    )
    paths = plot_all(tr, tmp_path)
    assert [p.name for p in paths][-2:] == ["metric_all_nan.png", "metric_sparse.png"]
    for p in paths:
        assert png_size(p)[0] > 100


def test_series_file_names_are_safe_and_unique(make_traj, tmp_path):
    tr = dataclasses.replace(
        make_traj(),
        costs={"a/b c": np.zeros(60), "a_b_c": np.ones(60)},
        metrics={"a/b c": np.zeros(60)},
    )
    names = [p.name for p in plot_all(tr, tmp_path)][5:]  # after the five fixed plots
    assert names == ["cost_a_b_c.png", "cost_a_b_c_2.png", "metric_a_b_c.png"]


def test_series_unknown_key_is_a_clear_error(traj, tmp_path):
    with pytest.raises(KeyError, match=r"no cost or metric named 'nope'.*clearance"):
        series(traj, "nope", tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()


def test_overlay_needs_a_trajectory(tmp_path):
    with pytest.raises(ValueError, match="at least one"):
        birdseye_overlay({}, tmp_path / "o.png")


def test_measured_visibility_has_its_own_plot(make_traj, tmp_path):
    """``visibility:<object>`` metrics (the measure phase) are drawn as
    ``visibility_<object>.png`` with the visible-fraction label, not as metric plots."""
    n = make_traj().n
    frac = np.where(np.arange(n) % 4 == 0, 0.75, np.nan)
    tr = dataclasses.replace(
        make_traj(), costs={}, metrics={"visibility:walker": frac, "occluded": np.zeros(n)}
    )
    names = [p.name for p in plot_all(tr, tmp_path)][5:]  # after the five fixed plots
    assert names == ["metric_occluded.png", "visibility_walker.png"]
    ref = series(tr, "visibility:walker", tmp_path / "ref.png", "visible fraction of walker")
    assert (tmp_path / "visibility_walker.png").read_bytes() == ref.read_bytes()
