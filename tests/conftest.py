"""Shared helpers of the numeric test tier.

Helpers are exposed as fixtures (factories), so test modules never import this file.
All randomness is seeded: every test that draws numbers asks for the ``rng`` fixture.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.compile.plan import FeatureTask, Plan, StopSettings
from shotkit.features.point import PointFeature
from shotkit.geometry import se3
from shotkit.geometry.camera import PinholeCamera
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.rotations import look_at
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
        help="rewrite tests/golden/*.npz from the current code (or SHOTKIT_UPDATE_GOLDENS=1)",
    )


@pytest.fixture
def update_goldens(request: pytest.FixtureRequest) -> bool:
    """True when goldens are to be regenerated on purpose (--update-goldens or the env var)."""
    import os

    return bool(request.config.getoption("--update-goldens")) or (
        os.environ.get("SHOTKIT_UPDATE_GOLDENS", "") == "1"
    )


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
