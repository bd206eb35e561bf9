"""load_sequence(path) -> LoadedSequence: read a sequence file, load and cross-check its shots.

Every problem is reported in one pass, each one located line. A problem of the sequence
file itself reads ``seq.yaml:line:col: field.path: message``; one found in a shot (or
scene) file the sequence names is prefixed with the place that names it, so that it is
clear which entry brought it in::

    seq.yaml:12:7: shots[1].candidates[0]: ots.yaml:5:13: task[0].point: unknown object 'carol'; ...
    seq.yaml:9:11: shots[0].shot: master.yaml:4:13: timing.duration: the shot runs to 3 s ...

The file's own validation problems (types, unknown keys, missing ones) come first and
alone, as :func:`shotkit.shotfile.load.load_shot` reports a shot's; then all the others
together: the timeline's (:meth:`SequenceSpec.problems`), the frames', and those of the
shots and the scene.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from shotkit.errors import SpecError
from shotkit.limits import Limits
from shotkit.shotfile.common import AnchorRef, Loc
from shotkit.shotfile.load import LoadedShot, Located, in_file_order, load_scene, load_shot
from shotkit.shotfile.scene import ObjectSpec, SceneSpec
from shotkit.shotfile.sequence import (
    TIME_TOLERANCE,
    SequenceEntry,
    SequenceSpec,
    is_sequence_data,
    usable_stem,
)
from shotkit.shotfile.validation import validate
from shotkit.shotfile.yamlio import load_yaml, path_exists, path_is_file

__all__ = [
    "FileKind",
    "LoadedEntry",
    "LoadedSequence",
    "document_kind",
    "file_kind",
    "is_sequence_file",
    "load_sequence",
]

#: What a YAML file of shotkit's holds.
FileKind = Literal["shot", "scene", "sequence"]


@dataclass(frozen=True)
class LoadedEntry:
    """One entry of a loaded sequence.

    Attributes
    ----------
    index : int
        Its place in the file's ``shots`` list.
    spec : SequenceEntry
    shots : tuple of LoadedShot
        One per shot file of ``spec.paths``, in that order (the ``shot``, or each
        candidate); an entry's shot files may be those of another entry (the same
        :class:`LoadedShot`).
    span : tuple of float
        The scene times (s) over which its shot is shown (:meth:`SequenceSpec.span`).
    """

    index: int
    spec: SequenceEntry
    shots: tuple[LoadedShot, ...]
    span: tuple[float, float]

    @property
    def name(self) -> str:
        return self.spec.name


@dataclass(frozen=True)
class LoadedSequence:
    """The output of a sequence's load phase.

    Attributes
    ----------
    path : Path
        The sequence file.
    spec : SequenceSpec
    src : Located
        Where things are in the file, for later messages (``src.problem(loc, text)``).
    scene : SceneSpec
        The scene every shot uses (its glTF objects included).
    scene_path : Path
        That scene file, resolved (absolute, symbolic links followed).
    fps : float
        The edit's frame rate: the file's ``fps``, or the shots' common rate.
    entries : tuple of LoadedEntry
        One per entry of ``spec.shots``, in file order.
    """

    path: Path
    spec: SequenceSpec
    src: Located
    scene: SceneSpec
    scene_path: Path
    fps: float
    entries: tuple[LoadedEntry, ...]

    @property
    def name(self) -> str:
        return self.spec.name or self.path.stem


def document_kind(data: object) -> FileKind:
    """What a parsed YAML document is: ``kind: sequence`` a sequence, a mapping with a
    top-level ``objects`` or ``gltf`` key and no ``camera`` a scene, anything else a
    shot (whose loader then says what is wrong with it). ``validate`` and ``check``
    tell files apart by this one rule."""
    if is_sequence_data(data):
        return "sequence"
    if isinstance(data, dict) and ("objects" in data or "gltf" in data) and "camera" not in data:
        return "scene"
    return "shot"


def file_kind(path: str | Path, limits: Limits | None = None) -> FileKind:
    """:func:`document_kind` of the file ``path``; a file that cannot be read or parsed
    is a shot (the shot loader then says why)."""
    limits = limits or Limits()
    try:
        doc = load_yaml(Path(path), max_bytes=limits.max_yaml_bytes)
    except SpecError:
        return "shot"
    return document_kind(doc.data)


def is_sequence_file(path: str | Path, limits: Limits | None = None) -> bool:
    """Whether ``path`` is a sequence file (a YAML mapping with ``kind: sequence``).

    A file that cannot be read or parsed is not one (the shot loader then says why).
    """
    return file_kind(path, limits) == "sequence"


@dataclass(frozen=True)
class _Reference:
    """The reference scene and frame rate the shots are held to, and who set them."""

    scene: Path | None
    scene_spec: SceneSpec | None
    scene_text: str
    fps: float | None
    fps_text: str


def load_sequence(path: str | Path, limits: Limits | None = None) -> LoadedSequence:
    """Load phase of a sequence: parse and validate the file, load every shot it names
    (:func:`~shotkit.shotfile.load.load_shot`) and check them together.

    Parameters
    ----------
    path
        The sequence file; its shot and scene files are relative to its folder.
    limits
        Bounds on file sizes, control steps and frames, applied to each file.

    Returns
    -------
    LoadedSequence

    Raises
    ------
    SpecError
        With every problem found, each a located one-line message, in file order.
    """
    path = Path(path)
    limits = limits or Limits()
    doc = load_yaml(path, max_bytes=limits.max_yaml_bytes)
    src = Located(doc)
    spec = validate(SequenceSpec, doc)
    problems = [src.problem(loc, message) for loc, message in spec.problems()]
    if spec.name is None and not usable_stem(path.stem):
        problems.append(
            src.problem(
                (),
                f"the file name {path.name!r} gives no usable sequence name: add 'name:'"
                " (letters, digits, '_', '-' and '.', not starting with '.')",
            )
        )
    base = path.parent
    ref, found = _sequence_scene(spec, src, base, limits)
    problems += found
    loaded, found = _load_shots(spec, src, base, limits)
    problems += found
    ref = _reference(spec, ref, loaded)
    for i, entry in enumerate(spec.shots):
        for j, shot in enumerate(loaded[i]):
            if shot is not None:
                at = _prefix(src, ("shots", i, *entry.path_loc(j)))
                problems += [at + line for line in _shot_problems(spec, i, shot, ref)]
    if ref.fps is not None:
        problems += [src.problem(loc, message) for loc, message in spec.frame_problems(ref.fps)]
    scene = ref.scene_spec
    if spec.line_of_action is not None and scene is not None:
        problems += _line_problems(spec.line_of_action, scene, src)
    if problems:
        raise SpecError(in_file_order(problems))
    assert scene is not None and ref.scene is not None and ref.fps is not None
    entries = tuple(
        LoadedEntry(i, entry, tuple(s for s in loaded[i] if s is not None), spec.span(i))
        for i, entry in enumerate(spec.shots)
    )
    return LoadedSequence(path, spec, src, scene, ref.scene, ref.fps, entries)


def _sequence_scene(
    spec: SequenceSpec, src: Located, base: Path, limits: Limits
) -> tuple[_Reference, list[str]]:
    """The sequence's own ``scene:`` (loaded, to check the line of action against), and
    its problems."""
    none = _Reference(None, None, "", spec.fps, "the sequence's fps")
    if spec.scene is None:
        return none, []
    scene_path = base / spec.scene
    at: Loc = ("scene",)
    if path_exists(scene_path) and not path_is_file(scene_path):
        return none, [src.problem(at, f"scene is not a regular file: {spec.scene}")]
    if not path_is_file(scene_path):
        return none, [src.problem(at, f"scene file not found: {spec.scene}")]
    try:
        scene = load_scene(scene_path, limits)[0]
    except SpecError as exc:
        return none, [_prefix(src, at) + line for line in exc.problems]
    text = f"the sequence's scene '{spec.scene}' ({scene_path.resolve()})"
    return _Reference(scene_path.resolve(), scene, text, spec.fps, "the sequence's fps"), []


def _load_shots(
    spec: SequenceSpec, src: Located, base: Path, limits: Limits
) -> tuple[list[list[LoadedShot | None]], list[str]]:
    """Every shot file of every entry (None where it does not load), and the problems of
    those that do not, each prefixed with where the sequence names it.

    A file named by several entries is loaded once (and its problems told at each)."""
    cache: dict[Path, LoadedShot | list[str]] = {}
    loaded: list[list[LoadedShot | None]] = []
    problems: list[str] = []
    for i, entry in enumerate(spec.shots):
        row: list[LoadedShot | None] = []
        for j, name in enumerate(entry.paths):
            at: Loc = ("shots", i, *entry.path_loc(j))
            file = base / name
            key = file.resolve() if path_exists(file) else file
            if key not in cache:
                cache[key] = _load_one(file, name, limits)
            got = cache[key]
            if isinstance(got, LoadedShot):
                row.append(got)
                continue
            row.append(None)
            problems += [_prefix(src, at) + line for line in got]
        loaded.append(row)
    return loaded, problems


def _load_one(file: Path, name: str, limits: Limits) -> LoadedShot | list[str]:
    """The loaded shot, or its problems: the shot file's located lines, or one message
    about the reference itself (a missing file)."""
    if path_exists(file) and not path_is_file(file):
        return [f"not a regular file: {name}"]
    if not path_is_file(file):
        return [f"shot file not found: {name}"]
    try:
        return load_shot(file, limits)
    except SpecError as exc:
        if is_sequence_file(file, limits):
            return [f"'{name}' is a sequence file: an entry names shot files, not sequences"]
        return list(exc.problems)


def _prefix(src: Located, loc: Loc) -> str:
    """``seq.yaml:line:col: field.path: ``, put before a line found through ``loc``."""
    return src.problem(loc, "")


def _reference(
    spec: SequenceSpec, own: _Reference, loaded: list[list[LoadedShot | None]]
) -> _Reference:
    """The scene and frame rate the shots are held to: the sequence's, else the first
    loaded shot's (with a scene file)."""
    scene, scene_spec, scene_text = own.scene, own.scene_spec, own.scene_text
    fps, fps_text = own.fps, own.fps_text
    for i, row in enumerate(loaded):
        for j, shot in enumerate(row):
            if shot is None:
                continue
            where = f"'{spec.shots[i].paths[j]}' (shots[{i}])"
            if fps is None:
                fps, fps_text = shot.spec.timing.fps, f"the fps of {where}"
            if scene is None and spec.scene is None and shot.scene_path is not None:
                scene, scene_spec = shot.scene_path.resolve(), shot.scene
                scene_text = f"the scene of {where}, '{shot.spec.scene}' ({scene})"
    return _Reference(scene, scene_spec, scene_text, fps, fps_text)


