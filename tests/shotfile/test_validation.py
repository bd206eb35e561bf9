"""Validation errors as located one-line reports, on a toy model."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import pytest
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from shotkit.errors import SpecError
from shotkit.shotfile.validation import format_validation_error, validate
from shotkit.shotfile.yamlio import load_yaml, parse_yaml


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Point(Strict):
    kind: Literal["point"]
    at: tuple[float, float]
    gain: float = 1.0

    @field_validator("gain")
    @classmethod
    def _positive(cls, v: float) -> float:
        if v <= 0:
            raise ValueError("gain must be positive")
        return v


class Line(Strict):
    kind: Literal["line"]
    through: list[tuple[float, float]]


class Circle(Strict):
    kind: Literal["circle"]
    centre: tuple[float, float]
    radius: float = Field(gt=0)


class Desired(Strict):
    from_camera: tuple[float, float, float]


class Points(Strict):
    kind: Literal["points"]
    points: list[str]
    desired: Desired


Task = Annotated[Point | Line | Circle | Points, Field(discriminator="kind")]


class Adaptive(Strict):
    start: float
    end: float


class Stage(Strict):
    name: str
    tasks: list[Task]


class Camera(Strict):
    fov: float


class Rig(Strict):
    rail: str


class Doc(Strict):
    name: str
    duration: float = 1.0
    stages: list[Stage]
    mount: Camera | Rig | None = None
    weights: dict[int, float] = {}
    gain: Annotated[float, Field(gt=0)] | Adaptive = 1.0


GOOD = """\
name: demo
stages:
  - name: intro
    tasks:
      - {kind: point, at: [0.1, -0.2]}
      - kind: line
        through: [[0, 0], [1, 1]]
"""


def problems(text: str, model: type[BaseModel] = Doc) -> list[str]:
    doc = parse_yaml(text, "shots/demo.yaml")
    with pytest.raises(SpecError) as info:
        validate(model, doc)
    assert info.value.exit_code == 2
    return info.value.lines()


def test_valid_document_validates() -> None:
    doc = validate(Doc, parse_yaml(GOOD, "shots/demo.yaml"))
    assert isinstance(doc, Doc)
    assert isinstance(doc.stages[0].tasks[1], Line)
    assert doc.stages[0].tasks[1].through == [(0.0, 0.0), (1.0, 1.0)]


def test_unknown_key_with_suggestion() -> None:
    text = GOOD.replace("    tasks:", "    taks:")
    assert problems(text) == [
        "shots/demo.yaml:3:5: stages[0].tasks: required field is missing",
        "shots/demo.yaml:4:5: stages[0].taks: unknown field 'taks'; did you mean 'tasks'?",
    ]


def test_no_suggestion_of_a_field_already_given() -> None:
    text = GOOD.replace("  - name: intro\n", "  - name: intro\n    taks: []\n")
    assert problems(text) == ["shots/demo.yaml:4:5: stages[0].taks: unknown field 'taks'"]


def test_unknown_key_suggests_within_the_union_member() -> None:
    text = GOOD.replace("{kind: point, at: [0.1, -0.2]}", "{kind: point, at: [0, 0], gian: 2}")
    assert problems(text) == [
        "shots/demo.yaml:5:35: stages[0].tasks[0].gian: unknown field 'gian'; did you mean 'gain'?",
    ]


def test_unknown_key_without_close_match_or_model() -> None:
    text = "name: x\nstages: []\nzzz: 1\n"
    assert problems(text) == ["shots/demo.yaml:3:1: zzz: unknown field 'zzz'"]
    doc = parse_yaml("stages: []\nnmae: x\n", "d.yaml")
    with pytest.raises(ValidationError) as info:
        Doc.model_validate(doc.data)
    assert format_validation_error(info.value, doc) == [
        "d.yaml:1:1: name: required field is missing",
        "d.yaml:2:1: nmae: unknown field 'nmae'",
    ]
    assert format_validation_error(info.value, doc, Doc) == [
        "d.yaml:1:1: name: required field is missing",
        "d.yaml:2:1: nmae: unknown field 'nmae'; did you mean 'name'?",
    ]


def test_wrong_type() -> None:
    assert problems("name: demo\nduration: long\nstages: []\n") == [
        "shots/demo.yaml:2:11: duration: input should be a valid number, unable to parse "
        "string as a number (got 'long')",
    ]


def test_wrong_type_mapping_expected() -> None:
    assert problems("name: demo\nstages: [5]\n") == [
        "shots/demo.yaml:2:10: stages[0]: expected a mapping (got 5)"
    ]


def test_unquoted_yes_for_a_string() -> None:
    assert problems("name: yes\nstages: []\n") == [
        "shots/demo.yaml:1:7: name: input should be a valid string (got true; YAML reads "
        "unquoted yes/no/on/off/true/false as booleans: quote it)",
    ]


def test_unknown_kind() -> None:
    text = GOOD.replace("- kind: line", "- kind: lin")
    assert problems(text) == [
        "shots/demo.yaml:6:15: stages[0].tasks[1].kind: unknown kind 'lin'; "
        "expected one of: point, line, circle, points; did you mean 'line'?",
    ]


def test_missing_kind_lists_the_kinds() -> None:
    text = GOOD.replace("- kind: line\n        through", "- through")
    assert problems(text) == [
        "shots/demo.yaml:6:9: stages[0].tasks[1].kind: required field is missing; "
        "expected one of: point, line, circle, points",
    ]


def test_missing_field_points_at_the_mapping() -> None:
    text = GOOD.replace("{kind: point, at: [0.1, -0.2]}", "{kind: point}")
    assert problems(text) == [
        "shots/demo.yaml:5:9: stages[0].tasks[0].at: required field is missing",
    ]
    assert problems("stages: []\n") == ["shots/demo.yaml:1:1: name: required field is missing"]


def test_missing_tuple_item() -> None:
    text = GOOD.replace("at: [0.1, -0.2]", "at: [0.1]")
    assert problems(text) == ["shots/demo.yaml:5:27: stages[0].tasks[0].at[1]: missing item"]


def test_deep_nested_error_in_a_list_item() -> None:
    text = GOOD.replace("through: [[0, 0], [1, 1]]", "through: [[0, 0], [1, 1], [2, two]]")
    assert problems(text) == [
        "shots/demo.yaml:7:39: stages[0].tasks[1].through[2][1]: input should be a valid "
        "number, unable to parse string as a number (got 'two')",
    ]


def test_value_error_prefix_removed_and_constraint_shows_value() -> None:
    text = GOOD + "      - {kind: circle, centre: [0, 0], radius: -1}\n"
    text = text.replace("at: [0.1, -0.2]}", "at: [0.1, -0.2], gain: 0}")
    assert problems(text) == [
        "shots/demo.yaml:5:46: stages[0].tasks[0].gain: gain must be positive",
        "shots/demo.yaml:8:48: stages[0].tasks[2].radius: input should be greater than 0 (got -1)",
    ]


def test_all_problems_in_one_pass_sorted_by_line() -> None:
    text = """\
