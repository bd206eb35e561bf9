"""``shotkit check`` through the CLI: blessing, holding, regressions, formats, errors."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image
from typer.testing import CliRunner

from shotkit.cli import make_app

SCENE = {
    "objects": [
        {
            "name": "board",
            "shape": {"kind": "box", "size": [0.6, 0.02, 0.6]},
            "pose": {"position": [0.0, 0.0, 1.0]},
            "anchors": {
                "tl": [-0.2, -0.011, 0.2],
                "tr": [0.2, -0.011, 0.2],
                "br": [0.2, -0.011, -0.2],
                "bl": [-0.2, -0.011, -0.2],
            },
        },
        {"name": "crate", "shape": {"kind": "box", "size": [0.3, 0.3, 0.3]},
         "pose": {"position": [0.9, -1.4, 0.4]}},
    ]
}  # fmt: skip


def _shot(gain: float = 2.0, crate_x: float = 0.9, expect: dict | None = None) -> dict:
    scene = json.loads(json.dumps(SCENE))
    scene["objects"][1]["pose"]["position"][0] = crate_x
    data = {
        "name": "tinycheck",
        "scene": scene,
        "camera": {"fov": 60, "resolution": [64, 48], "position": [0.3, -1.6, 1.2],
                   "look_at": [0.0, 0.0, 1.0]},
        # 5 s: under the cinematic comfort limits gain 2 converges after 3.5 s (final
        # error 1.1e-3 at 3 s, 2e-5 at 5 s); the checks' default gates ask it to converge.
        "timing": {"duration": 5.0, "dt": 0.02, "fps": 4},
        "task": [{"kind": "points", "name": "corners",
                  "points": ["board.tl", "board.tr", "board.br", "board.bl"],
                  "desired": {"from_camera": {"position": [0.0, -1.2, 1.0],
                                              "look_at": [0.0, 0.0, 1.0]}}}],
        "control": {"gain": gain},
    }  # fmt: skip
    # The default gates stay on, but the visibility one: it renders the task objects'
    # segmentation (an OpenGL context, the render tier); these tests check the goldens.
    data["expect"] = {"visibility": None, **(expect or {})}
    return data


def _write(folder: Path, data: dict) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / "tinycheck.yaml"
    p.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return p


def _run(args: list[str]):
    return CliRunner().invoke(make_app(), ["check", *[str(a) for a in args]])


@pytest.mark.slow
def test_no_plots_gives_the_same_verdicts_and_no_plots_folder(tmp_path: Path) -> None:
    """``--no-plots`` (CI runs that only want the verdicts): the same checks and the same
    trajectory bytes, and no ``plots/`` in the shot's folder nor in the report."""
    shot = _write(tmp_path / "shots", _shot())
    assert _run([shot, "--update", "--out", tmp_path / "b"]).exit_code == 0
    full = _run([shot, "--out", tmp_path / "full", "--format", "json"])
    bare = _run([shot, "--out", tmp_path / "bare", "--format", "json", "--no-plots"])
    assert full.exit_code == bare.exit_code == 0, bare.stdout + bare.stderr
    assert full.stdout == bare.stdout
    a, b = tmp_path / "full" / "tinycheck", tmp_path / "bare" / "tinycheck"
    assert list((a / "plots").glob("*.png")) and not (b / "plots").exists()
    for name in ("trajectory.csv", "trajectory.npz", "check.json"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    assert "plots/" not in (tmp_path / "bare" / "report.html").read_text(encoding="utf-8")


def test_bless_then_hold_deterministically(tmp_path: Path) -> None:
    shot = _write(tmp_path / "shots", _shot())
    first = _run([shot, "--update", "--out", tmp_path / "o1"])
    assert first.exit_code == 0, first.stdout + first.stderr
    goldens = tmp_path / "shots" / "goldens"
    csv = (goldens / "tinycheck.path.csv").read_text()
    assert csv.splitlines()[0] == "t,x,y,z,qx,qy,qz,qw,fov" and len(csv.splitlines()) == 22
    again = _run([shot, "--update", "--out", tmp_path / "o1"])
    assert "unchanged" in again.stdout  # --update writes only the goldens that changed
    runs = [_run([shot, "--out", tmp_path / f"r{i}", "--format", "json"]) for i in (1, 2)]
    assert all(r.exit_code == 0 for r in runs)
    assert runs[0].stdout == runs[1].stdout  # the same verdicts, byte for byte
    a = (tmp_path / "r1" / "tinycheck" / "check.json").read_bytes()
    assert a == (tmp_path / "r2" / "tinycheck" / "check.json").read_bytes()
    verdict = json.loads(runs[0].stdout)
    assert verdict["passed"] and {c["name"] for c in verdict["shots"][0]["checks"]} >= {
        "converged",
        "clearance",
        "golden.position",
        "golden.angle",
    }


def test_a_folder_s_scene_files_are_skipped_and_counted(tmp_path: Path) -> None:
    """``check DIR`` runs the shots of DIR and passes over its scene files the way
    ``validate`` tells them apart, saying how many it skipped (a scene read as a shot
    gave six misleading errors and exit 2)."""
    folder = tmp_path / "shots"
    data = _shot()
    scene = folder / "board.yaml"
    folder.mkdir()
    scene.write_text(yaml.safe_dump(data.pop("scene"), sort_keys=False), encoding="utf-8")
    data["scene"] = "board.yaml"
    _write(folder, data)
    result = _run([folder, "--update", "--out", tmp_path / "o", "--no-plots", "--no-report"])
    assert result.exit_code == 0, result.stdout + result.stderr
    assert f"skipped 1 scene file (not shots): {scene}" in result.stderr
    assert [p.name for p in (tmp_path / "o").iterdir() if p.is_dir()] == ["tinycheck"]


def _bless(tmp_path: Path) -> Path:
    shot = _write(tmp_path / "shots", _shot())
    assert _run([shot, "--update", "--out", tmp_path / "bless"]).exit_code == 0
    return shot


@pytest.mark.render
@pytest.mark.slow
def test_a_gain_ten_percent_off_is_a_regression(tmp_path: Path) -> None:
    shot = _bless(tmp_path)
    _write(tmp_path / "shots", _shot(gain=2.2))
    res = _run([shot, "--out", tmp_path / "o"])
    assert res.exit_code == 1
    assert "golden.position: camera position off the golden by up to" in res.stdout
    assert "FAIL" in res.stdout
    out = tmp_path / "o" / "tinycheck"
    assert (out / "check" / "diff.png").stat().st_size > 10_000
    assert json.loads((out / "check.json").read_text())["passed"] is False


def test_an_obstacle_moved_20_cm_is_a_regression(tmp_path: Path) -> None:
    shot = _bless(tmp_path)
    _write(tmp_path / "shots", _shot(crate_x=1.1))
    res = _run([shot, "--out", tmp_path / "o"])
    assert res.exit_code == 1
    assert "golden.clearance.min: clearance.min" in res.stdout


def test_a_change_inside_the_tolerance_passes(tmp_path: Path) -> None:
    shot = _bless(tmp_path)
    _write(tmp_path / "shots", _shot(gain=2.0 * (1 + 1e-9)))
    res = _run([shot, "--out", tmp_path / "o"])
    assert res.exit_code == 0, res.stdout


@pytest.mark.render
@pytest.mark.slow
def test_failed_expectations_are_annotated_at_their_line(tmp_path: Path) -> None:
    data = _shot(expect={"converged": True, "clearance": 5.0, "motion": {"acc_linear": 0.001}})
    shot = _write(tmp_path / "shots", data)
    lines = shot.read_text().splitlines()
    clearance_line = 1 + next(
        i for i, ln in enumerate(lines) if ln.strip().startswith("clearance:")
    )
    res = _run([shot, "--update", "--out", tmp_path / "o", "--format", "github"])
    assert res.exit_code == 1
    ann = [ln for ln in res.stdout.splitlines() if ln.startswith("::error")]
    assert any(f"line={clearance_line}," in a and "least clearance (m)" in a for a in ann), ann
    assert any("motion.acc_linear" in a for a in ann)
    junit = tmp_path / "report.xml"
    res = _run([shot, "--out", tmp_path / "o2", "--junit", junit])
    root = ET.fromstring(junit.read_text())
    cases = root.findall(".//testcase")
    assert len(cases) == int(root.get("tests")) >= 4
    failed = [c.get("name") for c in cases if c.find("failure") is not None]
    assert "clearance" in failed and "motion.acc_linear" in failed and "converged" not in failed


def test_bad_input_exits_2_with_located_messages(tmp_path: Path) -> None:
    data = _shot(expect={"clearance": "far", "visibility": [{"target": "ghost", "min": 0.9}]})
    shot = _write(tmp_path / "shots", data)
    res = _run([shot, "--out", tmp_path / "o"])
    assert res.exit_code == 2
    assert "tinycheck.yaml:" in res.stderr and "expect.clearance" in res.stderr
    assert "Traceback" not in res.stderr + res.stdout
    assert not (tmp_path / "o").exists()  # nothing half-written
    res = _run([tmp_path / "nowhere.yaml"])
    assert res.exit_code == 2 and "no such file or folder" in res.stderr
    res = _run([shot, "--format", "xml"])
    assert res.exit_code == 2 and "--format" in res.stderr


def test_a_missing_golden_fails_and_says_how_to_bless(tmp_path: Path) -> None:
    shot = _write(tmp_path / "shots", _shot())
    res = _run([shot, "--out", tmp_path / "o"])
    assert res.exit_code == 1 and "bless this run with --update" in res.stdout


@pytest.mark.render
def test_visibility_expectations_render_and_name_the_worst_frame(tmp_path: Path) -> None:
    data = _shot(expect={"visibility": [{"target": "board", "min": 1.01}]})
    data["expect"]["visibility"][0]["min"] = 1.0  # the board is not quite whole at 64x48
    shot = _write(tmp_path / "shots", data)
    res = _run([shot, "--update", "--out", tmp_path / "o"])
    assert "visibility.board.min" in res.stdout


@pytest.mark.render
def test_the_worst_framing_frame_shows_the_desired_and_actual_positions(tmp_path: Path) -> None:
    """A framing gate the run cannot meet (the error at t = 0 is the worst): its review
    picture marks the desired positions (yellow), the actual ones (red), the lines
    between them and the message across the top; a missing golden and no visibility
    give no ``diff.png`` (it was two empty panels)."""
    data = _shot(expect={"framing": {"fraction": 0.001}})
    shot = _write(tmp_path / "shots", data)
    res = _run([shot, "--out", tmp_path / "o", "--no-report"])
    assert res.exit_code == 1 and "framing.fraction" in res.stdout
    check = tmp_path / "o" / "tinycheck" / "check"
    assert not (check / "diff.png").exists()
    rgb = np.asarray(Image.open(check / "worst_framing_fraction.png").convert("RGB"), np.int64)
    yellow = (rgb[..., 0] > 240) & (np.abs(rgb[..., 1] - 210) < 10) & (rgb[..., 2] < 30)
    red = (rgb[..., 0] > 240) & (rgb[..., 1] < 80) & (rgb[..., 2] < 80)
    assert yellow.sum() > 20 and red.sum() > 20
    assert rgb[:4].mean() < rgb[12:].mean()  # the dark caption band at the top


def test_update_never_writes_over_a_file_shotkit_did_not_write(tmp_path: Path) -> None:
    shot = _write(tmp_path / "shots", _shot())
    mine = tmp_path / "shots" / "goldens" / "tinycheck.path.csv"
    mine.parent.mkdir(parents=True)
    mine.write_text("my own notes\n", encoding="utf-8")
    res = _run([shot, "--update", "--out", tmp_path / "o"])
    assert res.exit_code == 2
    assert "is not a shotkit golden" in res.stderr and "Traceback" not in res.stderr
    assert mine.read_text(encoding="utf-8") == "my own notes\n"
    assert not (tmp_path / "shots" / "goldens" / "tinycheck.metrics.json").exists()
    assert not (tmp_path / "o" / "tinycheck").exists()  # nothing half-written


# ------------------------------------------------- goldens, suite file and names (issue 23)


@pytest.fixture(scope="module")
def blessed(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    """The golden files of ``_shot()``, as ``check --update`` writes them (one run)."""
    root = tmp_path_factory.mktemp("blessed")
    shot = _write(root / "shots", _shot())
    res = _run([shot, "--update", "--out", root / "o", "--no-report"])
    assert res.exit_code == 0, res.stdout + res.stderr
    return {p.name: p.read_bytes() for p in sorted((root / "shots" / "goldens").iterdir())}


def _blessed_shot(tmp_path: Path, blessed: dict[str, bytes]) -> tuple[Path, Path]:
    shot = _write(tmp_path / "shots", _shot())
    goldens = tmp_path / "shots" / "goldens"
    goldens.mkdir()
    for name, data in blessed.items():
        (goldens / name).write_bytes(data)
    return shot, goldens


CONFLICTED = (
    b'{\n "figures": {\n<<<<<<< HEAD\n  "steps": 150\n=======\n  "steps": 151\n'
    b">>>>>>> theirs\n },\n"
)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "corrupt", "where"),
    [
        ("tinycheck.metrics.json", CONFLICTED, ":3: a git conflict marker (<<<<<<<)"),
        ("tinycheck.metrics.json", b"{}\n", ": no 'shot'"),
        ("tinycheck.path.csv", b"t,x,y,z,qx,qy,qz,qw,fov\n0.000000,0.3000000,-1.6", ":2: 3 values"),
    ],
    ids=["conflict-markers", "empty-object", "truncated-csv"],
)
def test_a_corrupt_golden_is_one_located_line_and_update_reblesses_it(
    tmp_path: Path, blessed: dict[str, bytes], name: str, corrupt: bytes, where: str
) -> None:
    """Before: a JSONDecodeError traceback (with and without --update), KeyError
    'figures', ValueError."""
    shot, goldens = _blessed_shot(tmp_path, blessed)
    (goldens / name).write_bytes(corrupt)
    res = _run([shot, "--out", tmp_path / "o"])
    assert res.exit_code == 2, res.stdout + res.stderr
    assert res.stderr.startswith(f"{goldens / name}{where}"), res.stderr
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr
    assert "bless this run with --update" in res.stderr
    assert not (tmp_path / "o").exists()  # refused before any shot ran
    res = _run([shot, "--update", "--out", tmp_path / "o"])
    assert res.exit_code == 0, res.stdout + res.stderr
    assert {p.name: p.read_bytes() for p in goldens.iterdir()} == blessed  # re-blessed


