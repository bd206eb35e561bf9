"""Shared helpers of the numeric test tier.

Helpers are exposed as fixtures (factories), so test modules never import this file.
All randomness is seeded: every test that draws numbers asks for the ``rng`` fixture.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.compile.plan import FeatureTask, Plan, StopSettings
from shotkit.features.point import PointFeature
from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.rotations import look_at
from shotkit.geometry.so3 import so3_exp
from shotkit.scene.world import BoxShape, SceneObject, Source, World
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.gain import ConstantGain

#: The classic target: a 20 cm square in the world plane z = 0, centred on the origin.
SQUARE = np.array([[-0.1, -0.1, 0.0], [0.1, -0.1, 0.0], [0.1, 0.1, 0.0], [-0.1, 0.1, 0.0]])
#: Desired camera pose: 1 m above the square, looking down, image 'up' = world +y.
T_DESIRED = look_at([0.0, 0.0, 1.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
#: A large initial displacement (0.8 m, tilted and rolled) that still sees the square.
T_START = look_at([0.6, -0.5, 1.6], [0.05, 0.0, 0.0], [0.0, 1.0, 0.3])


@pytest.fixture
def rng() -> np.random.Generator:
    """A fresh, seeded generator per test (results never depend on test order)."""
    return np.random.default_rng(20000515)


def random_rotation(rng: np.random.Generator, max_angle: float = np.pi) -> np.ndarray:
    """A rotation of uniformly random axis and angle in [0, max_angle)."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return se3.so3_exp(axis * rng.uniform(0.0, max_angle))


