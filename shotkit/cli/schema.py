"""``shotkit schema``: the JSON Schema of shot (or scene) files, for editors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from shotkit.cli._common import guarded
from shotkit.spec.scene import SceneSpec
from shotkit.spec.shot import ShotSpec


def schema_text(scene: bool = False) -> str:
    model = SceneSpec if scene else ShotSpec
    data = model.model_json_schema()
    data["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    data["title"] = "shotkit scene file" if scene else "shotkit shot file"
    return json.dumps(data, indent=2, sort_keys=True) + "\n"


@guarded
def schema(
    scene: Annotated[bool, typer.Option("--scene", help="the scene-file schema")] = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="write to this file")] = None,
) -> None:
    """Print the JSON Schema of shot files (or scene files with --scene)."""
    text = schema_text(scene)
    if out is None:
        print(text, end="")
    else:
        out.write_text(text, encoding="utf-8")