def test_update_refuses_a_users_file_before_the_run(tmp_path: Path) -> None:
    shot = _write(tmp_path / "shots", _shot())
    mine = tmp_path / "shots" / "goldens" / "tinycheck.metrics.json"
    mine.parent.mkdir(parents=True)
    mine.write_text('{"my": "notes"}\n', encoding="utf-8")
    res = _run([shot, "--update", "--out", tmp_path / "o"])
    assert res.exit_code == 2
    assert res.stderr == (
        f"{mine}: exists and is not a shotkit golden of tinycheck; not overwriting it"
        " (move it, or give another --golden folder)\n"
    )
    assert not (tmp_path / "o").exists()
    assert mine.read_text(encoding="utf-8") == '{"my": "notes"}\n'


@pytest.mark.parametrize("content", [b"[]\n", b'"a string"\n', b"\x00\xffgarbage", b""])
def test_a_suite_file_shotkit_did_not_write_is_refused_before_the_run(
    tmp_path: Path, content: bytes
) -> None:
    """Before: ``[]`` gave an AttributeError after every shot ran; the others were
    silently not written."""
    shot = _write(tmp_path / "shots", _shot())
    out = tmp_path / "o"
    out.mkdir()
    (out / "check-suite.json").write_bytes(content)
    res = _run([shot, "--out", out])
    assert res.exit_code == 2
    assert res.stderr == (
        f"{out / 'check-suite.json'}: exists and was not written by shotkit check; not"
        " replacing it (move it, or give another --out)\n"
    )
    assert [p.name for p in out.iterdir()] == ["check-suite.json"]  # nothing ran
    assert (out / "check-suite.json").read_bytes() == content