def random_pose(rng: np.random.Generator, scale: float = 1.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = random_rotation(rng)
    T[:3, 3] = rng.normal(scale=scale, size=3)
    return T


def random_viewing_pose(rng: np.random.Generator, target: np.ndarray | None = None) -> np.ndarray:
    """A camera pose 0.8-2 m from ``target`` (default origin), looking roughly at it."""
    target = np.zeros(3) if target is None else np.asarray(target, dtype=np.float64)
    d = rng.normal(size=3)
    d[2] = abs(d[2]) + 0.5  # from above
    d *= rng.uniform(0.8, 2.0) / np.linalg.norm(d)
    aim = target + rng.normal(scale=0.03, size=3)
    up = np.array([0.0, 1.0, 0.0]) + rng.normal(scale=0.2, size=3)
    return look_at(target + d, aim, up)


@pytest.fixture
def make_random_rotation() -> Callable[..., np.ndarray]:
    return random_rotation


@pytest.fixture
def make_random_pose() -> Callable[..., np.ndarray]:
    return random_pose


@pytest.fixture
def make_viewing_pose() -> Callable[..., np.ndarray]:
    return random_viewing_pose


def positioning_plan(
    T_wc0: np.ndarray = T_START,
    *,
    lam: float = 1.0,
    dt: float = 0.01,
    duration: float = 10.0,
    control: ControlSettings | None = None,
    stop: StopSettings | None = None,
    motion: Any = None,
    points: np.ndarray = SQUARE,
    T_desired: np.ndarray = T_DESIRED,
    secondary: tuple[Any, ...] = (),
    split_objects: bool = False,
    name: str = "positioning",
) -> Plan:
    """The classic 4-point positioning task (or n points), built by hand.

    ``s*`` is what the camera sees of ``points`` from ``T_desired``. With
    ``split_objects`` every point is its own scene object (all sharing ``motion``), so
    the simulation has to take its multi-object (finite-difference) path.
    """
    pts = np.asarray(points, dtype=np.float64)
    feat = PointFeature(pts.shape[0])
    T_cw_star = se3.inv(T_desired)
    s_star = feat.measure(T_cw_star, PointSet(pts))
    depth_star = feat.depth(T_cw_star, PointSet(pts))
    if split_objects:
        objects = {
            f"p{i}": SceneObject(
                f"p{i}", BoxShape(np.array([0.02, 0.02, 0.02])), np.eye(4), motion=motion
            )
            for i in range(pts.shape[0])
        }
        source = Source(tuple((f"p{i}", PointSet(pts[i : i + 1])) for i in range(pts.shape[0])))
    else:
        objects = {
            "target": SceneObject(
                "target", BoxShape(np.array([0.2, 0.2, 0.01])), np.eye(4), motion=motion
            )
        }
        source = Source((("target", PointSet(pts)),))
    task = FeatureTask("target", feat, source, s_star, depth_star)
    return Plan(
        name,
        PinholeCamera.from_fov(60.0, 640, 480),
        np.array(T_wc0, dtype=np.float64, copy=True),
        dt,
        World(objects),
        (task,),
        control if control is not None else ControlSettings(ConstantGain(lam)),
        stop if stop is not None else StopSettings(duration),
        secondary=secondary,
    )


@pytest.fixture
def make_positioning_plan() -> Callable[..., Plan]:
    """Factory: ``make_positioning_plan(T_wc0=..., lam=..., dt=..., ...) -> Plan``."""
    return positioning_plan


def point_task_matrices(
    T_wc: np.ndarray, points: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(s, Z, L)`` of the points (n, 3) seen from ``T_wc`` (current interaction)."""
    feat = PointFeature(points.shape[0])
    T_cw = se3.inv(T_wc)
    prim = PointSet(np.asarray(points, dtype=np.float64))
    s = feat.measure(T_cw, prim)
    Z = feat.depth(T_cw, prim)
    return s, Z, feat.interaction(s, Z)


@pytest.fixture
def point_matrices() -> Callable[..., tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Factory: ``point_matrices(T_wc, points) -> (s, Z, L)``."""
    return point_task_matrices


@pytest.fixture
def square() -> np.ndarray:
    return SQUARE.copy()


@pytest.fixture
def T_desired() -> np.ndarray:
    return T_DESIRED.copy()


@pytest.fixture
def T_start() -> np.ndarray:
    return T_START.copy()


# --------------------------------------------------------------------------- goldens


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-goldens",
        action="store_true",
        default=False,
        help="rewrite shots/goldens/ from the current code (or SHOTKIT_UPDATE_GOLDENS=1)",
    )


def _updating(config: pytest.Config) -> bool:
    """Whether goldens are to be regenerated on purpose (--update-goldens or the env var)."""
    return bool(config.getoption("--update-goldens")) or (
        os.environ.get("SHOTKIT_UPDATE_GOLDENS", "") == "1"
    )


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    """True when goldens are to be regenerated on purpose (--update-goldens or the env var)."""
    return _updating(request.config)


@pytest.fixture(scope="session")
def gl_problem() -> str | None:
    """None when an OpenGL context can be made in this process, else the reason."""
    from shotkit.render import gl

    return gl.probe()


@pytest.fixture(autouse=True)
def _skip_without_gl(request: pytest.FixtureRequest) -> None:
    """Tests marked ``render`` are skipped, with the reason, where no GL context exists."""
    if request.node.get_closest_marker("render") is not None:
        problem = request.getfixturevalue("gl_problem")
        if problem is not None:
            pytest.skip(f"no OpenGL context can be made: {problem}")


@pytest.fixture(scope="session")
def light_sphere_world() -> World:
    """The light_sphere scene (tests/lighting, tests/render)."""
    from shotkit.compile.compiler import build_world
    from shotkit.shotfile.load import load_scene

    scene, _, meshes = load_scene(
        Path(__file__).resolve().parents[1] / "scenes" / "light_sphere.yaml"
    )
    return build_world(scene, meshes)


_CLI_DATA = Path(__file__).resolve().parent / "cli" / "data"

#: The CLI's board scene with a pillar beside the board (an obstacle for the clearance).
_PILLAR_SCENE = (
    (_CLI_DATA / "board.yaml")
    .read_text(encoding="utf-8")
    .replace(
        "lights:\n",
        "  - name: pillar\n"
        "    shape: {kind: box, size: [0.2, 0.2, 2.0]}\n"
        "    pose: {position: [1.0, -1.0, 1.0]}\n"
        "lights:\n",
    )
)


def _tiny_with_pillar(tmp_path: Path, output: str = "") -> Path:
    """The CLI's tiny shot over the board and the pillar, ``output`` appended."""
    (tmp_path / "board.yaml").write_text(_PILLAR_SCENE, encoding="utf-8")
    shot = tmp_path / "tiny.yaml"
    shot.write_text(
        (_CLI_DATA / "tiny.yaml").read_text(encoding="utf-8") + output, encoding="utf-8"
    )
    return shot


@pytest.fixture
def tiny_with_pillar() -> Callable[..., Path]:
    """Factory: ``tiny_with_pillar(tmp_path, output="") -> shot path``: the CLI's tiny
    shot over its board with a pillar beside it (an obstacle), ``output`` appended."""
    return _tiny_with_pillar


# --------------------------------------------------------------------------- tiers

ROOT = Path(__file__).resolve().parents[1]
#: The example shots: shots/<name>.yaml by name.
EXAMPLES = {p.stem: p for p in sorted((ROOT / "shots").glob("*.yaml"))}
_TIERS = ("shots", "render", "slow")
#: Audit events of a new process.
_PROCESS_EVENTS = frozenset(
    {"subprocess.Popen", "os.fork", "os.forkpty", "os.posix_spawn", "os.spawn", "os.system"}
)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """A test with none of the tier marks is a ``unit`` test (``pytest -m unit``)."""
    for item in items:
        if not any(item.get_closest_marker(m) for m in _TIERS):
            item.add_marker(pytest.mark.unit)


class _UnitGuard:
    """What a ``unit`` test did that a unit test must not: start a process, make an
    OpenGL context, open a file of ``shots/`` (an audit hook sees every ``open`` and
    every new process, whoever asks; ``sys.addaudithook`` cannot be removed, so the
    hook is installed once and looks at ``active``)."""

    def __init__(self) -> None:
        self.active = False
        self.seen: list[str] = []
        self._shots = str(ROOT / "shots") + os.sep

    def __call__(self, event: str, args: tuple[Any, ...]) -> None:
        if not self.active:
            return
        if event in _PROCESS_EVENTS:
            self.seen.append(f"started a process ({event})")
        elif event == "open" and isinstance(args[0], str | Path):
            path = os.path.abspath(os.fspath(args[0]))
            if path.startswith(self._shots):
                self.seen.append(f"opened {os.path.relpath(path, ROOT)}")


_GUARD = _UnitGuard()


def pytest_configure(config: pytest.Config) -> None:
    sys.addaudithook(_GUARD)


@pytest.fixture(autouse=True)
def _unit_tier(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Any:
    """A ``unit`` test fails if it starts a process, makes an OpenGL context or opens
    an example shot: it belongs to the ``slow``, ``render`` or ``shots`` tier then."""
    if request.node.get_closest_marker("unit") is None:
        yield
        return
    from shotkit.render import gl

    def no_context(*args: Any, **kwargs: Any) -> Any:
        _GUARD.seen.append("made an OpenGL context")
        raise RuntimeError("a unit test made an OpenGL context: mark it render")

    monkeypatch.setattr(gl, "_new_offscreen", no_context)
    _GUARD.seen.clear()
    _GUARD.active = True
    try:
        yield
    finally:
        _GUARD.active = False
    if _GUARD.seen:
        seen = sorted(set(_GUARD.seen))
        more = f" and {len(seen) - 3} more" if len(seen) > 3 else ""
        pytest.fail(
            f"a unit test {', '.join(seen[:3])}{more}: mark it slow, render or shots",
            pytrace=False,
        )


# --------------------------------------------------------------------------- example shots


class ExampleRuns:
    """The one run of the example shots that every ``shots`` test reads.

    ``shotkit check`` runs the shots the selected tests name (their ``shots`` marks),
    once per session (shared by pytest-xdist's workers), in a subprocess, as CI and
    users run it: each shot's folder holds what
    ``render`` writes but the frames and the plots (``--no-plots``: no test reads them)
    (``trajectory.npz``, ``.csv``, ``summary.json``, the rendered camera) and
    ``check.json``; ``OUT/check-suite.json`` the suite.

    Attributes
    ----------
    out : Path
        The ``--out`` folder of the run.
    returncode : int
    stdout, stderr : str
    names : tuple of str
        The shots run.
    """

    def __init__(self, out: Path, names: tuple[str, ...], result: dict[str, Any]) -> None:
        self.out, self.names = out, names
        self.returncode: int = result["returncode"]
        self.stdout: str = result["stdout"]
        self.stderr: str = result["stderr"]
        self._traj: dict[str, Any] = {}
        self._plan: dict[str, Any] = {}

    @classmethod
    def shared(cls, root: Path, names: tuple[str, ...], update: bool) -> ExampleRuns:
        """The run in ``root/examples``: made by the first worker of the session that
        asks (pytest-xdist), under a lock, and read by the others."""
        import fcntl
        import subprocess

        folder = root / "examples"
        with open(root / "examples.lock", "a+b") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            done = folder / "run.json"
            if done.is_file():
                result = json.loads(done.read_text(encoding="utf-8"))
                if tuple(result["names"]) != names:
                    raise RuntimeError(f"workers selected other shots: {result['names']}")
            else:
                folder.mkdir(parents=True, exist_ok=True)
                out = folder / "out"
                args = [str(Path(sys.executable).parent / "shotkit"), "check"]
                args += [str(EXAMPLES[n]) for n in names]
                # --jobs 1: the shots in this one process. Pool workers (forked or
                # spawned) have died of heap corruption inside Mesa's segmentation
                # pass ('free(): corrupted unsorted chunks') in 2 of 4 clean-clone CI
                # runs and 4 of 18 zoo runs on 2 jobs, taking every shots test with
                # them; no in-process run has (about 300 shot runs). The crash is
                # open; tests/cli/test_jobs.py still runs --jobs.
                args += ["--out", str(out), "--jobs", "1"]
                args += ["--no-plots"]
                args += ["--update"] if update else []
                res = subprocess.run(args, capture_output=True, text=True, check=False)
                result = {
                    "names": list(names),
                    "returncode": res.returncode,
                    "stdout": res.stdout,
                    "stderr": res.stderr,
                }
                done.write_text(json.dumps(result), encoding="utf-8")
        return cls(folder / "out", names, result)

    def folder(self, name: str) -> Path:
        """The run's folder of shot ``name``."""
        if name not in self.names:
            raise KeyError(f"{name} is not in the run: name it in the test's shots mark")
        return self.out / name

    def trajectory(self, name: str) -> Any:
        """The measured Trajectory of shot ``name`` (its ``trajectory.npz``)."""
        from shotkit.trajectory import Trajectory

        if name not in self._traj:
            path = self.folder(name) / "trajectory.npz"
            if not path.is_file():
                pytest.fail(f"shotkit check wrote no {path}:\n{self.stderr}", pytrace=False)
            self._traj[name] = Trajectory.load(path)
        return self._traj[name]

    def plan(self, name: str) -> Any:
        """The compiled Plan of shot ``name`` (compiled here, not simulated)."""
        from shotkit.api import compile_shot, load_shot

        if name not in self._plan:
            self._plan[name] = compile_shot(load_shot(EXAMPLES[name]))
        return self._plan[name]

    def run(self, name: str) -> tuple[Any, Any]:
        """``(plan, trajectory)`` of shot ``name``."""
        return self.plan(name), self.trajectory(name)


@pytest.fixture(scope="session")
def example_runs(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> ExampleRuns:
    """The shared run of the example shots named by the selected tests' ``shots`` marks
    (``@pytest.mark.shots("museum_full")``; a mark without names: every shot). Skipped
    where no OpenGL context can be made (lighting renders in the loop, visibility and
    the report's pictures after it)."""
    names: set[str] = set()
    for item in request.session.items:
        for mark in item.iter_markers("shots"):
            names.update(mark.args or EXAMPLES)
    unknown = sorted(names - set(EXAMPLES))
    if unknown:
        raise pytest.UsageError(f"shots marks name no example shot: {unknown}")
    ordered = tuple(n for n in EXAMPLES if n in names)
    problem = request.getfixturevalue("gl_problem")
    if problem is not None:  # lighting renders in the loop, visibility after it
        pytest.skip(f"the example shots' run needs an OpenGL context: {problem}")
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):  # one run for every worker of the session
        root = root.parent
    return ExampleRuns.shared(root, ordered, _updating(request.config))


# --------------------------------------------------------------------------- small disks


@pytest.fixture
def tmpfs(tmp_path: Path) -> Callable[[str], Path]:
    """Factory: ``tmpfs("size=64k")`` mounts a tmpfs of those options at a new folder of
    ``tmp_path`` (a real full disk: ENOSPC), unmounted after the test; the test is skipped
    with the reason where mounting is not permitted (root only). Mounting runs a
    process: tests that take it are ``slow``."""
    import subprocess

    mounted: list[Path] = []

    def mount(options: str) -> Path:
        disk = tmp_path / f"disk{len(mounted)}"
        disk.mkdir()
        try:
            done = subprocess.run(
                ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(disk)],
                capture_output=True,
                text=True,
                check=False,
            )
        except OSError as exc:
            pytest.skip(f"cannot run mount: {exc}")
        if done.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip() or done.returncode}")
        mounted.append(disk)
        return disk

    yield mount
    for disk in mounted:
        subprocess.run(["umount", "-l", str(disk)], check=False)


