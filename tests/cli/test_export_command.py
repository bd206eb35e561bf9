"""``shotkit export`` and ``output.export``: files, refusals, missing libraries."""

from __future__ import annotations

import builtins
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from shotkit.cli import make_app

pytest.importorskip("pygltflib", reason="shotkit[export] (pygltflib) not installed")
pytest.importorskip("pxr", reason="shotkit[export] (usd-core) not installed")

ROOT = Path(__file__).resolve().parents[2]
SHOT = ROOT / "shots" / "follow.yaml"


def _run(*args: str):
    return CliRunner().invoke(make_app(), list(args))


@pytest.mark.slow
@pytest.mark.floors
def test_export_a_shot_file(tmp_path: Path) -> None:
    glb, usda = tmp_path / "c.glb", tmp_path / "c.usda"
    r = _run("export", str(SHOT), "--gltf", str(glb), "--usd", str(usda))
    assert r.exit_code == 0, r.output
    assert glb.read_bytes()[:4] == b"glTF"
    assert usda.read_text().startswith("#usda 1.0")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.glb", "c.usda"]  # no temp left
    # its own file is replaced again
    assert _run("export", str(SHOT), "--gltf", str(glb)).exit_code == 0


@pytest.mark.slow
@pytest.mark.floors
def test_never_overwrites_a_file_shotkit_did_not_write(tmp_path: Path) -> None:
    mine = tmp_path / "mine.glb"
    mine.write_bytes(b"precious")
    r = _run("export", str(SHOT), "--gltf", str(mine))
    assert r.exit_code == 2
    assert "not written by shotkit" in r.output and "Traceback" not in r.output
    assert mine.read_bytes() == b"precious"
    usda = tmp_path / "mine.usda"
    usda.write_text("#usda 1.0\n")
    assert _run("export", str(SHOT), "--usd", str(usda)).exit_code == 2
    assert _run("export", str(SHOT), "--gltf", str(mine), "--force").exit_code == 0


def test_force_never_replaces_a_file_the_shot_reads(tmp_path: Path) -> None:
    """Before: ``export --gltf MESH.glb --force`` wrote over the shot's own mesh."""
    import shutil

    import trimesh

    data = ROOT / "tests" / "cli" / "data"
    mesh = tmp_path / "tetra.glb"
    tetra = trimesh.Trimesh([[0, 0, 0], [0.3, 0, 0], [0, 0.3, 0], [0, 0, 0.3]],
                            [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])  # fmt: skip
    tetra.export(mesh)
    board = (
        (data / "board.yaml")
        .read_text(encoding="utf-8")
        .replace(
            "\nlights:\n",
            "\n  - name: tetra\n    shape: {kind: mesh, path: tetra.glb}\n"
            "    pose: {position: [2.0, 0.0, 0.0]}\nlights:\n",
        )
    )
    (tmp_path / "board.yaml").write_text(board, encoding="utf-8")
    shutil.copy(data / "tiny.yaml", tmp_path / "tiny.yaml")
    before = mesh.read_bytes()
    r = _run("export", str(tmp_path / "tiny.yaml"), "--gltf", str(mesh), "--force")
    assert r.exit_code == 2, r.output
    assert r.stderr == (
        f"{mesh}: refusing to replace it, even with --force: it is a file this shot reads"
        f" ({mesh.resolve()})\n"
    )
    assert mesh.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["board.yaml", "tetra.glb", "tiny.yaml"]


@pytest.mark.slow
@pytest.mark.floors
@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((), "nothing to export"),
        (("--gltf", "x.gltf"), "a gltf export is a .glb file"),
        (("--usd", "x.obj"), "a usd export is a"),
    ],
)
def test_bad_requests_are_one_line_exit_2(tmp_path: Path, args, message) -> None:
    args = tuple(str(tmp_path / a) if a.startswith("x.") else a for a in args)
    r = _run("export", str(SHOT), *args)
    assert r.exit_code == 2
    assert message in r.output
    assert len(r.output.strip().splitlines()) == 1


def test_a_missing_library_says_install_shotkit_export(tmp_path: Path, monkeypatch) -> None:
    real = builtins.__import__

    def fake(name, *a, **k):
        if name == "pygltflib" or name.startswith("pygltflib."):
            raise ImportError("no pygltflib")
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", fake)
    r = _run("export", str(SHOT), "--gltf", str(tmp_path / "c.glb"))
    assert r.exit_code == 2
    assert "install shotkit[export]" in r.output
    assert "Traceback" not in r.output
    assert not any(tmp_path.iterdir())


