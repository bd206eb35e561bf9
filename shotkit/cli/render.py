"""``shotkit render SHOT.yaml...``: simulate and write frames, trajectory, summary, plots."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeRemainingColumn,
)

from shotkit.api import RunOptions, compile_shot, load_shot, run_shot
from shotkit.cli._common import guarded
from shotkit.errors import SpecError, UsageError
from shotkit.spec.load import LoadedShot


def parse_size(text: str | None) -> tuple[int, int] | None:
    """``"640x480"`` -> (640, 480)."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or int(m[1]) == 0 or int(m[2]) == 0 or int(m[1]) > 16384 or int(m[2]) > 16384:
        raise UsageError(f"--size: expected WIDTHxHEIGHT such as 640x480, got {text!r}")
    return int(m[1]), int(m[2])


def _progress_to(bar: Progress, label: str) -> Callable[[str, int, int], None]:
    """A progress callback that keeps one bar per phase (simulate, render)."""
    ids: dict[str, TaskID] = {}

    def progress(phase: str, done: int, total: int) -> None:
        if phase not in ids:
            ids[phase] = bar.add_task(f"{label}: {phase}", total=total)
        bar.update(ids[phase], completed=done)

    return progress


@guarded
def render(
    shots: Annotated[list[Path], typer.Argument(help="shot files", exists=False)],
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="output folder (several shots: one sub-folder each)"),
    ] = None,
    size: Annotated[str | None, typer.Option(help="frame size WIDTHxHEIGHT")] = None,
    no_frames: Annotated[bool, typer.Option("--no-frames", help="skip rendering frames")] = False,
    no_plots: Annotated[bool, typer.Option("--no-plots", help="skip plots")] = False,
    workers: Annotated[int, typer.Option(min=1, max=64, help="frame-rendering processes")] = 1,
    quiet: Annotated[
        bool, typer.Option("--quiet", "-q", help="no progress, no summary line")
    ] = False,
) -> None:
    """Simulate each shot and write out/<shot>/: frames/, trajectory.csv, summary.json, plots/."""
    wh = parse_size(size)
    console = Console(stderr=True)
    targets = [out / s.stem if len(shots) > 1 and out is not None else out for s in shots]
    if len(shots) > 1 and out is not None and len(set(targets)) < len(targets):
        clash = sorted(
            {str(s) for s, t in zip(shots, targets, strict=True) if targets.count(t) > 1}
        )
        raise UsageError(
            f"--out {out}: these shots share a file name and would write the same folder: "
            + ", ".join(clash)
        )
    # Load and compile every shot first: a broken one is reported before anything is written.
    problems: list[str] = []
    loaded: list[LoadedShot] = []
    for s in shots:
        try:
            loaded.append(load_shot(s))
            compile_shot(loaded[-1])
        except SpecError as exc:
            problems.extend(exc.lines())
    if problems:
        raise SpecError(problems)
    for shot, shot_file, target in zip(shots, loaded, targets, strict=True):
        opts = RunOptions(
            out=target,
            size=wh,
            frames=False if no_frames else None,
            plots=False if no_plots else None,
            workers=workers,
        )
        show = not quiet and console.is_terminal
        with Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeRemainingColumn(),
            console=console,
            transient=True,
            disable=not show,
        ) as bar:
            folder, data = run_shot(shot_file, opts, _progress_to(bar, shot.name))
        if not quiet:
            state = "converged" if data["converged"] else "not converged"
            print(
                f"{shot}: {data['steps']} steps, {state} (final error {data['final_error']:.3g}),"
                f" {data['frames']} frames -> {folder}",
                file=sys.stdout,
            )
