"""``expect:`` checks are a registry (issue 25, item 3): the built-ins in their order, the
model built from it, and a toy check registered here alone validated, located, in the
schema and in messages, and evaluated after the built-ins."""

from __future__ import annotations

import ast
import pickle
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest
from pydantic import Field
from typer.testing import CliRunner

from shotkit.api import compile_shot, load_shot, simulate
from shotkit.check.expectations import CheckResult, at_most, evaluate
from shotkit.cli import make_app
from shotkit.cli.schema import schema_text
from shotkit.compile.plan import Plan
from shotkit.shotfile import expect as expect_module
from shotkit.shotfile.common import Loc, NonNegative, Positive
from shotkit.shotfile.expect import BUILTIN_CHECKS, CHECKS, ExpectSpec, expect_model
from shotkit.shotfile.registry import Check, CheckEntry, Checks
from shotkit.shotfile.shot import shot_model
from shotkit.trajectory import Trajectory

DATA = Path(__file__).resolve().parents[1] / "cli" / "data"


def travel(
    spec: TravelExpect, plan: Plan, traj: Trajectory, summary: dict[str, Any], loc: Loc
) -> list[CheckResult]:
    """Toy evaluator: the camera centre's path length (m) at most ``spec.max``."""
    path = float(np.linalg.norm(np.diff(traj.T_wc[:, :3, 3], axis=0), axis=1).sum())
    return [at_most("travel", path, spec.max, (*loc, "max"), "camera path length (m)")]


class TravelExpect(CheckEntry):
    """Toy: the camera's path length."""

    key: ClassVar[str] = "travel"
    key_description: ClassVar[str] = "toy: how far the camera may travel"
    evaluator: ClassVar[Any] = travel

    max: NonNegative = Field(description="longest path of the camera centre (m)")


SHOT = """\
name: toy
scene: {scene}
camera:
  fov: 60
  resolution: [64, 48]
  position: [0.3, -1.6, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {{duration: 0.4, dt: 0.02, fps: 10}}
task:
  - kind: points
    name: corners
    points: [board.tl, board.tr, board.br, board.bl]
    desired: {{from_camera: {{position: [0.0, -1.2, 1.0], look_at: [0, 0, 1]}}}}
control: {{gain: 2.0, profile: paper}}
expect:
  travel: {travel}
  final_error: 10.0
  defaults: false
"""


@pytest.fixture
def toy_check() -> Iterator[None]:
    CHECKS.add(TravelExpect)
    try:
        yield
    finally:
        CHECKS.remove(TravelExpect)


def _write(tmp_path: Path, travel: str = "{max: 10}") -> Path:
    path = tmp_path / "toy.yaml"
    path.write_text(SHOT.format(scene=DATA / "board.yaml", travel=travel), encoding="utf-8")
    return path


def test_the_builtin_checks_are_the_keys_of_expect_in_evaluation_order() -> None:
    order = ["converged", "final_error", "visibility", "clearance", "framing", "motion"]
    order += ["distance", "horizon", "hold", "side", "vantage"]
    order += ["headroom", "lead_room", "thirds", "shot_size", "balance"]  # composition
    assert [c.key for c in CHECKS] == order
    assert list(ExpectSpec.model_fields) == [*order, "defaults", "golden"]
    assert expect_model() is ExpectSpec
    assert shot_model().model_fields["expect"].annotation == ExpectSpec | None
    assert CHECKS.builtin == BUILTIN_CHECKS
    # each built-in names its evaluator in its own module of shotkit/check/checks/
    assert [c.evaluator for c in CHECKS] == [
        f"shotkit.check.checks.{key}:evaluate" for key in order
    ]
    assert all(callable(c.function()) for c in CHECKS)


def test_the_static_view_of_the_model_has_every_builtin_key() -> None:
    """``ExpectBase``'s TYPE_CHECKING annotations (what mypy sees) are the model's fields."""
    tree = ast.parse(Path(expect_module.__file__).read_text(encoding="utf-8"))
    base = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "ExpectBase")
    block = next(n for n in base.body if isinstance(n, ast.If))
    names = [n.target.id for n in block.body if isinstance(n, ast.AnnAssign)]  # type: ignore[union-attr]
    assert names == list(ExpectSpec.model_fields)


