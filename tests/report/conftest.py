"""Fixtures of the report tests: fake output folders (no OpenGL) and a fake check.json."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from shotkit.outdir import write_marker


def summary_of(name: str) -> dict[str, Any]:
    """A summary.json with the figures a report shows (a clearance, a visibility)."""
    return {
        "shot": name,
        "source": f"shots/{name}.yaml",
        "shotkit_version": "0.0-test",
        "steps": 51,
        "simulated_time": 0.5,
        "converged": True,
        "initial_error": 0.3958965724401799,
        "final_error": 0.00028060792948112834,
        "rank_min": 6,
        "rank_max": 6,
        "cond_max": 96.4017391607622,
        "frames": 6,
        "fps": 10.0,
        "size": [32, 24],
        "visibility": {
            "board": {
                "frames": 6,
                "frames_under": 2,
                "mean": 0.97,
                "min": 0.9371590909090909,
                "threshold": 0.95,
            }
        },
        "clearance": {"min": 1.1925640364475556, "steps_under": 0, "threshold": 0.0},
        "motion": {
            "acc_linear": {"max": 18.609836478760748, "p99": 13.27},
            "acc_angular": {"max": 185.86404540657892, "p99": 133.4},
            "jerk_linear": {"max": 111.0, "p99": 71.5},
            "jerk_angular": {"max": 1051.6, "p99": 682.2},
            "chatter": {"per_s": 0.0, "threshold": 0.05},
            "zigzag": {"linear": 0, "angular": 3, "thresholds": {"linear": 0.5, "angular": 20.0}},
            "first_step_speed": {"linear": 4.577302561881294, "angular": 56.3},
        },
        "costs": {"keep_distance": {"min": 0.0, "max": 0.25, "final": 0.01}},
        "metrics": {"clearance": {"min": 1.19, "max": 2.5, "final": 1.19}},
    }


def failing_check(name: str) -> dict[str, Any]:
    """check.json as ``shotkit check`` writes it, with one failing check of two."""
    return {
        "shot": name,
        "file": f"shots/{name}.yaml",
        "passed": False,
        "checks": [
            {
                "name": "visibility.board.min",
                "figure": 0.9861,
                "threshold": ">= 0.987",
                "passed": False,
                "message": "min visibility of board 0.9861 < 0.987",
                "line": 12,
            },
            {
                "name": "clearance.min",
                "figure": 1.1926,
                "threshold": ">= 0.5",
                "passed": True,
                "message": "",
                "line": 14,
            },
        ],
        "golden": {"passed": True, "max_position_error_m": 0.0, "max_angle_error_deg": 0.0},
        "artifacts": ["check/diff.png", "check/missing.png"],
    }


def _png(path: Path, rgb: tuple[int, int, int], size: tuple[int, int] = (32, 24)) -> None:
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    img = np.zeros((size[1], size[0], 3), np.uint8)
    img[:] = rgb
    img[: size[1] // 2, : size[0] // 2] = 255  # a corner, so thumbnails are not flat
    Image.fromarray(img).save(path)


def make_output(
    folder: Path,
    name: str,
    *,
    frames: int = 6,
    check: dict[str, Any] | None = None,
    video: bool = False,
) -> Path:
    """A fake shotkit output folder: marker, summary.json, frames, two plots."""
    folder.mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps(summary_of(name), indent=1), "utf-8")
    for i in range(frames):
        _png(folder / "frames" / f"frame_{i:05d}.png", (20 * i % 256, 80, 160))
    _png(folder / "plots" / "errors.png", (250, 250, 250), (64, 48))
    _png(folder / "plots" / "birdseye.png", (240, 240, 255), (64, 48))
    if video:
        (folder / "video.mp4").write_bytes(b"\x00\x00\x00\x18ftypmp42")
    write_marker(folder, name)
    if check is not None:
        _png(folder / "check" / "diff.png", (255, 0, 255))
        (folder / "check.json").write_text(json.dumps(check), "utf-8")
    return folder


@pytest.fixture
def fake_output() -> Callable[..., Path]:
    """Factory: ``fake_output(folder, name, frames=6, check=None, video=False)``."""
    return make_output


@pytest.fixture
def fake_check() -> Callable[[str], dict[str, Any]]:
    """Factory: ``fake_check(name)``: a check.json with one failing check of two."""
    return failing_check
