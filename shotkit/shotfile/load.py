"""load_shot(path) -> LoadedShot: read, validate and cross-check a shot and its scene.

All problems of a file are reported in one pass, each as ``file:line:col: field: message``;
a shot whose scene file is broken reports the scene's problems with the scene's file name.
Meshes named by the scene are read here (the only file reading before rendering).
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import TypeAdapter, ValidationError

from shotkit.errors import SpecError, UsageError
from shotkit.limits import Limits
from shotkit.shotfile.camera_moves import MOVES
from shotkit.shotfile.common import MAX_LENGTH, MIN_LENGTH, AnchorRef, Strict
from shotkit.shotfile.constraints import PredictOcclusionsSpec
from shotkit.shotfile.features import FEATURES
from shotkit.shotfile.gltf import GltfScene, read_gltf, referenced_files
from shotkit.shotfile.overrides import with_camera_path, with_output
from shotkit.shotfile.planning import DENSE_STEP, MIN_LAYERS, FollowPlanSpec
from shotkit.shotfile.profiles import ProfileConflict, resolve_control
from shotkit.shotfile.registry import Kinds
from shotkit.shotfile.scene import GltfSpec, MeshSpec, ObjectSpec, SceneSpec
from shotkit.shotfile.secondary import SECONDARY
from shotkit.shotfile.shot import CameraSpec, OutputSpec, ShotSpec, shot_model
from shotkit.shotfile.validation import validate
from shotkit.shotfile.yamlio import LoadedYaml, load_yaml, parse_yaml, path_exists, path_is_file

Loc = tuple[str | int, ...]

#: A file name stem usable as a shot name (and output folder): no hidden or dot names.
_STEM_RE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.\- ]*$")


@dataclass(frozen=True)
class Located:
    """A YAML document and the prefix of its locations (an inline scene lives in a shot)."""

    doc: LoadedYaml
    prefix: Loc = ()

    def where(self, loc: Loc) -> str:
        return self.doc.where(self.prefix + tuple(loc))

    def problem(self, loc: Loc, message: str) -> str:
        """``file:line:col: field.path: message`` (the path includes the prefix)."""
        full = self.prefix + tuple(loc)
        if not full:
            return f"{self.where(loc)}: {message}"
        return f"{self.where(loc)}: {_dotted(full)}: {message}"


def _dotted(loc: Sequence[str | int]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


@dataclass(frozen=True)
class LoadedShot:
    """The output of the load phase.

    Attributes
    ----------
    path : Path
        The shot file.
    spec : ShotSpec
    scene : SceneSpec
    scene_path : Path or None
        The scene file (None for an inline scene).
    shot_src, scene_src : Located
        Where things are in the files, for later (compile-time) error messages.
    meshes : dict[str, tuple[ndarray (n, 3), ndarray (m, 3)]]
        Vertices (scaled, object frame) and faces of mesh objects, by object name.
    n_move_tasks, n_user_secondary : int
        A ``move`` puts its features first in ``spec.task`` and its costs last in
        ``spec.secondary``; these counts map entries back to the file (``task_loc``).
    problems : tuple of str
        Reference problems still to report, only with ``keep_going=True``: the compiler
        adds its own and raises them all at once.
    broken : frozenset of Loc
        The entries (``("task", i)``, ``("secondary", i)``, ``("move",)``) those problems
        are about; the compiler leaves them out.
    control_sources : tuple of (str, str)
        Where each resolved ``spec.control`` key comes from (``"shot"``, ``"move
        <kind>"``, ``"profile <name>"``, ``"default"``): see :mod:`shotkit.shotfile.profiles`.
    """

    path: Path
    spec: ShotSpec
    scene: SceneSpec
    scene_path: Path | None
    shot_src: Located
    scene_src: Located
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    n_move_tasks: int = 0
    n_user_secondary: int | None = None
    problems: tuple[str, ...] = ()
    broken: frozenset[Loc] = frozenset()
    control_sources: tuple[tuple[str, str], ...] = ()

    @property
    def name(self) -> str:
        return self.spec.name or self.path.stem

    def task_loc(self, i: int) -> Loc:
        """Where task ``i`` of the (expanded) spec is written in the shot file."""
        return ("move",) if i < self.n_move_tasks else ("task", i - self.n_move_tasks)

    def secondary_loc(self, i: int) -> Loc:
        """Where secondary entry ``i`` of the (expanded) spec is written."""
        n_user = (
            len(self.spec.secondary) if self.n_user_secondary is None else self.n_user_secondary
        )
        return ("secondary", i) if i < n_user else ("move",)


def _recording_resolver(path: Path, read: list[Path]) -> Any:
    """trimesh's resolver of the files a mesh file names (an OBJ's .mtl and textures, a
    glTF's buffers and images), which also appends each file it reads to ``read``."""

    from trimesh.resolvers import FilePathResolver  # start-up: trimesh ~0.7 s, for mesh files only

    class Recording(FilePathResolver):
        def get(self, name: str) -> bytes:
            data = FilePathResolver.get(self, name)
            stripped = name.strip()
            for candidate in (stripped, stripped.lstrip("/"), os.path.split(name)[-1]):
                p = Path(self.parent) / candidate
                if p.is_file():  # the candidates trimesh tries: keep every one that exists
                    read.append(p.resolve())
            return data

    return Recording(str(path))


def _load_mesh(
    path: Path, scale: float, limits: Limits, read: list[Path] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (scaled) and faces of a mesh file; the other files trimesh reads for it
    are appended to ``read``."""
    import trimesh  # start-up: trimesh ~0.7 s, for mesh files only

    size = path.stat().st_size
    if size > limits.max_mesh_bytes:
        raise ValueError(
            f"the file is {size / 2**20:.3g} MiB, over the limit of"
            f" {limits.max_mesh_bytes / 2**20:.3g} MiB (--max-mesh-mb)"
        )

    resolver = _recording_resolver(path, read if read is not None else [])
    mesh = trimesh.load(str(path), force="mesh", resolver=resolver)
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError("no triangles in the file")
    V = np.asarray(mesh.vertices, dtype=np.float64) * scale
    if not np.all(np.isfinite(V)):
        raise ValueError("some vertices are not finite numbers")
    extent = float(np.ptp(V, axis=0).max())
    if not MIN_LENGTH <= extent <= MAX_LENGTH:
        raise ValueError(
            f"the mesh is {extent:.3g} m across (after scale): sizes are"
            f" {MIN_LENGTH:g} m to {MAX_LENGTH:g} m"
        )
    sv = np.linalg.svd(V - V.mean(0), compute_uv=False)
    if sv.size < 2 or sv[1] < 1e-9 * sv[0]:
        raise ValueError("all vertices lie on one line: the mesh has no surface")
    return V, np.asarray(mesh.faces, dtype=np.int64)


def load_scene(
    path: Path, limits: Limits | None = None
) -> tuple[SceneSpec, Located, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """Read and check a scene file on its own (``shotkit validate scene.yaml``).

    A scene with a ``gltf:`` file comes back with the file's objects after its own, its
    meshes among the others and the node tracks in ``scene.tracks``.
    """
    limits = limits or Limits()
    doc = load_yaml(path, max_bytes=limits.max_yaml_bytes)
    src = Located(doc)
    scene = validate(SceneSpec, doc)
    scene, meshes = _check_scene(scene, src, path.parent, limits)
    return scene, src, meshes


def _check_scene(
    scene: SceneSpec, src: Located, base: Path, limits: Limits
) -> tuple[SceneSpec, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """The scene's problems (raised together); the scene with its glTF objects, and the
    meshes by object name."""
    problems: list[str] = []
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    files: list[Path] = []
    seen: dict[str, int] = {}
    gltf = GltfScene()
    if scene.gltf is not None:
        gltf, found = _gltf_objects(scene.gltf, scene.objects, src, base, limits)
        problems += found
    names = {o.name for o in scene.objects} | {o.name for o in gltf.objects}
    for i, obj in enumerate(scene.objects):
        if obj.name in seen:
            problems.append(
                src.problem(
                    ("objects", i, "name"),
                    f"duplicate object name '{obj.name}' (first at objects[{seen[obj.name]}])",
                )
            )
        seen.setdefault(obj.name, i)
        if isinstance(obj.shape, MeshSpec):
            at: Loc = ("objects", i, "shape", "path")
            problem = _read_mesh(obj.name, obj.shape, base, limits, meshes, files)
            if problem is not None:
                problems.append(src.problem(at, problem))
        if obj.attached_to is not None:
            problems += _attachment_problems(scene, i, names, src)
        if obj.turn is not None and obj.turn.kind == "look_at" and obj.turn.target is not None:
            problems += _look_at_problems(scene, gltf, i, names, src)
        if obj.motion is not None and obj.motion.kind == "circle":
            c, p = obj.motion.centre, obj.pose.position
            if (c[0] - p[0]) ** 2 + (c[1] - p[1]) ** 2 < 1e-12:
                problems.append(
                    src.problem(
                        ("objects", i, "motion", "centre"),
                        "the object sits on the circle's centre (radius 0)",
                    )
                )
    if problems:
        raise SpecError(in_file_order(problems))
    if scene.gltf is None:
        scene._files = files
        return scene, meshes
    meshes.update(gltf.meshes)
    full = scene.model_copy(update={"objects": [*scene.objects, *gltf.objects]})
    full._tracks = dict(gltf.tracks)
    full._files = [*files, *gltf.files]
    return full, meshes


def _gltf_objects(
    spec: GltfSpec, objects: list[ObjectSpec], src: Located, base: Path, limits: Limits
) -> tuple[GltfScene, list[str]]:
    """The objects of a scene's ``gltf:`` file and the problems it brings.

    Parameters
    ----------
    spec : GltfSpec
        The scene's ``gltf:`` entry.
    objects : list of ObjectSpec
        The scene's own objects (a glTF object may not take one of their names).
    src : Located
        The scene's YAML, where the problems are located.
    base : Path
        The folder ``spec.path`` is relative to.
    limits : Limits
        The size limits of the file and its meshes.

    Returns
    -------
    GltfScene
        What the file adds (empty when it cannot be read).
    list of str
        The problems of the file, then of the names it takes, each ``file:line:col: ...``.
    """

    problems: list[str] = []
    gltf, found = read_gltf(spec, base, limits)
    problems += [src.problem(p.loc, p.message) for p in found]
    own = {o.name: i for i, o in enumerate(objects)}
    for o in gltf.objects:
        if o.name in own:
            problems.append(
                src.problem(
                    ("objects", own[o.name], "name"),
                    f"object name '{o.name}' is also a node of {spec.path}",
                )
            )
    return gltf, problems


def _read_mesh(
    name: str,
    shape: MeshSpec,
    base: Path,
    limits: Limits,
    meshes: dict[str, tuple[np.ndarray, np.ndarray]],
    files: list[Path],
) -> str | None:
    """Read the mesh file of object ``name`` into ``meshes[name]``; the problem of its
    path, or None.

    Parameters
    ----------
    name : str
        The object's name.
    shape : MeshSpec
        Its shape: the file (``path``, relative to ``base``) and its ``scale``.
    base : Path
        The scene file's folder.
    limits : Limits
        The size limits of a mesh.
    meshes : dict of str to ((n, 3) float, (m, 3) int)
        Vertices (scaled, m) and faces by object name: this one is added.
    files : list of Path
        The files the load reads: the mesh file and those it names are appended.

    Returns
    -------
    str or None
        What is wrong with the file (not a regular file, not found, unreadable).
    """
    mpath = (base / shape.path).resolve()
    files.append(mpath)
    if path_exists(mpath) and not path_is_file(mpath):
        return f"not a regular file: {shape.path}"
    if not path_is_file(mpath):
        return f"mesh file not found: {shape.path}"
    if mpath.suffix.lower() in (".gltf", ".glb"):
        files.extend(referenced_files(mpath))  # its buffers and images
    try:
        meshes[name] = _load_mesh(mpath, shape.scale, limits, files)
    except Exception as exc:  # trimesh raises many kinds
        return f"cannot read mesh {shape.path}: {exc}"
    return None


def _attachment_problems(scene: SceneSpec, i: int, names: set[str], src: Located) -> list[str]:
    """The problem of object ``i``'s ``attached_to`` (located in ``src``): an unknown
    object (``names``: the scene's and its glTF file's) or an attachment loop."""
    obj = scene.objects[i]
    parents = {o.name: o.attached_to for o in scene.objects}
    chain: list[str] = [obj.name]
    cur: str | None = obj.attached_to
    while cur is not None and cur in names and cur not in chain:
        chain.append(cur)
        cur = parents.get(cur)  # a glTF object is attached to nothing
    if obj.attached_to not in names:
        return [src.problem(("objects", i, "attached_to"), f"unknown object '{obj.attached_to}'")]
    if cur is not None and cur in chain:
        return [
            src.problem(
                ("objects", i, "attached_to"),
                f"attachment loop: {' -> '.join([*chain, cur])}",
            )
        ]
    return []


def _look_at_problems(
    scene: SceneSpec, gltf: GltfScene, i: int, names: set[str], src: Located
) -> list[str]:
    """The problem of object ``i``'s ``turn.target`` (a ``look_at`` turn): an unknown
    object or anchor, or the object itself or a part attached to it."""
    obj = scene.objects[i]
    assert obj.turn is not None and obj.turn.kind == "look_at" and obj.turn.target is not None
    ref = obj.turn.target
    at: Loc = ("objects", i, "turn", "target")
    if ref.object not in names:
        return [src.problem(at, f"unknown object '{ref.object}'")]
    specs = {o.name: o for o in [*scene.objects, *gltf.objects]}
    if ref.anchor is not None and ref.anchor not in specs[ref.object].anchors:
        return [src.problem(at, f"object '{ref.object}' has no anchor '{ref.anchor}'")]
    cur: str | None = ref.object
    seen: set[str] = set()
    while cur is not None and cur in specs and cur not in seen:
        if cur == obj.name:
            return [src.problem(at, f"'{ref}' turns with '{obj.name}': it cannot look at it")]
        seen.add(cur)
        cur = specs[cur].attached_to
    return []


def _ref_problems(entry: Strict, base: Loc, objs: dict[str, ObjectSpec], src: Located) -> list[str]:
    """Unknown objects and anchors among an entry's references, then the kind's own checks."""
    problems: list[str] = []
    for loc, r in entry.refs():
        problem = _unknown(r, objs)
        if problem:
            problems.append(src.problem((*base, *loc), problem))
    if not problems and hasattr(entry, "check"):
        problems += [src.problem((*base, *loc), msg) for loc, msg in entry.check(objs)]
    return problems


def _unknown(r: AnchorRef, objs: dict[str, ObjectSpec]) -> str | None:
    if r.object not in objs:
        return f"unknown object '{r.object}'; scene objects: {', '.join(sorted(objs))}"
    if r.anchor is not None and r.anchor not in objs[r.object].anchors:
        known = ", ".join(sorted(objs[r.object].anchors)) or "none"
        return f"object '{r.object}' has no anchor '{r.anchor}' (anchors: {known})"
    return None


def _check_refs(spec: ShotSpec, scene: SceneSpec, src: Located) -> dict[Loc, list[str]]:
    """Reference problems of every entry, by the entry they are in."""
    objs = {o.name: o for o in scene.objects}
    out: dict[Loc, list[str]] = {}
    entries: list[tuple[Loc, Strict]] = [(("task", i), f) for i, f in enumerate(spec.task)]
    entries += [(("secondary", i), s) for i, s in enumerate(spec.secondary)]
    entries += [(("beats", i), b) for i, b in enumerate(spec.beats)]
    if spec.move is not None:
        entries.append((("move",), spec.move))
    entries.append((("camera",), spec.camera))
    entries.append((("output",), spec.output))
    if spec.expect is not None:
        entries.append((("expect",), spec.expect))
    for base, entry in entries:
        problems = _ref_problems(entry, base, objs, src)
        if problems:
            out[base] = problems
    problems = []
    for j, r in enumerate(spec.output.visibility or []):
        if r.object in objs and not objs[r.object].visible:
            problems.append(
                src.problem(
                    ("output", "visibility", j),
                    f"object '{r.object}' is not rendered (visible: false)",
                )
            )
    if problems:
        out.setdefault(("output",), []).extend(problems)
    return out


def load_shot(
    path: str | Path,
    limits: Limits | None = None,
    *,
    keep_going: bool = False,
    output: Mapping[str, Any] | None = None,
    camera: str | Path | None = None,
) -> LoadedShot:
    """Load phase: parse and validate a shot file and its scene; check every reference.

    Parameters
    ----------
    path
        The shot file.
    limits
        Bounds on file sizes, control steps and frames (``shotkit.limits``).
    keep_going
        Return a shot whose references are wrong, with its ``problems`` and ``broken``
        entries, so that ``compile_shot`` reports them together with its own.
    output
        Keys of ``output:`` over the file's (``render --set``, parsed by
        :func:`shotkit.shotfile.overrides.output_overrides`), validated with the file.
    camera
        A camera file measured instead of the shot's task or camera path (``measure
        --camera``: :func:`shotkit.shotfile.overrides.with_camera_path`; relative to the
        current folder).

    Raises
    ------
    SpecError
        With every problem found, each a located one-line message.
    """
    path = Path(path)
    limits = limits or Limits()
    doc = load_yaml(path, max_bytes=limits.max_yaml_bytes)
    if output:
        doc = replace(doc, data=with_output(doc.data, output))
    if camera is not None:
        doc = replace(doc, data=with_camera_path(doc.data, str(Path(camera).absolute())))
    return _load(doc, path.parent, path, limits, keep_going)


def load_shot_text(
    text: str,
    name: str = "<string>",
    base: str | Path = ".",
    limits: Limits | None = None,
    *,
    keep_going: bool = False,
) -> LoadedShot:
    """:func:`load_shot` of YAML text: messages read ``<name>:line:col: field: message``.

    ``base`` is the folder a ``scene:`` file and meshes are relative to. The shot needs
    a ``name:`` unless ``name`` is usable as one.
    """
    limits = limits or Limits()
    size = len(text.encode("utf-8", "surrogatepass"))
    if size > limits.max_yaml_bytes:
        raise SpecError(
            f"{name}:1:1: the text is {size / 2**20:.3g} MiB, over the limit of"
            f" {limits.max_yaml_bytes / 2**20:.3g} MiB (--max-yaml-mb)"
        )
    return _load(parse_yaml(text, name), Path(base), Path(name), limits, keep_going)


def load_shot_data(
    data: dict[str, Any],
    name: str = "<dict>",
    base: str | Path = ".",
    limits: Limits | None = None,
    *,
    keep_going: bool = False,
) -> LoadedShot:
    """:func:`load_shot` of a dict in the shot-file format (the parsed YAML).

    There are no lines: messages read ``<name>: task[0].point: message``, the key path.
    """
    limits = limits or Limits()
    return _load(LoadedYaml.from_data(data, name), Path(base), Path(name), limits, keep_going)


def _load(doc: LoadedYaml, base: Path, path: Path, limits: Limits, keep_going: bool) -> LoadedShot:
    shot_src = Located(doc)
    try:
        spec = validate(shot_model(), doc)
    except SpecError as exc:  # also tell what the valid entries get wrong
        raise SpecError(in_file_order(exc.problems + _salvage(doc, base, limits))) from None
    _check_work(spec, shot_src, limits)
    both = _path_problems(spec, shot_src)
    if both:
        raise SpecError(both)
    if spec.name is None and not _STEM_RE.match(path.stem):
        what = "file name" if doc.positions and path.suffix else "source name"
        raise SpecError(
            shot_src.problem(
                (),
                f"the {what} {path.name!r} gives no usable shot name (the output folder is"
                " named after it): add 'name:' (letters, digits, '_', '-' and '.', not"
                " starting with '.')",
            )
        )
    scene, scene_path, scene_src, meshes = _shot_scene(spec, doc, base, shot_src, limits)
    _check_plans(spec, scene, shot_src, limits)
    _check_predictions(spec, scene, shot_src, limits)
    by_entry = _check_refs(spec, scene, shot_src)
    camera = [
        shot_src.problem(("camera", *loc), message)
        for loc, message in spec.camera.problems(spec.timing.duration)
    ]
    if camera:
        by_entry.setdefault(("camera",), []).extend(camera)
    lens = spec.camera.lens
    if spec.output.depth_of_field and (lens is None or lens.f_stop is None or lens.focus is None):
        by_entry.setdefault(("output",), []).append(
            shot_src.problem(
                ("output", "depth_of_field"),
                "the depth of field needs camera.lens with an f_stop and a focus",
            )
        )
    problems = [p for ps in by_entry.values() for p in ps]
    if problems and not keep_going:
        raise SpecError(in_file_order(problems))
    n_move, n_user_sec = 0, len(spec.secondary)
    move_control: dict[str, Any] = {}
    if spec.move is not None and ("move",) not in by_entry:
        spec, n_move, move_control = _expanded(spec, shot_src)
        moved = _move_problems(spec, n_move, n_user_sec, scene, shot_src)
        if moved and not keep_going:
            raise SpecError(in_file_order(moved))
        if moved:
            by_entry[("move",)] = moved
            problems += moved
    spec, sources = _resolved(spec, move_control, shot_src)
    return LoadedShot(
        path,
        spec,
        scene,
        scene_path,
        shot_src,
        scene_src,
        meshes,
        n_move,
        n_user_sec,
        tuple(problems),
        frozenset(by_entry),
        sources,
    )


def _path_problems(spec: ShotSpec, src: Located) -> list[str]:
    """A ``camera_path:`` shot is measured, not simulated: a task, move, beat or secondary
    entry beside it is a problem, one per key, located at the key."""
    if spec.camera_path is None:
        return []
    given = [k for k in ("move", "task", "beats", "secondary") if getattr(spec, k)]
    return [
        src.problem(
            (k,),
            f"a shot with a camera_path is measured as it is, not simulated: give"
            f" camera_path or {k}, not both",
        )
        for k in given
    ]


def _shot_scene(
    spec: ShotSpec, doc: LoadedYaml, base: Path, shot_src: Located, limits: Limits
) -> tuple[SceneSpec, Path | None, Located, dict[str, tuple[np.ndarray, np.ndarray]]]:
    """The shot's scene (inline or a file), its path, locations and meshes."""
    if isinstance(spec.scene, SceneSpec):
        scene_src = Located(doc, ("scene",))
        scene, meshes = _check_scene(spec.scene, scene_src, base, limits)
        return scene, None, scene_src, meshes
    scene_path = base / spec.scene
    if path_exists(scene_path) and not path_is_file(scene_path):
        raise SpecError(shot_src.problem(("scene",), f"scene is not a regular file: {spec.scene}"))
    if not path_is_file(scene_path):
        raise SpecError(shot_src.problem(("scene",), f"scene file not found: {spec.scene}"))
    scene, scene_src, meshes = load_scene(scene_path, limits)
    return scene, scene_path, scene_src, meshes


