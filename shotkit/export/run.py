"""``export_shot``: the export files of a shot file or of an output folder (the CLI's)."""

from __future__ import annotations

import json
from pathlib import Path

from shotkit.errors import OutputError, SpecError, UsageError
from shotkit.export.files import require, write_export
from shotkit.export.scene import export_scene
from shotkit.outdir import add_to_marker
from shotkit.safeio import open_regular

__all__ = ["export_shot"]

_MAX_SUMMARY = 64 * 2**20  # a summary.json is some KB


def _recorded_source(folder: Path) -> str:
    """``summary.json``'s ``source`` ("" when it has none or cannot be read)."""
    try:
        with open_regular(folder / "summary.json") as fh:
            data = json.loads(fh.read(_MAX_SUMMARY))
        source = data["source"]
    except (OSError, ValueError, KeyError, TypeError):
        return ""
    return source if isinstance(source, str) else ""


def _shot_of_folder(folder: Path, shot: Path | None) -> Path:
    """The shot file an output folder was made from: ``shot``, else ``summary.json``'s
    ``source``. shotkit records it absolute; an older output's relative one is looked
    for from the current folder, then from each folder above the output (the run
    started in one of them, most often)."""
    if shot is not None:
        return shot
    source = _recorded_source(folder)
    candidates = [Path(source)] if source else []
    if source and not Path(source).is_absolute():
        candidates += [parent / source for parent in folder.resolve().parents]
    for path in candidates:
        if path.is_file():
            return path
    raise UsageError(
        f"{folder}: cannot find the shot file it was made from"
        f" ({source or 'no source in summary.json'}); give it with --shot"
    )


def _refuse_inputs(targets: list[tuple[str, Path]], inputs: list[Path]) -> None:
    """Refuse, even with ``force``, an export file that is a file the shot reads."""
    read = {p.resolve(): p for p in inputs}
    for _, target in targets:
        if target.resolve() in read:
            raise OutputError(
                f"{target}: refusing to replace it, even with --force: it is a file this"
                f" shot reads ({read[target.resolve()]})"
            )


def export_shot(
    source: Path,
    *,
    gltf: Path | None = None,
    usd: Path | None = None,
    shot: Path | None = None,
    force: bool = False,
) -> list[Path]:
    """Write the glTF and/or USD export of a shot.

    Parameters
    ----------
    source : Path
        A shot file (simulated here), or an output folder of ``shotkit render`` (its
        ``trajectory.npz``; the world is rebuilt from the shot file).
    gltf, usd : Path, optional
        The files to write (.glb; .usda, .usd or .usdc).
    shot : Path, optional
        With an output folder: its shot file, when ``summary.json``'s ``source`` is not
        where it was.
    force : bool
        Replace files shotkit did not write.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    UsageError
        Nothing to write, a missing library (``shotkit[export]``), no shot file.
    SpecError, OutputError
        A bad shot, a trajectory of another shot, a refused or unwritable file.
    """
    from shotkit import api
    from shotkit.trajectory import Trajectory

    targets = [(fmt, p) for fmt, p in (("gltf", gltf), ("usd", usd)) if p is not None]
    if not targets:
        raise UsageError("nothing to export: give --gltf FILE and/or --usd FILE")
    for fmt, _ in targets:
        require(fmt)  # before any simulating
    source = Path(source)
    if source.is_dir():
        npz = source / "trajectory.npz"
        if not npz.is_file():
            raise UsageError(f"{source}: not an output folder (no trajectory.npz)")
        shot_path = _shot_of_folder(source, shot)
        loaded = api.load_shot(shot_path)
        _refuse_inputs(targets, api.shot_inputs(loaded))
        plan = api.compile_shot(loaded)
        try:
            traj = Trajectory.load(npz)
        except (OSError, ValueError, KeyError) as exc:
            raise SpecError(f"{npz}: cannot read: {exc}") from None
        if traj.name != plan.name:
            raise SpecError(
                f"{npz}: a trajectory of shot {traj.name!r}, not of {shot_path} ({plan.name!r})"
            )
    elif source.is_file():
        loaded = api.load_shot(source)
        _refuse_inputs(targets, api.shot_inputs(loaded))
        plan = api.compile_shot(loaded)
        traj = api.simulate(plan)
    else:
        raise UsageError(f"{source}: no such shot file or output folder")
    scene = export_scene(traj, plan)
    written = []
    for fmt, p in targets:
        written.append(write_export(scene, p, fmt, force=force))
        add_to_marker(p.parent, p.name)  # into an output folder: it stays replaceable
    return written
