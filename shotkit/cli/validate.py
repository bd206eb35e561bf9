"""``shotkit validate FILES...``: check shot and scene files, every problem in one pass."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from shotkit.api import validate_files
from shotkit.cli._common import guarded, report


@guarded
def validate(
    files: Annotated[list[Path], typer.Argument(help="shot or scene files")],
) -> None:
    """Validate files; prints 'ok: FILE' for each good one, located problems otherwise."""
    bad = False
    for f in files:
        problems = validate_files([f])
        if problems:
            bad = True
            report(problems)
        else:
            print(f"ok: {f}")
    if bad:
        raise typer.Exit(2)
