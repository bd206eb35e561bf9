"""A new kind touches one module: toy kinds registered here alone run end to end.

The toy feature ``midpoint`` (the image centroid of two points) and the toy secondary
cost ``toward_goal`` are defined in this module only, model and builder side by side,
and registered with ``FEATURES.add`` / ``SECONDARY.add``. A shot using them validates,
compiles, renders through the CLI, appears in the JSON Schema, gets its references
checked and located, and is listed in "expected one of" messages.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar, Literal

import numpy as np
import pytest
from pydantic import Field
from typer.testing import CliRunner

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.cli import make_app
from shotkit.features.centroid import CentroidFeature
from shotkit.features.sources import FeatureBuild, points_source
from shotkit.geometry.types import Pose
from shotkit.scene.world import World
from shotkit.shotfile.common import Ref, Vec3
from shotkit.shotfile.features import FEATURES, _PointLike
from shotkit.shotfile.registry import Kinds, SecondaryEntry, kinds_of
from shotkit.shotfile.secondary import SECONDARY
from shotkit.tasks.secondary import MoveToward

DATA = Path(__file__).resolve().parents[1] / "cli" / "data"


def build_midpoint(entry: MidpointSpec, world: World) -> FeatureBuild:
    return FeatureBuild(CentroidFeature(n=2), points_source(world, entry.ends))


class MidpointSpec(_PointLike):
    """Toy: the image centroid of two points."""

    kind: Literal["midpoint"]
    ends: tuple[Ref, Ref] = Field(description="the two points")
    builder: ClassVar[Any] = build_midpoint


def build_toward_goal(
    entry: TowardGoalSpec,
    world: World,
    *,
    name: str,
    task_objects: tuple[str, ...] = (),
    start: Pose | None = None,
) -> MoveToward:
    return MoveToward(np.asarray(entry.goal, dtype=np.float64), name)


class TowardGoalSpec(SecondaryEntry):
    """Toy: pull the camera toward a point."""

    kind: Literal["toward_goal"]
    goal: Vec3
    builder: ClassVar[Any] = build_toward_goal


SHOT = """\
name: toy
scene: {scene}
camera:
  fov: 60
  resolution: [64, 48]
  position: [0.3, -1.6, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {{duration: 0.5, dt: 0.01, fps: 10}}
task:
  - kind: midpoint
    name: middle
    ends: [board.tl, {far}]
    desired: {{fraction: [[0.35, 0.6]]}}
control: {{gain: 4.0, profile: paper, solver: qp}}  # unlimited: 0.5 s at the limits is short
secondary:
  - kind: toward_goal
    goal: [0.0, -1.4, 1.0]
    weight: 0.5
"""


@pytest.fixture
def toy_kinds() -> Iterator[None]:
    FEATURES.add(MidpointSpec)
    SECONDARY.add(TowardGoalSpec)
    try:
        yield
    finally:
        FEATURES.remove(MidpointSpec)
        SECONDARY.remove(TowardGoalSpec)


def _write(tmp_path: Path, far: str = "board.br") -> Path:
    path = tmp_path / "toy.yaml"
    path.write_text(SHOT.format(scene=DATA / "board.yaml", far=far), encoding="utf-8")
    return path


@pytest.mark.render
@pytest.mark.slow
def test_toy_kinds_render_end_to_end(toy_kinds: None, tmp_path: Path) -> None:
    shot = _write(tmp_path)
    out = tmp_path / "out"
    result = CliRunner().invoke(make_app(), ["render", str(shot), "--out", str(out), "-q"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["steps"] == 51
    header = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()[0]
    assert "toward_goal" in header  # the toy cost's column
    plan = compile_shot(load_shot(shot))
    assert [t.name for t in plan.tasks] == ["middle"]
    assert isinstance(plan.tasks[0].feature, CentroidFeature)
    traj = simulate(plan)
    e = np.linalg.norm(traj.e, axis=1)
    assert e[-1] < 0.2 * e[0]  # the toy feature is servoed: its error falls


def test_toy_kinds_are_in_the_schema(toy_kinds: None) -> None:
    result = CliRunner().invoke(make_app(), ["schema"])
    assert result.exit_code == 0
    assert "midpoint" in result.stdout and "toward_goal" in result.stdout
    assert "Toy: the image centroid of two points." in result.stdout


def test_toy_references_are_checked_and_located(toy_kinds: None, tmp_path: Path) -> None:
    shot = _write(tmp_path, far="board.nowhere")
    result = CliRunner().invoke(make_app(), ["validate", str(shot)])
    assert result.exit_code == 2
    assert f"{shot}:12:22: task[0].ends[1]: object 'board' has no anchor 'nowhere'" in (
        result.stderr
    )


def test_without_registration_the_kind_is_unknown(tmp_path: Path) -> None:
    shot = _write(tmp_path)
    result = CliRunner().invoke(make_app(), ["validate", str(shot)])
    assert result.exit_code == 2
    assert "unknown kind 'midpoint'; expected one of: point, points" in result.stderr
    assert "unknown kind 'toward_goal'; expected one of: move_toward" in result.stderr


def test_registry_refuses_clashes_and_bad_models() -> None:
    class Again(SecondaryEntry):
        kind: Literal["keep_distance"]

    with pytest.raises(ValueError, match="already registered"):
        SECONDARY.add(Again)
    with pytest.raises(TypeError, match="derives from"):
        FEATURES.add(TowardGoalSpec)  # type: ignore[arg-type]

    class NoKind(SecondaryEntry):
        pass

    with pytest.raises(TypeError, match="kind: Literal"):
        kinds_of(NoKind)
    kinds: Kinds[SecondaryEntry] = Kinds("toy", SecondaryEntry, (TowardGoalSpec,))
    assert list(kinds) == [TowardGoalSpec] and "toward_goal" in kinds
    kinds.remove(TowardGoalSpec)
    assert list(kinds) == []