def _shot_problems(spec: SequenceSpec, i: int, shot: LoadedShot, ref: _Reference) -> list[str]:
    """What one loaded shot of entry ``i`` gets wrong in the sequence: its scene, its
    frame rate, its duration, an early stop. Each a line located in the shot file."""
    src = shot.shot_src
    out: list[str] = []
    if shot.scene_path is None:
        out.append(
            src.problem(
                ("scene",),
                "the scene is inline: the shots of a sequence share one scene file (give"
                " scene: a path)",
            )
        )
    elif ref.scene is not None and shot.scene_path.resolve() != ref.scene:
        out.append(
            src.problem(
                ("scene",),
                f"the scene '{shot.spec.scene}' ({shot.scene_path.resolve()}) is not"
                f" {ref.scene_text}: the shots of a sequence share one scene",
            )
        )
    fps = shot.spec.timing.fps
    if ref.fps is not None and abs(fps - ref.fps) > TIME_TOLERANCE * ref.fps:
        out.append(
            src.problem(("timing", "fps"), f"the shot's fps is {fps:g}, {ref.fps_text} {ref.fps:g}")
        )
    end = spec.span(i)[1]
    duration = shot.spec.timing.duration
    if duration < end - TIME_TOLERANCE:
        entry = spec.shots[i]
        extra = (
            f" (at[1] {entry.at[1]:g} s and half the transition after it)"
            if (end > entry.at[1])
            else ""
        )
        out.append(
            src.problem(
                ("timing", "duration"),
                f"the shot runs to {duration:g} s of the scene, but '{entry.name}' shows it up"
                f" to {end:g} s{extra}: give a timing.duration of at least {end:g} s",
            )
        )
    if shot.spec.stop.error_below is not None:
        out.append(
            src.problem(
                ("stop", "error_below"),
                "a shot of a sequence runs to the end of what it shows: error_below would"
                " stop it early, once converged (leave it out)",
            )
        )
    return out


def _line_problems(line: Sequence[AnchorRef], scene: SceneSpec, src: Located) -> list[str]:
    """Points of ``line_of_action`` that are not in the scene."""
    objs: dict[str, ObjectSpec] = {o.name: o for o in scene.objects}
    out: list[str] = []
    for k, ref in enumerate(line):
        if ref.object not in objs:
            known = ", ".join(sorted(objs))
            out.append(
                src.problem(
                    ("line_of_action", k),
                    f"unknown object '{ref.object}'; scene objects: {known}",
                )
            )
        elif ref.anchor is not None and ref.anchor not in objs[ref.object].anchors:
            anchors = ", ".join(sorted(objs[ref.object].anchors)) or "none"
            out.append(
                src.problem(
                    ("line_of_action", k),
                    f"object '{ref.object}' has no anchor '{ref.anchor}' (anchors: {anchors})",
                )
            )
    return out