def test_an_interrupted_export_leaves_nothing(tmp_path: Path, monkeypatch) -> None:
    from shotkit.export import gltf

    def broken(scene, path):
        path.write_bytes(b"half")
        raise KeyboardInterrupt

    monkeypatch.setattr(gltf, "write_glb", broken)
    from shotkit.export.files import write_export
    from shotkit.export.scene import ExportScene

    with pytest.raises(KeyboardInterrupt):
        write_export(ExportScene.__new__(ExportScene), tmp_path / "c.glb", "gltf")
    assert not any(tmp_path.iterdir())


@pytest.mark.slow
@pytest.mark.floors
def test_export_an_output_folder_and_the_output_export_keys(tmp_path: Path) -> None:
    import yaml

    data = yaml.safe_load(SHOT.read_text())
    data["scene"] = str((SHOT.parent / data["scene"]).resolve())
    data["output"] = {**data.get("output", {}), "frames": False, "plots": False,
                      "export": {"gltf": True, "usd": True}}  # fmt: skip
    shot = tmp_path / "follow.yaml"
    shot.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    r = _run("render", str(shot), "--out", str(out), "-q")
    assert r.exit_code == 0, r.output
    assert (out / "camera.glb").is_file() and (out / "camera.usda").is_file()
    marker = json.loads((out / ".shotkit-output").read_text())
    assert {"camera.glb", "camera.usda"} <= set(marker["files"])
    # the folder: its trajectory, the world of its source shot
    glb = tmp_path / "again.glb"
    r = _run("export", str(out), "--gltf", str(glb))
    assert r.exit_code == 0, r.output
    import numpy as np
    import pygltflib

    a = pygltflib.GLTF2().load(str(out / "camera.glb"))
    b = pygltflib.GLTF2().load(str(glb))
    assert a.binary_blob() == b.binary_blob()
    assert np.array_equal(a.nodes[0].translation, b.nodes[0].translation)
    # an output folder whose source is gone needs --shot
    moved = tmp_path / "moved.yaml"
    shot.rename(moved)
    r = _run("export", str(out), "--gltf", str(glb))
    assert r.exit_code == 2 and "--shot" in r.output
    assert _run("export", str(out), "--gltf", str(glb), "--shot", str(moved)).exit_code == 0


def test_export_of_an_output_folder_from_any_folder_and_into_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The source shot is recorded absolute, so ``export OUT`` works from any folder (it
    said "cannot find the shot file"); an older output's relative source is found from
    the folders above the output. A file exported into the output folder is listed in
    its marker, so the next render still replaces the folder (it refused it)."""
    import shutil

    data = ROOT / "tests" / "cli" / "data"
    (tmp_path / "shots").mkdir()
    for name in ("tiny.yaml", "board.yaml"):
        shutil.copy(data / name, tmp_path / "shots" / name)
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path)
    render = ("render", "shots/tiny.yaml", "--no-frames", "--no-plots", "-q", "--out", "out/t")
    assert _run(*render).exit_code == 0
    out = tmp_path / "out" / "t"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["source"] == str(tmp_path / "shots" / "tiny.yaml")
    monkeypatch.chdir(tmp_path / "elsewhere")
    r = _run("export", str(out), "--gltf", str(out / "cam.glb"), "--usd", str(out / "cam.usda"))
    assert r.exit_code == 0, r.output
    marker = json.loads((out / ".shotkit-output").read_text())
    assert {"cam.glb", "cam.usda"} <= set(marker["files"])
    monkeypatch.chdir(tmp_path)
    r = _run(*render)  # the folder is still shotkit's: replaced
    assert r.exit_code == 0, r.output
    assert not (out / "cam.glb").exists()
    # an output of an older shotkit: the source relative to where the run started
    summary["source"] = "shots/tiny.yaml"
    (out / "summary.json").write_text(json.dumps(summary))
    monkeypatch.chdir(tmp_path / "elsewhere")
    r = _run("export", str(out), "--gltf", str(tmp_path / "old.glb"))
    assert r.exit_code == 0, r.output