stages:
  - name: intro
    tasks:
      - {kind: point, at: [0, 0], gian: 2}
      - {kind: square}
duration: slow
"""
    assert problems(text) == [
        "shots/demo.yaml:1:1: name: required field is missing",
        "shots/demo.yaml:4:35: stages[0].tasks[0].gian: unknown field 'gian'; did you mean 'gain'?",
        "shots/demo.yaml:5:16: stages[0].tasks[1].kind: unknown kind 'square'; "
        "expected one of: point, line, circle, points",
        "shots/demo.yaml:6:11: duration: input should be a valid number, unable to parse "
        "string as a number (got 'slow')",
    ]


def test_plain_union_names_the_member() -> None:
    text = "name: x\nstages: []\nmount: {fvo: 60}\n"
    assert problems(text) == [
        "shots/demo.yaml:3:8: mount.fov: required field is missing (as Camera)",
        "shots/demo.yaml:3:8: mount.rail: required field is missing (as Rig)",
        "shots/demo.yaml:3:9: mount.fvo: unknown field 'fvo' (as Camera); did you mean 'fov'?",
        "shots/demo.yaml:3:9: mount.fvo: unknown field 'fvo' (as Rig)",
    ]


def test_invalid_dict_key() -> None:
    text = "name: x\nstages: []\nweights:\n  1: 0.5\n  two: 1.0\n"
    assert problems(text) == [
        "shots/demo.yaml:5:3: weights.two: invalid key: input should be a valid integer, "
        "unable to parse string as an integer (got 'two')",
    ]


def test_error_inside_aliased_data_points_at_the_anchor() -> None:
    text = """\
name: x
defaults: &d {kind: point, at: [0, zero]}
stages:
  - name: a
    tasks: [*d]
"""
    assert problems(text) == [
        "shots/demo.yaml:2:1: defaults: unknown field 'defaults'",
        "shots/demo.yaml:2:36: stages[0].tasks[0].at[1]: input should be a valid number, "
        "unable to parse string as a number (got 'zero')",
    ]


def test_validate_reads_a_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("shots").mkdir()
    Path("shots/demo.yaml").write_text(GOOD.replace("name: demo", "name: [demo]"))
    with pytest.raises(SpecError) as info:
        validate(Doc, load_yaml(Path("shots/demo.yaml")))
    assert info.value.lines() == [
        "shots/demo.yaml:1:7: name: input should be a valid string (got a list)"
    ]


POINTS = """\
name: demo
stages:
  - name: intro
    tasks:
      - kind: points
        points: [a, b]
        desired: {from_camra: [0, 0, 1]}
"""


def test_a_tag_that_is_also_a_field_name() -> None:
    assert problems(POINTS) == [
        "shots/demo.yaml:7:18: stages[0].tasks[0].desired.from_camera: required field is missing",
        "shots/demo.yaml:7:19: stages[0].tasks[0].desired.from_camra: unknown field "
        "'from_camra'; did you mean 'from_camera'?",
    ]
    # without the model, the data alone tells the tag from the field
    doc = parse_yaml(POINTS, "shots/demo.yaml")
    loc = ("stages", 0, "tasks", 0, "points", "desired", "from_camra")
    assert doc.locate(loc, key=True) == (7, 19)
    assert doc.locate(("stages", 0, "tasks", 0, "points", 1)) == (6, 21)
    assert doc.locate(("stages", 0, "tasks", 0, "points", "points", 1)) == (6, 21)


def test_typo_in_the_discriminator() -> None:
    text = POINTS.replace("- kind: points", "- knid: points")
    assert problems(text) == [
        "shots/demo.yaml:5:9: stages[0].tasks[0].kind: required field is missing; "
        "expected one of: point, line, circle, points; is 'knid' a typo for 'kind'?",
    ]


def test_union_member_as_last_component() -> None:
    assert problems("name: x\nstages: []\ngain: fast\n") == [
        "shots/demo.yaml:3:7: gain: input should be a valid number, unable to parse string as "
        "a number (got 'fast') (as float)",
        "shots/demo.yaml:3:7: gain: expected a mapping (got 'fast') (as Adaptive)",
    ]
