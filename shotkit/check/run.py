"""Run shots and hold them to their expectations and goldens (``shotkit check``)."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shotkit.api import compile_shot, shot_inputs, simulate
from shotkit.atomicfile import write_texts
from shotkit.check.artifacts import diff_plot, failures_plot, worst_frames
from shotkit.check.expectations import CheckResult, evaluate, visibility_targets
from shotkit.check.golden import (
    Golden,
    check_golden_target,
    compare,
    figures,
    golden_texts,
    read_golden,
    sampled_path,
    write_golden,
)
from shotkit.errors import GoldenError, OutputError, SolveError, UsageError
from shotkit.geometry.lens import fov_deg
from shotkit.measure import measure
from shotkit.outdir import TaskFolders, _reason, output_folder, write_marker
from shotkit.parallel import Task, run_tasks
from shotkit.scene.regions import Region
from shotkit.shotfile.expect import ExpectSpec, GoldenTolerance
from shotkit.shotfile.load import LoadedShot
from shotkit.shotfile.load_sequence import file_kind
from shotkit.sinks import RenderJob, shot_summary, write_outputs
from shotkit.sinks.output_plan import check_outputs, measure_options

if TYPE_CHECKING:
    from shotkit.compile.plan import Plan
    from shotkit.parallel import Engine
    from shotkit.sinks.output_plan import OutputPlan

#: Written into ``check.json`` and ``check-suite.json``: a file shotkit check wrote.
GENERATOR = "shotkit check"


@dataclass(frozen=True)
class ShotVerdict:
    """The checks of one shot.

    Attributes
    ----------
    shot : str
        Its name.
    file : Path
        The shot file.
    out : Path or None
        Where its run was written.
    checks : list of CheckResult
    lines : dict
        Shot-file line of each check's location (for annotations), by check name.
    updated : bool or None
        With ``--update``: whether its golden changed (None without).
    artifacts : list of str
        Files (relative to ``out``) showing why a check failed.
    """

    shot: str
    file: Path
    out: Path | None
    checks: list[CheckResult]
    lines: dict[str, int] = field(default_factory=dict)
    updated: bool | None = None
    artifacts: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def as_dict(self) -> dict[str, Any]:
        return {
            "shot": self.shot,
            "file": str(self.file),
            "passed": self.passed,
            "checks": [c.as_dict() | {"line": self.lines.get(c.name)} for c in self.checks],
            "golden_updated": self.updated,
            "artifacts": self.artifacts,
            "generator": GENERATOR,
        }


@dataclass(frozen=True)
class FoundShots:
    """The files ``check`` runs, and the scene files it passed over in folders.

    Attributes
    ----------
    files : list of Path
        Shot and sequence files, in the order given (a folder's sorted), each once.
    skipped_scenes : list of Path
        Scene files found in a folder (``document_kind``: what ``validate`` calls a
        scene); a scene file named on its own is not skipped (its loader says why it
        is no shot).
    """

    files: list[Path]
    skipped_scenes: list[Path]


def find_shots(paths: Sequence[Path]) -> FoundShots:
    """The shot files named by ``paths``: files as given, folders by their ``*.yaml``
    shot and sequence files (scene files are skipped and counted).

    Raises
    ------
    UsageError
        A path does not exist, or a folder holds no ``.yaml`` file.
    """
    out: list[Path] = []
    scenes: list[Path] = []
    for p in paths:
        if p.is_dir():
            found = sorted(q for q in p.glob("*.yaml") if q.is_file())
            if not found:
                raise UsageError(f"{p}: no shot files (*.yaml) in this folder")
            for q in found:
                (scenes if file_kind(q) == "scene" else out).append(q)
        elif p.is_file():
            out.append(p)
        else:
            raise UsageError(f"{p}: no such file or folder")
    return FoundShots(list(dict.fromkeys(out)), list(dict.fromkeys(scenes)))


def _line(shot: LoadedShot, loc: tuple[Any, ...]) -> int:
    doc = shot.shot_src.doc
    if not loc or not doc.positions or not isinstance(doc.data, dict) or loc[0] not in doc.data:
        return 1
    try:
        line, _ = shot.shot_src.doc.locate(loc)
    except Exception:  # a default (no such key in the file): the file's first line
        return 1
    return int(line)


@dataclass(frozen=True)
class CheckRun:
    """One shot's check once loaded and compiled: all a worker needs (it pickles)."""

    plan: Plan
    expect: ExpectSpec | None
    outputs: OutputPlan
    source: str
    golden: Golden | None
    golden_dir: str
    update: bool


@dataclass(frozen=True)
class CheckOutcome:
    """What a check task sends back: its checks (without shot-file lines), the
    artifacts it wrote, and with ``update`` the golden texts to write here."""

    checks: list[CheckResult]
    artifacts: list[str]
    golden_texts: tuple[str, str] | None
    solved: bool = True


def prepare_check(
    shot: LoadedShot,
    golden_dir: Path,
    *,
    update: bool = False,
    plan: Plan | None = None,
    plots: bool = True,
    also: Sequence[str] = (),
) -> CheckRun:
    """The :class:`CheckRun` of ``shot`` (its golden read here, from ``golden_dir``);
    ``plan``: ``compile_shot(shot)`` when the caller already has it (not compiled again:
    an automatic guide's search is seconds of a shot's compile); ``plots``: False to
    write no ``plots/`` (``check --no-plots``); ``also``: objects whose visibility is
    measured besides (a sequence's shot: the objects its score counts)."""
    if plan is None:
        plan = compile_shot(shot)
    # what the checks need, and what `render` measures of this shot: a check's folder
    # holds the render's outputs but the frames
    # (with the default gates on, a cinematic shot's task targets too)
    gates: list[str | Region] = [*visibility_targets(shot.spec.expect, plan), *also]
    return CheckRun(
        plan=plan,
        expect=shot.spec.expect,
        outputs=check_outputs(shot.spec, plan, gates, plots=plots),
        source=str(Path(shot.path).absolute()),  # export OUT reads it from any folder
        golden=golden_before(golden_dir, plan.name, update=update),
        golden_dir=str(golden_dir),
        update=update,
    )


def golden_before(golden_dir: Path, name: str, *, update: bool = False) -> Golden | None:
    """The golden of shot ``name`` as it is before the run. With ``update`` a corrupt one
    is None (it is replaced: re-blessed), and a file the golden must not replace is
    refused here, before the run.

    Raises
    ------
    GoldenError
        Without ``update``: a corrupt golden (one located line).
    OutputError
        With ``update``: a file of a golden's name that is not a golden of this shot.
    """
    if not update:
        return read_golden(golden_dir, name)
    check_golden_target(golden_dir, name)
    try:
        return read_golden(golden_dir, name)
    except GoldenError:
        return None


def check_task(run: CheckRun, folder: Path) -> CheckOutcome:
    """Simulate, measure, write the sinks of ``render`` but the frames (plots,
    ``trajectory.npz`` and ``.csv``, the rendered camera, the summary) and check, into
    ``folder`` (no golden, ``check.json`` or marker: those are written by
    :func:`finish_check`, where the shot and its goldens are). The task of ``check --jobs``."""
    plan, expect = run.plan, run.expect
    tol = expect.golden if expect is not None else GoldenTolerance()
    try:
        traj = simulate(plan)
    except SolveError as exc:
        unsolved = CheckResult("solved", None, "solved", False, str(exc).splitlines()[0])
        return CheckOutcome([unsolved], [], None, solved=False)
    measured = measure(traj, plan, measure_options(run.outputs))
    job = RenderJob.of(measured, plan, run.outputs, run.source)
    done = write_outputs(job, folder)
    summary = shot_summary(done)
    mtraj = measured.trajectory
    checks = evaluate(expect, plan, mtraj, summary)
    path = sampled_path(mtraj, plan.fps, fov_deg(plan.camera.fy, plan.camera.height))
    figs = figures(summary)
    texts = None
    golden = run.golden
    if run.update:
        texts = golden_texts(plan.name, path, figs, tol)
    elif golden is None:
        checks.append(
            CheckResult(
                "golden",
                None,
                "a golden",
                False,
                f"no golden in {run.golden_dir}: bless this run with --update",
                ("expect", "golden"),
            )
        )
    else:
        checks.extend(compare(golden, path, figs, tol))
    artifacts: list[str] = []
    failed = [c for c in checks if not c.passed]
    if failed:
        sub = folder / "check"
        if diff_plot(
            sub / "diff.png", path, None if golden is None else golden.path, mtraj, plan.name
        ):
            artifacts.append("check/diff.png")
        if failures_plot(sub / "failures.png", failed, mtraj):
            artifacts.append("check/failures.png")
        for p in worst_frames(sub, failed, plan, mtraj):
            artifacts.append(f"check/{p.name}")
    return CheckOutcome(checks, artifacts, texts)


def finish_check(
    shot: LoadedShot, run: CheckRun, outcome: CheckOutcome, out: Path, golden_dir: Path, tmp: Path
) -> ShotVerdict:
    """Here, after the task: write the golden (``--update``), ``check.json`` and the
    marker into ``tmp``; the verdict."""
    name = run.plan.name
    checks = outcome.checks
    updated = None
    if outcome.golden_texts is not None:
        updated = write_golden(golden_dir, name, outcome.golden_texts)
    if not outcome.solved:
        verdict = ShotVerdict(name, shot.path, out, checks)
    else:
        verdict = ShotVerdict(
            name,
            shot.path,
            out,
            checks,
            {c.name: _line(shot, c.loc) for c in checks},
            updated,
            outcome.artifacts,
        )
    (tmp / "check.json").write_text(
        json.dumps(verdict.as_dict(), indent=1, sort_keys=True) + "\n", encoding="utf-8"
    )

    write_marker(tmp, name)
    return verdict


def check_shot(
    shot: LoadedShot,
    out: Path,
    golden_dir: Path,
    *,
    update: bool = False,
    progress: Callable[[str, int, int], None] | None = None,
    plan: Plan | None = None,
    plots: bool = True,
    also: Sequence[str] = (),
) -> ShotVerdict:
    """Run one shot into ``out`` and check it against its expectations and golden.

    Parameters
    ----------
    shot : LoadedShot
    out : Path
        Its output folder (replaced only if shotkit wrote it: ``shotkit.outdir``).
    golden_dir : Path
        Where its golden is (``<shot>.path.csv``, ``<shot>.metrics.json``).
    update : bool
        Bless this run: write its golden when it differs (the golden checks are then
        not made).
    progress : callable, optional
        Not used (kept for callers of the earlier signature).
    plan : Plan, optional
        ``compile_shot(shot)`` when the caller already has it (not compiled again).
    plots : bool
        False: no ``plots/`` in ``out`` (the checks are the same).
    also : sequence of str
        Objects whose visibility is measured besides (:func:`prepare_check`).
    """
    run = prepare_check(shot, golden_dir, update=update, plan=plan, plots=plots, also=also)
    with output_folder(out, run.plan.name, inputs=shot_inputs(shot)) as tmp:
        outcome = check_task(run, tmp)
        verdict = finish_check(shot, run, outcome, out, golden_dir, tmp)
    return verdict


def check_shots(
    shots: Sequence[LoadedShot],
    out: Path,
    golden_dir: Callable[[LoadedShot], Path],
    engine: Engine,
    *,
    update: bool = False,
    on_done: Callable[[int, ShotVerdict], None] | None = None,
    plans: Sequence[Plan] | None = None,
    plots: bool = True,
) -> list[ShotVerdict]:
    """:func:`check_shot` of every shot, as tasks of ``engine`` (``check --jobs``,
    ``--scheduler``); the verdicts in the shots' order, each folder atomic as in
    ``api.run_shots``. Goldens are read and written here, never in a worker.
    ``plans``: the shots' compiled plans when the caller already has them; ``plots``
    False: no ``plots/``."""
    if plans is not None and len(plans) != len(shots):
        raise ValueError(f"{len(plans)} plans for {len(shots)} shots")
    runs = [
        prepare_check(
            s,
            golden_dir(s),
            update=update,
            plan=None if plans is None else plans[i],
            plots=plots,
        )
        for i, s in enumerate(shots)
    ]
    verdicts: dict[int, ShotVerdict] = {}
    folders = TaskFolders(RuntimeError("cancelled"))
    opened = folders.opened

    def start(i: int) -> Task:
        cm = output_folder(out / shots[i].name, runs[i].plan.name, inputs=shot_inputs(shots[i]))
        tmp = cm.__enter__()
        opened[i] = (cm, tmp)
        return Task(f"shot {runs[i].plan.name} ({shots[i].path})", check_task, (runs[i],), tmp)

    def finish(i: int, outcome: CheckOutcome) -> None:
        cm, tmp = opened.pop(i)
        try:
            verdicts[i] = finish_check(
                shots[i], runs[i], outcome, out / shots[i].name, golden_dir(shots[i]), tmp
            )
        except BaseException:
            cm.__exit__(*sys.exc_info())
            raise
        cm.__exit__(None, None, None)
        if on_done is not None:
            on_done(i, verdicts[i])

    folders.run(lambda: run_tasks(engine, range(len(shots)), start, finish, folders.abort))
    return [verdicts[i] for i in range(len(shots))]


#: The file ``check`` writes at the top of ``--out`` beside the shots' folders.
SUITE_FILE = "check-suite.json"


def suite_files(out: Path, *, report: bool = True, junit: Path | None = None) -> list[str]:
    """The names ``check`` writes at the top of ``out`` (beside the shots' folders):
    ``check-suite.json``, ``report.html`` (with ``report``), and the ``--junit`` file
    when it is in ``out``."""
    names = [SUITE_FILE]
    if report:
        names.append("report.html")
    if junit is not None and junit.parent.resolve() == out.resolve():
        names.append(junit.name)
    return names


def name_clashes(shots: Sequence[LoadedShot], out: Path, names: Sequence[str]) -> list[str]:
    """One located line for each shot whose output folder ``out/<shot>`` would be one of
    the suite's own files ``names`` (compared without case: some disks ignore it)."""
    taken = {n.casefold(): n for n in names}
    problems = []
    for shot in shots:
        clash = taken.get(shot.name.casefold())
        if clash is None:
            continue
        why = (
            f"its folder would be {out / shot.name}, the suite's own {clash}: give the"
            " shot another name"
        )
        if shot.spec.name is not None:
            problems.append(shot.shot_src.problem(("name",), f"{shot.name!r}: {why}"))
        else:
            problems.append(
                shot.shot_src.problem(
                    (),
                    f"the file name {shot.path.name!r} gives the shot name {shot.name!r}:"
                    f" {why} (add 'name:')",
                )
            )
    return problems


def _written_by_check(text: str) -> bool:
    """Whether ``text`` is a suite file shotkit check wrote, whole or cut short."""
    try:
        data = json.loads(text)
    except (ValueError, RecursionError):
        return f'"generator": "{GENERATOR}"' in text
    return isinstance(data, dict) and data.get("generator") == GENERATOR


def check_suite_target(root: Path) -> None:
    """Refuse, before any shot runs, a ``check-suite.json`` in ``root`` that the suite
    must not replace: one shotkit check did not write (of any content: ``[]``, a
    string, bytes), a folder or a symbolic link. One cut short is replaced.

    Raises
    ------
    OutputError
    """
    target = root / SUITE_FILE
    if target.is_symlink():
        raise OutputError(f"{target}: is a symbolic link; not replacing it (give another --out)")
    if not target.exists():
        return
    if not target.is_file():
        raise OutputError(f"{target}: is not a file; not replacing it (give another --out)")
    try:
        ours = target.stat().st_size <= 64 * 2**20 and _written_by_check(
            target.read_bytes().decode("utf-8", errors="replace")
        )
    except OSError as exc:
        raise OutputError(f"{target}: cannot read it: {exc.strerror or exc}") from None
    if not ours:
        raise OutputError(
            f"{target}: exists and was not written by shotkit check; not replacing it"
            " (move it, or give another --out)"
        )


def write_suite(root: Path, verdicts: Sequence[ShotVerdict]) -> Path:
    """``<root>/check-suite.json``: the shots and their verdicts, written atomically
    (a temporary file in ``root``, fsync, rename).

    Raises
    ------
    OutputError
        The file is not one shotkit check wrote (:func:`check_suite_target`; never
        replaced), or ``root`` cannot be written (the message names it); nothing
        half-written is left.
    """
    target = root / SUITE_FILE
    check_suite_target(root)  # again: it may have appeared while the shots ran
    data = {
        "generator": GENERATOR,
        "passed": all(v.passed for v in verdicts),
        "shots": [
            {
                "shot": v.shot,
                "dir": v.out.name if v.out is not None else None,
                "passed": v.passed,
            }
            for v in verdicts
        ],
    }
    try:
        root.mkdir(parents=True, exist_ok=True)
        write_texts([(target, json.dumps(data, indent=1, sort_keys=True) + "\n")])
    except OSError as exc:
        raise OutputError(f"--out {root}: cannot write {SUITE_FILE}: {_reason(exc)}") from None
    return target