def test_a_registered_check_is_validated_and_in_the_schema(toy_check: None, tmp_path: Path) -> None:
    model = expect_model()
    assert issubclass(model, ExpectSpec) and "travel" in model.model_fields
    e = model.model_validate({"travel": {"max": 2}})
    assert e.travel.max == 2.0  # type: ignore[attr-defined]
    assert "travel" in e.model_fields_set
    assert shot_model().model_fields["expect"].annotation == model | None
    text = schema_text()
    assert "toy: how far the camera may travel" in text and "TravelExpect" in text
    runner = CliRunner()
    shot = _write(tmp_path, "{max: -1}")
    result = runner.invoke(make_app(), ["validate", str(shot)])
    assert result.exit_code == 2
    assert f"{shot}:16:17: expect.travel.max: input should be greater than or equal to 0" in (
        result.stderr
    )
    shot = _write(tmp_path, "{maxx: 1}")
    result = runner.invoke(make_app(), ["validate", str(shot)])
    assert result.exit_code == 2
    assert (
        f"{shot}:16:12: expect.travel.maxx: unknown field 'maxx'; did you mean 'max'?"
        in result.stderr
    )
    assert runner.invoke(make_app(), ["validate", str(_write(tmp_path))]).exit_code == 0


def test_without_registration_the_key_is_unknown(tmp_path: Path) -> None:
    shot = _write(tmp_path)
    result = CliRunner().invoke(make_app(), ["validate", str(shot)])
    assert result.exit_code == 2
    assert f"{shot}:16:3: expect.travel: unknown field 'travel'" in result.stderr
    assert "TravelExpect" not in schema_text()


def test_a_registered_check_is_evaluated_after_the_builtins(
    toy_check: None, tmp_path: Path
) -> None:
    shot = load_shot(_write(tmp_path))
    plan = compile_shot(shot)
    traj = simulate(plan)
    summary = {"final_error": float(np.linalg.norm(traj.e[-1]))}
    checks = evaluate(shot.spec.expect, plan, traj, summary)
    assert [c.name for c in checks] == ["final_error", "travel"]
    toy = checks[1]
    path = float(np.linalg.norm(np.diff(traj.T_wc[:, :3, 3], axis=0), axis=1).sum())
    assert 0.05 < toy.figure == path < 10  # type: ignore[operator]
    assert toy.passed and toy.loc == ("expect", "travel", "max")
    assert toy.threshold == "<= 10"
    tight = load_shot(_write(tmp_path, "{max: 0.001}"))
    failed = evaluate(tight.spec.expect, plan, traj, summary)[1]
    assert not failed.passed and failed.message.startswith("camera path length (m) ")


def test_the_registry_refuses_taken_keys_and_bad_checks() -> None:
    class Again(CheckEntry):
        key: ClassVar[str] = "motion"
        evaluator: ClassVar[Any] = travel

    with pytest.raises(ValueError, match="already registered"):
        CHECKS.add(Again)
    for key in ("golden", "defaults", "model_copy", "_private"):
        with pytest.raises(ValueError, match="is taken"):
            CHECKS.add(Check(key, bool, "", travel))

    class NoKey(CheckEntry):
        evaluator: ClassVar[Any] = travel

    class NoEvaluator(CheckEntry):
        key: ClassVar[str] = "nothing"

    with pytest.raises(TypeError, match="needs key"):
        CHECKS.add(NoKey)
    with pytest.raises(TypeError, match="names no evaluator"):
        CHECKS.add(NoEvaluator)
    with pytest.raises(TypeError, match="CheckEntry model"):
        CHECKS.add(dict)  # type: ignore[arg-type]
    assert [c.key for c in CHECKS] == [c.key for c in BUILTIN_CHECKS]
    # the same check again is no clash; a list check takes one item at least
    mine = Checks([TravelExpect, Check("close", Positive, "a scalar", travel)])
    assert mine.add(TravelExpect) == Check.of(TravelExpect)
    assert [c.key for c in mine] == ["travel", "close"] and "close" in mine
    many = Check.of(type("ManyTravel", (TravelExpect,), {"many": True}))
    assert many.min_length == 1 and many.value == list[many.value.__args__[0]]  # type: ignore[attr-defined]
    mine.remove(TravelExpect)
    assert [c.key for c in mine] == ["close"]


def test_a_value_of_the_built_model_pickles_to_the_registry_model(toy_check: None) -> None:
    """What a worker process is sent: the model expect_model() built is no module attribute."""
    value = expect_model().model_validate({"travel": {"max": 2}, "motion": {"speed": 1}})
    back = pickle.loads(pickle.dumps(value))
    assert type(back) is expect_model() and back == value
    assert back.model_fields_set == {"travel", "motion"}
    assert back.motion.model_fields_set == {"speed"}  # type: ignore[union-attr]
    plain = ExpectSpec.model_validate({"final_error": 1})
    assert type(pickle.loads(pickle.dumps(plain))) is ExpectSpec