def capsule_person(
    name: str, x: float, y: float, to: tuple[float, float] | None = None, until: float = 3.0
) -> dict[str, Any]:
    """A person at ``(x, y)``: a capsule (radius 0.22 m, 1.75 m tall) with a ``head``
    anchor; with ``to``, walking there in a straight line (waypoints) by ``until`` s."""
    obj: dict[str, Any] = {
        "name": name,
        "shape": {"kind": "capsule", "radius": 0.22, "height": 1.75},
        "pose": {"position": [x, y, 0.875]},
        "anchors": {"head": [0, 0, 0.72]},
    }
    if to is not None:
        obj["motion"] = {
            "kind": "waypoints",
            "points": [
                {"t": 0.0, "position": [x, y, 0.875]},
                {"t": until, "position": [to[0], to[1], 0.875]},
            ],
        }
    return obj


def group_shot(
    shot: str,
    people: list[dict[str, Any]],
    *,
    eye: tuple[float, float] = (1.8, 5.0),
    duration: float = 4.0,
    size: float = 0.5,
    radius: float = 0.15,
    targets: list[Any] | None = None,
    **task: Any,
) -> dict[str, Any]:
    """Shot ``shot``: a group of ``people`` (:func:`capsule_person`) framed by their
    heads, the camera at the origin at height ``eye[0]`` looking +y at
    ``(0, eye[1], 1.5)`` (64 x 36 px, fov 50); ``targets`` in place of the heads,
    ``task`` more keys of the group entry."""
    return {
        "name": shot,
        "scene": {"objects": people},
        "camera": {
            "fov": 50,
            "resolution": [64, 36],
            "position": [0.0, 0.0, eye[0]],
            "look_at": [0.0, eye[1], 1.5],
        },
        "timing": {"duration": duration, "dt": 0.02},
        "task": [
            {
                "kind": "group",
                "targets": targets
                if targets is not None
                else [{"at": f"{p['name']}.head", "radius": radius} for p in people],
                "desired": {"fraction": [[0.5, 0.45]], "size": size},
                **task,
            }
        ],
    }


