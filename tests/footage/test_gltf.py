"""A glTF camera made elsewhere (pygltflib, ``tools/camera_glb.py``): read back as keyed,
its parent counted, its zoom followed; its defects caught by their gates at their times;
a bad file refused with one located line."""

from __future__ import annotations

import json
import math
import struct
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit import api
from shotkit.errors import SpecError

from .conftest import measured, write_shot

pytest.importorskip("pygltflib")


def _camera(folder: Path, tool: Any, kind: str, **kw: Any) -> Path:
    times, T, vfov = tool.dolly(kind)
    path = folder / f"{kind}.glb"
    tool.camera_glb(times, T, vfov, **kw).save(path)
    return path


def test_a_smooth_dolly_reads_back_its_keys_under_its_parent(
    tmp_path: Path, camera_tool: Any
) -> None:
    _camera(tmp_path, camera_tool, "smooth")
    run = measured(write_shot(tmp_path, "{file: smooth.glb}"))
    times, T, _ = camera_tool.dolly("smooth")
    traj = run.traj
    assert np.allclose(traj.t, times, atol=1e-12)  # dt = 1 / fps: a step per key
    # the Rig's 0.2 m lift counts: the camera is where the tool put it, 1.2 m up
    assert np.allclose(traj.positions, T[:, :3, 3], atol=2e-6)
    assert np.allclose(traj.T_wc[:, :3, :3], T[:, :3, :3], atol=2e-6)
    # the zoom through KHR_animation_pointer: 50 -> 46 degrees over 4 s
    assert traj.fov is not None and traj.fov[50] == pytest.approx(48.0, abs=1e-4)
    assert run.plan.camera.height == 480 and run.plan.camera.width == 640  # aspect 4:3
    # a camera moving at 1 m/s without a bump passes every gate
    assert all(r.passed for r in run.results.values()), [r.message for r in run.results.values()]
    lin = traj.v[:-1, :3]  # camera frame: x is world x
    assert np.allclose(lin, [1.0, 0.0, 0.0], atol=1e-4)


def test_the_pop_fails_acceleration_and_jerk_at_its_time(tmp_path: Path, camera_tool: Any) -> None:
    _camera(tmp_path, camera_tool, "pop")
    run = measured(write_shot(tmp_path, "{file: pop.glb, node: Camera}"))
    acc, jerk = run.results["motion.acc_linear"], run.results["motion.jerk_linear"]
    assert not acc.passed and not jerk.passed
    # 0.3 m in one 0.04 s step: 7.5 m/s more, then less: 187.5 m/s^2 either side of 1 s
    assert acc.figure == pytest.approx(0.3 / 0.04 / 0.04, rel=1e-4)
    for r in (acc, jerk):
        assert r.worst_time is not None and 0.96 - 1e-9 <= r.worst_time <= 1.0 + 1e-9
        assert r.message.endswith(f" at {r.worst_time:.6g} s")
    assert run.results["motion.chatter"].passed and run.results["clearance"].passed


def test_the_jitter_fails_chatter_and_zigzag_at_its_time(tmp_path: Path, camera_tool: Any) -> None:
    _camera(tmp_path, camera_tool, "jitter")
    run = measured(write_shot(tmp_path, "{file: jitter.glb}"))
    for name in ("motion.chatter", "motion.zigzag"):
        r = run.results[name]
        assert not r.passed
        # frames 60..69 (2.4 .. 2.76 s) shake; the first reversal is in them
        assert r.worst_time is not None and 2.36 - 1e-9 <= r.worst_time <= 2.8 + 1e-9, r.message
        assert "at 2." in r.message
    assert run.results["clearance"].passed


def test_the_pass_through_the_pillar_fails_clearance_at_its_time(
    tmp_path: Path, camera_tool: Any
) -> None:
    _camera(tmp_path, camera_tool, "wall")
    run = measured(write_shot(tmp_path, "{file: wall.glb}"))
    r = run.results["clearance"]
    assert not r.passed
    assert r.figure == pytest.approx(-0.2, abs=1e-5)  # the pillar's centre: 0.2 m inside
    assert r.worst_time == pytest.approx(camera_tool.WALL_AT, abs=1e-9)
    assert r.message.endswith(" at 3.2 s")
    assert run.results["motion.acc_linear"].passed


def test_step_keys_hold_until_the_next(tmp_path: Path, camera_tool: Any) -> None:
    times, T, _ = camera_tool.dolly("smooth")
    camera_tool.camera_glb(times[::25], T[::25], interpolation="STEP").save(tmp_path / "s.glb")
    run = measured(write_shot(tmp_path, "{file: s.glb}", more=""))
    x = run.traj.positions[:, 0]
    assert np.allclose(x[:25], -2.0, atol=1e-6) and np.allclose(x[25:50], -1.0, atol=1e-6)
    assert run.traj.fov is None  # a fixed yfov: the camera's
    assert run.plan.camera.fy == pytest.approx(240.0 / math.tan(math.radians(25.0)), rel=1e-6)


