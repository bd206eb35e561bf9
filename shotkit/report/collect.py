"""What a report reads from an output folder: summary, check results, frames, plots, video.

Nothing here writes. A folder is a shotkit output when it holds the marker
(:data:`shotkit.outdir.MARKER`); a *suite* folder is one whose sub-folders are outputs
(``shotkit render --out DIR`` of several shots, where ``shotkit check`` writes
``check-suite.json``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shotkit.errors import UsageError
from shotkit.outdir import MARKER
from shotkit.sinks.frames import FRAMES_DIR

__all__ = [
    "CHECK",
    "CHECK_SUITE",
    "ShotRun",
    "Suite",
    "find_outputs",
    "is_image",
    "is_output",
    "load_run",
    "load_suite",
]

#: The check results ``shotkit check`` writes in a shot's output folder.
CHECK = "check.json"
#: The suite's verdict ``shotkit check`` writes in the parent of the shots' folders.
CHECK_SUITE = "check-suite.json"
#: Files larger than this are not read as JSON (a report never loads a huge file).
_MAX_JSON = 64 * 2**20
_IMAGES = (".png", ".jpg", ".jpeg", ".gif", ".svg", ".webp")


@dataclass(frozen=True)
class ShotRun:
    """One output folder, as a report shows it.

    Attributes
    ----------
    folder : Path
        The output folder (absolute).
    name : str
        The shot's name (``summary.json``'s ``shot``, else the folder's name).
    summary : dict or None
        ``summary.json`` (None when absent or unreadable).
    check : dict or None
        ``check.json`` (None: the shot was rendered but not checked).
    frames : list of Path
        ``frames/frame_*.png``, in order.
    plots : list of Path
        ``plots/*.png``: the main plots first, then the others by name.
    videos : list of Path
        ``*.mp4`` in the folder, by name.
    artifacts : list of Path
        The files ``check.json`` lists under ``artifacts`` that exist inside the folder.
    missing_artifacts : list of str
        Those it lists that do not (or that point outside the folder).
    """

    folder: Path
    name: str
    summary: dict[str, Any] | None
    check: dict[str, Any] | None
    frames: list[Path] = field(default_factory=list)
    plots: list[Path] = field(default_factory=list)
    videos: list[Path] = field(default_factory=list)
    artifacts: list[Path] = field(default_factory=list)
    missing_artifacts: list[str] = field(default_factory=list)

    @property
    def verdict(self) -> str:
        """``"pass"``, ``"fail"`` (from ``check.json``) or ``"unchecked"``."""
        if self.check is None:
            return "unchecked"
        return "pass" if self.check.get("passed") is True else "fail"


@dataclass(frozen=True)
class Suite:
    """A suite folder's ``check-suite.json``: its verdict and its shots'."""

    folder: Path
    passed: bool
    shots: list[dict[str, Any]]


def _read_json(path: Path) -> dict[str, Any] | None:
    try:
        if not path.is_file() or path.stat().st_size > _MAX_JSON:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def is_output(folder: Path) -> bool:
    """Whether ``folder`` holds a shotkit output marker."""
    marker = _read_json(folder / MARKER)
    return marker is not None and str(marker.get("format", "")).startswith("shotkit-output/")


#: Plots shown first, in this order (the rest follow by name).
_MAIN_PLOTS = ("birdseye", "errors", "image_paths", "velocities", "motion", "fov")


def _plot_key(path: Path) -> tuple[int, str]:
    stem = path.stem
    if stem in _MAIN_PLOTS:
        return _MAIN_PLOTS.index(stem), stem
    if stem.startswith("visibility_"):
        return len(_MAIN_PLOTS), stem
    return len(_MAIN_PLOTS) + 1, stem


def _artifacts(folder: Path, check: dict[str, Any] | None) -> tuple[list[Path], list[str]]:
    found: list[Path] = []
    missing: list[str] = []
    listed = check.get("artifacts") if check else None
    if not isinstance(listed, list):
        return found, missing
    root = folder.resolve()
    for item in listed:
        rel = str(item)
        path = (folder / rel).resolve()
        if (root in path.parents) and path.is_file():
            found.append(path)
        else:
            missing.append(rel)
    return found, missing


def load_run(folder: Path) -> ShotRun:
    """Read one output folder.

    Parameters
    ----------
    folder : Path
        A shotkit output folder (it holds the marker).

    Returns
    -------
    ShotRun
    """
    folder = folder.resolve()
    summary = _read_json(folder / "summary.json")
    check = _read_json(folder / CHECK)
    name = folder.name
    if summary is not None and isinstance(summary.get("shot"), str):
        name = summary["shot"]
    frames_dir = folder / FRAMES_DIR
    frames = sorted(frames_dir.glob("frame_*.png")) if frames_dir.is_dir() else []
    plots = sorted((folder / "plots").glob("*.png"), key=_plot_key)
    videos = sorted(folder.glob("*.mp4"))
    artifacts, missing = _artifacts(folder, check)
    return ShotRun(folder, name, summary, check, frames, plots, videos, artifacts, missing)


def is_image(path: Path) -> bool:
    """Whether a browser shows ``path`` as an image (by its suffix)."""
    return path.suffix.lower() in _IMAGES


def load_suite(folder: Path) -> Suite | None:
    """The ``check-suite.json`` of ``folder``, or None when it has none (or a bad one)."""
    data = _read_json(folder / CHECK_SUITE)
    if data is None:
        return None
    shots = data.get("shots")
    rows = [s for s in shots if isinstance(s, dict)] if isinstance(shots, list) else []
    return Suite(folder.resolve(), data.get("passed") is True, rows)


def find_outputs(paths: list[Path]) -> list[Path]:
    """The output folders that ``paths`` name, each once, sorted by path.

    Each path is an output folder, or a suite folder: then its sub-folders that are
    outputs (hidden ones, such as a run's temporary folder, are skipped).

    Raises
    ------
    UsageError
        A path that is neither (exit 2), or no path at all.
    """
    if not paths:
        raise UsageError("report: give at least one output folder")
    found: set[Path] = set()
    for p in paths:
        if not p.is_dir():
            what = "does not exist" if not p.exists() else "is not a folder"
            raise UsageError(f"{p}: {what}; give a shotkit output folder (shotkit render --out)")
        if is_output(p):
            found.add(p.resolve())
            continue
        subs = [
            s.resolve()
            for s in sorted(p.iterdir())
            if not s.name.startswith(".") and s.is_dir() and is_output(s)
        ]
        if not subs:
            raise UsageError(
                f"{p}: not a shotkit output folder (no {MARKER} marker), nor a folder of them"
            )
        found.update(subs)
    return sorted(found, key=lambda f: f.as_posix())
