"""The generated zoo (``tools/zoo.py``): deterministic, 8 kinds x 5, every shot valid.

Unit tier: the shots are generated and loaded in process (inline scenes, no file of
``shots/``), nothing is simulated. The ``slow`` test that runs :func:`zoo.zoo_subset`
and asserts the default gates is added once the cinematic defaults hold them.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))  # the generator is a tool, not part of shotkit

import zoo  # noqa: E402

from shotkit.api import load_shot_data  # noqa: E402


def test_the_same_seed_writes_the_same_bytes(tmp_path: Path) -> None:
    a = [p.read_bytes() for p in zoo.write(tmp_path / "a")]
    b = [p.read_bytes() for p in zoo.write(tmp_path / "b")]
    assert a == b
    assert len(a) == 40
    other = [zoo.shot_text(g).encode() for g in zoo.generate(seed=25)]
    assert other != a  # the seed matters


def test_forty_shots_of_eight_kinds_with_no_control_and_no_expect() -> None:
    gs = zoo.generate()
    assert len(gs) == 40
    assert len({g.name for g in gs}) == 40
    kinds = {g.kind for g in gs}
    assert kinds == set(zoo.KINDS) and len(kinds) == 8
    for g in gs:
        assert sum(h.kind == g.kind for h in gs) == 5
        assert "control" not in g.shot and "expect" not in g.shot  # the defaults decide
        assert g.shot["timing"]["dt"] == 0.02
        assert 6.0 <= g.shot["timing"]["duration"] <= 10.0


def test_a_shot_does_not_depend_on_how_many_are_generated() -> None:
    few = {g.name: g.shot for g in zoo.generate(per_kind=2)}
    for g in zoo.generate():
        if g.name in few:
            assert few[g.name] == g.shot


def test_every_shot_validates() -> None:
    for g in zoo.generate():
        shot = load_shot_data(g.shot, name=f"{g.name}.yaml")
        assert shot.name == g.name


def test_the_follow_clutter_rooms_are_cluttered_with_movers() -> None:
    for g in zoo.generate():
        if g.kind != "follow_clutter":
            continue
        objs = g.shot["scene"]["objects"]
        boxes = [o for o in objs if o["name"].startswith("box")]
        carts = [o for o in objs if o["name"].startswith("cart")]
        assert 15 <= len(boxes) <= 30 and 1 <= len(carts) <= 2


def test_the_subset_is_one_fixed_shot_per_kind() -> None:
    sub = zoo.zoo_subset()
    assert [g.kind for g in sub] == list(zoo.KINDS)
    full = {g.name: g.shot for g in zoo.generate()}
    assert all(full[g.name] == g.shot for g in sub)