def walking_pair_shot(
    name: str, camera: dict[str, Any], side: str, duration: float, dt: float
) -> dict[str, Any]:
    """A newcomer's over-the-shoulder walk (README only, defaults): Alice and Bob walking
    side by side along +x at 0.8 m/s, an ``external_view`` of Alice over Bob's shoulder
    kept on ``side``, the camera as ``camera`` gives it."""

    def person(who: str, y: float, r: float, h: float, anchors: dict) -> dict[str, Any]:
        return {
            "name": who,
            "shape": {"kind": "capsule", "radius": r, "height": h},
            "pose": {"position": [-3.0, y, h / 2]},
            "anchors": anchors,
            "motion": {"kind": "line", "direction": [1, 0, 0], "speed": 0.8},
        }

    return {
        "name": name,
        "scene": {
            "objects": [
                person("alice", 0.0, 0.22, 1.65, {"head": [0, 0, 0.68]}),
                person("bob", 1.0, 0.25, 1.8, {"head": [0, 0, 0.72], "shoulder": [0, 0.05, 0.5]}),
            ]
        },
        "camera": camera,
        "timing": {"duration": duration, "dt": dt},
        "move": {
            "kind": "external_view",
            "subject": "alice.head",
            "other": "bob.shoulder",
            "side": side,
            "at": [0.4, 0.4],
            "other_at": [0.8, 0.6],
        },
    }


