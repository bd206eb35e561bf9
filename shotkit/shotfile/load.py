"""load_shot(path) -> LoadedShot: read, validate and cross-check a shot and its scene.

All problems of a file are reported in one pass, each as ``file:line:col: field: message``;
a shot whose scene file is broken reports the scene's problems with the scene's file name.
Meshes named by the scene are read here (the only file reading before rendering).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydantic import TypeAdapter, ValidationError

from shotkit.constraints.obstacles import AvoidObstaclesSpec
from shotkit.constraints.occlusion import AvoidOcclusionsSpec
from shotkit.constraints.risk import PredictOcclusionsSpec
from shotkit.errors import SpecError
from shotkit.lighting.spec import LIGHTING_SPECS
from shotkit.lighting.spec import refs as lighting_refs
from shotkit.limits import Limits
from shotkit.moves.spec import MOVE_SPECS
from shotkit.moves.spec import refs as cost_refs
from shotkit.shotfile.camera_moves import expand as expand_move
from shotkit.shotfile.camera_moves import move_refs
from shotkit.shotfile.common import MAX_LENGTH, MIN_LENGTH
from shotkit.shotfile.report import validate
from shotkit.shotfile.scene import MeshSpec, ObjectSpec, SceneSpec
from shotkit.shotfile.shot import (
    CentroidFeatureSpec,
    CircleFeatureSpec,
    ControlSpec,
    CylinderFeatureSpec,
    DepthFeatureSpec,
    FeatureSpec,
    KeepDistanceSpec,
    LineFeatureSpec,
    PointFeatureSpec,
    PointsFeatureSpec,
    SecondarySpec,
    SegmentFeatureSpec,
    ShotSpec,
    SphereFeatureSpec,
)
from shotkit.shotfile.yamlio import LoadedYaml, load_yaml

Loc = tuple[str | int, ...]

#: A file name stem usable as a shot name (and output folder): no hidden or dot names.
_STEM_RE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.\- ]*$")


@dataclass(frozen=True)
class Located:
    """A YAML document and the prefix of its locations (an inline scene lives in a shot)."""

    doc: LoadedYaml
    prefix: Loc = ()

    def where(self, loc: Loc) -> str:
        line, col = self.doc.locate(self.prefix + tuple(loc))
        return f"{self.doc.path}:{line}:{col}"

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


def _load_mesh(path: Path, scale: float, limits: Limits) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    size = path.stat().st_size
    if size > limits.max_mesh_bytes:
        raise ValueError(
            f"the file is {size / 2**20:.3g} MiB, over the limit of"
            f" {limits.max_mesh_bytes / 2**20:.3g} MiB (--max-mesh-mb)"
        )

    mesh = trimesh.load(str(path), force="mesh")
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
    """Read and check a scene file on its own (``shotkit validate scene.yaml``)."""
    limits = limits or Limits()
    doc = load_yaml(path, max_bytes=limits.max_yaml_bytes)
    src = Located(doc)
    scene = validate(SceneSpec, doc)
    meshes = _check_scene(scene, src, path.parent, limits)
    return scene, src, meshes


def _check_scene(
    scene: SceneSpec, src: Located, base: Path, limits: Limits
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    problems: list[str] = []
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    seen: dict[str, int] = {}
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
            mpath = (base / obj.shape.path).resolve()
            if mpath.exists() and not mpath.is_file():
                problems.append(
                    src.problem(
                        ("objects", i, "shape", "path"),
                        f"not a regular file: {obj.shape.path}",
                    )
                )
            elif not mpath.is_file():
                problems.append(
                    src.problem(
                        ("objects", i, "shape", "path"), f"mesh file not found: {obj.shape.path}"
                    )
                )
            else:
                try:
                    meshes[obj.name] = _load_mesh(mpath, obj.shape.scale, limits)
                except Exception as exc:  # trimesh raises many kinds
                    problems.append(
                        src.problem(
                            ("objects", i, "shape", "path"),
                            f"cannot read mesh {obj.shape.path}: {exc}",
                        )
                    )
        if obj.attached_to is not None:
            names = {o.name for o in scene.objects}
            chain: list[str] = [obj.name]
            cur: str | None = obj.attached_to
            while cur is not None and cur in names and cur not in chain:
                chain.append(cur)
                cur = next(o.attached_to for o in scene.objects if o.name == cur)
            if obj.attached_to not in names:
                problems.append(
                    src.problem(
                        ("objects", i, "attached_to"), f"unknown object '{obj.attached_to}'"
                    )
                )
            elif cur is not None and cur in chain:
                problems.append(
                    src.problem(
                        ("objects", i, "attached_to"),
                        f"attachment loop: {' -> '.join([*chain, cur])}",
                    )
                )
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
        raise SpecError(problems)
    return meshes


_SAME_POINT = f"the two {{}} are the same point (closer than {MIN_LENGTH:g} m)"


def _same_point(objs: dict[str, ObjectSpec], a: str, b: str) -> bool:
    """Whether two references name the same point of the same object."""
    (na, _, aa), (nb, _, ab) = a.partition("."), b.partition(".")
    if na != nb or na not in objs:
        return False
    anchors = objs[na].anchors
    origin = (0.0, 0.0, 0.0)
    pa = anchors.get(aa, origin) if aa else origin
    pb = anchors.get(ab, origin) if ab else origin
    return math.dist(pa, pb) < MIN_LENGTH


def _check_refs(spec: ShotSpec, scene: SceneSpec, src: Located) -> list[str]:
    objs = {o.name: o for o in scene.objects}
    problems: list[str] = []

    def ref(loc: Loc, r: str) -> None:
        name, _, anchor = r.partition(".")
        if name not in objs:
            problems.append(
                src.problem(
                    loc, f"unknown object '{name}'; scene objects: {', '.join(sorted(objs))}"
                )
            )
        elif anchor and anchor not in objs[name].anchors:
            known = ", ".join(sorted(objs[name].anchors)) or "none"
            problems.append(
                src.problem(loc, f"object '{name}' has no anchor '{anchor}' (anchors: {known})")
            )

    for i, f in enumerate(spec.task):
        base: Loc = ("task", i)
        if isinstance(f, PointFeatureSpec | DepthFeatureSpec):
            ref((*base, "point"), f.point)
        elif isinstance(f, PointsFeatureSpec | CentroidFeatureSpec):
            for j, r in enumerate(f.points):
                ref((*base, "points", j), r)
        elif isinstance(f, SegmentFeatureSpec):
            for j, r in enumerate(f.ends):
                ref((*base, "ends", j), r)
            if _same_point(objs, *f.ends):
                problems.append(src.problem((*base, "ends"), _SAME_POINT.format("ends")))
        elif isinstance(f, LineFeatureSpec):
            for j, r in enumerate(f.through):
                ref((*base, "through", j), r)
            if f.through[0].partition(".")[0] != f.through[1].partition(".")[0]:
                problems.append(
                    src.problem(
                        (*base, "through"), "both points of a line must be on the same object"
                    )
                )
            elif _same_point(objs, *f.through):
                problems.append(src.problem((*base, "through"), _SAME_POINT.format("points")))
        elif isinstance(f, CircleFeatureSpec):
            ref((*base, "centre"), f.centre)
        elif isinstance(f, SphereFeatureSpec | CylinderFeatureSpec):
            want = "sphere" if isinstance(f, SphereFeatureSpec) else "cylinder"
            if f.object not in objs:
                problems.append(src.problem((*base, "object"), f"unknown object '{f.object}'"))
            elif objs[f.object].shape.kind != want:
                problems.append(
                    src.problem(
                        (*base, "object"),
                        f"object '{f.object}' is a {objs[f.object].shape.kind}, not a {want}",
                    )
                )
    for j, name in enumerate(spec.output.visibility or []):
        loc: Loc = ("output", "visibility", j)
        if name not in objs:
            ref(loc, name)
        elif not objs[name].visible:
            problems.append(src.problem(loc, f"object '{name}' is not rendered (visible: false)"))
    for i, sc in enumerate(spec.secondary):
        if isinstance(sc, KeepDistanceSpec):
            ref(("secondary", i, "target"), sc.target)
        elif isinstance(sc, MOVE_SPECS):
            for loc, r in cost_refs(sc):
                ref(("secondary", i, *loc), r)
        elif isinstance(sc, LIGHTING_SPECS):
            for loc, r in lighting_refs(sc):
                ref(("secondary", i, *loc), r)
        elif isinstance(sc, AvoidObstaclesSpec | AvoidOcclusionsSpec | PredictOcclusionsSpec):
            for j, r in enumerate(sc.targets):
                ref(("secondary", i, "targets", j), r)
            names = sc.obstacles if isinstance(sc, AvoidObstaclesSpec) else sc.occluders
            field = "obstacles" if isinstance(sc, AvoidObstaclesSpec) else "occluders"
            for j, r in enumerate(names or []):
                if r not in objs:
                    problems.append(
                        src.problem(("secondary", i, field, j), f"unknown object '{r}'")
                    )
    return problems


def load_shot(path: str | Path, limits: Limits | None = None) -> LoadedShot:
    """Load phase: parse and validate a shot file and its scene; check every reference.

    Parameters
    ----------
    path
        The shot file.
    limits
        Bounds on file sizes, control steps and frames (``shotkit.limits``).

    Raises
    ------
    SpecError
        With every problem found, each a located one-line message.
    """
    path = Path(path)
    limits = limits or Limits()
    doc = load_yaml(path, max_bytes=limits.max_yaml_bytes)
    shot_src = Located(doc)
    spec = validate(ShotSpec, doc)
    _check_work(spec, shot_src, limits)
    if spec.name is None and not _STEM_RE.match(path.stem):
        raise SpecError(
            shot_src.problem(
                (),
                f"the file name {path.name!r} gives no usable shot name (the output folder is"
                " named after it): add 'name:' (letters, digits, '_', '-' and '.', not"
                " starting with '.')",
            )
        )
    if isinstance(spec.scene, SceneSpec):
        scene, scene_path = spec.scene, None
        scene_src = Located(doc, ("scene",))
        meshes = _check_scene(scene, scene_src, path.parent, limits)
    else:
        scene_path = path.parent / spec.scene
        if scene_path.exists() and not scene_path.is_file():
            raise SpecError(
                shot_src.problem(("scene",), f"scene is not a regular file: {spec.scene}")
            )
        if not scene_path.is_file():
            raise SpecError(shot_src.problem(("scene",), f"scene file not found: {spec.scene}"))
        scene, scene_src, meshes = load_scene(scene_path, limits)
    problems = _check_refs(spec, scene, shot_src)
    if spec.move is not None:
        problems += _check_move_refs(spec, scene, shot_src)
    if problems:
        raise SpecError(problems)
    n_move, n_user_sec = 0, len(spec.secondary)
    if spec.move is not None:
        spec, n_move = _expanded(spec, shot_src)
    return LoadedShot(
        path, spec, scene, scene_path, shot_src, scene_src, meshes, n_move, n_user_sec
    )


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
    frames = t.duration * t.fps
    if spec.output.frames and frames > limits.max_frames:
        problems.append(
            src.problem(
                ("timing", "fps"),
                f"{frames:.3g} frames (duration x fps) is over the limit of"
                f" {limits.max_frames:,}: lower fps or raise it with --max-frames",
            )
        )
    if problems:
        raise SpecError(problems)


def _check_move_refs(spec: ShotSpec, scene: SceneSpec, src: Located) -> list[str]:
    assert spec.move is not None
    objs = {o.name: o for o in scene.objects}
    problems = []
    for loc, r in move_refs(spec.move):
        name, _, anchor = r.partition(".")
        if name not in objs:
            problems.append(src.problem(("move", *loc), f"unknown object '{name}'"))
        elif anchor and anchor not in objs[name].anchors:
            problems.append(
                src.problem(("move", *loc), f"object '{name}' has no anchor '{anchor}'")
            )
    return problems


def _expanded(spec: ShotSpec, src: Located) -> tuple[ShotSpec, int]:
    """The shot with its move turned into features, control settings and costs.

    The shot's own ``control`` fields win over the move's: a move sets defaults.
    """
    assert spec.move is not None
    tasks, control, secondary = expand_move(spec.move)
    try:
        new_tasks = [TypeAdapter(FeatureSpec).validate_python(t) for t in tasks]
        new_sec = [TypeAdapter(SecondarySpec).validate_python(s) for s in secondary]
        own = spec.control.model_dump(include=spec.control.model_fields_set)
        new_control = ControlSpec.model_validate({**control, **own})
    except ValidationError as exc:  # a move that cannot be expanded is a bug, but say where
        raise SpecError(src.problem(("move",), f"cannot expand this move: {exc}")) from None
    spec = spec.model_copy(
        update={
            "task": new_tasks + list(spec.task),
            "control": new_control,
            "secondary": list(spec.secondary) + new_sec,
        }
    )
    return spec, len(new_tasks)
