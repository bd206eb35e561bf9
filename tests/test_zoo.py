"""The cinematic defaults on shots nobody tuned: one generated shot per kind of the zoo
(``tools/zoo.py: zoo_subset``), run with the default profile, holds every default gate
``shotkit check`` applies to a shot without ``expect:`` (issue 24, item 7).

When one fails, change the defaults, not the generated shots. A shot the defaults do not
hold yet is listed in :data:`NOT_YET` with what fails, as a strict xfail: it fails this
test the day it passes, so that the list only shrinks.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_zoo  # noqa: E402
import zoo  # noqa: E402

#: Generated shots the defaults do not hold yet: name -> the gates that fail.
NOT_YET: dict[str, str] = {}

SUBSET = zoo.zoo_subset()


@pytest.mark.slow
@pytest.mark.render
@pytest.mark.parametrize(
    "generated",
    [
        pytest.param(
            g,
            id=g.name,
            marks=[pytest.mark.xfail(strict=True, reason=NOT_YET[g.name])]
            if g.name in NOT_YET
            else [],
        )
        for g in SUBSET
    ],
)
def test_a_generated_shot_holds_the_default_gates(generated: zoo.Generated) -> None:
    row = bench_zoo.measure_shot(generated.name, generated.shot, visibility=True)
    assert row["error"] is None, row["error"]
    assert row["gates_failed"] == [], row["gates_failed"]
    # the figures the gates read exist and are finite
    for key in ("acc_linear", "acc_angular", "jerk_linear", "jerk_angular", "roll"):
        assert row[key] is not None and math.isfinite(row[key]), key
    assert row["acc_linear"] <= 3.0 and row["acc_angular"] <= 180.0
    assert row["jerk_linear"] <= 20.0 and row["jerk_angular"] <= 1500.0
    assert row["chatter"] == 0 and row["zigzag"] == 0
    assert row["first_step"] <= 0.05


def test_the_subset_is_one_shot_of_each_kind() -> None:
    assert sorted(g.kind for g in SUBSET) == sorted(zoo.KINDS)
