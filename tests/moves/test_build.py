"""Shot-file models of the moves: validation, builders, references."""

from __future__ import annotations

import math
from typing import Annotated

import numpy as np
import pytest
from pydantic import Field, TypeAdapter, ValidationError

from shotkit.moves.curves import CircleCurve, PolylineCurve, SplineCurve
from shotkit.moves.follow import TrajectoryFollowing
from shotkit.moves.horizon import LevelHorizon
from shotkit.moves.side import KeepSide
from shotkit.scene.world import BoxShape, SceneObject, World
from shotkit.shotfile.moves import FollowCurveSpec, KeepSideSpec, LevelHorizonSpec
from shotkit.shotfile.registry import resolve

MOVE_SPECS = (FollowCurveSpec, LevelHorizonSpec, KeepSideSpec)
ADAPTER: TypeAdapter = TypeAdapter(
    Annotated[FollowCurveSpec | LevelHorizonSpec | KeepSideSpec, Field(discriminator="kind")]
)


def build(spec, world, name=None):
    """The cost, built as the compiler builds it: by the builder the model names."""
    return resolve(type(spec))(spec, world, name=name or spec.name or spec.kind)


def refs(spec):
    return [(loc, str(r)) for loc, r in spec.refs()]


def _world() -> World:
    def obj(name, p, anchors=None):
        T = np.eye(4)
        T[:3, 3] = p
        return SceneObject(name, BoxShape(np.full(3, 0.2)), T, anchors=anchors or {})

    return World(
        {
            "hero": obj("hero", [0.0, 0.0, 0.0], {"head": np.array([0.0, 0.0, 1.7])}),
            "villain": obj("villain", [3.0, 0.0, 0.0]),
            "pole": obj("pole", [0.0, 0.0, 3.0]),
        }
    )


def _follow(curve: dict, **kw) -> FollowCurveSpec:
    return ADAPTER.validate_python({"kind": "follow_curve", "curve": curve, **kw})


def test_kinds_and_discriminator():
    assert [m.model_fields["kind"].annotation.__args__[0] for m in MOVE_SPECS] == [  # type: ignore[union-attr]
        "follow_curve",
        "level_horizon",
        "keep_side",
    ]
    assert isinstance(ADAPTER.validate_python({"kind": "level_horizon"}), LevelHorizonSpec)
    with pytest.raises(ValidationError):
        ADAPTER.validate_python({"kind": "level_horizon", "wieght": 2.0})  # strict: typo
    with pytest.raises(ValidationError):
        ADAPTER.validate_python({"kind": "fly"})


def test_circle_in_degrees_builds_the_curve():
    spec = _follow(
        {
            "kind": "circle",
            "radius": 2.0,
            "height": 1.5,
            "start_angle": 90,
            "angular_speed": 30,
            "relative_to": "hero",
        },
        weight=2.0,
        name="orbit",
    )
    cost = build(spec, _world())
    assert isinstance(cost, TrajectoryFollowing) and cost.name == "orbit"
    pc = cost.placed
    assert pc.relative_to == "hero" and pc.axes == "object"
    assert isinstance(pc.curve, CircleCurve)
    assert pc.curve.angular_speed == pytest.approx(math.pi / 6)
    np.testing.assert_allclose(pc.curve.position(0.0), [0.0, 2.0, 1.5], atol=1e-15)
    np.testing.assert_allclose(pc.curve.position(3.0), [-2.0, 0.0, 1.5], atol=1e-14)


def test_circle_sweep_and_radians():
    spec = _follow(
        {"kind": "circle", "radius": 1.0, "sweep": -math.pi, "duration": 2.0, "degrees": False}
    )
    curve = build(spec, _world()).placed.curve  # type: ignore[attr-defined]
    assert curve.angular_speed == pytest.approx(-math.pi / 2) and curve.duration == 2.0
    np.testing.assert_allclose(curve.position(5.0), [-1.0, 0.0, 0.0], atol=1e-15)


