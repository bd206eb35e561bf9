"""``shotkit check SHOT_OR_DIR...``: shots as CI regression tests.

Exit codes: 0 every check holds; 1 a failed expectation or a regression against a
golden; 2 bad input (a shot file, an option); 4 rendering is not available.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from shotkit.cli import _common as common
from shotkit.cli._common import guarded, report
from shotkit.errors import OutputError, ShotkitError, UsageError
from shotkit.outdir import _reason
from shotkit.safeio import check_name_lengths, refuse_non_regular

if TYPE_CHECKING:
    from shotkit.check.run import ShotVerdict
    from shotkit.compile.plan import Plan
    from shotkit.parallel import Engine
    from shotkit.shotfile.load import LoadedShot
    from shotkit.shotfile.load_sequence import LoadedSequence


@contextlib.contextmanager
def _bad_input_to(problems: list[str]) -> Iterator[None]:
    """The block's bad input (a ShotkitError of exit code 2) goes to ``problems``, as
    its located lines; any other error is raised."""
    try:
        yield
    except ShotkitError as exc:
        if exc.exit_code != 2:
            raise
        problems.extend(exc.lines())


def _stop_on(problems: list[str]) -> None:
    """Every problem at once, exit 2, before anything runs (none: go on)."""
    if problems:
        report(problems)
        raise typer.Exit(2)


# The check command's options (one alias each, so that its signature is its table).
Paths = Annotated[list[Path], typer.Argument(help="shot or sequence files, or folders of them")]
Golden = Annotated[
    Path | None, typer.Option(help="folder of the goldens (default: goldens/ beside each shot)")
]
Update = Annotated[
    bool, typer.Option("--update", help="bless these runs: write the goldens that changed")
]
Format = Annotated[str, typer.Option("--format", help="text, json, junit or github (annotations)")]
Out = Annotated[Path, typer.Option("--out", "-o", help="folder of the runs (one folder per shot)")]
Junit = Annotated[Path | None, typer.Option(help="also write JUnit XML to this file")]
Html = Annotated[
    bool, typer.Option("--report/--no-report", help="write OUT/report.html (HTML report)")
]
NoPlots = Annotated[
    bool,
    typer.Option("--no-plots", help="write no plots/ (the checks are the same; 2-7 s a shot less)"),
]
Camera = Annotated[
    Path | None,
    typer.Option(
        "--camera",
        help="with one shot file: measure this camera file (.glb, .usda, .csv, .json...) in"
        " place of its camera_path file or its task",
        metavar="FILE",
    ),
]


@guarded
def check(
    paths: Paths,
    golden: Golden = None,
    update: Update = False,
    fmt: Format = "text",
    out: Out = Path("out/check"),
    junit: Junit = None,
    html: Html = True,
    no_plots: NoPlots = False,
    jobs: common.Jobs = None,
    scheduler: common.Scheduler = None,
    camera: Camera = None,
) -> None:
    """Run shots and hold them to their expect: and their goldens."""
    from shotkit.check.formats import FORMATS  # start-up: loads the engine

    if fmt not in FORMATS:
        raise UsageError(f"--format: expected one of {', '.join(FORMATS)}, got '{fmt}'")
    if golden is not None:
        check_name_lengths(golden, "--golden")
    check_name_lengths(out, "--out")
    if junit is not None:
        check_name_lengths(junit, "--junit")
        refuse_non_regular(junit, "--junit")  # a FIFO or device is not replaced
    if camera is not None and (len(paths) != 1 or not paths[0].is_file()):
        raise UsageError("--camera: give one shot file")
    shots, plans, sequences = _load_all(paths, camera)

    def golden_dir(shot: LoadedShot) -> Path:
        return golden if golden is not None else shot.path.parent / "goldens"

    _check_targets(shots, out, golden_dir, update=update, html=html, junit=junit)
    _check_sequence_names(shots, sequences)
    with common.engine(jobs, scheduler) as engine:
        verdicts = _run_all(shots, plans, out, golden_dir, engine, update, not no_plots)
    verdicts += _run_sequences(sequences, out, golden, update, not no_plots)
    _write_results(verdicts, out, fmt, html=html, junit=junit)
    if not all(v.passed for v in verdicts):
        raise typer.Exit(1)


def _load_all(
    paths: list[Path], camera: Path | None = None
) -> tuple[list[LoadedShot], list[Plan], list[LoadedSequence]]:
    """The shots of ``paths``, each loaded and compiled once (the runs take these plans),
    and the sequence files among them, loaded: every bad one reported at once (exit 2),
    and no two shots of the same name. ``camera``: the camera file a shot measures
    (``--camera``, one shot)."""
    from shotkit.api import compile_shot, load_shot  # start-up: loads the engine
    from shotkit.check.run import find_shots  # start-up: loads the engine
    from shotkit.sequence.run import sequence_shots  # start-up: loads the engine
    from shotkit.shotfile.load_sequence import (  # start-up: loads pydantic
        is_sequence_file,
        load_sequence,
    )

    shots: list[LoadedShot] = []
    plans: list[Plan] = []
    sequences: list[LoadedSequence] = []
    problems: list[str] = []
    found = find_shots(paths)
    if found.skipped_scenes:
        n = len(found.skipped_scenes)
        listed = ", ".join(str(p) for p in found.skipped_scenes)
        print(
            f"skipped {n} scene file{'s' if n != 1 else ''} (not shots): {listed}", file=sys.stderr
        )
    for f in found.files:  # every shot is loaded and compiled first: all bad input at once
        with _bad_input_to(problems):
            if is_sequence_file(f):
                if camera is not None:
                    raise UsageError(f"{f}: --camera measures a shot file, not a sequence")
                seq = load_sequence(f)
                sequence_shots(seq)  # its shots compile (each located at its entry)
                sequences.append(seq)
                continue
            loaded = load_shot(f, camera=camera)
            plan = compile_shot(loaded)
            shots.append(loaded)
            plans.append(plan)
    _stop_on(problems)
    names = [s.name for s in shots]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise UsageError(f"two shots are named {dup[0]}: give each its own name")
    return shots, plans, sequences


def _check_sequence_names(shots: list[LoadedShot], sequences: list[LoadedSequence]) -> None:
    """A sequence's folder is ``OUT/<sequence>``: its name may be no shot's, nor
    another sequence's."""
    names = [s.name for s in shots] + [q.name for q in sequences]
    for q in sequences:
        if names.count(q.name) > 1:
            raise UsageError(
                f"{q.path}: the sequence '{q.name}' has the name of another shot or"
                " sequence of this check: give each its own name"
            )


