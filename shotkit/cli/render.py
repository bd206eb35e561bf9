"""``shotkit render SHOT.yaml...``: simulate and write frames, trajectory, summary, plots."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TaskID,
    TextColumn,
    TimeRemainingColumn,
)

from shotkit.cli import _common as common
from shotkit.cli import _sequences
from shotkit.cli._common import guarded
from shotkit.errors import SpecError, UsageError
from shotkit.limits import MAX_FRAME_SIDE, Limits
from shotkit.outdir import check_target

if TYPE_CHECKING:  # the API (and all it imports) loads when a command runs
    from shotkit.api import RunOptions
    from shotkit.compile.plan import Plan
    from shotkit.shotfile.load import LoadedShot
    from shotkit.sinks.output_plan import OutputFlags


def parse_size(text: str | None) -> tuple[int, int] | None:
    """``"640x480"`` -> (640, 480)."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if not m or int(m[1]) == 0 or int(m[2]) == 0:
        raise UsageError(f"--size: expected WIDTHxHEIGHT such as 640x480, got {text!r}")
    if int(m[1]) > MAX_FRAME_SIDE or int(m[2]) > MAX_FRAME_SIDE:
        raise UsageError(
            f"--size {text}: a frame side is over the limit of {MAX_FRAME_SIDE} pixels"
            " (the OpenGL framebuffer's)"
        )
    return int(m[1]), int(m[2])


def parse_overlays(text: str | None) -> tuple[str, ...] | None:
    """``"thirds,burn_in"`` -> ("thirds", "burn_in"); ``"none"`` -> (); None stays None."""
    from shotkit.render.style import OVERLAYS  # start-up: loads numpy

    if text is None:
        return None
    names = [n.strip() for n in text.split(",") if n.strip()]
    if names == ["none"]:
        return ()
    bad = [n for n in names if n not in OVERLAYS]
    if bad or not names:
        raise UsageError(
            f"--overlay {text!r}: expected a comma-separated list of {', '.join(OVERLAYS)}"
            " (or none)"
        )
    return tuple(dict.fromkeys(names))


def parse_every(text: str | None) -> int | None:
    """``"every:5"`` -> 5 (``--frames``); None stays None."""
    if text is None:
        return None
    m = re.fullmatch(r"\s*every\s*:\s*(\d+)\s*", text)
    if not m or int(m[1]) == 0:
        raise UsageError(f"--frames: expected every:N with N >= 1 such as every:10, got {text!r}")
    return int(m[1])


def _progress_to(bar: Progress, label: str) -> Callable[[str, int, int], None]:
    """A progress callback that keeps one bar per phase (simulate, render)."""
    ids: dict[str, TaskID] = {}

    def progress(phase: str, done: int, total: int) -> None:
        if phase not in ids:
            ids[phase] = bar.add_task(f"{label}: {phase}", total=total)
        bar.update(ids[phase], completed=done)

    return progress


# The render command's options (one alias each, so that its signature is its table).
Shots = Annotated[list[Path], typer.Argument(help="shot files, or sequence files", exists=False)]
Out = Annotated[
    Path | None,
    typer.Option("--out", "-o", help="output folder (several shots: one sub-folder each)"),
]
Size = Annotated[str | None, typer.Option(help="frame size WIDTHxHEIGHT")]
NoFrames = Annotated[
    bool, typer.Option("--no-frames", help="write no PNG frames (with --video: the video only)")
]
Frames = Annotated[
    str | None,
    typer.Option("--frames", help="every:N writes every N-th frame as PNG", metavar="every:N"),
]
Video = Annotated[
    str | None,
    typer.Option("--video", help="also write video.mp4 (needs shotkit\\[video]) or video.gif"),
]
ContactSheet = Annotated[
    bool | None,
    typer.Option(
        "--contact-sheet/--no-contact-sheet", help="contact_sheet.png (default: with a video)"
    ),
]
NoPlots = Annotated[bool, typer.Option("--no-plots", help="skip plots")]
Workers = Annotated[
    int | None, typer.Option(min=1, max=64, help="the same as --jobs (its name before --jobs)")
]
Overlay = Annotated[
    str | None,
    typer.Option(
        help="overlays on the frames, comma-separated, in place of output.overlays:"
        " thirds, safe_frame, desired, burn_in (none: no overlay)"
    ),
]
Force = Annotated[
    bool,
    typer.Option(
        "--force", help="replace an existing --out folder even if shotkit did not write it"
    ),
]
Quiet = Annotated[bool, typer.Option("--quiet", "-q", help="no progress, no summary line")]
Set = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="a key of the shot's output: over the file's, VALUE in YAML (repeatable):"
        " output.video=mp4, output.size=[320,240], a plug-in sink's output.KEY={...}",
        metavar="output.KEY=VALUE",
    ),
]


