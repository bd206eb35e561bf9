"""output.shadows, background, grid and overlays: the frame style, and located errors."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from shotkit.api import frame_style, load_shot_data
from shotkit.cli.render import parse_overlays
from shotkit.errors import SpecError, UsageError
from shotkit.render.style import FrameStyle, GridLines

DATA = Path(__file__).resolve().parents[1] / "cli" / "data"

BASE: dict[str, Any] = {
    "name": "style",
    "scene": "board.yaml",
    "camera": {"resolution": [640, 480], "position": [0.3, -1.6, 1.2], "look_at": [0, 0, 1]},
    "timing": {"duration": 1.0},
    "task": [{"kind": "point", "point": "board.tl", "desired": {"normalized": [[0, 0]]}}],
}


def style_of(**output: Any) -> FrameStyle | None:
    data = copy.deepcopy(BASE)
    data["output"] = output
    return frame_style(load_shot_data(data, base=DATA).spec.output)


def test_the_default_output_is_the_default_style():
    assert style_of() is None
    assert style_of(background=[0.12, 0.12, 0.14]) is None


def test_every_key_reaches_the_style():
    st = style_of(
        shadows=True,
        background={"top": [1, 1, 1], "bottom": [0, 0, 0]},
        grid={"spacing": 0.5},
        overlays=["thirds", "burn_in"],
    )
    assert st == FrameStyle(
        background=(0.5, 0.5, 0.5),
        gradient=((1, 1, 1), (0, 0, 0)),
        shadows=True,
        grid=GridLines(spacing=0.5),
        overlays=("thirds", "burn_in"),
    )
    st2 = style_of(overlays=["thirds"])
    assert st2 is not None
    assert frame_style(load_shot_data(BASE, base=DATA).spec.output, ("desired",)) == FrameStyle(
        overlays=("desired",)
    )


@pytest.mark.parametrize(
    ("output", "where"),
    [
        ({"overlays": ["thirds", "grid"]}, "output.overlays[1]"),
        ({"background": [1.5, 0, 0]}, "output.background"),
        ({"grid": {"spacing": 0.001, "extent": 10}}, "output.grid"),
    ],
)
def test_bad_values_are_located(output, where):
    data = copy.deepcopy(BASE)
    data["output"] = output
    with pytest.raises(SpecError) as err:
        load_shot_data(data, base=DATA)
    assert where in str(err.value), str(err.value)


def test_the_overlay_flag():
    assert parse_overlays(None) is None
    assert parse_overlays("none") == ()
    assert parse_overlays("thirds, burn_in,thirds") == ("thirds", "burn_in")
    with pytest.raises(UsageError, match="--overlay"):
        parse_overlays("thirds,rule")