# ----------------------------------------------------------------------------- turning
# Objects only translate today; a subject that turns is this (the facing lookups and the
# vantage feed-forward are tested with it).


@dataclass(frozen=True)
class Turning(SceneObject):
    """A test object that turns about the world z at ``rate`` (rad/s) and walks along
    ``velocity``: the pose and twist a turning subject will have."""

    rate: float = 0.0
    velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def pose(self, t: float) -> np.ndarray:
        T = self.T_wo.copy()
        T[:3, :3] = so3_exp(np.array([0.0, 0.0, self.rate * t])) @ self.T_wo[:3, :3]
        T[:3, 3] = self.T_wo[:3, 3] + np.asarray(self.velocity) * t
        return T

    def twist(self, t: float) -> np.ndarray:
        p = self.pose(t)[:3, 3]
        w = np.array([0.0, 0.0, self.rate])
        return np.r_[np.asarray(self.velocity) - np.cross(w, p), w]


# ----------------------------------------------------------------------------- glTF validator
# Here, not in tests/export/conftest.py: the edit's tests use it too, and pytest 7.4 (the
# floor) cannot import a sibling folder's conftest while collecting.

VALIDATOR_JS = """
const v = require('gltf-validator'); const fs = require('fs');
v.validateBytes(new Uint8Array(fs.readFileSync(process.argv[2])))
  .then(r => console.log(JSON.stringify(r.issues)))
  .catch(e => { console.error(String(e)); process.exit(1); });
"""


