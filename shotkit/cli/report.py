"""``shotkit report OUT... -o report.html``: an HTML page of output folders."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from shotkit.cli._common import guarded


@guarded
def report(
    outs: Annotated[
        list[Path],
        typer.Argument(
            metavar="OUT...", help="output folders of shotkit render (or check), or suite folders"
        ),
    ],
    out: Annotated[Path, typer.Option("--out", "-o", help="the report file to write")] = Path(
        "report.html"
    ),
    thumbs: Annotated[
        int, typer.Option("--thumbs", min=1, max=100, help="most frames on a contact sheet")
    ] = 16,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="no progress, no summary line")
    ] = False,
) -> None:
    """Write one HTML page of the shots: verdicts, figures, contact sheets, plots, video."""
    from shotkit import api  # start-up: loads the engine

    def progress(name: str) -> None:
        if not quiet:
            print(f"report: {name}", file=sys.stderr)

    target = api.build_report(outs, out, thumbs=thumbs, progress=progress)
    if not quiet:
        print(f"report -> {target}")
