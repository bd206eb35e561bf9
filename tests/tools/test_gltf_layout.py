"""The warehouse of ``shots/warehouse.yaml``: the committed GLB is the generator's output."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))  # the generator is a tool, not part of shotkit

import gltf_layout  # noqa: E402


def test_the_committed_glb_is_the_generators_output() -> None:
    data = (ROOT / "scenes" / "warehouse.glb").read_bytes()
    assert gltf_layout.layout().glb() == data, (
        "run: python tools/gltf_layout.py scenes/warehouse.glb"
    )


def test_the_layout_has_over_200_nodes_and_two_clips() -> None:
    g = gltf_layout.layout().gltf
    assert len(g.nodes) >= 200
    assert [a.name for a in g.animations] == ["Drive", "Turn"]