@pytest.fixture(scope="session")
def gltf_validator(tmp_path_factory) -> Path:
    """A node script that prints the Khronos glTF-Validator's issues of a file.

    The npm package ``gltf-validator`` is taken from ``$SHOTKIT_GLTF_VALIDATOR`` (a
    folder holding ``node_modules``, as .ci/run installs it) or installed here with npm;
    the test is skipped only when node or npm is not on this machine.
    """
    node, npm = shutil.which("node"), shutil.which("npm")
    if node is None or npm is None:
        pytest.skip("node and npm are needed for the Khronos glTF-Validator (npm gltf-validator)")
    folder = (
        Path(os.environ.get("SHOTKIT_GLTF_VALIDATOR", ""))
        if os.environ.get("SHOTKIT_GLTF_VALIDATOR")
        else tmp_path_factory.mktemp("gltf-validator")
    )
    if not (folder / "node_modules" / "gltf-validator").is_dir():
        subprocess.run(
            [npm, "install", "--silent", "--no-audit", "--no-fund", "--prefix", str(folder),
             "gltf-validator@2.0.0-dev.3.10"],
            check=True,
            timeout=600,
        )  # fmt: skip
    script = folder / "validate.js"
    script.write_text(VALIDATOR_JS, encoding="utf-8")
    return script


def validate_glb(script: Path, glb: Path) -> dict:
    """The validator's ``issues`` of ``glb``."""
    out = subprocess.run(
        ["node", str(script), str(glb)],
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
        env={"NODE_PATH": str(script.parent / "node_modules"), "PATH": os.environ["PATH"]},
    )
    return json.loads(out.stdout)
