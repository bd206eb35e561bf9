"""Every problem of a shot file is told in one run, each at its file:line:col.

``three_errors.yaml`` has problems in the move, the task, a secondary entry and the
output section, found by the reference checks and by the compiler; ``invalid_and_refs``
fails validation and still gets the references of its valid entries checked.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from shotkit.cli import make_app

DATA = Path(__file__).resolve().parent / "data"

THREE = [
    "three_errors.yaml:10:41: move.subjects[1]: object 'board' has no anchor 'middle'"
    " (anchors: bl, br, tl, tr)",
    "three_errors.yaml:14:23: task[0].desired.values: expected 2 values for a line, got 3",
    "three_errors.yaml:16:35: secondary[0].target: unknown object 'ghost'; scene objects: board",
    "three_errors.yaml:18:23: output.visibility[1]: unknown object 'phantom'; scene objects: board",
]
INVALID = [
    "invalid_and_refs.yaml:8:29: timing.dt: input should be a valid number (got 'fast')",
    "invalid_and_refs.yaml:11:12: task[0].point: object 'board' has no anchor 'nowhere'"
    " (anchors: bl, br, tl, tr)",
    "invalid_and_refs.yaml:13:11: task[1].kind: unknown kind 'pont'; expected one of: point,"
    " points, centroid, segment, line, sphere, circle, cylinder, depth, group;"
    " did you mean 'point'?",
    "invalid_and_refs.yaml:16:35: secondary[0].target: unknown object 'ghost';"
    " scene objects: board",
]


@pytest.mark.parametrize("command", ["validate", "compile", "render"])
@pytest.mark.parametrize(
    ("name", "expected"), [("three_errors", THREE), ("invalid_and_refs", INVALID)]
)
def test_every_problem_in_one_run(
    command: str, name: str, expected: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(DATA)
    args = [command, f"{name}.yaml"] + (
        ["--out", str(tmp_path / "out")] if command == "render" else []
    )
    result = CliRunner().invoke(make_app(), args)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == expected
    assert "Traceback" not in result.output
    assert not (tmp_path / "out").exists()
