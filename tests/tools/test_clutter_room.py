"""The cluttered room of ``shots/clutter_follow.yaml``: the generator and its output."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))  # the generator is a tool, not part of shotkit

import clutter_room  # noqa: E402


def test_the_committed_scene_is_the_generators_output() -> None:
    text = (ROOT / "scenes" / "clutter_room.yaml").read_text(encoding="utf-8")
    assert clutter_room.scene_text() == text, (
        "run: python tools/clutter_room.py scenes/clutter_room.yaml"
    )


def test_the_room_is_cluttered_and_the_walk_long_enough() -> None:
    obs = clutter_room.obstacles(np.random.default_rng(clutter_room.SEED))
    assert len(obs) >= 25
    path = clutter_room._walk_path()
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).sum() >= 10.0
    for _, kind, c, size in obs:  # nothing stands on her path
        assert clutter_room._footprint_distance(kind, c[:2], size, path).min() >= 0.8
