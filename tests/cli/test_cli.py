"""The command line through ``typer.testing.CliRunner`` on ``shotkit.cli.make_app()``.

What is pinned here is the user's contract (DESIGN.md section 7 and ``shotkit.errors``):
commands and their output, the files of ``shotkit render`` and their columns, exit codes
(0 ok, 1 internal error, 2 bad input, 3 cannot solve, 4 no rendering, 130 interrupted),
and the atomic output folder: a run that fails or is interrupted leaves neither a new
folder nor a temporary ``.NAME.tmp-*`` one, and a previous good output untouched.

Renders run with ``--no-frames`` (no OpenGL) on ``data/tiny.yaml`` (51 steps) or the
example shots; the one test that writes frames is marked ``render``.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import shotkit.api
import shotkit.plots
import shotkit.render
import shotkit.render.visibility
from shotkit.cli import make_app
from shotkit.errors import RenderError
from shotkit.trajectory import Trajectory

HEADER = "step,t,x,y,z,qx,qy,qz,qw,error_norm,vx,vy,vz,wx,wy,wz"
SHOTKIT = Path(sys.executable).parent / "shotkit"


def run(runner: CliRunner, *args: object) -> Any:
    return runner.invoke(make_app(), [str(a) for a in args])


def leftovers(folder: Path) -> list[str]:
    """Temporary or backup folders an atomic write may leave next to its target."""
    return sorted(p.name for p in folder.iterdir() if ".tmp-" in p.name or ".old-" in p.name)


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` with its bytes (to check it was left untouched)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


# --------------------------------------------------------------------------- validate


def test_validate_ok(runner: CliRunner, data_dir: Path) -> None:
    files = [data_dir / "tiny.yaml", data_dir / "board.yaml", data_dir / "diverge.yaml"]
    result = run(runner, "validate", *files)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [f"ok: {f}" for f in files]
    assert result.stderr == ""


@pytest.mark.slow
def test_validate_the_example_shots_and_scenes(runner: CliRunner, repo_root: Path) -> None:
    files = sorted(repo_root.glob("shots/*.yaml")) + sorted(repo_root.glob("scenes/*.yaml"))
    assert files
    result = run(runner, "validate", *files)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [f"ok: {f}" for f in files]


def test_validate_bad(runner: CliRunner, data_dir: Path) -> None:
    broken = data_dir.parent / "broken"
    good, empty, typo = data_dir / "tiny.yaml", broken / "empty.yaml", broken / "yes_as_name.yaml"
    result = run(runner, "validate", empty, good, typo)
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [f"ok: {good}"]
    lines = result.stderr.splitlines()
    assert len(lines) == 2, result.stderr
    assert lines[0] == f"{empty}:1:1: file is empty"
    assert lines[1].startswith(f"{typo}:2:7: name: ")


def test_validate_missing_file(runner: CliRunner, tmp_path: Path) -> None:
    missing = tmp_path / "nowhere.yaml"
    result = run(runner, "validate", missing)
    assert result.exit_code == 2
    assert result.stderr == f"{missing}:1:1: file not found\n"


def test_validate_a_sequence(runner: CliRunner, data_dir: Path, tmp_path: Path) -> None:
    """A sequence file is validated with its shots; a shot's compile problem is told at
    the entry that names it."""
    behind = tmp_path / "behind.yaml"
    text = (data_dir.parent / "broken" / "behind_camera.yaml").read_text(encoding="utf-8")
    text = text.replace("scenes/board.yaml", str(data_dir / "board.yaml"))
    behind.write_text(text.replace("{duration: 0.1}", "{duration: 1.0, fps: 10}"))
    good = tmp_path / "good.yaml"
    good.write_text(
        f"kind: sequence\nshots:\n  - {{name: a, at: [0, 0.5], shot: {data_dir / 'tiny.yaml'}}}\n"
    )
    bad = tmp_path / "bad.yaml"
    bad.write_text(good.read_text() + "  - {name: b, at: [0.5, 1.0], shot: behind.yaml}\n")
    result = run(runner, "validate", good, bad)
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [f"ok: {good}"]
    assert result.stderr.splitlines() == [
        f"{bad}:4:37: shots[1].shot: {behind}:9:5: task[0]: the point is behind the camera"
        " (at the start)"
    ]


# --------------------------------------------------------------------------- compile


@pytest.mark.slow
def test_compile_table(runner: CliRunner, repo_root: Path) -> None:
    result = run(runner, "compile", repo_root / "shots" / "positioning.yaml")
    assert result.exit_code == 0, result.output
    text = result.stdout
    assert "markers" in text
    assert "rank 6 at the start" in text
    assert "free axes: vx vy vz wx wy wz" in text
    assert "null space left for secondary tasks: 0 dof" in text


@pytest.mark.slow
def test_compile_json(runner: CliRunner, repo_root: Path) -> None:
    result = run(runner, "compile", "--json", repo_root / "shots" / "focus_sphere.yaml")
    assert result.exit_code == 0, result.output
    info = json.loads(result.stdout)
    assert {"rows", "rank_at_start", "free_axes", "null_space_dim"} <= set(info)
    assert info["rows"] == 3
    assert info["rank_at_start"] == 3
    assert info["free_axes"] == ["vx", "vy", "vz", "wx", "wy", "wz"]
    assert info["locked_axes"] == []
    assert info["null_space_dim"] == 3
    assert "swing" in [s["name"] for s in info["secondary"]]


def test_compile_json_tripod(runner: CliRunner, shot_copy: Callable[..., Path]) -> None:
    shot = shot_copy("tripod", "gain: 2.0", "gain: 2.0\n  rig: tripod")
    result = run(runner, "compile", "--json", shot)
    assert result.exit_code == 0, result.output
    info = json.loads(result.stdout)
    assert info["free_axes"] == ["wx", "wy", "wz"]
    assert info["locked_axes"] == ["vx", "vy", "vz"]
    assert info["rows"] == 8
    assert info["rank_at_start"] == 3
    assert info["null_space_dim"] == 0
    table = run(runner, "compile", shot)
    assert "free axes: wx wy wz; locked: vx vy vz" in table.stdout


def test_compile_bad_input(runner: CliRunner, data_dir: Path) -> None:
    bad = data_dir.parent / "broken" / "behind_camera.yaml"
    result = run(runner, "compile", "--json", bad)
    assert result.exit_code == 2
    assert result.stdout == ""
    assert result.stderr.startswith(f"{bad}:9:5: task[0]: ")


# --------------------------------------------------------------------------- schema


def _check_refs(node: Any, root: dict[str, Any]) -> int:
    """Every ``$ref`` of the schema resolves inside it; returns how many there are."""
    count = 0
    if isinstance(node, dict):
        ref = node.get("$ref")
        if ref is not None:
            assert isinstance(ref, str) and ref.startswith("#/"), ref
            target: Any = root
            for part in ref[2:].split("/"):
                assert isinstance(target, dict) and part in target, f"dangling $ref {ref}"
                target = target[part]
            count += 1
        count += sum(_check_refs(v, root) for v in node.values())
    elif isinstance(node, list):
        count += sum(_check_refs(v, root) for v in node)
    return count


@pytest.mark.parametrize(
    ("flags", "props"),
    [
        ([], {"task", "camera", "scene", "timing"}),
        (["--scene"], {"objects", "lights"}),
        (["--sequence"], {"kind", "shots", "line_of_action"}),
    ],
    ids=["shot", "scene", "sequence"],
)
def test_schema(runner: CliRunner, flags: list[str], props: set[str]) -> None:
    result = run(runner, "schema", *flags)
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert data["type"] == "object"
    assert props <= set(data["properties"])
    assert _check_refs(data, data) > 0


@pytest.mark.slow
def test_schema_with_jsonschema(runner: CliRunner, data_dir: Path, repo_root: Path) -> None:
    """A real JSON Schema validator accepts the schemas and the example files."""
    jsonschema = pytest.importorskip("jsonschema", reason="jsonschema is not installed")
    for flags, files in (
        ([], [data_dir / "tiny.yaml", *sorted(repo_root.glob("shots/*.yaml"))]),
        (["--scene"], [data_dir / "board.yaml", *sorted(repo_root.glob("scenes/*.yaml"))]),
    ):
        schema = json.loads(run(runner, "schema", *flags).stdout)
        jsonschema.Draft202012Validator.check_schema(schema)
        # what jsonschema.validate does, with the schema checked once, not once per file
        cls = jsonschema.validators.validator_for(schema)
        cls.check_schema(schema)
        validator = cls(schema)
        for f in files:
            validator.validate(yaml.safe_load(f.read_text(encoding="utf-8")))


def test_schema_scene_and_sequence_at_once(runner: CliRunner) -> None:
    result = run(runner, "schema", "--scene", "--sequence")
    assert result.exit_code == 2 and result.stdout == ""
    assert result.stderr == "give --scene or --sequence, not both\n"


def test_schema_out(runner: CliRunner, tmp_path: Path) -> None:
    out = tmp_path / "shot.schema.json"
    result = run(runner, "schema", "--out", out)
    assert result.exit_code == 0
    assert result.stdout == ""
    assert out.read_text(encoding="utf-8") == run(runner, "schema").stdout


# --------------------------------------------------------------------------- render


def test_render_no_frames(runner: CliRunner, data_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--out", out)
    assert result.exit_code == 0, result.output
    assert result.stdout.strip().endswith(f"-> {out}")
    assert "51 steps" in result.stdout

    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["shot"] == "tiny"
    assert summary["steps"] == 51
    assert isinstance(summary["converged"], bool)
    assert summary["final_error"] < summary["initial_error"]
    assert summary["frames"] == 0
    assert not (out / "frames").exists()

    with open(out / "trajectory.csv", encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    header = ",".join(rows[0])
    assert header.startswith(HEADER), header
    assert len(rows) == 1 + summary["steps"]
    assert [int(r[0]) for r in rows[1:]] == list(range(summary["steps"]))
    # the CSV holds the trajectory exactly (floats written to read back bit for bit)
    traj = Trajectory.load(out / "trajectory.npz")
    xyz = np.array([[float(v) for v in r[2:5]] for r in rows[1:]])
    assert np.array_equal(xyz, traj.positions)
    err = np.array([float(r[9]) for r in rows[1:]])
    assert np.array_equal(err, traj.error_norm)
    assert err[-1] == summary["final_error"]

    plots = sorted((out / "plots").glob("*.png"))
    assert plots, "no plots written"
    for p in plots:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", p
    assert leftovers(tmp_path) == []


def test_render_warns_of_the_failed_default_gates(
    runner: CliRunner, data_dir: Path, tmp_path: Path
) -> None:
    """One warning line names the gates a run fails among those it has figures for: tiny
    with its motion limits and smooth start turned off starts far above 0.05 m/s (no
    visibility measured: not named); under the defaults its motion passes (0.5 s is too
    short to converge at the comfort limits: that is all it fails)."""
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--no-plots", "-o", out)
    assert result.exit_code == 0, result.output
    assert "fails gates converged (no)" in result.stderr, result.stderr
    assert "first_step" not in result.stderr
    assert json.loads((out / "summary.json").read_text(encoding="utf-8"))["profile"] == "cinematic"
    shot = yaml.safe_load((data_dir / "tiny.yaml").read_text(encoding="utf-8"))
    shot["scene"] = str(data_dir / shot["scene"])
    shot["control"].update(
        {k: None for k in ("max_linear_accel", "max_angular_accel", "smooth_start")}
        | {"max_linear_jerk": None, "max_angular_jerk": None}
    )
    loose = tmp_path / "loose.yaml"
    loose.write_text(yaml.safe_dump(shot), encoding="utf-8")
    result = run(runner, "render", loose, "--no-frames", "--no-plots", "-o", tmp_path / "o2")
    assert result.exit_code == 0, result.output
    lines = [ln for ln in result.stderr.splitlines() if "fails gates" in ln]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"warning: {loose}: fails gates ")
    assert (
        "first_step (" in lines[0] and "m/s at 0 s)" in lines[0]
    )  # the failed gate names its time
    assert "visibility" not in lines[0] and "acc_linear" not in lines[0]


@pytest.mark.render
def test_render_warns_of_a_failed_default_visibility_gate(
    runner: CliRunner, tmp_path: Path
) -> None:
    """A group on a tripod whose ann stands behind ben for the whole shot: render (which
    renders frames anyway) measures the default gates' targets and its warning line names
    ann's visibility gate; with --no-frames they are not measured, and not named."""
    from tests.conftest import capsule_person

    shot = {
        "name": "hidden",
        "scene": {"objects": [capsule_person("ann", 0.0, 6.0), capsule_person("ben", 0.0, 4.0)]},
        "camera": {
            "fov": 50,
            "resolution": [96, 54],
            "position": [0.0, 0.0, 1.8],
            "look_at": [0.0, 5.0, 1.5],
        },
        "timing": {"duration": 0.4, "dt": 0.02, "fps": 10},
        "control": {"rig": "tripod"},
        "task": [
            {
                "kind": "group",
                "targets": [{"at": f"{n}.head", "radius": 0.15} for n in ("ann", "ben")],
                "desired": {"fraction": [[0.5, 0.45]], "size": 0.3},
            }
        ],
    }
    path = tmp_path / "hidden.yaml"
    path.write_text(yaml.safe_dump(shot), encoding="utf-8")
    result = run(runner, "render", path, "--no-plots", "-o", tmp_path / "o1")
    assert result.exit_code == 0, result.output
    lines = [ln for ln in result.stderr.splitlines() if "fails gates" in ln]
    assert len(lines) == 1, result.stderr
    # never in sight (0.04 visible at best): failed whatever the share
    assert "visibility.ann.head.share_below (0.04, not >= 0.95 on some frame at 0 s)" in lines[0]
    assert "ben.head" not in lines[0]
    summary = json.loads((tmp_path / "o1" / "summary.json").read_text(encoding="utf-8"))
    assert summary["visibility"]["ann.head"]["min"] < 0.5
    result = run(runner, "render", path, "--no-frames", "--no-plots", "-o", tmp_path / "o2")
    assert result.exit_code == 0, result.output
    assert "visibility" not in result.stderr, result.stderr


