"""``expect:``'s keys of the default gates (issue 24): ``horizon``, ``hold``, ``defaults``
and ``motion.jerk_after``, their defaults and what they refuse."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from shotkit.shotfile.expect import ExpectSpec


def test_horizon_hold_and_defaults_parse_with_their_defaults() -> None:
    e = ExpectSpec.model_validate({"horizon": {}, "hold": {"task": "subject"}})
    assert e.horizon is not None and (e.horizon.max, e.horizon.after) == (1.0, 0.0)
    assert e.hold is not None
    assert (e.hold.task, e.hold.speed, e.hold.angular, e.hold.after) == ("subject", 0.01, 0.5, 0.3)
    assert e.defaults is True
    assert ExpectSpec.model_validate({"defaults": False}).defaults is False
    assert ExpectSpec.model_validate({"motion": {"jerk_linear": 20}}).motion.jerk_after == 0.2  # type: ignore[union-attr]


@pytest.mark.parametrize(
    "data",
    [
        {"horizon": {"max": -1}},
        {"horizon": {"limit": 1}},
        {"hold": {}},  # which task
        {"hold": {"task": "s", "speed": -0.1}},
        {"hold": {"task": "s", "after": -1}},
        {"defaults": {"on": 1}},
        {"motion": {"jerk_after": -0.2}},
    ],
)
def test_bad_values_are_refused(data: dict) -> None:
    with pytest.raises(ValidationError):
        ExpectSpec.model_validate(data)
