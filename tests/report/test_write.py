"""``build_report`` and ``shotkit report`` on fake output folders (no OpenGL, no browser)."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from html.parser import HTMLParser
from pathlib import Path
from typing import Any
from urllib.parse import unquote

import pytest
from typer.testing import CliRunner

from shotkit.cli import make_app
from shotkit.errors import OutputError, UsageError
from shotkit.outdir import is_shotkit_output
from shotkit.report import build_report, find_outputs, is_report
from shotkit.report.thumbs import contact_indices

MakeOutput = Callable[..., Path]


class _Links(HTMLParser):
    """Every src and href of a page, and every id."""

    def __init__(self) -> None:
        super().__init__()
        self.src: list[str] = []
        self.href: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if a.get("src"):
            self.src.append(str(a["src"]))
        if a.get("href"):
            self.href.append(str(a["href"]))
        if a.get("id"):
            self.ids.add(str(a["id"]))


def links(page: Path) -> _Links:
    p = _Links()
    p.feed(page.read_text(encoding="utf-8"))
    return p


@pytest.fixture
def suite(tmp_path: Path, fake_output: MakeOutput, fake_check: Callable[[str], Any]) -> Path:
    """A suite folder: ``alpha`` checked and failing, ``beta`` not checked (with a video)."""
    root = tmp_path / "out"
    fake_output(root / "alpha", "alpha", frames=40, check=fake_check("alpha"))
    fake_output(root / "beta", "beta", frames=3, video=True)
    (root / "check-suite.json").write_text(
        json.dumps(
            {
                "passed": False,
                "shots": [
                    {"shot": "alpha", "dir": "alpha", "passed": False},
                    {"shot": "beta", "dir": "beta", "passed": True},
                ],
            }
        ),
        "utf-8",
    )
    return root


def test_contact_indices_spread_evenly() -> None:
    assert contact_indices(5, 16) == [0, 1, 2, 3, 4]
    picks = contact_indices(451, 16)
    assert len(picks) == 16 and picks[0] == 0 and picks[-1] == 450
    assert picks == sorted(set(picks))
    assert contact_indices(0) == []


def test_page_shows_verdicts_checks_figures_and_links(suite: Path) -> None:
    page = build_report([suite], suite / "report.html")
    text = page.read_text(encoding="utf-8")
    assert '<meta name="generator" content="shotkit report">' in text
    # verdicts: the suite, the failing shot, its checks; the shot without check.json
    assert re.search(r'suite out/: <span class="badge fail">FAIL</span> 1 of 2', text)
    assert '<section class="shot" id="shot-1-alpha" data-verdict="fail">' in text
    assert '<section class="shot" id="shot-2-beta" data-verdict="unchecked">' in text
    assert "NOT CHECKED" in text and "not checked: no check.json" in text
    assert "visibility.board.min" in text and "0.9861" in text and "&gt;= 0.987" in text
    assert "min visibility of board 0.9861 &lt; 0.987" in text
    assert "shots/alpha.yaml:12" in text
    assert "1 of 2" in text  # checks failed, in the index
    # the summary's figures with their thresholds
    assert "0.9372" in text and "&gt;= 0.95 counted" in text  # visibility min
    assert "2 of 6" in text  # frames under
    assert "1.193" in text and "&gt;= 0 m counted" in text  # clearance
    assert "18.61 / 13.27" in text  # acceleration max / p99
    assert "0 / 3" in text  # zigzag
    assert "0.0002806" in text  # final error
    # contact sheet: 16 of 40 frames, embedded; the video; the plots, main ones first
    assert "16 of 40 frames" in text and text.count("data:image/jpeg;base64,") == 16 + 3
    assert '<video src="beta/video.mp4" controls' in text
    assert text.index("alpha/plots/birdseye.png") < text.index("alpha/plots/errors.png")
    # check artifacts: the one present is shown, the missing one said
    assert '<img src="alpha/check/diff.png"' in text
    assert "artifact missing: check/missing.png" in text
    # every relative link resolves; every in-page link has its target
    found = links(page)
    for ref in found.src + found.href:
        if ref.startswith("#"):
            assert ref[1:] in found.ids, ref
        elif not ref.startswith("data:"):
            assert (page.parent / unquote(ref)).exists(), ref
    assert {"#shot-1-alpha", "#shot-2-beta", "#index"} <= set(found.href)


def test_the_same_folders_give_the_same_bytes(suite: Path, tmp_path: Path) -> None:
    a = build_report([suite / "beta", suite / "alpha"], suite / "a.html").read_bytes()
    b = build_report([suite / "alpha", suite / "beta"], suite / "b.html").read_bytes()
    again = build_report([suite], suite / "a.html").read_bytes()
    assert a == b == again


def test_links_are_relative_to_where_the_report_is(suite: Path, tmp_path: Path) -> None:
    page = build_report([suite / "alpha"], tmp_path / "elsewhere" / "deep" / "r.html")
    found = links(page)
    rel = [r for r in found.src + found.href if not r.startswith(("#", "data:"))]
    assert rel and all(r.startswith("../../out/alpha/") for r in rel)
    for ref in rel:
        assert (page.parent / unquote(ref)).exists(), ref


def test_text_is_escaped(tmp_path: Path, fake_output: MakeOutput) -> None:
    check = {
        "passed": False,
        "checks": [{"name": "<b>x</b>", "figure": "<i>", "threshold": '"q"', "passed": False}],
    }
    fake_output(tmp_path / "evil", "<script>alert(1)</script>", check=check)
    text = build_report([tmp_path / "evil"], tmp_path / "r.html").read_text(encoding="utf-8")
    assert "<script>" not in text and "<b>x</b>" not in text and "<i>" not in text
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in text and "&quot;q&quot;" in text


def test_a_folder_without_frames_or_plots_or_summary(tmp_path: Path) -> None:
    from shotkit.outdir import write_marker

    bare = tmp_path / "bare"
    bare.mkdir()
    write_marker(bare, "bare")
    text = build_report([bare], tmp_path / "r.html").read_text(encoding="utf-8")
    assert "no summary.json" in text and "no frames" in text and "no plots" in text


def test_not_an_output_folder_is_refused(tmp_path: Path) -> None:
    (tmp_path / "plain").mkdir()
    with pytest.raises(UsageError, match="not a shotkit output folder"):
        find_outputs([tmp_path / "plain"])
    with pytest.raises(UsageError, match="does not exist"):
        find_outputs([tmp_path / "nope"])
    assert not list(tmp_path.glob("*.html"))


def test_never_overwrites_a_file_it_did_not_write(suite: Path) -> None:
    mine = suite / "notes.html"
    mine.write_text("<html>my notes</html>", encoding="utf-8")
    with pytest.raises(OutputError, match="not a report shotkit wrote"):
        build_report([suite], mine)
    assert mine.read_text(encoding="utf-8") == "<html>my notes</html>"
    with pytest.raises(OutputError, match="is a folder"):
        build_report([suite], suite / "alpha")
    # its own report is replaced, and nothing is left beside it
    page = build_report([suite], suite / "report.html")
    assert is_report(page)
    build_report([suite / "beta"], page)
    assert "beta" in page.read_text(encoding="utf-8")
    assert not [p.name for p in suite.iterdir() if ".tmp-" in p.name]


def test_a_report_inside_an_output_keeps_it_replaceable(
    tmp_path: Path, fake_output: MakeOutput
) -> None:
    folder = fake_output(tmp_path / "one", "one")
    assert is_shotkit_output(folder)[0]
    page = build_report([folder], folder / "report.html")
    assert is_shotkit_output(folder) == (True, "")  # listed in the marker
    assert "plots/errors.png" in page.read_text(encoding="utf-8")


def run(*args: object) -> Any:
    return CliRunner().invoke(make_app(), [str(a) for a in args])


def test_cli_writes_the_report(suite: Path) -> None:
    result = run("report", suite / "alpha", suite / "beta", "-o", suite / "r.html")
    assert result.exit_code == 0, result.output
    assert f"report -> {suite / 'r.html'}" in result.stdout
    assert is_report(suite / "r.html")


@pytest.mark.parametrize(
    ("case", "message"),
    [
        ("plain", "not a shotkit output folder (no .shotkit-output marker), nor a folder of them"),
        ("missing", "does not exist"),
        ("theirs", "the file exists and is not a report shotkit wrote"),
    ],
)
def test_cli_errors_are_one_line_exit_2(
    tmp_path: Path, suite: Path, case: str, message: str
) -> None:
    (tmp_path / "plain").mkdir()
    (tmp_path / "theirs.html").write_text("x", encoding="utf-8")
    outs = {"plain": tmp_path / "plain", "missing": tmp_path / "missing"}.get(case, suite)
    target = tmp_path / ("theirs.html" if case == "theirs" else "r.html")
    result = run("report", outs, "-o", target)
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr
    assert "Traceback" not in result.output
    assert not (tmp_path / "r.html").exists()
    assert (tmp_path / "theirs.html").read_text(encoding="utf-8") == "x"


def test_a_measured_camera_shows_its_camera_not_a_convergence(
    tmp_path: Path, fake_output: MakeOutput
) -> None:
    """A camera made elsewhere has no task: the index says ``measured`` and the shot's
    figures name the camera file, with no converged or final-error row."""
    import json

    folder = fake_output(tmp_path / "out" / "imported", "imported")
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    summary["camera_path"] = {"source": "bad_camera.glb: node 'Camera'", "keys": [0.0, 4.0]}
    (folder / "summary.json").write_text(json.dumps(summary), encoding="utf-8")
    text = build_report([tmp_path / "out"], tmp_path / "report.html").read_text(encoding="utf-8")
    assert "<td>measured</td>" in text and "camera measured" in text
    assert "bad_camera.glb: node" in text
    assert "final error" not in text.split('<nav id="index">')[1].split("</nav>")[1]
