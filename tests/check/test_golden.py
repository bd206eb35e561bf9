"""The golden reader's located messages, one corruption at a time (issue 23, item 6);
``test_golden_fuzz.py`` throws random ones at it."""

from __future__ import annotations

from pathlib import Path

import pytest

from shotkit.check.golden import _replaceable, golden_files, read_golden
from shotkit.errors import GoldenError

ROOT = Path(__file__).resolve().parents[2]
SHOT = "dolly_zoom"
CSV, JSON = (p.read_bytes() for p in golden_files(ROOT / "shots" / "goldens", SHOT))
ROW2 = CSV.split(b"\n")[1]


def _golden(tmp_path: Path, csv: bytes = CSV, meta: bytes = JSON) -> Path:
    p_csv, p_json = golden_files(tmp_path, SHOT)
    p_csv.write_bytes(csv)
    p_json.write_bytes(meta)
    return tmp_path


@pytest.mark.parametrize(
    ("csv", "meta", "message"),
    [
        (CSV, JSON.replace(b'"steps": 201', b'"steps": "201"'),
         'metrics.json:17: /figures/steps: "201" is not a finite number, true, false or null'),
        (CSV, JSON.replace(b'"steps": 201', b'"steps": NaN'),
         "metrics.json:17: /figures/steps: NaN is not a finite number"),
        (CSV, JSON.replace(b'"steps": 201', b'"steps": 1e999'),
         "metrics.json:17: /figures/steps: Infinity is not a finite number"),
        (CSV, JSON.replace(b'"steps": 201', b'"steps": ' + b"9" * 5000),
         "metrics.json: not JSON shotkit reads (an integer of over 4300 digits)"),
        (CSV, JSON.replace(b'"fov": 1e-06', b'"fov": [1]'),
         "metrics.json:23: /tolerance/fov: [1] is not a finite number"),
        (CSV, JSON.replace(b'"dolly_zoom"', b'"pan"'),
         'metrics.json:20: /shot: "pan": the golden of another shot, not of "dolly_zoom"'),
        (CSV, JSON.replace(b'"dolly_zoom"', b"5"),
         'metrics.json:20: /shot: 5 is not this shot\'s name "dolly_zoom"'),
        (CSV, b"[]\n", "metrics.json:1: an array, not an object"),
        # a newline in a figure's name used to break the one-line check messages
        (CSV, JSON.replace(b'"motion.zigzag"', b'"moti\\n.zigzag"'),
         "metrics.json:2: /figures/moti\\n.zigzag: not a name (a control character"),
        (CSV, JSON[:40], "metrics.json:3: not JSON (Expecting"),
        (CSV, JSON.replace(b"steps", b"st\xffeps"),
         "metrics.json:17: not UTF-8 text (byte 0xff at offset"),
        (CSV[:20], JSON, "path.csv:1: the first line is not the header"),
        (CSV.replace(ROW2, ROW2.rsplit(b",", 1)[0] + b",nan"), JSON, "path.csv:2: fov: nan is not"),
        (CSV.replace(ROW2, ROW2.replace(b"0.000000,", b"1e10,", 1)), JSON,
         "path.csv:2: t: 1e10 is not a finite number within ±1e9"),
        (CSV.replace(ROW2, ROW2.replace(b",", b";", 1)), JSON, "path.csv:2: 8 values, not 9"),
        (CSV.split(b"\n")[0] + b"\n", JSON, "path.csv: no frames, only the header"),
        (CSV.replace(ROW2, b">>>>>>> theirs"), JSON,
         "path.csv:2: a git conflict marker (>>>>>>>)"),
    ],
)  # fmt: skip
def test_a_corrupt_golden_is_one_located_line(
    tmp_path: Path, csv: bytes, meta: bytes, message: str
) -> None:
    folder = _golden(tmp_path, csv, meta)
    with pytest.raises(GoldenError) as info:
        read_golden(folder, SHOT)
    (line,) = info.value.lines()
    assert line.startswith(f"{folder / SHOT}.{message}"), line
    if "another shot" not in message:  # which --update would refuse to replace
        assert line.endswith("; fix it, or bless this run with --update")
    assert info.value.exit_code == 2


@pytest.mark.parametrize(
    ("name", "content", "ours"),
    [
        ("metrics.json", b"{}", True),
        ("metrics.json", b"", True),
        ("metrics.json", b"\x00" * 4096, True),  # a file a power loss left as zeros
        ("metrics.json", JSON[:100], True),
        ("metrics.json", b"<<<<<<< HEAD\n" + JSON + b"=======\n" + JSON + b">>>>>>> b\n", True),
        ("metrics.json", JSON.replace(b"steps", b"st\xffeps"), True),
        ("metrics.json", JSON.replace(b'"dolly_zoom"', b"5"), True),
        ("metrics.json", JSON.replace(b'"dolly_zoom"', b'"pan"'), False),  # another shot's
        ("metrics.json", b'{"my": "notes"}', False),
        ("metrics.json", b"my notes", False),
        ("metrics.json", b"true", False),
        ("path.csv", CSV[:3], True),
        ("path.csv", b"\xff" + CSV, True),
        ("path.csv", b"my own notes\n", False),
        ("path.csv", b"x,y\n1,2\n", False),
    ],
)  # fmt: skip
def test_update_replaces_a_golden_gone_bad_and_nothing_else(
    tmp_path: Path, name: str, content: bytes, ours: bool
) -> None:
    p = tmp_path / f"{SHOT}.{name}"
    p.write_bytes(content)
    assert _replaceable(p, SHOT) is ours


def test_a_golden_folder_that_is_a_file_is_refused_before_the_run(tmp_path: Path) -> None:
    from shotkit.check.run import golden_before
    from shotkit.errors import OutputError

    folder = tmp_path / "goldens"
    folder.write_text("not a folder\n", encoding="utf-8")
    with pytest.raises(OutputError) as info:
        golden_before(folder, SHOT, update=True)
    assert str(info.value) == f"golden folder {folder}: is a file, not a folder"
    assert folder.read_text(encoding="utf-8") == "not a folder\n"