@guarded
@common.with_limits
def render(
    shots: Shots,
    out: Out = None,
    size: Size = None,
    no_frames: NoFrames = False,
    frames: Frames = None,
    video: Video = None,
    contact_sheet: ContactSheet = None,
    no_plots: NoPlots = False,
    jobs: common.Jobs = None,
    workers: Workers = None,
    scheduler: common.Scheduler = None,
    overlay: Overlay = None,
    force: Force = False,
    quiet: Quiet = False,
    set_: Set = None,
    *,
    limits: Limits,
) -> None:
    """Simulate each shot and write out/<shot>/: frames/, trajectory.csv, summary.json, plots/.

    A sequence file (kind: sequence) writes out/<sequence>/: each shot's folder, the
    chosen edit's video, edit.otio, edit.edl and sequence.json.
    """
    flags = _output_flags(size, overlay, frames, no_frames, video, contact_sheet, no_plots)
    from shotkit.shotfile.load_sequence import is_sequence_file  # start-up: loads pydantic

    sequences = [p for p in shots if is_sequence_file(p, limits)]
    if sequences:
        given = {
            "--no-frames": no_frames,
            "--frames": frames is not None,
            "--video": video is not None,
            "--contact-sheet": contact_sheet is not None,
            "--no-plots": no_plots,
            "--overlay": overlay is not None,
            "--set": bool(set_),
        }
        _sequences.refuse_shot_flags(given)
        if len(sequences) != len(shots):
            raise UsageError("give shot files or sequence files, not both in one command")
        where = (jobs if jobs is not None else workers, scheduler)
        _sequences.render_sequences(shots, out, force, flags.size, where, quiet, limits)
        return
    from shotkit.shotfile.overrides import output_overrides  # start-up: loads pydantic

    overrides = output_overrides(set_ or [])
    if jobs is not None and workers is not None and jobs != workers:
        raise UsageError(f"--jobs {jobs} and --workers {workers}: give one of them")
    jobs = jobs if jobs is not None else workers
    # Load and compile every shot first: a broken one is reported before anything is written.
    loaded, plans = _load_all(shots, limits, flags.size, overrides)
    targets = _targets(out, loaded)
    # Every target is checked before any shot runs (refused folders, files, permissions).
    from shotkit import api  # start-up: the API loads when a command runs

    for shot_file, target in zip(loaded, targets, strict=True):
        check_target(target, force=force, inputs=api.shot_inputs(shot_file))
    from shotkit.check import expectations  # start-up: loads the engine

    base = api.RunOptions(**vars(flags), force=force)
    options = [
        replace(
            base,
            out=target,
            gate_visibility=tuple(expectations.visibility_targets(shot.spec.expect, plan)),
        )
        for target, shot, plan in zip(targets, loaded, plans, strict=True)
    ]
    _run_all(shots, loaded, plans, options, (jobs, scheduler), quiet)


def _output_flags(
    size: str | None,
    overlay: str | None,
    frames: str | None,
    no_frames: bool,
    video: str | None,
    contact_sheet: bool | None,
    no_plots: bool,
) -> OutputFlags:
    """The output flags, parsed and checked in this order (``UsageError``: exit 2,
    before any work)."""
    from shotkit.sinks.output_plan import OutputFlags  # start-up: the sinks load plots

    wh, overlays, every = parse_size(size), parse_overlays(overlay), parse_every(frames)
    if every is not None and no_frames:
        raise UsageError("--frames every:N and --no-frames: give one of them")
    if video is not None:
        from shotkit.sinks.video import require_video  # start-up: as above

        video = video.strip().lower()
        require_video(video)
    return OutputFlags(
        size=wh,
        frames=False if no_frames else None,
        plots=False if no_plots else None,
        overlays=overlays,
        frames_every=every,
        video=video,
        contact_sheet=contact_sheet,
    )