@pytest.mark.parametrize(
    "bad",
    [
        {"kind": "circle", "radius": 1.0},
        {"kind": "circle", "radius": 1.0, "sweep": 90},
        {"kind": "circle", "radius": 1.0, "sweep": 90, "duration": 2, "angular_speed": 10},
        {"kind": "circle", "radius": 0.0, "angular_speed": 10},
        {"kind": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
        {"kind": "polyline", "points": [[0, 0, 0], [1, 0, 0]], "times": [0, 1], "duration": 2},
        {"kind": "polyline", "points": [[0, 0, 0], [1, 0, 0]], "times": [0, 1, 2]},
        {"kind": "polyline", "points": [[0, 0, 0], [1, 0, 0]], "times": [1, 1]},
        {"kind": "polyline", "points": [[0, 0, 0], [1, 0, 0]], "times": [0, 1], "start": 1},
        {"kind": "polyline", "points": [[0, 0, 0], [0, 0, 0]], "duration": 1},
        {"kind": "polyline", "points": [[0, 0, 0]], "duration": 1},
        {"kind": "spline", "points": [[0, 0, 0], [1, 0, 0]], "duration": 1, "ends": "periodic"},
        {"kind": "spline", "points": [[0, 0, 0], [1, 0, 0]], "duration": 1, "ends": "loose"},
        {"kind": "helix", "radius": 1.0},
    ],
)
def test_bad_curves_are_rejected(bad):
    with pytest.raises(ValidationError):
        _follow(bad)


def test_polyline_timed_and_untimed():
    pts = [[0, 0, 1], [3, 0, 1], [3, 4, 1]]
    timed = build(_follow({"kind": "polyline", "points": pts, "times": [1, 2, 6]}), _world())
    curve = timed.placed.curve  # type: ignore[attr-defined]
    assert isinstance(curve, PolylineCurve)
    np.testing.assert_allclose(curve.position(4.0), [3.0, 2.0, 1.0])
    untimed = _follow({"kind": "polyline", "points": pts, "duration": 7, "start": 1})
    curve = build(untimed, _world()).placed.curve  # type: ignore[attr-defined]
    np.testing.assert_allclose(curve.times, [1.0, 4.0, 8.0])
    assert np.linalg.norm(curve.velocity(2.0)) == pytest.approx(1.0)


def test_spline_spec():
    pts = [[0, 0, 1], [3, 0, 1], [3, 4, 1], [0, 0, 1]]
    spec = _follow(
        {
            "kind": "spline",
            "points": pts,
            "duration": 12,
            "ends": "periodic",
            "relative_to": "hero",
            "axes": "world",
        },
        feedforward=0.5,
    )
    cost = build(spec, _world())
    assert isinstance(cost, TrajectoryFollowing) and cost.feedforward == 0.5
    assert cost.placed.axes == "world"
    assert isinstance(cost.placed.curve, SplineCurve) and cost.placed.curve.ends == "periodic"
    assert refs(spec) == [(("curve", "relative_to"), "hero")]


def test_level_horizon_spec():
    spec = ADAPTER.validate_python({"kind": "level_horizon", "weight": 3.0})
    cost = build(spec, _world(), name="horizon2")
    assert isinstance(cost, LevelHorizon) and cost.name == "horizon2"
    assert build(spec, _world()).name == "level_horizon"
    assert refs(spec) == []


def test_keep_side_spec():
    spec = ADAPTER.validate_python(
        {"kind": "keep_side", "line": ["hero.head", "villain"], "side": "right", "margin": 1.0}
    )
    assert isinstance(spec, KeepSideSpec)
    cost = build(spec, _world())
    assert isinstance(cost, KeepSide)
    assert (cost.a.object, cost.a.anchor, cost.b.object, cost.b.anchor) == (
        "hero",
        "head",
        "villain",
        None,
    )
    assert cost.side == "right" and cost.margin == 1.0 and cost.name == "keep_side"
    assert refs(spec) == [(("line", 0), "hero.head"), (("line", 1), "villain")]


@pytest.mark.parametrize(
    "bad",
    [
        {"kind": "keep_side", "line": ["hero", "villain"]},
        {"kind": "keep_side", "line": ["hero", "hero"], "side": "left"},
        {"kind": "keep_side", "line": ["hero", "villain"], "side": "behind"},
        {"kind": "keep_side", "line": ["hero", "villain"], "side": "left", "margin": -1},
        {"kind": "keep_side", "line": ["hero", "a.b.c"], "side": "left"},
        {"kind": "keep_side", "line": ["hero"], "side": "left"},
    ],
)
def test_bad_keep_side_is_rejected(bad):
    with pytest.raises(ValidationError):
        ADAPTER.validate_python(bad)


def test_keep_side_on_a_vertical_line_is_a_build_error():
    spec = ADAPTER.validate_python({"kind": "keep_side", "line": ["hero", "pole"], "side": "left"})
    with pytest.raises(ValueError, match="vertical"):
        build(spec, _world())


def test_json_schema_is_generated():
    schema = ADAPTER.json_schema()
    assert "follow_curve" in str(schema) and "keep_side" in str(schema)