def test_a_users_report_or_junit_file_is_refused_before_the_run(tmp_path: Path) -> None:
    """Before: a report.html of the user's in OUT was refused only after every shot ran;
    a --junit file of the user's was overwritten."""
    shot = _write(tmp_path / "shots", _shot())
    out = tmp_path / "o"
    out.mkdir()
    mine = out / "report.html"
    mine.write_text("<html>my page</html>\n", encoding="utf-8")
    res = _run([shot, "--out", out])
    assert res.exit_code == 2 and "Traceback" not in res.stderr
    assert res.stderr.startswith(f"-o {mine}: the file exists and is not a report shotkit")
    assert [p.name for p in out.iterdir()] == ["report.html"]  # nothing ran
    notes = tmp_path / "notes.xml"
    notes.write_text("<notes/>\n", encoding="utf-8")
    res = _run([shot, "--out", tmp_path / "o2", "--junit", notes])
    assert res.exit_code == 2
    assert res.stderr == (
        f"--junit {notes}: the file exists and was not written by shotkit check; not"
        " replacing it (give another file, or remove it first)\n"
    )
    assert notes.read_text(encoding="utf-8") == "<notes/>\n"
    assert not (tmp_path / "o2").exists()


@pytest.mark.slow
def test_a_suite_file_shotkit_wrote_is_replaced_even_cut_short(
    tmp_path: Path, blessed: dict[str, bytes]
) -> None:
    shot, _ = _blessed_shot(tmp_path, blessed)
    out = tmp_path / "o"
    out.mkdir()
    (out / "check-suite.json").write_text('{\n "generator": "shotkit check",\n "pas')
    res = _run([shot, "--out", out, "--no-report"])
    assert res.exit_code == 0, res.stdout + res.stderr
    suite = json.loads((out / "check-suite.json").read_text(encoding="utf-8"))
    assert suite["generator"] == "shotkit check" and suite["passed"] is True
    assert sorted(p.name for p in out.iterdir()) == ["check-suite.json", "tinycheck"]


