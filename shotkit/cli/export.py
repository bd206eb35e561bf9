"""``shotkit export SHOT_OR_OUT --gltf FILE --usd FILE``: the camera and scene for DCC
tools and engines."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from shotkit.cli._common import guarded


@guarded
def export(
    source: Annotated[
        Path,
        typer.Argument(
            metavar="SHOT_OR_OUT", help="a shot file (simulated first) or an output folder"
        ),
    ],
    gltf: Annotated[
        Path | None, typer.Option("--gltf", help="write a binary glTF 2.0 file (.glb)")
    ] = None,
    usd: Annotated[
        Path | None, typer.Option("--usd", help="write a USD file (.usda text, .usd/.usdc)")
    ] = None,
    shot: Annotated[
        Path | None,
        typer.Option("--shot", help="the shot file of an output folder (default: its source)"),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="replace files that shotkit did not write")
    ] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="print nothing")] = False,
) -> None:
    """Export the rendered camera (per frame) and the scene's objects, animated."""
    from shotkit.api import export_shot  # start-up: loads the engine

    for path in export_shot(source, gltf=gltf, usd=usd, shot=shot, force=force):
        if not quiet:
            print(f"export -> {path}")