def test_a_time_offset_moves_the_keys_on_the_shot_clock(tmp_path: Path, camera_tool: Any) -> None:
    _camera(tmp_path, camera_tool, "smooth")
    run = measured(write_shot(tmp_path, "{file: smooth.glb, time_offset: 1.0}", more=""))
    x = run.traj.positions[:, 0]
    assert np.allclose(x[:26], -2.0, atol=1e-6)  # held before its first key, at 1 s
    assert x[50] == pytest.approx(-1.0, abs=1e-6)


def _one_line(shot: Path) -> str:
    with pytest.raises(SpecError) as err:
        api.compile_shot(api.load_shot(shot))
    lines = err.value.lines()
    assert len(lines) == 1, lines
    return lines[0]


def test_a_missing_node_is_one_located_line_naming_the_cameras(
    tmp_path: Path, camera_tool: Any
) -> None:
    _camera(tmp_path, camera_tool, "smooth")
    shot = write_shot(tmp_path, "{file: smooth.glb, node: Cam}")
    line = _one_line(shot)
    assert line.startswith(f"{shot}:3:")
    assert "camera_path.file: smooth.glb: no node 'Cam' (camera nodes: 'Camera')" in line


def test_several_camera_nodes_ask_for_one(tmp_path: Path, camera_tool: Any) -> None:
    import pygltflib as g  # the test writes its file with it

    path = _camera(tmp_path, camera_tool, "smooth")
    doc = g.GLTF2().load(str(path))
    doc.nodes.append(g.Node(name="Witness", camera=0))
    doc.scenes[0].nodes.append(len(doc.nodes) - 1)
    doc.save(str(path))
    line = _one_line(write_shot(tmp_path, "{file: smooth.glb}"))
    assert "has 2 camera nodes: choose one with node: 'Camera', 'Witness'" in line


def _rewrite(path: Path, change: Any, which: str = "input") -> None:
    """Apply ``change`` to the float32s of the file's first sampler's ``which`` accessor
    (its key times, or its values: ``output``)."""
    import pygltflib as g  # the test writes its file with it

    doc = g.GLTF2().load(str(path))
    acc = doc.accessors[getattr(doc.animations[0].samplers[0], which)]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[acc.type]
    view = doc.bufferViews[acc.bufferView]
    blob = bytearray(doc.binary_blob())
    start = (view.byteOffset or 0) + (acc.byteOffset or 0)
    size = 4 * acc.count * width
    t = np.frombuffer(bytes(blob[start : start + size]), dtype="<f4").copy()
    change(t)
    blob[start : start + size] = t.astype("<f4").tobytes()
    doc.set_binary_blob(bytes(blob))
    doc.save(str(path))


def test_times_that_go_back_are_refused_at_their_key(tmp_path: Path, camera_tool: Any) -> None:
    path = _camera(tmp_path, camera_tool, "smooth")
    _rewrite(path, lambda t: t.__setitem__(30, 0.5))
    line = _one_line(write_shot(tmp_path, "{file: smooth.glb}"))
    assert "animation 'dolly', sampler 0: key times must increase: key 30 is at 0.5 s" in line


def test_a_nan_key_is_refused(tmp_path: Path, camera_tool: Any) -> None:
    path = _camera(tmp_path, camera_tool, "smooth")
    _rewrite(path, lambda v: v.__setitem__(3 * 7, np.nan), "output")  # key 7's x
    line = _one_line(write_shot(tmp_path, "{file: smooth.glb}"))
    assert "node 1 translation: key 7 is not a number" in line


def test_a_camera_that_never_sees_the_scene_is_refused(tmp_path: Path, camera_tool: Any) -> None:
    times, T, vfov = camera_tool.dolly("smooth")
    T = T.copy()
    T[:, :3, :3] = np.eye(3)  # looking straight up (z forward is world z) ...
    T[:, 1, 3] = -8.0  # ... from 8 m before the board
    camera_tool.camera_glb(times, T, vfov).save(tmp_path / "away.glb")
    line = _one_line(write_shot(tmp_path, "{file: away.glb}"))
    assert "away.glb: the camera never sees the scene" in line and "101 frames" in line


@pytest.mark.parametrize(
    "data",
    [b"glTF\x02\x00\x00\x00\xff\xff", b"not a gltf at all", b"", json.dumps({"asset": 3}).encode()],
)
def test_a_corrupt_file_is_one_located_line(tmp_path: Path, data: bytes) -> None:
    (tmp_path / "bad.glb").write_bytes(data)
    line = _one_line(write_shot(tmp_path, "{file: bad.glb}"))
    assert "camera_path.file: bad.glb: " in line
    assert "not a readable glTF file" in line or "has no camera node" in line


def test_a_truncated_buffer_is_refused(tmp_path: Path, camera_tool: Any) -> None:
    path = _camera(tmp_path, camera_tool, "smooth")
    data = path.read_bytes()
    json_len = struct.unpack("<I", data[12:16])[0]
    doc = json.loads(data[20 : 20 + json_len])
    doc["accessors"][0]["count"] = 10_000  # the first key times reach past the data
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    rest = data[20 + json_len :]
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    line = _one_line(write_shot(tmp_path, "{file: smooth.glb}"))
    assert "reaches past its data" in line


def test_a_missing_file_is_located(tmp_path: Path) -> None:
    line = _one_line(write_shot(tmp_path, "{file: gone.glb}"))
    assert line.endswith("camera_path.file: gone.glb: not found")