def _load_all(
    shots: list[Path],
    limits: Limits,
    size: tuple[int, int] | None,
    overrides: dict[str, Any] | None = None,
) -> tuple[list[LoadedShot], list[Plan]]:
    """Every shot loaded (with ``overrides`` over its ``output:``, ``--set``) and
    compiled (once: ``run_shot`` is given its Plan); every broken one reported together
    (``SpecError``)."""
    from shotkit import api  # start-up: the API loads when a command runs
    from shotkit.shotfile.load import check_frame_size  # start-up: loads pydantic

    problems: list[str] = []
    loaded: list[LoadedShot] = []
    plans: list[Plan] = []
    for s in shots:
        try:
            shot_file = api.load_shot(s, limits, keep_going=True, output=overrides)
            if size is not None:  # the file's own size was checked by the load phase
                check_frame_size(shot_file, limits, size)
            plans.append(api.compile_shot(shot_file))
            loaded.append(shot_file)
        except SpecError as exc:
            problems.extend(exc.lines())
    if problems:
        raise SpecError(problems)
    return loaded, plans


def _targets(out: Path | None, loaded: list[LoadedShot]) -> list[Path]:
    """The output folder of each shot: ``out/<shot>`` by default, ``--out`` for one
    shot, ``--out/<shot>`` for several; two shots may not share one (``UsageError``)."""
    if out is None:
        targets = [Path("out") / shot.name for shot in loaded]
    elif len(loaded) == 1:
        targets = [out]
    else:
        targets = [out / shot.name for shot in loaded]
    if len(set(targets)) < len(targets):
        clash = sorted(
            {str(s.path) for s, t in zip(loaded, targets, strict=True) if targets.count(t) > 1}
        )
        raise UsageError(
            f"--out {out or 'out'}: these shots have the same name and would write the same"
            " folder: " + ", ".join(clash)
        )
    return targets


def _run_all(
    shots: list[Path],
    loaded: list[LoadedShot],
    plans: list[Plan],
    options: list[RunOptions],
    where: tuple[int | None, str | None],
    quiet: bool,
) -> None:
    """Run the shots, one after the other or on the engine of ``where`` (``--jobs``,
    ``--scheduler``), a progress bar on a terminal and a line per shot as it lands."""
    from shotkit import api  # start-up: the API loads when a command runs

    console = Console(stderr=True)
    show = not quiet and console.is_terminal

    def done(i: int, folder: Path, data: dict[str, Any]) -> None:
        _report_shot(console, quiet, shots[i], _gate_line(loaded[i], plans[i], folder, data), data)
        if not quiet:
            print(f"{shots[i]}: {_result_words(data)} -> {folder}", file=sys.stdout, flush=True)

    with common.engine(*where) as engine:
        if api.shots_in_parallel(len(loaded), engine):
            assert engine is not None
            with _bar(console, show) as bar:
                task = bar.add_task(f"{len(loaded)} shots on {engine.name}", total=len(loaded))

                def landed(i: int, folder: Path, data: dict[str, Any]) -> None:
                    bar.advance(task)
                    done(i, folder, data)

                api.run_shots(list(zip(loaded, plans, options, strict=True)), engine, landed)
            return
        for i, (shot, shot_file, plan, opts) in enumerate(
            zip(shots, loaded, plans, options, strict=True)
        ):
            with _bar(console, show) as bar:
                folder, data = api.run_shot(
                    shot_file, opts, _progress_to(bar, shot.name), plan=plan, engine=engine
                )
            done(i, folder, data)


