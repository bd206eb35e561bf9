"""Scene files: an object's ``turn:`` (keys, face_travel, look_at), read into the World,
and bad turns refused with one located error each."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from shotkit.compile.world import build_world
from shotkit.errors import SpecError
from shotkit.shotfile.load import load_scene

HEAD = """objects:
  - name: post
    shape: {kind: sphere, radius: 0.1}
    pose: {position: [0, 5, 1]}
    anchors: {top: [0, 0, 0.1]}
"""


def _scene(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "scene.yaml"
    path.write_text(HEAD + body, encoding="utf-8")
    return path


def _problems(tmp_path: Path, body: str) -> list[str]:
    with pytest.raises(SpecError) as err:
        load_scene(_scene(tmp_path, body))
    return list(err.value.problems)


def test_turns_of_each_kind_reach_the_world(tmp_path: Path) -> None:
    body = """  - name: keyed
    shape: {kind: box, size: [0.4, 0.2, 1]}
    pose: {position: [0, 0, 0.5]}
    turn:
      kind: keys
      keys: [{t: 0, yaw: 0}, {t: 2, yaw: 90}]
  - name: walker
    shape: {kind: capsule, radius: 0.2, height: 1.6}
    pose: {position: [0, 0, 0.8]}
    motion: {kind: line, direction: [0, -1, 0], speed: 1}
    turn: {kind: face_travel, max_rate: 90}
  - name: watcher
    shape: {kind: sphere, radius: 0.2}
    pose: {position: [5, 0, 1]}
    turn: {kind: look_at, target: post.top}
"""
    scene, _, meshes = load_scene(_scene(tmp_path, body))
    world = build_world(scene, meshes)
    assert world.heading("keyed", 1.0) == pytest.approx(math.pi / 4)
    # turning right (to -y) at 90 deg/s: a quarter turn in 1 s, then facing its travel
    assert world.heading("walker", 0.5) == pytest.approx(-math.pi / 4, abs=1e-9)
    assert world.heading("walker", 3.0) == pytest.approx(-math.pi / 2, abs=1e-9)
    np.testing.assert_allclose(world.facing("walker", 3.0), [0.0, -1.0, 0.0], atol=1e-12)
    # from (5, 0) to the post at (0, 5): heading 135 degrees once turned
    assert math.degrees(world.heading("watcher", 2.0)) == pytest.approx(135.0, abs=1e-9)
    assert world.is_moving("keyed") and world.turns("watcher") and not world.turns("post")


@pytest.mark.parametrize(
    ("turn", "where", "message"),
    [
        (
            "{kind: look_at, target: ghost}",
            "objects[1].turn.target",
            "unknown object 'ghost'",
        ),
        (
            "{kind: look_at, target: post.nose}",
            "objects[1].turn.target",
            "object 'post' has no anchor 'nose'",
        ),
        (
            "{kind: look_at, target: me}",
            "objects[1].turn.target",
            "'me' turns with 'me'",
        ),
        (
            "{kind: keys, keys: [{t: 1, yaw: 0}, {t: 1, yaw: 90}]}",
            "objects[1].turn",
            "turn key times must be strictly increasing",
        ),
        (
            "{kind: keys, keys: [{t: 0, yaw: .nan}, {t: 1, yaw: 90}]}",
            "objects[1].turn.keys[0].yaw",
            "finite number",
        ),
        (
            "{kind: keys, keys: [{t: 0, yaw: 3, quaternion: [0, 0, 0, 1]}, {t: 1}]}",
            "objects[1].turn.keys[0]",
            "not both",
        ),
        ("{kind: face_travel}", "objects[1]", "needs a motion"),
        ("{kind: look_at}", "objects[1].turn", "a target or a point"),
    ],
)
def test_a_bad_turn_is_one_located_error(
    tmp_path: Path, turn: str, where: str, message: str
) -> None:
    body = f"""  - name: me
    shape: {{kind: sphere, radius: 0.2}}
    pose: {{position: [5, 0, 1]}}
    turn: {turn}
"""
    (line,) = _problems(tmp_path, body)
    assert "scene.yaml:" in line and f": {where}: " in line and message in line
