"""Control profiles: profile < move < shot, explicit null wins, and what compile shows."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from shotkit.api import load_shot_data
from shotkit.cli import make_app
from shotkit.errors import SpecError
from shotkit.shotfile import profiles

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"


def _dialogue(**control: Any) -> dict[str, Any]:
    """An over-the-shoulder shot: its move sets feedforward 1."""
    data: dict[str, Any] = {
        "name": "talk",
        "scene": str(SCENES / "two_characters.yaml"),
        "camera": {"fov": 50, "position": [2.4, -1.3, 1.7], "look_at": [-0.5, 0.0, 1.45]},
        "timing": {"duration": 1.0, "dt": 0.02},
        "move": {
            "kind": "external_view",
            "subject": "alice.head",
            "other": "bob.shoulder",
            "side": "right",
        },
    }
    if control:
        data["control"] = control
    return data


def _control(data: dict[str, Any]) -> tuple[Any, dict[str, str]]:
    shot = load_shot_data(data, name="talk", base=SCENES)
    return shot.spec.control, dict(shot.control_sources)


@pytest.fixture
def limited(monkeypatch: pytest.MonkeyPatch) -> None:
    """A cinematic profile that sets qp-only keys (as the real one may)."""
    monkeypatch.setitem(
        profiles.PROFILES,
        "cinematic",
        {"solver": "qp", "max_linear_accel": 3.0, "feedforward": 0.5, "horizon": "level"},
    )


def test_the_shot_wins_over_the_move_which_wins_over_the_profile(limited: None) -> None:
    control, sources = _control(_dialogue(gain=1.5))
    assert control.profile == "cinematic" and sources["profile"] == "default"
    assert (control.gain, sources["gain"]) == (1.5, "shot")
    assert (control.feedforward, sources["feedforward"]) == (1.0, "move external_view")
    assert (control.max_linear_accel, sources["max_linear_accel"]) == (3.0, "profile cinematic")
    assert (control.horizon, sources["horizon"]) == ("level", "profile cinematic")
    assert (control.interaction, sources["interaction"]) == ("current", "default")
    control, sources = _control(_dialogue(feedforward=0.25, max_linear_accel=2.0))
    assert (control.feedforward, sources["feedforward"]) == (0.25, "shot")
    assert (control.max_linear_accel, sources["max_linear_accel"]) == (2.0, "shot")


def test_an_explicit_null_turns_a_profile_key_off(limited: None) -> None:
    control, sources = _control(_dialogue(max_linear_accel=None))
    assert (control.max_linear_accel, sources["max_linear_accel"]) == (None, "shot")


def test_projection_drops_what_the_profile_set_but_refuses_what_the_shot_set(
    limited: None,
) -> None:
    control, sources = _control(_dialogue(solver="projection"))
    assert control.max_linear_accel is None and sources["max_linear_accel"] == "default"
    assert control.horizon == "free" and control.feedforward == 1.0
    with pytest.raises(SpecError, match="max_linear_jerk needs solver: qp"):
        _control(_dialogue(solver="projection", max_linear_jerk=20.0))


def test_a_qp_key_under_the_paper_profile_is_one_located_line_per_key() -> None:
    # found by test_fuzz: the profile's solver against the shot's own key was a
    # multi-line pydantic report located at `control`
    with pytest.raises(SpecError) as info:
        _control(_dialogue(profile="paper", horizon=-45.0, distance_band=0.1))
    lines = info.value.problems
    assert len(lines) == 2 and all("\n" not in line for line in lines)
    assert "control.horizon: horizon needs solver: qp, and profile paper sets" in lines[0]
    assert "control.distance_band: distance_band needs solver: qp" in lines[1]


def test_the_paper_profile_is_the_projection_law() -> None:
    control, sources = _control(_dialogue(profile="paper"))
    assert (control.solver, sources["solver"]) == ("projection", "profile paper")
    assert control.max_linear_accel is None and control.horizon == "free"
    assert sources["profile"] == "shot"


def test_compile_prints_the_resolved_keys_and_their_sources(limited: None, tmp_path: Path) -> None:
    shot = tmp_path / "talk.yaml"
    shot.write_text(yaml.safe_dump(_dialogue(gain=1.5)), encoding="utf-8")
    runner = CliRunner()
    text = runner.invoke(make_app(), ["compile", str(shot)])
    assert text.exit_code == 0, text.output
    assert "control (profile cinematic)" in text.output
    rows = {
        line.split("│")[1].strip(): [c.strip() for c in line.split("│")[2:5]]
        for line in text.output.splitlines()
        if line.count("│") >= 5
    }
    assert rows["max_linear_accel"] == ["3", "m/s^2", "profile cinematic"]
    assert rows["feedforward"] == ["1", "", "move external_view"]
    assert rows["gain"] == ["1.5", "1/s", "shot"]
    assert rows["max_linear_jerk"] == ["null", "m/s^3", "default"]
    out = runner.invoke(make_app(), ["compile", str(shot), "--json"])
    info = json.loads(out.output)
    assert info["profile"] == "cinematic"
    assert info["control"]["max_linear_accel"] == {
        "value": 3.0,
        "unit": "m/s^2",
        "from": "profile cinematic",
    }
    assert info["control"]["horizon"] == {"value": "level", "unit": "", "from": "profile cinematic"}
