"""The output plan: which sinks a run writes (flags over the shot's output:, over the
defaults), and output.shadows, background, grid and overlays: the frame style."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from shotkit.api import compile_shot, load_shot_data
from shotkit.cli.render import parse_overlays
from shotkit.errors import SpecError, UsageError
from shotkit.render.look import GRID_LIFT
from shotkit.render.style import FrameStyle, GridLines, Sky, ToneMap
from shotkit.scene.regions import Region
from shotkit.sinks.output_plan import (
    OutputFlags,
    OutputPlan,
    check_outputs,
    composition_ask,
    frame_style,
    measure_options,
    resolve_outputs,
)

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


def test_the_flat_look_is_the_flat_style():
    assert style_of(look="flat") is None
    assert style_of(look="flat", background=[0.12, 0.12, 0.14]) is None


def test_the_default_look_is_film():
    assert style_of() == FrameStyle(shadows=True, tone=ToneMap(exposure=-1.0), sky=Sky())
    assert style_of(exposure=0.5) == FrameStyle(shadows=True, tone=ToneMap(0.5), sky=Sky())
    # shadows can be turned off; a background of the shot's own replaces the sky; a
    # grid of its own, the floor's
    assert style_of(shadows=False) == FrameStyle(tone=ToneMap(exposure=-1.0), sky=Sky())
    assert style_of(background=[0.2, 0.2, 0.2], grid={"spacing": 0.5}) == FrameStyle(
        background=(0.2, 0.2, 0.2),
        shadows=True,
        grid=GridLines(spacing=0.5),
        tone=ToneMap(exposure=-1.0),
    )


def test_the_film_look_draws_its_grid_on_the_floor() -> None:
    data = copy.deepcopy(BASE)
    data["scene"] = {
        "objects": [
            {"name": "board", "shape": {"kind": "box", "size": [0.6, 0.02, 0.6]},
             "pose": {"position": [0, 0, 1]}, "anchors": {"tl": [-0.2, -0.011, 0.2]}},
            {"name": "floor", "shape": {"kind": "plane", "size": [6.0, 4.0]},
             "pose": {"position": [0, 0, 0.25]}},
        ]
    }  # fmt: skip
    shot = load_shot_data(data, base=DATA)
    style = resolve_outputs(shot.spec, OutputFlags(), compile_shot(shot)).style
    assert style is not None
    # half the floor's smaller side, at its height (lifted clear of the depth buffer)
    assert style.grid == GridLines(
        spacing=1.0, extent=2.0, color=style.grid.color, z=0.25 + GRID_LIFT
    )
    assert resolve_outputs(shot.spec, OutputFlags(), compile_shot(shot)).style == style


def test_every_key_reaches_the_style():
    st = style_of(
        look="flat",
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
    flat = copy.deepcopy(BASE)
    flat["output"] = {"look": "flat"}
    assert frame_style(load_shot_data(flat, base=DATA).spec.output, ("desired",)) == FrameStyle(
        overlays=("desired",)
    )


@pytest.mark.parametrize(
    ("output", "where"),
    [
        ({"overlays": ["thirds", "grid"]}, "output.overlays[1]"),
        ({"background": [1.5, 0, 0]}, "output.background"),
        ({"grid": {"spacing": 0.001, "extent": 10}}, "output.grid"),
        ({"look": "filmic"}, "output.look"),
        ({"exposure": 7.0}, "output.exposure"),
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


def plan_of(flags: OutputFlags | None = None, **output: Any) -> OutputPlan:
    data = copy.deepcopy(BASE)
    data["output"] = output
    shot = load_shot_data(data, base=DATA)
    return resolve_outputs(shot.spec, flags or OutputFlags(), compile_shot(shot))


def test_the_defaults_write_frames_plots_tables_and_the_summary() -> None:
    plan = plan_of()
    assert plan.sinks == ("frames", "plots", "csv", "npz", "summary")
    assert (plan.size, plan.frame_every, plan.video, plan.contact_sheet) == (
        (640, 480),
        1,
        None,
        False,
    )
    assert plan.visibility == () and plan.visibility_threshold == 0.95


def test_the_shot_file_chooses_and_the_flags_override_it() -> None:
    filed = plan_of(video="gif", frames_every=5, plots=False, size=[320, 240])
    assert filed.sinks == ("frames", "video", "contact_sheet", "csv", "npz", "summary")
    assert (filed.size, filed.frame_every) == ((320, 240), 5)
    flagged = plan_of(
        OutputFlags(size=(64, 48), frames=False, contact_sheet=False, plots=True, frames_every=2),
        video="gif",
        frames_every=5,
        plots=False,
    )
    # no PNGs, but the frames still render for the video
    assert flagged.sinks == ("frames", "video", "plots", "csv", "npz", "summary")
    assert (flagged.size, flagged.frame_every, flagged.renders_frames) == ((64, 48), 0, True)


def test_no_frames_and_no_video_render_no_frames() -> None:
    plan = plan_of(OutputFlags(frames=False, plots=False))
    assert plan.sinks == ("csv", "npz", "summary") and not plan.renders_frames


def test_gate_targets_are_measured_only_when_frames_render() -> None:
    gates = ("board",)
    assert plan_of(OutputFlags(gate_visibility=gates)).visibility == (Region("board"),)
    assert plan_of(OutputFlags(frames=False, gate_visibility=gates)).visibility == ()
    assert plan_of(OutputFlags(gate_visibility=gates), visibility=["board"]).visibility == (
        Region("board"),
    )
    assert plan_of(visibility=["board"]).visibility == ("board",)


def test_export_formats_and_a_missing_library_are_found_before_any_work(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    plan = plan_of(export={"gltf": True, "usd": True})
    assert plan.export == ("gltf", "usd")
    assert plan.sinks[-3:] == ("gltf", "usd", "summary")
    import builtins

    real_import = builtins.__import__

    def no_pygltflib(name: str, *args: Any, **kwargs: Any) -> Any:
        if name == "pygltflib":
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pygltflib)
    with pytest.raises(UsageError, match="gltf export needs pygltflib"):
        plan.require(25.0)


def test_a_gif_too_fast_to_play_is_refused_before_any_work() -> None:
    with pytest.raises(UsageError, match="over the 50 a GIF can play"):
        plan_of(video="gif").require(60.0)


def test_check_writes_the_render_files_but_frames_video_and_exports() -> None:
    data = copy.deepcopy(BASE)
    data["output"] = {
        "video": "mp4",
        "export": {"gltf": True},
        "size": [64, 48],
        "visibility": ["board"],
    }
    shot = load_shot_data(data, base=DATA)
    corner = Region("board", "tl", 0.1)
    plan = check_outputs(shot.spec, compile_shot(shot), [corner, "board"], plots=False)
    assert plan.sinks == ("csv", "npz", "summary")
    assert plan.size == (640, 480)  # the camera's: nothing renders
    assert plan.visibility == (corner, Region("board"))  # each name once


def _composition_shot(**extra: Any):
    ball = {"kind": "sphere", "radius": 0.2}
    obj = [
        {"name": n, "shape": ball, "pose": {"position": [x, 0.0, 1.0]}}
        for n, x in (("a", -1), ("b", 0), ("c", 1))
    ]
    data: dict[str, Any] = {
        "name": "comp",
        "scene": {"objects": obj},
        "camera": {"resolution": [320, 240], "position": [0, -4, 1], "look_at": [0, 0, 1]},
        "timing": {"duration": 0.2},
        "task": [{"kind": "point", "point": "b", "desired": {"normalized": [[0, 0]]}}],
        **extra,
    }
    return load_shot_data(data)


def test_composition_is_measured_only_for_what_the_shot_names() -> None:
    shot = _composition_shot()
    assert not composition_ask(shot.spec)  # an existing shot measures nothing new
    plan = compile_shot(shot)
    assert not resolve_outputs(shot.spec, OutputFlags(), plan).composition
    assert not measure_options(check_outputs(shot.spec, plan, [])).composition


def test_composition_subjects_from_output_and_expect_in_file_order_once() -> None:
    shot = _composition_shot(
        output={"composition": ["c", "a"], "size": [640, 240]},
        expect={
            "headroom": {"subject": "b", "min": 0.1},
            "lead_room": {"subject": "c", "min": 0.5},
            "balance": {"subjects": ["a", "b"], "within": 0.1},
        },
    )
    ask = composition_ask(shot.spec)
    assert ask.subjects == ("c", "a", "b")
    assert ask.pairs == (("c", "a"), ("a", "b"))  # every pair listed, then expect's
    assert ask.size == (640, 240)  # the shot's frame, whatever render --size says
    plan = compile_shot(shot)
    flags = OutputFlags(size=(64, 48))
    assert resolve_outputs(shot.spec, flags, plan).composition == ask
    assert measure_options(check_outputs(shot.spec, plan, [])).composition == ask


def test_a_composition_subject_not_in_the_scene_is_located() -> None:
    with pytest.raises(SpecError, match=r"expect\.thirds\.subject.*'nobody'"):
        _composition_shot(expect={"thirds": {"subject": "nobody", "within": 0.1}})
    with pytest.raises(SpecError, match=r"output\.composition\[1\].*'ghost'"):
        _composition_shot(output={"composition": ["a", "ghost"]})