def _unnamed(tmp_path: Path, stem: str) -> Path:
    """``_shot()`` without ``name:`` in ``shots/<stem>.yaml`` (its name is the stem; a
    ``name:`` cannot hold a '.')."""
    data = _shot()
    del data["name"]
    return _write(tmp_path / "shots", data).rename(tmp_path / "shots" / f"{stem}.yaml")


@pytest.mark.parametrize(
    ("stem", "clash"),
    [
        ("report.html", "report.html"),
        ("check-suite.json", "check-suite.json"),
        ("Report.HTML", "report.html"),  # some disks ignore case
    ],
)
def test_a_shot_named_like_a_suite_file_is_refused_before_the_run(
    tmp_path: Path, stem: str, clash: str
) -> None:
    """Before: ``report.html.yaml`` collided with the report; ``check-suite.json.yaml``
    silently lost the suite file."""
    shot = _unnamed(tmp_path, stem)
    out = tmp_path / "o"
    res = _run([shot, "--out", out])
    assert res.exit_code == 2
    assert res.stderr == (
        f"{shot}:1:1: the file name '{stem}.yaml' gives the shot name '{stem}': its folder"
        f" would be {out / stem}, the suite's own {clash}: give the shot another name"
        " (add 'name:')\n"
    )
    assert not out.exists()


