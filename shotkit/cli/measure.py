"""``shotkit measure SHOT [--camera FILE]``: measure a camera made elsewhere.

The shot's ``camera_path:`` (or ``--camera FILE``, in place of its camera path or its
task) is sampled at the shot's control steps against its scene and written as a render
writes a simulated shot -- trajectory.csv with the measured metrics, trajectory.npz,
plots/ (velocities.png...), summary.json -- with frames only when asked (``--frames``).
A failed gate of its ``expect:`` (or the default gates) is a warning naming its time.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Annotated

import typer

from shotkit.cli import _common as common
from shotkit.cli._common import guarded
from shotkit.cli.render import Force, NoPlots, Out, Quiet, Size, _output_flags, _run_all
from shotkit.errors import UsageError
from shotkit.limits import Limits
from shotkit.outdir import check_target

Shot = Annotated[Path, typer.Argument(help="a shot file with camera_path: (or use --camera)")]
Camera = Annotated[
    Path | None,
    typer.Option(
        "--camera",
        help="the camera file to measure (.glb/.gltf, .usd/.usda/.usdc, .csv, .json), in"
        " place of the shot's camera_path file or its task",
        metavar="FILE",
    ),
]
WithFrames = Annotated[
    bool, typer.Option("--frames", help="also render the PNG frames (frames/) at timing.fps")
]


@guarded
@common.with_limits
def measure(
    shot: Shot,
    camera: Camera = None,
    out: Out = None,
    frames: WithFrames = False,
    size: Size = None,
    no_plots: NoPlots = False,
    force: Force = False,
    quiet: Quiet = False,
    *,
    limits: Limits,
) -> None:
    """Measure a camera path against its shot's scene: out/<shot>/ with trajectory.csv,
    summary.json and plots/, as render writes (frames only with --frames)."""
    flags = _output_flags(size, None, None, not frames, None, None, no_plots)
    from shotkit import api  # start-up: the API loads when a command runs
    from shotkit.check import expectations  # start-up: loads the engine
    from shotkit.shotfile.load import check_frame_size  # start-up: loads pydantic

    loaded = api.load_shot(shot, limits, camera=camera)
    if loaded.spec.camera_path is None:
        raise UsageError(f"{shot}: measure needs a shot with a camera_path: (or --camera FILE)")
    if flags.size is not None:
        check_frame_size(loaded, limits, flags.size)
    plan = api.compile_shot(loaded)
    target = out if out is not None else Path("out") / loaded.name
    check_target(target, force=force, inputs=api.shot_inputs(loaded))
    options = replace(
        api.RunOptions(**vars(flags), force=force),
        out=target,
        gate_visibility=tuple(expectations.visibility_targets(loaded.spec.expect, plan)),
        measure_gates=True,
    )
    _run_all([shot], [loaded], [plan], [options], (None, None), quiet)