def _salvage(doc: LoadedYaml, base: Path, limits: Limits) -> list[str]:
    """For a shot that failed validation: the problems of its scene file, and the
    reference problems of the entries that are valid on their own."""
    data = doc.data if isinstance(doc.data, dict) else {}
    src = Located(doc)
    raw = data.get("scene")
    scene: SceneSpec | None = None
    try:
        if isinstance(raw, str) and path_is_file(base / raw):
            scene = load_scene(base / raw, limits)[0]
        elif isinstance(raw, dict) and "gltf" not in raw:  # a glTF scene is read, not salvaged
            scene = SceneSpec.model_validate(raw)
    except SpecError as exc:  # the scene file's own problems belong to this report
        return exc.problems
    except ValidationError:  # an inline scene: its problems are already reported
        return []
    if scene is None:
        return []
    objs = {o.name: o for o in scene.objects}
    problems: list[str] = []
    for section, kinds in (("task", FEATURES), ("secondary", SECONDARY)):
        items = data.get(section)
        for i, item in enumerate(items if isinstance(items, list) else []):
            entry = _valid_alone(kinds, item)
            if entry is not None:
                problems += _ref_problems(entry, (section, i), objs, src)
    move = _valid_alone(MOVES, data.get("move"))
    if move is not None:
        problems += _ref_problems(move, ("move",), objs, src)
    for section, model in (("camera", CameraSpec), ("output", OutputSpec)):
        try:
            entry = model.model_validate(data.get(section, {}))
        except ValidationError:
            continue
        problems += _ref_problems(entry, (section,), objs, src)
    return problems