def test_every_clash_is_one_line_and_the_junit_file_in_out_is_one_of_them(
    tmp_path: Path,
) -> None:
    shots = [_unnamed(tmp_path, stem) for stem in ("ci.xml", "report.html", "fine")]
    out = tmp_path / "o"
    res = _run([*shots, "--out", out, "--junit", out / "ci.xml"])
    assert res.exit_code == 2
    lines = res.stderr.splitlines()
    assert len(lines) == 2 and "the suite's own ci.xml" in lines[0]
    assert lines[1].startswith(f"{shots[1]}:1:1:") and "own report.html" in lines[1]
    assert not out.exists()
    # without the report, and with the JUnit file elsewhere, the names are free
    assert name_clashes_of(shots, out) == []


def name_clashes_of(paths: list[Path], out: Path) -> list[str]:
    from shotkit.api import load_shot
    from shotkit.check.run import name_clashes, suite_files

    shots = [load_shot(p) for p in paths]
    return name_clashes(shots, out, suite_files(out, report=False, junit=out.parent / "ci.xml"))


def _no_space_on_second_file(monkeypatch: pytest.MonkeyPatch) -> list[Path]:
    """Make the atomic writes fail as a full disk does: the first file whole, the second
    cut short by ENOSPC. Returns the temporary files the writes made."""
    import errno

    from shotkit import atomicfile

    real = atomicfile._write
    made: list[Path] = []

    def write(tmp: Path, data: bytes) -> None:
        made.append(tmp)
        if len(made) == 1:
            real(tmp, data)
            return
        tmp.write_bytes(data[: len(data) // 2])
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(atomicfile, "_write", write)
    return made


@pytest.mark.slow
def test_a_full_disk_leaves_the_golden_as_it_was_and_names_its_folder(
    tmp_path: Path, blessed: dict[str, bytes], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Before: a half-written ``<shot>.path.csv.tmp`` was left behind and the message
    named the output folder."""
    shot, goldens = _blessed_shot(tmp_path, blessed)
    _write(tmp_path / "shots", _shot(gain=2.2))  # --update has new goldens to write
    made = _no_space_on_second_file(monkeypatch)
    res = _run([shot, "--update", "--out", tmp_path / "o"])
    assert res.exit_code == 2, res.stdout + res.stderr
    progress, error = res.stderr.splitlines()
    assert progress == f"[1/1] {shot}"
    assert error == (
        f"golden folder {goldens}: cannot write tinycheck.metrics.json: no space left on the device"
    )
    assert len(made) == 2 and not any(p.exists() for p in made)
    assert {p.name: p.read_bytes() for p in goldens.iterdir()} == blessed
    assert not (tmp_path / "o").exists() or list((tmp_path / "o").iterdir()) == []


def test_a_full_disk_leaves_no_suite_file_half_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from shotkit.check.run import write_suite
    from shotkit.errors import OutputError

    made = _no_space_on_second_file(monkeypatch)
    made.append(tmp_path / "not-this-one")  # the suite file is the write that fails
    with pytest.raises(OutputError) as info:
        write_suite(tmp_path, [])
    assert str(info.value) == (
        f"--out {tmp_path}: cannot write check-suite.json: no space left on the device"
    )
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def tiny_disk(tmpfs):
    """A 64 KiB tmpfs (root only; skipped elsewhere)."""
    return tmpfs("size=64k")


def _fill(disk: Path) -> None:
    """Fill ``disk`` to its last byte."""
    import os

    fd = os.open(disk / "filler", os.O_WRONLY | os.O_CREAT)
    try:
        for size in (4096, 1):
            while True:
                try:
                    os.write(fd, b"\0" * size)
                except OSError:
                    break
    finally:
        os.close(fd)


@pytest.mark.slow
def test_a_really_full_disk_leaves_the_golden_as_it_was(
    tiny_disk: Path, tmp_path: Path, blessed: dict[str, bytes]
) -> None:
    shot = _write(tmp_path / "shots", _shot(gain=2.2))
    goldens = tiny_disk / "goldens"
    goldens.mkdir()
    for name, data in blessed.items():
        (goldens / name).write_bytes(data)
    _fill(tiny_disk)
    res = _run([shot, "--update", "--golden", goldens, "--out", tmp_path / "o"])
    assert res.exit_code == 2, res.stdout + res.stderr
    error = res.stderr.splitlines()[-1]
    assert error.startswith(f"golden folder {goldens}: cannot write tinycheck.")
    assert error.endswith(": no space left on the device")
    assert {p.name: p.read_bytes() for p in goldens.iterdir()} == blessed
    assert sorted(p.name for p in tiny_disk.iterdir()) == ["filler", "goldens"]
