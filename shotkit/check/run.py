"""Run shots and hold them to their expectations and goldens (``shotkit check``)."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shotkit.check.expectations import CheckResult, evaluate, visibility_targets
from shotkit.check.golden import (
    compare,
    figures,
    golden_texts,
    read_golden,
    sampled_path,
    write_golden,
)
from shotkit.errors import SolveError, UsageError
from shotkit.geometry.lens import fov_deg
from shotkit.shotfile.expect import GoldenTolerance
from shotkit.shotfile.load import LoadedShot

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


def find_shots(paths: Sequence[Path]) -> list[Path]:
    """The shot files named by ``paths``: files as given, folders by their ``*.yaml``.

    Raises
    ------
    UsageError
        A path does not exist, or a folder holds no ``.yaml`` file.
    """
    out: list[Path] = []
    for p in paths:
        if p.is_dir():
            found = sorted(q for q in p.glob("*.yaml") if q.is_file())
            if not found:
                raise UsageError(f"{p}: no shot files (*.yaml) in this folder")
            out.extend(found)
        elif p.is_file():
            out.append(p)
        else:
            raise UsageError(f"{p}: no such file or folder")
    return list(dict.fromkeys(out))


def _line(shot: LoadedShot, loc: tuple[Any, ...]) -> int:
    doc = shot.shot_src.doc
    if not loc or not doc.positions or not isinstance(doc.data, dict) or loc[0] not in doc.data:
        return 1
    try:
        line, _ = shot.shot_src.doc.locate(loc)
    except Exception:  # a default (no such key in the file): the file's first line
        return 1
    return int(line)


def check_shot(
    shot: LoadedShot,
    out: Path,
    golden_dir: Path,
    *,
    update: bool = False,
    progress: Callable[[str, int, int], None] | None = None,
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
    """
    from shotkit.api import compile_shot, shot_inputs, simulate
    from shotkit.check.artifacts import diff_plot, worst_frames
    from shotkit.measure import MeasureOptions, measure
    from shotkit.outdir import output_folder, write_marker
    from shotkit.sinks import RenderJob, shot_summary, write_outputs

    plan = compile_shot(shot)
    expect = shot.spec.expect
    tol = expect.golden if expect is not None else GoldenTolerance()
    with output_folder(out, plan.name, inputs=shot_inputs(shot)) as tmp:
        try:
            traj = simulate(
                plan, progress=None if progress is None else lambda d, t: progress("simulate", d, t)
            )
        except SolveError as exc:
            unsolved = ShotVerdict(
                plan.name,
                shot.path,
                out,
                [CheckResult("solved", None, "solved", False, str(exc).splitlines()[0])],
            )
            (tmp / "check.json").write_text(
                json.dumps(unsolved.as_dict(), indent=1, sort_keys=True) + "\n", encoding="utf-8"
            )
            write_marker(tmp, plan.name)
            return unsolved
        measured = measure(traj, plan, MeasureOptions(visibility=tuple(visibility_targets(expect))))
        job = RenderJob(
            trajectory=measured.trajectory,
            plan=plan,
            size=(plan.camera.width, plan.camera.height),
            outputs=("plots", "csv", "summary"),
            visibility_threshold=shot.spec.output.visibility_threshold,
            clearance_threshold=shot.spec.output.clearance_threshold,
            frame_times=measured.frame_times,
            visibility=measured.visibility,
            source=str(shot.path),
        )
        done = write_outputs(job, tmp)
        summary = shot_summary(done)
        mtraj = measured.trajectory
        checks = evaluate(expect, plan, mtraj, summary)
        path = sampled_path(mtraj, plan.fps, fov_deg(plan.camera.fy, plan.camera.height))
        figs = figures(summary)
        updated = None
        golden = read_golden(golden_dir, plan.name)
        if update:
            updated = write_golden(golden_dir, plan.name, golden_texts(plan.name, path, figs, tol))
        elif golden is None:
            checks.append(
                CheckResult(
                    "golden",
                    None,
                    "a golden",
                    False,
                    f"no golden in {golden_dir}: bless this run with --update",
                    ("expect", "golden"),
                )
            )
        else:
            checks.extend(compare(golden, path, figs, tol))
        artifacts: list[str] = []
        failed = [c for c in checks if not c.passed]
        if failed:
            folder = tmp / "check"
            diff_plot(
                folder / "diff.png", path, None if golden is None else golden.path, mtraj, plan.name
            )
            artifacts.append("check/diff.png")
            for p in worst_frames(folder, failed, plan, mtraj):
                artifacts.append(f"check/{p.name}")
        verdict = ShotVerdict(
            plan.name,
            shot.path,
            out,
            checks,
            {c.name: _line(shot, c.loc) for c in checks},
            updated,
            artifacts,
        )
        (tmp / "check.json").write_text(
            json.dumps(verdict.as_dict(), indent=1, sort_keys=True) + "\n", encoding="utf-8"
        )
        write_marker(tmp, plan.name)
    return verdict


def write_suite(root: Path, verdicts: Sequence[ShotVerdict]) -> Path | None:
    """``<root>/check-suite.json``: the shots and their verdicts (not written over a
    file shotkit check did not write; None then)."""
    target = root / "check-suite.json"
    if target.exists():
        try:
            if json.loads(target.read_text(encoding="utf-8")).get("generator") != GENERATOR:
                return None
        except (OSError, ValueError):
            return None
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
    root.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(target.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    tmp.replace(target)
    return target