def _report_shot(
    console: Console, quiet: bool, shot: Path, gate_line: str | None, data: dict[str, Any]
) -> None:
    """The warnings of one shot's run on stderr: stalls, rows that gave way, failed gates."""
    for line in stall_warnings(data) + gave_way_warnings(data):
        console.print(f"[yellow]warning:[/] {shot}: {line}", highlight=False)
    if gate_line is not None:
        # one line whatever the terminal's width
        console.print(
            f"[yellow]warning:[/] {escape(f'{shot}: {gate_line}')}",
            highlight=False,
            soft_wrap=True,
        )


def _result_words(data: dict[str, Any]) -> str:
    """``120 steps, converged (final error 0.00123), 49 frames, motion: ...``; a camera
    made elsewhere (``camera_path``) has no task to converge: ``measured (bad.glb: node
    'Camera')``."""
    path = data.get("camera_path")
    if isinstance(path, dict):
        state = f"measured ({path.get('source', 'a camera file')})"
    else:
        state = "converged" if data["converged"] else "not converged"
        state += f" (final error {data['final_error']:.3g})"
    return f"{data['steps']} steps, {state}, {data['frames']} frames{_motion_words(data)}"


def _bar(console: Console, show: bool) -> Progress:
    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=console,
        transient=True,
        disable=not show,
    )


def stall_warnings(data: dict[str, Any]) -> list[str]:
    """One line per planned guide the camera stalled behind, per reactive stall and per
    span of lost sight while a clear position existed (``summary.json``'s ``stall``)."""
    stall = data.get("stall")
    if not stall:
        return []
    out = []
    for name, r in stall["guides"].items():
        if r["stalled"]:
            spans = ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in r["intervals"])
            out.append(
                f"the camera stalled behind the guide of {name}: more than"
                f" {r['stall_lag']:g} m behind it at {spans} (max {r['max_lag']:.2f} m)"
            )
    reactive = stall.get("reactive") or []
    if reactive:
        spans = ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in reactive)
        out.append(f"the camera stood still while its task error did not fall: {spans}")
    for s in stall.get("lost_sight") or []:
        if s["clear_position"]:
            out.append(
                f"{s['target']} was partly hidden at {s['from']:.2f}-{s['to']:.2f} s"
                f" (visible {s['min_visibility']:.0%} at worst, {s['source']}) while a"
                " clear camera position existed"
            )
    return out


def gave_way_warnings(data: dict[str, Any]) -> list[str]:
    """One line per row category that gave way (``summary.json``'s ``gave_way``, a
    ``safety_first`` run's)."""
    out = []
    for name, r in (data.get("gave_way") or {}).items():
        spans = ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in r["spans"])
        out.append(
            f"the {name} rows gave way on {r['steps']} steps at {spans}"
            f" (max slack {r['max_slack']:.3g})"
        )
    return out


def _gate_line(shot: LoadedShot, plan: Plan, folder: Path, data: dict[str, Any]) -> str | None:
    """The gates the run in ``folder`` fails (``check.expectations.gate_warning``), those
    it has figures for (no visibility unless measured); None when it fails none."""
    from shotkit.check import expectations  # start-up: loads the engine
    from shotkit.trajectory import Trajectory  # start-up: loads numpy

    traj = Trajectory.load(folder / "trajectory.npz")
    return expectations.gate_warning(shot.spec.expect, plan, traj, data)


def _zigzag_words(m: dict[str, Any]) -> str:
    z = m.get("zigzag")
    return "" if not z else f" zigzag {z['linear'] + z['angular']} steps,"


def _motion_words(data: dict[str, Any]) -> str:
    """``, motion: acceleration <= 18.6 m/s^2, 186 deg/s^2, chatter 0/s, zigzag 0 steps,
    first step 4.58 m/s``: the quality figures beside the convergence, which is not a
    verdict."""
    m = data.get("motion")
    if not m or m["acc_linear"]["max"] is None:
        return ""
    return (
        f", motion: acceleration <= {m['acc_linear']['max']:.3g} m/s^2,"
        f" {m['acc_angular']['max']:.3g} deg/s^2, chatter {m['chatter']['per_s']:.3g}/s,"
        f"{_zigzag_words(m)} first step {m['first_step_speed']['linear']:.3g} m/s"
    )
