"""``shotkit render`` video flags: ``--video``, ``--frames every:N``, ``--no-frames``,
``--contact-sheet``; a missing ``shotkit[video]`` extra is one line, exit 2."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from shotkit.cli import make_app
from shotkit.cli.render import parse_every
from shotkit.errors import UsageError


def run(runner: CliRunner, *args: object):
    return runner.invoke(make_app(), [str(a) for a in args])


@pytest.fixture
def gl() -> None:
    from shotkit.render import gl as glmod

    problem = glmod.probe()
    if problem is not None:
        pytest.skip(f"no OpenGL context can be made: {problem}")


def test_every_n_is_parsed_and_bad_forms_refused() -> None:
    assert parse_every("every:5") == 5 and parse_every(" every : 1 ") == 1
    assert parse_every(None) is None
    for bad in ("5", "every:0", "every:x", "all"):
        with pytest.raises(UsageError, match="expected every:N"):
            parse_every(bad)


def test_mp4_without_the_extra_is_one_line_and_exit_2(
    runner: CliRunner, data_dir: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)  # the import fails
    result = run(runner, "render", data_dir / "tiny.yaml", "--video", "mp4", "-o", tmp_path / "o")
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "install shotkit[video]" in lines[0], result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--video", "avi"], "expected one of mp4, gif"),
        (["--frames", "every:2", "--no-frames"], "give one of them"),
        (["--frames", "2"], "expected every:N"),
    ],
)
def test_bad_video_options_exit_2(
    runner: CliRunner, data_dir: Path, tmp_path: Path, args: list[str], message: str
) -> None:
    result = run(runner, "render", data_dir / "tiny.yaml", *args, "-o", tmp_path / "o")
    assert result.exit_code == 2 and message in result.stderr, result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.render
def test_no_frames_with_gif_and_every_n(
    gl: None, runner: CliRunner, data_dir: Path, tmp_path: Path
) -> None:
    out = tmp_path / "o"
    result = run(runner, "render", data_dir / "tiny.yaml", "--video", "gif", "--no-frames",
                 "--no-plots", "-q", "-o", out)  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == [
        ".shotkit-output", "contact_sheet.png", "summary.json", "trajectory.csv",
        "trajectory.npz", "video.gif",
    ]  # fmt: skip
    result = run(runner, "render", data_dir / "tiny.yaml", "--frames", "every:2",
                 "--no-contact-sheet", "--no-plots", "-q", "-o", out)  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert sorted(p.name for p in (out / "frames").iterdir()) == [
        "frame_00000.png",
        "frame_00002.png",
        "frame_00004.png",
    ]
    assert not (out / "contact_sheet.png").exists()
