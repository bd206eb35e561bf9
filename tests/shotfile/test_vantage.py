"""The ``vantage`` entry's model: one form, values, ranges, the presets."""

from __future__ import annotations

from typing import Any

import pytest

from shotkit.shotfile.vantage import PRESETS, VantageSpec


def _spec(**kw: Any) -> VantageSpec:
    return VantageSpec.model_validate({"kind": "vantage", "subject": "fig.head", **kw})


@pytest.mark.parametrize(
    ("fields", "match"),
    [
        ({}, "one form"),
        ({"vantage": "front", "keys": [{"at": 0, "vantage": "front"}]}, "one form"),
        ({"vantage": "front", "azimuth_deg": 10}, "not both"),
        ({"from": {"vantage": "front"}, "duration": 2}, "from, to and duration"),
        ({"vantage": "front", "duration": 2}, "change"),
        ({"keys": [{"at": 0, "vantage": "front", "elevation_deg": 85}]}, "less than or equal"),
        ({"keys": [{"at": 1, "vantage": "front"}, {"at": 1, "vantage": "behind"}]}, "increasing"),
        ({"keys": [{"at": 0}]}, "vantage"),
        ({"keys": [{"at": 0, "vantage": "front"}], "distance": 2}, "each key"),
        ({"vantage": "sideways"}, "front"),
    ],
)
def test_the_file_model_refuses(fields, match):
    with pytest.raises(ValueError, match=match):
        _spec(**fields)


def test_the_forms_give_their_values_at_their_times():
    assert [(t, v.azimuth()) for t, v in _spec(vantage="behind").timed_values()] == [(0.0, 180.0)]
    change = _spec(**{"from": {"azimuth_deg": 10.0}, "to": {"vantage": "profile_right"}},
                   start=2.0, duration=3.0)  # fmt: skip
    assert [(t, v.azimuth()) for t, v in change.timed_values()] == [(2.0, 10.0), (5.0, -90.0)]
    keys = _spec(keys=[{"at": 0.5, "vantage": "front"}, {"at": 1.5, "azimuth_deg": 700.0}])
    assert [(t, v.azimuth()) for t, v in keys.timed_values()] == [(0.5, 0.0), (1.5, 700.0)]


def test_the_presets_name_the_documented_azimuths():
    assert PRESETS["front"] == 0.0 and PRESETS["behind"] == 180.0
    assert PRESETS["profile_left"] == 90.0 and PRESETS["profile_right"] == -90.0
    assert PRESETS["three_quarter_front"] == PRESETS["three_quarter_front_left"] == 45.0
    assert PRESETS["three_quarter_back_right"] == -135.0
