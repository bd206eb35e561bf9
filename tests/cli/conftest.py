"""Fixtures of the CLI tests: paths, a runner, and the OpenGL probe for ``render`` tests;
and two helpers other test modules import: a run's files, a process's children."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from typer.testing import CliRunner

from shotkit.outdir import MARKER

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def output_files(folder: Path) -> dict[str, bytes]:
    """The bytes of every file under ``folder`` by relative path, shotkit's output
    markers left out (they name the writing process: two equal runs differ only there)."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != MARKER
    }


def child_pids(pid: int) -> list[int]:
    """The child processes of ``pid`` (Linux ``/proc``; none elsewhere)."""
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(x) for x in text.split()]


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


@pytest.fixture
def data_dir() -> Path:
    """``tests/cli/data``: a small board scene, ``tiny.yaml`` and ``diverge.yaml``."""
    return HERE / "data"


@pytest.fixture
def repo_root() -> Path:
    return ROOT


@pytest.fixture
def shot_copy(tmp_path: Path, data_dir: Path) -> Callable[[str, str, str], Path]:
    """``shot_copy(name, old, new)``: ``tiny.yaml`` with ``old`` replaced by ``new``,
    written as ``tmp_path/shots/<name>.yaml`` next to a copy of its scene."""

    def make(name: str, old: str = "", new: str = "") -> Path:
        folder = tmp_path / "shots"
        folder.mkdir(exist_ok=True)
        shutil.copy(data_dir / "board.yaml", folder / "board.yaml")
        text = (data_dir / "tiny.yaml").read_text(encoding="utf-8")
        if old:
            assert old in text, old
            text = text.replace(old, new)
        path = folder / f"{name}.yaml"
        path.write_text(text, encoding="utf-8")
        return path

    return make
