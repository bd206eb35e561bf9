"""The handheld lens shot (shots/handheld_lens.yaml): the lens and the shake in the outputs.

- the shake never reaches the simulation: without it, trajectory.csv and trajectory.npz
  are the same bytes, and the summary differs only by its ``shake`` entry;
- the same seed gives the same bytes; another seed another path (same trajectory);
- camera_rendered.csv holds one row per frame: the rendered pose, the 35 mm lens, the
  auto-focus distance and the shake offsets; a shot without lens or shake has no such
  file and no ``lens``/``shake`` in its summary;
- rendered at 160x120, the frames are the shaken camera's, not the simulated one's.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from shotkit.cli import make_app

ROOT = Path(__file__).resolve().parents[1]
SHOT = ROOT / "shots" / "handheld_lens.yaml"


def variant(tmp: Path, name: str, **shake: Any) -> Path:
    """The shot with its shake changed (``shake=None``: removed), written beside ``tmp``."""
    data = yaml.safe_load(SHOT.read_text(encoding="utf-8"))
    data["scene"] = str(ROOT / "scenes" / "room_walk.yaml")
    if shake.get("shake", 1) is None:
        del data["camera"]["shake"]
    else:
        data["camera"]["shake"].update(shake)
    path = tmp / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def render(shot: Path, out: Path, *extra: str) -> Path:
    result = CliRunner().invoke(
        make_app(), ["render", str(shot), "--out", str(out), "-q", *extra], catch_exceptions=False
    )
    assert result.exit_code == 0, result.stderr
    return out


def rows(path: Path) -> list[dict[str, str]]:
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("handheld")
    quick = ("--no-frames", "--no-plots")
    return {
        "shaken": render(SHOT, tmp / "shaken", *quick),
        "again": render(SHOT, tmp / "again", *quick),
        "seed8": render(variant(tmp, "seed8", seed=8), tmp / "seed8", *quick),
        "still": render(variant(tmp, "still", shake=None), tmp / "still", *quick),
    }


def test_the_shake_leaves_the_simulated_outputs_unchanged(runs: dict[str, Path]) -> None:
    shaken, still = runs["shaken"], runs["still"]
    for name in ("trajectory.csv", "trajectory.npz"):
        assert (shaken / name).read_bytes() == (still / name).read_bytes(), name
    a = json.loads((shaken / "summary.json").read_text())
    b = json.loads((still / "summary.json").read_text())
    assert "shake" in a and "shake" not in b
    del a["shake"]
    for d in (a, b):
        d.pop("source")
    assert a == b


def test_the_same_seed_gives_the_same_bytes(runs: dict[str, Path]) -> None:
    name = "camera_rendered.csv"
    assert (runs["shaken"] / name).read_bytes() == (runs["again"] / name).read_bytes()
    assert (runs["shaken"] / name).read_bytes() != (runs["seed8"] / name).read_bytes()
    same = (runs["shaken"] / "trajectory.csv").read_bytes()
    assert same == (runs["seed8"] / "trajectory.csv").read_bytes()


def test_camera_rendered_csv_is_the_hand_off(runs: dict[str, Path]) -> None:
    shaken, clean = (
        rows(runs["shaken"] / "camera_rendered.csv"),
        rows(runs["still"] / "camera_rendered.csv"),
    )
    assert len(shaken) == len(clean) == 101  # 4 s at 25 fps
    assert list(shaken[0])[:13] == [
        "frame", "t", "x", "y", "z", "qx", "qy", "qz", "qw", "vfov_deg",
        "focal_length_mm", "focus_distance", "f_stop",
    ]  # fmt: skip
    assert list(shaken[0])[13:] == [
        "shake_x", "shake_y", "shake_z", "shake_rx", "shake_ry", "shake_rz",
    ]  # fmt: skip
    assert "shake_x" not in clean[0]
    for r in shaken:
        assert float(r["focal_length_mm"]) == 35.0 and float(r["f_stop"]) == 2.8
        assert float(r["vfov_deg"]) == pytest.approx(math.degrees(2 * math.atan(24 / 70)))
        assert 4.4 < float(r["focus_distance"]) < 5.0  # the walker's head, 4.6-4.9 m away
    off = np.array([[float(r[c]) for c in list(r)[13:]] for r in shaken])
    # translation within 4 cm, rotation within 3 degrees (noise RMS 0.2-0.4 degrees and
    # a 1.5-degree kick at 2.5 s)
    assert np.abs(off[:, :3]).max() < 0.04 and np.abs(off[:, 3:]).max() < 3.0
    assert np.abs(off[:, 3:]).max() > 0.5
    moved = np.array([[float(r[c]) for c in "xyz"] for r in shaken])
    still = np.array([[float(r[c]) for c in "xyz"] for r in clean])
    assert 1e-3 < np.abs(moved - still).max() < 0.04
    focus = np.array([float(r["focus_distance"]) for r in clean])
    assert np.all(np.abs(focus - np.array([float(r["focus_distance"]) for r in shaken])) < 0.05)


def test_the_summary_records_lens_and_shake(runs: dict[str, Path]) -> None:
    s = json.loads((runs["shaken"] / "summary.json").read_text())
    lens = s["lens"]
    assert lens["focal_length_mm"] == 35.0 and lens["sensor"] == "full_frame"
    assert lens["sensor_mm"] == [36.0, 24.0] and lens["sensor_fit"] == "fill"
    assert lens["vfov_deg"] == pytest.approx(37.849288832)
    assert lens["f_stop"] == 2.8 and lens["focus"]["target"] == "walker.head"
    assert lens["focus"]["steps_without"] == 0
    assert s["shake"]["seed"] == 7 and s["shake"]["impulses"] == 1
    assert "camera_rendered.csv" in s["files"]
    assert s["metrics"]["focal_length_mm"] == {"min": 35.0, "max": 35.0, "final": 35.0}


def test_a_shot_without_lens_or_shake_writes_what_it_did(tmp_path: Path) -> None:
    out = render(ROOT / "tests" / "cli" / "data" / "tiny.yaml", tmp_path / "tiny", "--no-frames")
    assert not (out / "camera_rendered.csv").exists()
    s = json.loads((out / "summary.json").read_text())
    assert "lens" not in s and "shake" not in s
    header = (out / "trajectory.csv").read_text().splitlines()[0]
    assert "focal_length" not in header and "focus" not in header


@pytest.mark.render
def test_frames_are_rendered_from_the_shaken_camera(tmp_path: Path) -> None:
    from PIL import Image

    from shotkit.api import compile_shot, load_shot, simulate
    from shotkit.render import Renderer
    from shotkit.render import gl as glmod
    from shotkit.sim.rendered import rendered_camera

    problem = glmod.probe()
    if problem is not None:
        pytest.skip(f"no OpenGL context can be made: {problem}")
    # the flat look without the lens's depth of field: the bytes of a bare Renderer
    flat = ("--set", "output.look=flat", "--set", "output.depth_of_field=false")
    out = render(SHOT, tmp_path / "out", "--no-plots", "--size", "160x120", *flat)
    frames = sorted((out / "frames").glob("frame_*.png"))
    assert len(frames) == 101
    plan = compile_shot(load_shot(SHOT))
    cam = rendered_camera(simulate(plan), plan)
    with Renderer(plan.world, plan.camera.scaled(160, 120)) as r:
        for k in (0, 66):  # 66: the kick at 2.5 s rolls the frame
            png = np.asarray(Image.open(frames[k]).convert("RGB"))
            shaken = r.render(cam.T_wc[k], float(cam.times[k]))
            clean = r.render(cam.T_clean[k], float(cam.times[k]))
            assert np.array_equal(png, shaken), f"frame {k} is not the shaken camera's"
            diff = np.abs(png.astype(int) - clean.astype(int)).mean()
            assert diff > 1.0, f"frame {k}: the shake does not show ({diff:.2f})"