def _run_sequences(
    sequences: list[LoadedSequence], out: Path, golden: Path | None, update: bool, plots: bool
) -> list[ShotVerdict]:
    """Check every sequence (one after the other; its shots inside it)."""
    from shotkit.check.sequence import check_sequence  # start-up: loads the engine

    verdicts: list[ShotVerdict] = []
    for i, seq in enumerate(sequences):
        print(f"[sequence {i + 1}/{len(sequences)}] {seq.path}", file=sys.stderr)
        verdicts += check_sequence(seq, out, golden, update=update, plots=plots)
    return verdicts


def _check_targets(
    shots: list[LoadedShot],
    out: Path,
    golden_dir: Callable[[LoadedShot], Path],
    *,
    update: bool,
    html: bool,
    junit: Path | None,
) -> None:
    """Before any shot runs: names that are the suite's own files, goldens that are
    corrupt (or, with ``--update``, files a golden must not replace), the suite file,
    the report and the JUnit file may be written."""
    from shotkit.check.formats import check_junit_target  # start-up: loads the engine
    from shotkit.check.run import (  # start-up: loads the engine
        check_suite_target,
        golden_before,
        name_clashes,
        suite_files,
    )

    problems = name_clashes(shots, out, suite_files(out, report=html, junit=junit))
    for shot in shots:
        with _bad_input_to(problems):
            golden_before(golden_dir(shot), shot.name, update=update)
    _stop_on(problems)
    check_suite_target(out)
    if html:
        from shotkit.report.write import check_report_target  # start-up: loads the engine

        check_report_target(out / "report.html")
    if junit is not None:
        check_junit_target(junit)


def _run_all(
    shots: list[LoadedShot],
    plans: list[Plan],
    out: Path,
    golden_dir: Callable[[LoadedShot], Path],
    engine: Engine | None,
    update: bool,
    plots: bool,
) -> list[ShotVerdict]:
    """Check every shot: on ``engine`` when there is one and several shots (a line as
    each lands), else one after the other (a line as each starts)."""
    from shotkit.check.run import check_shot, check_shots  # start-up: loads the engine

    if engine is not None and len(shots) > 1:
        landed = [0]

        def done(i: int, verdict: ShotVerdict) -> None:
            landed[0] += 1
            state = "passed" if verdict.passed else "FAILED"
            print(
                f"[{landed[0]}/{len(shots)}] {shots[i].path}: {state}", file=sys.stderr, flush=True
            )

        print(f"{len(shots)} shots on {engine.name}", file=sys.stderr, flush=True)
        return check_shots(
            shots, out, golden_dir, engine, update=update, on_done=done, plans=plans, plots=plots
        )
    verdicts = []
    for i, shot in enumerate(shots):
        print(f"[{i + 1}/{len(shots)}] {shot.path}", file=sys.stderr)
        verdicts.append(
            check_shot(
                shot, out / shot.name, golden_dir(shot), update=update, plan=plans[i], plots=plots
            )
        )
    return verdicts


def _write_results(
    verdicts: list[ShotVerdict], out: Path, fmt: str, *, html: bool, junit: Path | None
) -> None:
    """The suite file, the HTML report, the verdicts on stdout in ``fmt``, the JUnit file."""
    from shotkit.check.formats import check_junit_target, render  # start-up: loads the engine
    from shotkit.check.formats import junit as junit_xml  # start-up: loads the engine
    from shotkit.check.run import write_suite  # start-up: loads the engine

    write_suite(out, verdicts)
    if html:
        from shotkit.report import build_report  # start-up: loads the engine

        page = build_report([out], out / "report.html")
        print(f"report: {page}", file=sys.stderr)
    sys.stdout.write(render(verdicts, fmt))
    if junit is not None:
        from shotkit.atomicfile import write_texts  # start-up: --help loads no atomicfile

        check_junit_target(junit)  # again: it may have appeared while the shots ran
        try:
            write_texts([(junit, junit_xml(verdicts))])
        except OSError as exc:
            raise OutputError(f"--junit {junit}: cannot write it: {_reason(exc)}") from None