def _valid_alone(kinds: Kinds[Any], item: object) -> Strict | None:
    try:
        return TypeAdapter(kinds.union()).validate_python(item)  # type: ignore[no-any-return,unused-ignore]
    except ValidationError:
        return None


def in_file_order(problems: list[str]) -> list[str]:
    """Located lines sorted by file, line and column (the order a user reads them)."""

    def key(line: str) -> tuple[str, int, int]:
        m = re.match(r"^(.*?):(\d+):(\d+): ", line)
        return (m[1], int(m[2]), int(m[3])) if m else (line, 0, 0)

    return sorted(dict.fromkeys(problems), key=key)


def _check_work(spec: ShotSpec, src: Located, limits: Limits) -> None:
    """Refuse a shot that asks for more steps or frames than ``limits`` allow."""
    t = spec.timing
    problems = []
    steps = t.duration / t.dt
    if steps > limits.max_steps:
        problems.append(
            src.problem(
                ("timing", "dt"),
                f"{steps:.3g} control steps (duration / dt) is over the limit of"
                f" {limits.max_steps:,}: use a larger dt or raise it with --max-steps",
            )
        )
    # frames: false still samples the camera at fps (lens, shake, visibility, export, a
    # video, shotkit check's golden): every output mode counts its frames
    frames = t.duration * t.fps
    if frames > limits.max_frames:
        problems.append(
            src.problem(
                ("timing", "fps"),
                f"{frames:.3g} frames (duration x fps) is over the limit of"
                f" {limits.max_frames:,}: lower fps or raise it with --max-frames",
            )
        )
    else:
        problems += _pixel_problems(spec, src, limits, frames, steps)
    if problems:
        raise SpecError(problems)


