"""``shotkit validate FILES...``: check shot and scene files, every problem in one pass."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from shotkit.cli import _common as common
from shotkit.cli._common import guarded, report


@guarded
def validate(
    ctx: typer.Context,
    files: Annotated[list[Path], typer.Argument(help="shot or scene files")],
    max_steps: common.MaxSteps = common.DEFAULT_MAX_STEPS,
    max_frames: common.MaxFrames = common.DEFAULT_MAX_FRAMES,
    max_yaml_mb: common.MaxYamlMb = common.DEFAULT_MAX_YAML_MB,
    max_mesh_mb: common.MaxMeshMb = common.DEFAULT_MAX_MESH_MB,
    max_pixels: common.MaxPixels = common.DEFAULT_MAX_PIXELS,
    max_plan_candidates: common.MaxPlanCandidates = common.DEFAULT_MAX_PLAN_CANDIDATES,
    max_plan_samples: common.MaxPlanSamples = common.DEFAULT_MAX_PLAN_SAMPLES,
    max_plan_work: common.MaxPlanWork = common.DEFAULT_MAX_PLAN_WORK,
    max_occlusion_work: common.MaxOcclusionWork = common.DEFAULT_MAX_OCCLUSION_WORK,
) -> None:
    """Validate files; prints 'ok: FILE' for each good one, located problems otherwise."""
    from shotkit.api import validate_files  # start-up: loads the engine

    limits = common.make_limits(ctx.params)
    bad = False
    for f in files:
        problems = validate_files([f], limits)
        if problems:
            bad = True
            report(problems)
        else:
            print(f"ok: {f}")
    if bad:
        raise typer.Exit(2)
