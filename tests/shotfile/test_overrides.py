"""``render --set output.KEY=VALUE``: parsed and validated before any shot is read."""

from __future__ import annotations

from pathlib import Path

import pytest

from shotkit.errors import SpecError, UsageError
from shotkit.shotfile.load import load_shot
from shotkit.shotfile.overrides import output_overrides, with_output

DATA = Path(__file__).resolve().parents[1] / "cli" / "data"


def test_values_are_yaml_and_the_last_of_a_key_wins() -> None:
    got = output_overrides(
        ["output.video=mp4", "output.size=[320, 240]", "output.plots=false", "output.video=gif"]
    )
    assert got == {"video": "gif", "size": [320, 240], "plots": False}
    assert output_overrides(["output.export={gltf: true}"]) == {"export": {"gltf": True}}
    assert output_overrides([]) == {}


@pytest.mark.parametrize(
    ("pair", "message"),
    [
        ("video=mp4", "--set video=mp4: expected output.KEY=VALUE such as output.video=mp4"),
        ("output.video", "--set output.video: expected output.KEY=VALUE"),
        ("output.=1", "--set output.=1: expected output.KEY=VALUE"),
        ("output.vidoe=mp4", "--set output.vidoe=mp4: output: has no key 'vidoe' (its keys: size,"),
        ("output.size=[1,", "--set output.size=[1,: the value is not YAML: "),
        ("output.video=avi", "--set output.video=avi: Input should be 'mp4' or 'gif'"),
        ("output.frames_every=0", "--set output.frames_every=0: Input should be greater than or"),
        ("output.export={gltf: 1.5}", "--set output.export={gltf: 1.5}: gltf: Input should be a"),
    ],
)
def test_a_bad_pair_is_one_usage_line_naming_the_flag(pair: str, message: str) -> None:
    with pytest.raises(UsageError) as err:
        output_overrides(["output.plots=false", pair])
    assert str(err.value).startswith(message) and "\n" not in str(err.value)
    assert err.value.exit_code == 2


def test_overrides_go_over_the_file_s_output_keys_and_leave_the_others() -> None:
    data = {"name": "a", "output": {"video": "gif", "plots": False}}
    assert with_output(data, {"video": "mp4"}) == {
        "name": "a",
        "output": {"video": "mp4", "plots": False},
    }
    assert data["output"] == {"video": "gif", "plots": False}  # a copy
    assert with_output({"name": "a"}, {"plots": False}) == {"name": "a", "output": {"plots": False}}
    assert with_output({"output": "nonsense"}, {"plots": False}) == {"output": "nonsense"}


def test_the_load_phase_validates_overrides_with_the_file() -> None:
    shot = load_shot(DATA / "tiny.yaml", output={"video": "gif", "size": [80, 60]})
    assert shot.spec.output.video == "gif" and shot.spec.output.size == (80, 60)
    assert load_shot(DATA / "tiny.yaml").spec.output.video is None
    # a reference is checked against the scene like the file's own
    with pytest.raises(SpecError, match=r"output.visibility\[0\]: unknown object 'nobody'"):
        load_shot(DATA / "tiny.yaml", output={"visibility": ["nobody"]})


def test_with_camera_path_replaces_the_file_or_the_task() -> None:
    from shotkit.shotfile.overrides import with_camera_path

    shot = {"camera_path": {"file": "a.glb", "node": "cam", "time_offset": 1.0}, "name": "s"}
    assert with_camera_path(shot, "/x/b.glb") == {
        "name": "s",
        "camera_path": {"file": "/x/b.glb", "node": "cam", "time_offset": 1.0},
    }
    # another format: the glTF node is not the CSV's; the clock's offset stays
    assert with_camera_path(shot, "b.csv")["camera_path"] == {"file": "b.csv", "time_offset": 1.0}
    simulated = {"task": [{"kind": "point"}], "move": {}, "secondary": [], "timing": {}}
    assert with_camera_path(simulated, "c.csv") == {"timing": {}, "camera_path": {"file": "c.csv"}}
    assert shot["camera_path"]["file"] == "a.glb"  # a copy