def check_frame_size(shot: LoadedShot, limits: Limits, size: tuple[int, int]) -> None:
    """Refuse a frame size given apart from the file (``render --size``) that makes the
    shot render more pixels than ``limits`` allow."""
    t = shot.spec.timing
    found = _pixel_problems(
        shot.spec, shot.shot_src, limits, t.duration * t.fps, t.duration / t.dt, size
    )
    if found:
        w, h = size
        raise UsageError(f"--size {w}x{h}: {shot.path}: {found[0].split(': ', 2)[-1]}")


def _pixel_problems(
    spec: ShotSpec,
    src: Located,
    limits: Limits,
    frames: float,
    steps: float,
    size: tuple[int, int] | None = None,
) -> list[str]:
    """Pixels rendered: frames x frame size, and steps x the image of each lighting cost."""
    cam_w, cam_h = spec.camera.resolution
    out_w, out_h = size or spec.output.size or (cam_w, cam_h)
    frame_loc: Loc = ("output", "size") if spec.output.size else ("camera", "resolution")
    parts: list[tuple[float, Loc, str]] = [
        (frames * max(out_w * out_h, cam_w * cam_h), frame_loc, "frames x frame size")
    ]
    for i, entry in enumerate(spec.secondary):
        size = getattr(entry, "resolution", None)
        if isinstance(size, tuple) and len(size) == 2:
            what = f"control steps x the {getattr(entry, 'kind', 'cost')} image"
            parts.append((steps * size[0] * size[1], ("secondary", i, "resolution"), what))
    total = sum(p for p, _, _ in parts)
    if total <= limits.max_pixels:
        return []
    figure, loc, what = max(parts, key=lambda p: p[0])
    return [
        src.problem(
            loc,
            f"{total:.3g} pixels to render ({figure:.3g} of them {what}) is over the"
            f" limit of {limits.max_pixels:.3g}: fewer or smaller frames or images, or raise"
            " it with --max-pixels",
        )
    ]