def test_render_no_plots_quiet(runner: CliRunner, data_dir: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = run(
        runner, "render", data_dir / "tiny.yaml", "--no-frames", "--no-plots", "-q", "-o", out
    )
    assert result.exit_code == 0, result.output
    assert result.stdout == ""
    assert not (out / "plots").exists()
    assert {p.name for p in out.iterdir()} == {
        ".shotkit-output",
        "summary.json",
        "trajectory.csv",
        "trajectory.npz",
    }


def test_render_default_output_folder(
    runner: CliRunner, data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result = run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--no-plots")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out" / "tiny" / "summary.json").is_file()


@pytest.mark.parametrize("size", ["0x5", "640x0", "abc", "640*480", "-640x480"])
def test_render_bad_size(runner: CliRunner, data_dir: Path, tmp_path: Path, size: str) -> None:
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", f"--size={size}", "--out", out)
    assert result.exit_code == 2
    assert result.stderr == f"--size: expected WIDTHxHEIGHT such as 640x480, got {size!r}\n"
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("size", ["99999x10", "16384x16384", "8193x100"])
def test_render_size_over_the_framebuffer_limit(
    runner: CliRunner, data_dir: Path, tmp_path: Path, size: str
) -> None:
    """Refused at once with exit 2 (16384 x 16384 used to fail in OpenGL after 18 s)."""
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", f"--size={size}", "--out", out)
    assert result.exit_code == 2
    assert result.stderr == (
        f"--size {size}: a frame side is over the limit of 8192 pixels (the OpenGL framebuffer's)\n"
    )
    assert list(tmp_path.iterdir()) == []


def test_render_several_shots(
    runner: CliRunner, data_dir: Path, tmp_path: Path, shot_copy: Callable[..., Path]
) -> None:
    shots = [data_dir / "tiny.yaml", shot_copy("second", "name: tiny", "name: second")]
    out = tmp_path / "out"
    result = run(runner, "render", *shots, "--no-frames", "--no-plots", "--out", out)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == ["second", "tiny"]
    assert len(result.stdout.splitlines()) == 2
    for s in shots:
        summary = json.loads((out / s.stem / "summary.json").read_text(encoding="utf-8"))
        assert summary["source"] == str(s)
        assert summary["shot"] == s.stem
    assert leftovers(out) == [] and leftovers(tmp_path) == []


def test_render_several_shots_with_the_same_name(
    runner: CliRunner, data_dir: Path, tmp_path: Path, shot_copy: Callable[..., Path]
) -> None:
    shots = [data_dir / "tiny.yaml", shot_copy("tiny", "gain: 2.0", "gain: 3.0")]
    out = tmp_path / "out"
    result = run(runner, "render", *shots, "--no-frames", "--no-plots", "--out", out)
    assert result.exit_code == 2, result.output
    assert all(str(s) in result.stderr for s in shots), result.stderr
    assert not out.exists()


def test_render_replaces_a_previous_output_on_success(
    runner: CliRunner, data_dir: Path, tmp_path: Path
) -> None:
    """A previous shotkit output is replaced whole: what the new run does not write is gone."""
    out = tmp_path / "out"
    args = ("render", data_dir / "tiny.yaml", "--no-frames", "--out", out)
    assert run(runner, *args).exit_code == 0
    assert (out / "plots").is_dir()
    result = run(runner, *args, "--no-plots")
    assert result.exit_code == 0, result.output
    assert not (out / "plots").exists(), "the folder was merged into, not replaced"
    assert (out / "summary.json").is_file()
    assert leftovers(tmp_path) == []


def test_render_unsolvable_shot(runner: CliRunner, data_dir: Path, tmp_path: Path) -> None:
    """A SolveError (the board goes behind the camera): exit 3, one line, no folder."""
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "diverge.yaml", "--no-frames", "--out", out)
    assert result.exit_code == 3, result.output
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and "behind the camera" in lines[0], result.stderr
    assert "Traceback" not in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_failed_run_keeps_the_previous_output(
    runner: CliRunner, data_dir: Path, tmp_path: Path
) -> None:
    out = tmp_path / "out"
    assert run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--out", out).exit_code == 0
    before = snapshot(out)
    result = run(runner, "render", data_dir / "diverge.yaml", "--no-frames", "--out", out)
    assert result.exit_code == 3, result.output
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_interrupt_during_simulation(
    runner: CliRunner, data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(shotkit.api, "simulate", interrupted)
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--out", out)
    assert result.exit_code == 130
    assert "interrupted" in result.stderr
    assert list(tmp_path.iterdir()) == []


def test_interrupt_while_writing_keeps_the_previous_output(
    runner: CliRunner, data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C while frames are written (inside the temporary folder): nothing changes."""
    out = tmp_path / "out"
    assert run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--out", out).exit_code == 0
    before = snapshot(out)
    calls = []

    def interrupted(
        traj: object, world: object, camera: object, out_dir: Path, *a: object, **k: object
    ) -> None:
        calls.append(Path(out_dir))
        Path(out_dir).mkdir(parents=True)
        (Path(out_dir) / "frame_00000.png").write_bytes(b"half a frame")
        raise KeyboardInterrupt

    monkeypatch.setattr(shotkit.render, "render_frames", interrupted)
    # a run that renders frames also measures its default gates' targets (OpenGL too)
    monkeypatch.setattr(
        shotkit.render.visibility, "measure_visibility", lambda *a, **k: (np.zeros(0), {})
    )
    result = run(runner, "render", data_dir / "tiny.yaml", "--out", out)
    assert calls, "the renderer was not called"
    assert result.exit_code == 130
    assert "interrupted" in result.stderr
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []
    assert not calls[0].exists()


def test_render_error_exit_code(
    runner: CliRunner, data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def no_gl(*args: object, **kwargs: object) -> None:
        raise RenderError("no OpenGL context (test)")

    monkeypatch.setattr(shotkit.render, "render_frames", no_gl)
    # where there is no OpenGL the default gates' visibility (measured first) fails alike
    monkeypatch.setattr(shotkit.render.visibility, "measure_visibility", no_gl)
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", "--out", out)
    assert result.exit_code == 4
    assert result.stderr == "no OpenGL context (test)\n"
    assert list(tmp_path.iterdir()) == []


def test_internal_error_cleans_up(
    runner: CliRunner, data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A bug while writing (exit 1, the exception is not hidden) leaves no temp folder."""

    def broken(*args: object, **kwargs: object) -> None:
        raise RuntimeError("a bug in the plots")

    monkeypatch.setattr(shotkit.plots, "plot_all", broken)
    out = tmp_path / "out"
    result = run(runner, "render", data_dir / "tiny.yaml", "--no-frames", "--out", out)
    assert result.exit_code == 1
    assert isinstance(result.exception, RuntimeError)
    assert list(tmp_path.iterdir()) == []


def test_render_compiles_each_shot_once(
    runner: CliRunner,
    shot_copy: Callable[..., Path],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The CLI compiles every shot up front (to report every broken one) and hands the
    Plan to run_shot, which does not compile it again."""

    compiled: list[str] = []
    real = shotkit.api.compile_shot

    def counting(shot: Any) -> Any:
        compiled.append(shot.name)
        return real(shot)

    monkeypatch.setattr(shotkit.api, "compile_shot", counting)
    a, b = shot_copy("a"), shot_copy("b", "name: tiny", "name: other")
    args = ["render", a, b, "--no-frames", "--no-plots", "-q", "--out", tmp_path / "out"]
    assert run(runner, *args).exit_code == 0
    assert sorted(compiled) == ["other", "tiny"]


@pytest.mark.render
def test_render_frames_small(runner: CliRunner, data_dir: Path, tmp_path: Path) -> None:
    from PIL import Image

    out = tmp_path / "out"
    result = run(
        runner, "render", data_dir / "tiny.yaml", "--size", "40x30", "--no-plots", "-o", out
    )
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    frames = sorted((out / "frames").glob("*.png"))
    assert summary["frames"] == len(frames) == 6  # 0.5 s at 10 fps, both ends included
    assert summary["size"] == [40, 30]
    for f in frames:
        with Image.open(f) as im:
            assert im.size == (40, 30)


# --------------------------------------------------------------------------- a real process


@pytest.mark.slow
def test_console_script_end_to_end(data_dir: Path, tmp_path: Path) -> None:
    assert SHOTKIT.is_file(), f"no console script at {SHOTKIT}: is shotkit installed?"
    out = tmp_path / "out"
    proc = subprocess.run(
        [str(SHOTKIT), "render", "tiny.yaml", "--no-frames", "--no-plots", "--out", str(out)],
        cwd=data_dir,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("tiny.yaml: 51 steps, ")
    assert (out / "trajectory.csv").read_text(encoding="utf-8").startswith(HEADER)
    bad = subprocess.run(
        [str(SHOTKIT), "render", "diverge.yaml", "--no-frames", "--out", str(out)],
        cwd=data_dir,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert bad.returncode == 3
    assert "Traceback" not in bad.stderr
    assert (out / "trajectory.csv").is_file()


# --------------------------------------------------------------------------- packaging


@pytest.mark.slow
def test_version_is_single_sourced() -> None:
    """``shotkit --version``, the installed metadata and ``shotkit.__version__`` agree."""
    from importlib.metadata import version

    import shotkit

    result = subprocess.run([str(SHOTKIT), "--version"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout == f"shotkit {shotkit.__version__}\n"
    assert version("shotkit") == shotkit.__version__


def test_license_is_spdx_and_shipped() -> None:
    from importlib.metadata import metadata

    meta = metadata("shotkit")
    assert meta["License-Expression"] == "MIT"
    assert (Path(__file__).resolve().parents[2] / "LICENSE").read_text().startswith("MIT License")


@pytest.mark.slow
def test_shell_completion_script() -> None:
    # typer finds the user's shell among the parent processes (shellingham): a test run
    # started by a process that is no shell (a CI agent, an IDE) has none, so the shell
    # is named here, by typer's own switch for that
    env = {**os.environ, "_TYPER_COMPLETE_TEST_DISABLE_SHELL_DETECTION": "1"}
    result = subprocess.run(
        [str(SHOTKIT), "--show-completion", "bash"], capture_output=True, text=True, env=env
    )
    assert result.returncode == 0, result.stderr
    assert "_shotkit_completion" in result.stdout
    assert "complete" in result.stdout


@pytest.mark.slow
@pytest.mark.parametrize("command", [[], ["render"], ["validate"], ["compile"], ["schema"]])
def test_help_of_every_command(command: list[str]) -> None:
    """``--help`` crashed with typer 0.13-0.15 (the reason for the typer floor)."""
    result = subprocess.run([str(SHOTKIT), *command, "--help"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "Usage: shotkit" in result.stdout
    assert "Traceback" not in result.stderr
