"""``shotkit compile SHOT.yaml``: show what the shot became (tasks, ranks, free axes)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from shotkit.cli import _common as common
from shotkit.cli._common import guarded
from shotkit.limits import Limits


@guarded
@common.with_limits
def compile_(
    shot: Annotated[Path, typer.Argument(help="shot file")],
    as_json: Annotated[bool, typer.Option("--json", help="print JSON")] = False,
    *,
    limits: Limits,
) -> None:
    """Compile a shot and print its task stack without simulating."""
    from shotkit.api import compile_shot, describe, load_shot  # start-up: loads the engine

    info = describe(compile_shot(load_shot(shot, limits, keep_going=True)))
    if as_json:
        print(json.dumps(info, indent=2, allow_nan=False))
        return
    console = Console(highlight=False)
    console.print(
        f"[bold]{info['shot']}[/]  {info['steps']} steps of {info['dt']} s, {info['fps']} fps"
    )
    cam = info["camera"]
    if "focal_length_mm" in cam:
        w, h = cam["sensor_mm"]
        stop = f", f/{cam['f_stop']:g}" if cam["f_stop"] is not None else ""
        console.print(
            f"lens {cam['focal_length_mm']:.4g} mm on a {w:g}x{h:g} mm sensor"
            f" ({cam['sensor_fit']}){stop}: vertical fov {cam['vfov_deg']:.4g} degrees"
        )
    if "camera_path" in info:
        console.print(f"measured camera: {info['camera_path']['source']} (no task)")
    table = Table("task", "kind", "rows", "rank", "objects")
    for t in info["tasks"]:
        table.add_row(t["name"], t["kind"], str(t["rows"]), str(t["rank"]), ", ".join(t["objects"]))
    console.print(table)
    console.print(
        f"primary task: {info['rows']} rows, rank {info['rank_at_start']} at the start; "
        f"free axes: {' '.join(info['free_axes'])}"
        + (f"; locked: {' '.join(info['locked_axes'])}" if info["locked_axes"] else "")
    )
    console.print(f"null space left for secondary tasks: {info['null_space_dim']} dof")
    console.print(
        f"gain {info['gain']}, interaction matrix: {info['interaction']},"
        f" feed-forward {info['feedforward']}"
    )
    control = Table("key", "value", "unit", "from", title=f"control (profile {info['profile']})")
    for key, entry in info["control"].items():
        control.add_row(key, _shown(entry["value"]), entry["unit"], entry["from"])
    console.print(control)
    for s in info["secondary"]:
        console.print(f"secondary: {s['name']} ({s['kind']}), weight {s['weight']}")
    if not info["secondary"]:
        console.print("secondary: none")
    for r in info["row_sources"]:
        console.print(f"hard rows: {r['name']} ({r['kind']})")

    if "guide" in info:
        console.print(f"guide: {info['guide']}")


def _shown(value: object) -> str:
    """A control value as the shot file would write it (``null`` when off)."""
    if value is None:
        return "null"
    if isinstance(value, float):
        return f"{value:g}"
    return json.dumps(value) if isinstance(value, dict | list) else str(value)