def _rest_time(scene: SceneSpec, name: str) -> float | None:
    """When object ``name`` and every parent are at rest (s), from the scene's numbers
    (``shotkit.planning.guide.motion_end`` of the run-time world); None: never."""
    objs = {o.name: o for o in scene.objects}
    end, cur, seen = 0.0, name, set()
    while cur in objs and cur not in seen:
        seen.add(cur)
        m = objs[cur].motion
        if m is not None and m.kind == "waypoints":
            end = max(end, m.points[-1].t)
        elif m is not None and m.kind == "line":
            if m.duration is None and m.speed != 0.0:
                return None
            end = max(end, m.start + (m.duration or 0.0))
        elif m is not None:
            return None
        track = scene.tracks.get(cur)
        if track is not None:
            end = max(end, float(track.chain.end))
        parent = objs[cur].attached_to
        if parent is None:
            break
        cur = parent
    return end


def _check_plans(spec: ShotSpec, scene: SceneSpec, src: Located, limits: Limits) -> None:
    """Refuse a ``follow_plan`` whose search is over the limits, before it is planned."""
    problems: list[str] = []
    for i, entry in enumerate(spec.secondary):
        if not isinstance(entry, FollowPlanSpec):
            continue
        loc: Loc = ("secondary", i)
        horizon = entry.horizon
        h_loc: Loc = (*loc, "horizon")
        if horizon is None:
            end = _rest_time(scene, entry.target.object)
            if end is None:  # the compiler says so
                continue
            horizon, h_loc = max(end, MIN_LAYERS * entry.step), (*loc, "target")
        layers, candidates, samples = entry.plan_size(horizon)
        if candidates > limits.max_plan_candidates:
            problems.append(
                src.problem(
                    (*loc, "angles"),
                    f"{candidates:,} candidate positions per layer (angles x rings) is over"
                    f" the limit of {limits.max_plan_candidates:,}: lower angles or rings,"
                    " or raise it with --max-plan-candidates",
                )
            )
            continue
        n = max(layers, samples)
        if n > limits.max_plan_samples:
            problems.append(
                src.problem(
                    h_loc,
                    f"a horizon of {horizon:.6g} s is {n:,} time samples ({layers:,} layers of"
                    f" {entry.step:g} s, {samples:,} guide samples of {DENSE_STEP:g} s), over"
                    f" the limit of {limits.max_plan_samples:,}: give a shorter horizon or"
                    " raise it with --max-plan-samples",
                )
            )
            continue
        work = layers * candidates**2
        if work > limits.max_plan_work:
            problems.append(
                src.problem(
                    (*loc, "step"),
                    f"{work:.3g} transitions to score ({layers:,} layers x {candidates:,} x"
                    f" {candidates:,} candidate pairs) is over the limit of"
                    f" {limits.max_plan_work:,}: a longer"
                    " step, a shorter horizon, fewer angles or rings, or raise it with"
                    " --max-plan-work",
                )
            )
    if problems:
        raise SpecError(in_file_order(problems))


