"""The USD export: read back with usd-core, poses, lens and time codes."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from shotkit.export.usd import usd_generator, write_usd
from shotkit.geometry.interchange import camera_from_gl
from shotkit.render.sampling import sample_fovs, sample_poses

pxr = pytest.importorskip("pxr", reason="shotkit[export] (usd-core) not installed")
from pxr import Usd, UsdGeom  # noqa: E402


def _pose(xformable, code: float) -> np.ndarray:
    M = xformable.ComputeLocalToWorldTransform(Usd.TimeCode(code))
    return np.array(M, dtype=np.float64).T  # USD acts on row vectors


@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
def test_camera_transform_at_time_codes_equals_the_sampled_poses(simulated, scenes, tmp_path,
                                                                 suffix):  # fmt: skip
    traj, plan = simulated["follow"]
    path = tmp_path / f"c{suffix}"
    write_usd(scenes["follow"], path)
    stage = Usd.Stage.Open(str(path))
    assert stage.GetTimeCodesPerSecond() == plan.fps
    assert stage.GetFramesPerSecond() == plan.fps
    assert stage.GetStartTimeCode() == 0
    assert stage.GetEndTimeCode() == scenes["follow"].frames - 1
    assert UsdGeom.GetStageUpAxis(stage) == "Z"
    cam = UsdGeom.Camera(stage.GetPrimAtPath("/World/camera"))
    codes = [0, 1, 17, scenes["follow"].frames - 1]
    want = sample_poses(traj.t, traj.T_wc, traj.v, np.array(codes) / plan.fps)
    got = np.array([camera_from_gl(_pose(cam, c)) for c in codes])
    assert np.abs(got - want).max() < 1e-6


def test_focal_length_and_apertures_give_the_fov_of_a_zoom(simulated, scenes, tmp_path):
    traj, plan = simulated["dolly_zoom"]
    path = tmp_path / "z.usda"
    write_usd(scenes["dolly_zoom"], path)
    stage = Usd.Stage.Open(str(path))
    cam = UsdGeom.Camera(stage.GetPrimAtPath("/World/camera"))
    h = cam.GetHorizontalApertureAttr().Get()
    v = cam.GetVerticalApertureAttr().Get()
    # no lens: 36x24-equivalent under the fill fit (480x270 is wider: full width)
    assert h == pytest.approx(36.0) and v == pytest.approx(36.0 * 270 / 480)
    for code in (0, 40, 100):
        f = cam.GetFocalLengthAttr().Get(Usd.TimeCode(code))
        vfov = math.degrees(2 * math.atan(v / (2 * f)))
        want = sample_fovs(traj.t, traj.fov, np.array([code / plan.fps]))[0]
        assert vfov == pytest.approx(want, abs=1e-4)
        gf = cam.GetCamera(Usd.TimeCode(code))
        assert gf.GetFieldOfView(gf.FOVVertical) == pytest.approx(want, abs=1e-4)
    near, far = cam.GetClippingRangeAttr().Get()
    assert near == pytest.approx(0.05) and far == pytest.approx(500.0)


def test_a_lens_gives_focal_length_sensor_f_stop_and_focus(simulated, scenes, tmp_path):
    from shotkit.sim.rendered import rendered_camera

    traj, plan = simulated["handheld_lens"]
    path = tmp_path / "h.usda"
    write_usd(scenes["handheld_lens"], path)
    stage = Usd.Stage.Open(str(path))
    cam = UsdGeom.Camera(stage.GetPrimAtPath("/World/camera"))
    assert cam.GetFocalLengthAttr().Get() == pytest.approx(35.0)
    # 640x480 on 36x24 under fill: the full height, 32 mm of the width
    assert cam.GetVerticalApertureAttr().Get() == pytest.approx(24.0)
    assert cam.GetHorizontalApertureAttr().Get() == pytest.approx(32.0)
    assert cam.GetFStopAttr().Get() == pytest.approx(2.8)
    rc = rendered_camera(traj, plan)
    for code in (0, 50):
        d = cam.GetFocusDistanceAttr().Get(Usd.TimeCode(code))
        assert d == pytest.approx(rc.focus[code], rel=1e-6)
        np.testing.assert_allclose(camera_from_gl(_pose(cam, code)), rc.T_wc[code], atol=1e-6)


def test_objects_carry_their_transforms_meshes_and_colours(simulated, scenes, tmp_path):
    _traj, plan = simulated["follow"]
    path = tmp_path / "o.usda"
    write_usd(scenes["follow"], path)
    stage = Usd.Stage.Open(str(path))
    world = plan.world
    for name, obj in world.objects.items():
        prim = stage.GetPrimAtPath(f"/World/objects/{name}")
        assert prim.IsValid() == obj.visible, name
        if not obj.visible:
            continue
        for code in (0, 60):
            np.testing.assert_allclose(
                _pose(UsdGeom.Xformable(prim), code), world.pose(name, code / plan.fps), atol=1e-6
            )
        mesh = UsdGeom.Mesh(stage.GetPrimAtPath(f"/World/objects/{name}/mesh"))
        assert len(mesh.GetPointsAttr().Get()) == obj.shape.mesh().vertices.shape[0]
        np.testing.assert_allclose(mesh.GetDisplayColorAttr().Get()[0], obj.material.color[:3],
                                   rtol=1e-6)  # fmt: skip
    assert usd_generator(path).startswith("shotkit ")


def test_a_usd_error_is_one_oserror_and_nothing_on_stderr(scenes, tmp_path, capfd):
    """USD raised ``pxr.Tf.ErrorException`` with its C++ lines (function, file, line);
    now one OSError, and nothing USD printed reaches stderr."""
    import errno

    target = tmp_path / "taken.usda"
    target.mkdir()  # USD writes a temporary file and cannot rename it over a folder
    with pytest.raises(OSError) as caught:
        write_usd(scenes["follow"], target)
    assert caught.value.errno == errno.EISDIR
    assert type(caught.value) is not pxr.Tf.ErrorException
    assert "pxrInternal" not in str(caught.value) and "\n" not in str(caught.value)
    out, err = capfd.readouterr()
    assert err == "" and out == ""


@pytest.fixture
def full_disk(tmpfs):
    """A 4 KiB tmpfs, filled (root only: skipped where mounting is not permitted)."""
    disk = tmpfs("size=4k")
    fd = os.open(disk / "filler", os.O_WRONLY | os.O_CREAT)
    try:
        while os.write(fd, b"\0" * 1024):
            pass
    except OSError:  # ENOSPC: full
        pass
    finally:
        os.close(fd)
    return disk


@pytest.mark.slow
@pytest.mark.floors
@pytest.mark.parametrize("name", ["c.usda", "c.usdc", "c.glb"])
def test_export_onto_a_full_disk_is_one_line(full_disk, name, capfd):
    from typer.testing import CliRunner

    from shotkit.cli import make_app

    if name.endswith(".glb"):
        pytest.importorskip("pygltflib")
    shot = Path(__file__).resolve().parents[1] / "cli" / "data" / "tiny.yaml"
    target = full_disk / name
    flag = "--gltf" if name.endswith(".glb") else "--usd"
    result = CliRunner().invoke(make_app(), ["export", str(shot), flag, str(target)])
    assert result.exit_code == 2, result.output
    assert result.stderr == f"{target}: cannot write: no space left on the device\n"
    assert sorted(p.name for p in full_disk.iterdir()) == ["filler"]
    assert capfd.readouterr().err == ""  # nothing of USD's own printing
