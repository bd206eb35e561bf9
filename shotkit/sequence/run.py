"""``run_sequence``: a sequence file's shots run, scored, chosen, cut together, written.

The phases, each a function with a typed output:

1. :func:`sequence_shots` -- every shot file the sequence names, once (a shot listed by
   several entries runs once), compiled;
2. :func:`run_sequence_shots` -- each run as ``shotkit render`` runs it, into
   ``shots/<shot>/`` of the sequence's folder (on an engine of ``--jobs`` / Dask when
   there are enough of them), every frame written, the task objects' visibility
   measured;
3. :func:`shotkit.sequence.choose.choose` -- per entry the best candidate by score
   (``edit/score.py``), with the continuity of the cut into it from the entry before;
4. the servoed transitions (``sequence/transition.py``): the camera of the outgoing
   shot continued into the incoming shot's task;
5. :mod:`shotkit.sequence.write` -- the edit: ``sequence.json``, ``edit.otio``,
   ``edit.edl``, the cut ``video.mp4``, ``edit.glb`` / ``edit.usda``.

All in one atomic output folder (``outdir.output_folder``): a failure leaves nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shotkit.api import (
    RunOptions,
    compile_shot,
    run_shot,
    run_shots,
    shot_inputs,
    shots_in_parallel,
)
from shotkit.compile.plan import Plan
from shotkit.errors import SpecError
from shotkit.outdir import output_folder, write_marker
from shotkit.parallel.base import Engine
from shotkit.sequence.choose import choose, continuity_results, framed_objects
from shotkit.sequence.transition import transition_problems, transition_runs
from shotkit.sequence.write import require_outputs, write_edit
from shotkit.shotfile.load import LoadedShot
from shotkit.shotfile.load_sequence import LoadedSequence
from shotkit.trajectory import Trajectory

__all__ = [
    "SHOTS_DIR",
    "SequenceOptions",
    "SequenceShot",
    "run_sequence",
    "run_sequence_shots",
    "sequence_shots",
]

#: The folder of the shots' own outputs inside a sequence's folder.
SHOTS_DIR = "shots"


@dataclass(frozen=True)
class SequenceOptions:
    """How ``run_sequence`` runs.

    Attributes
    ----------
    out : Path or None
        The sequence's output folder (default ``out/<sequence>``).
    force : bool
        Replace an existing folder even if shotkit did not write it.
    size : (width, height) or None
        Frame size of every shot (default: each shot's own).
    """

    out: Path | None = None
    force: bool = False
    size: tuple[int, int] | None = None


@dataclass(frozen=True)
class SequenceShot:
    """One shot file of a sequence, run once however many entries name it.

    Attributes
    ----------
    loaded : LoadedShot
    plan : Plan
    folder : str
        Its output folder, relative to the sequence's (``shots/<name>``).
    """

    loaded: LoadedShot
    plan: Plan
    folder: str

    @property
    def name(self) -> str:
        return self.loaded.name


def sequence_shots(seq: LoadedSequence) -> list[SequenceShot]:
    """Every shot file of ``seq`` once, in the order they are first named, compiled.

    Raises
    ------
    SpecError
        A shot does not compile, or two shot files have the same name (their folders
        would clash), each located at the entry naming it.
    """
    shots: list[SequenceShot] = []
    seen: dict[Path, int] = {}
    problems: list[str] = []
    for entry in seq.entries:
        for j, loaded in enumerate(entry.shots):
            key = loaded.path.resolve()
            if key in seen:
                continue
            at = seq.src.problem(("shots", entry.index, *entry.spec.path_loc(j)), "")
            clash = next((s for s in shots if s.name == loaded.name), None)
            if clash is not None:
                problems.append(
                    f"{at}{loaded.path}: the shot name '{loaded.name}' is also"
                    f" {clash.loaded.path}'s: each shot of a sequence writes shots/<name>/"
                )
                continue
            try:
                plan = compile_shot(loaded)
            except SpecError as exc:
                problems += [at + line for line in exc.lines()]
                continue
            seen[key] = len(shots)
            shots.append(SequenceShot(loaded, plan, f"{SHOTS_DIR}/{loaded.name}"))
    if problems:
        raise SpecError(problems)
    return shots


def shot_options(shot: SequenceShot, folder: Path, options: SequenceOptions) -> RunOptions:
    """A shot's run in a sequence: ``render``'s, with every frame written (the cut video
    reads them) and the visibility of the objects its task frames measured (the score's
    visibility term reads it)."""
    return RunOptions(
        out=folder / shot.folder,
        size=options.size,
        frames=True,
        frames_every=1,
        gate_visibility=framed_objects(shot.plan),
    )


def run_sequence_shots(
    shots: list[SequenceShot],
    folder: Path,
    options: SequenceOptions,
    engine: Engine | None = None,
    on_done: Callable[[int, Path, dict[str, Any]], None] | None = None,
) -> dict[str, Trajectory]:
    """Run every shot into ``folder / shot.folder``; their measured Trajectories by name.

    On ``engine`` (whole shots as tasks) when :func:`shotkit.api.shots_in_parallel` says
    so, else one after the other here (their frames in chunks on ``engine``).
    """
    runs = [(s.loaded, s.plan, shot_options(s, folder, options)) for s in shots]
    if engine is not None and shots_in_parallel(len(runs), engine):
        run_shots(runs, engine, on_done)
    else:
        for i, (loaded, plan, opts) in enumerate(runs):
            out, summary = run_shot(loaded, opts, plan=plan, engine=engine)
            if on_done is not None:
                on_done(i, out, summary)
    return {s.name: Trajectory.load(folder / s.folder / "trajectory.npz") for s in shots}


def sequence_inputs(seq: LoadedSequence, shots: list[SequenceShot]) -> list[Path]:
    """Every file the sequence reads: itself, and each shot's inputs."""
    paths = [seq.path, seq.scene_path]
    for s in shots:
        paths += shot_inputs(s.loaded)
    return list(dict.fromkeys(paths))


def run_sequence(
    seq: LoadedSequence,
    options: SequenceOptions = SequenceOptions(),
    engine: Engine | None = None,
    on_done: Callable[[int, Path, dict[str, Any]], None] | None = None,
) -> tuple[Path, dict[str, Any]]:
    """Run ``seq`` into its output folder; the folder and what ``sequence.json`` holds.

    Parameters
    ----------
    seq : LoadedSequence
    options : SequenceOptions
    engine : Engine, optional
        Where the shots (or their frames) run.
    on_done : callable, optional
        ``on_done(index, folder, summary)`` as each shot of :func:`sequence_shots` lands.

    Raises
    ------
    SpecError
        A shot does not compile, or a transition joins shots that cannot be joined
        (located at its entry).
    UsageError
        An output's optional library is missing (before any work).
    """
    shots = sequence_shots(seq)
    by_name = {s.name: s for s in shots}
    joins = transition_problems(seq, by_name)
    if joins:
        raise SpecError(joins)
    require_outputs(seq.spec.output, seq.fps)
    final = options.out if options.out is not None else Path("out") / seq.name
    inputs = sequence_inputs(seq, shots)
    with output_folder(final, seq.name, force=options.force, inputs=inputs) as tmp:
        trajs = run_sequence_shots(shots, tmp, options, engine, on_done)
        picks = choose(seq, trajs, {n: s.plan for n, s in by_name.items()})
        shown, figures = transition_runs(seq, picks, by_name, trajs, tmp, options.size)
        verdicts = continuity_results(seq, picks, shown, shots[0].plan.world)
        summary = write_edit(seq, picks, shown, verdicts, by_name, tmp, {"transitions": figures})
        write_marker(tmp, seq.name)
    return final, summary