def _check_predictions(spec: ShotSpec, scene: SceneSpec, src: Located, limits: Limits) -> None:
    """Refuse a ``predict_occlusions`` whose sample tests over the shot (control steps x
    targets x occluders x samples) are over the limit, before it is built."""
    problems: list[str] = []
    steps = spec.timing.duration / spec.timing.dt
    for i, entry in enumerate(spec.secondary):
        if not isinstance(entry, PredictOcclusionsSpec):
            continue
        targets = len(entry.targets)
        if entry.occluders is not None:
            occluders = len({r.object for r in entry.occluders})
        else:  # at most: the visible ones but the targets' objects (and the ground)
            skip = {r.object for r in entry.targets}
            occluders = sum(
                1 for o in scene.objects if o.visible and o.occluder and o.name not in skip
            )
        work = steps * targets * occluders * entry.samples
        if work > limits.max_occlusion_work:
            problems.append(
                src.problem(
                    ("secondary", i, "samples"),
                    f"{work:.3g} occlusion sample tests ({steps:,.0f} control steps x"
                    f" {targets:,} targets x {occluders:,} occluders x {entry.samples:,}"
                    f" samples) is over the limit of {limits.max_occlusion_work:.3g}: fewer"
                    " samples, occluders or steps, or raise it with --max-occlusion-work",
                )
            )
    if problems:
        raise SpecError(in_file_order(problems))


def _move_problems(
    spec: ShotSpec, n_move: int, n_user_sec: int, scene: SceneSpec, src: Located
) -> list[str]:
    """The kinds' own checks of the entries a move expanded into, located at ``move``
    (a pan's ``line`` through one point twice is the ``line`` feature's problem)."""
    objs = {o.name: o for o in scene.objects}
    made: list[Strict] = [*spec.task[:n_move], *spec.secondary[n_user_sec:]]
    out: list[str] = []
    for entry in made:
        if hasattr(entry, "check"):
            out += [src.problem(("move",), msg) for _, msg in entry.check(objs)]
    return out


def _expanded(spec: ShotSpec, src: Located) -> tuple[ShotSpec, int, dict[str, Any]]:
    """The shot with its move turned into features and costs, and the move's control keys.

    The control keys are merged by :func:`_resolved` (the shot's own keys win: a move
    sets defaults).
    """
    assert spec.move is not None
    tasks, control, secondary = spec.move.expand()
    try:
        new_tasks = [TypeAdapter(FEATURES.union()).validate_python(t) for t in tasks]
        new_sec = [TypeAdapter(SECONDARY.union()).validate_python(s) for s in secondary]
        resolve_control(spec.control, control, spec.move.kind)
    except ProfileConflict as exc:  # the shot's own keys against its move's solver
        raise SpecError([src.problem(("control", k), exc.message(k)) for k in exc.keys]) from None
    except ValidationError as exc:  # a move that cannot be expanded is a bug, but say where
        raise SpecError(
            src.problem(("move",), f"cannot expand this move: {_one_line(exc)}")
        ) from None
    spec = spec.model_copy(
        update={"task": new_tasks + list(spec.task), "secondary": list(spec.secondary) + new_sec}
    )
    return spec, len(new_tasks), control


def _one_line(exc: ValidationError) -> str:
    """A validation error's messages on one line (its own text spans several)."""
    return "; ".join(
        ".".join(str(p) for p in e["loc"]) + (": " if e["loc"] else "") + e["msg"]
        for e in exc.errors()
    )


def _resolved(
    spec: ShotSpec, move_control: dict[str, Any], src: Located
) -> tuple[ShotSpec, tuple[tuple[str, str], ...]]:
    """The shot with its control keys resolved: profile, then move, then the shot's own."""
    kind = spec.move.kind if spec.move is not None and move_control else None
    try:
        control, sources = resolve_control(spec.control, move_control, kind)
    except ProfileConflict as exc:  # the shot's own keys against its profile's solver
        raise SpecError([src.problem(("control", k), exc.message(k)) for k in exc.keys]) from None
    except ValidationError as exc:  # a profile that does not validate is a bug: say where
        raise SpecError(
            src.problem(("control",), f"cannot resolve the profile: {_one_line(exc)}")
        ) from None
    return spec.model_copy(update={"control": control}), sources
