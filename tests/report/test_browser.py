"""The report of real rendered shots, loaded in a headless Chromium.

Two tiny shots are rendered into a suite folder (frames, plots, a visibility and a
clearance), one given a ``check.json`` with a failing check. Chromium loads the page:
``--dump-dom`` of a copy with a probe script (which writes the count of images and of
broken ones, and where the FAIL badge is, into the title) and ``--screenshot`` of the
page itself. Skipped only where no Chromium is installed (``.ci/run`` installs Debian's).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from collections.abc import Callable
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

import numpy as np
import pytest
from typer.testing import CliRunner

from shotkit.cli import make_app

_PROBE = """<script>
window.addEventListener("load", () => {
  const imgs = Array.from(document.images);
  const broken = imgs.filter((i) => !i.complete || i.naturalWidth === 0).length;
  const box = (sel) => {
    const r = document.querySelector(sel).getBoundingClientRect();
    return [r.left, r.top, r.width, r.height].map(Math.round).join(",");
  };
  document.title = `images:${imgs.length} broken:${broken}`
    + ` fail:${box("#index .badge.fail")} unchecked:${box("#index .badge.unchecked")}`;
});
</script>
"""
WIDTH, HEIGHT = 1280, 1000


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        found = shutil.which(name)
        if found:
            return found
    return None


def _browse(tmp: Path, *args: str) -> subprocess.CompletedProcess[str]:
    exe = _chromium()
    if exe is None:
        pytest.skip("no Chromium installed (.ci/run installs Debian's chromium)")
    cmd = [
        exe,
        "--headless",
        "--disable-gpu",
        "--no-sandbox",  # root in a container has no sandbox
        f"--user-data-dir={tmp / 'chromium-profile'}",
        "--hide-scrollbars",
        "--force-device-scale-factor=1",
        "--virtual-time-budget=10000",
        f"--window-size={WIDTH},{HEIGHT}",
        *args,
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=180, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return done


class _Text(HTMLParser):
    """The text of a page (what a reader sees), and its images' src."""

    def __init__(self) -> None:
        super().__init__()
        self.parts: list[str] = []
        self.src: list[str] = []
        self._skip = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag in ("script", "style"):
            self._skip += 1
        if tag == "img":
            self.src.append(str(dict(attrs).get("src")))

    def handle_endtag(self, tag: str) -> None:
        if tag in ("script", "style"):
            self._skip -= 1

    def handle_data(self, data: str) -> None:
        if not self._skip:
            self.parts.append(data)

    @property
    def text(self) -> str:
        return re.sub(r"\s+", " ", " ".join(self.parts))


@pytest.fixture
def rendered(
    tmp_path_factory: pytest.TempPathFactory, tiny_with_pillar: Callable[..., Path]
) -> Path:
    """A suite folder of two rendered shots, ``tiny`` failing its (fake) check."""
    tmp = tmp_path_factory.mktemp("report")
    shot = tiny_with_pillar(tmp, output="output: {visibility: [board]}\n")
    plain = shot.with_name("tiny_plain.yaml")
    plain.write_text(shot.read_text(encoding="utf-8").replace("name: tiny", "name: tiny_plain"))
    suite = tmp / "suite"
    args = ["render", shot, plain, "--out", suite, "--size", "320x240", "-q"]
    result = CliRunner().invoke(make_app(), [str(a) for a in args])
    assert result.exit_code == 0, result.output
    check = {
        "shot": "tiny",
        "file": "tiny.yaml",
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
                "figure": 0.5123,
                "threshold": ">= 0.2",
                "passed": True,
                "message": "",
                "line": 14,
            },
        ],
        "golden": None,
        "artifacts": ["plots/errors.png"],
    }
    (suite / "tiny" / "check.json").write_text(json.dumps(check), encoding="utf-8")
    (suite / "check-suite.json").write_text(
        json.dumps(
            {
                "passed": False,
                "shots": [
                    {"shot": "tiny", "dir": "tiny", "passed": False},
                    {"shot": "tiny_plain", "dir": "tiny_plain", "passed": True},
                ],
            }
        ),
        encoding="utf-8",
    )
    return suite


def _fmt(x: float) -> str:
    return f"{x:.4g}"


@pytest.mark.render
@pytest.mark.slow
def test_the_report_in_a_browser(rendered: Path, tmp_path: Path) -> None:
    if _chromium() is None:
        pytest.skip("no Chromium installed (.ci/run installs Debian's chromium)")
    page = rendered / "report.html"
    result = CliRunner().invoke(make_app(), ["report", str(rendered), "-o", str(page)])
    assert result.exit_code == 0, result.output
    html = page.read_text(encoding="utf-8")

    # every relative image is a file next to the page
    src = _Text()
    src.feed(html)
    relative = [s for s in src.src if not s.startswith("data:")]
    assert relative and all((page.parent / unquote(s)).is_file() for s in relative)
    assert sum(s.startswith("data:image/jpeg") for s in src.src) == 12  # 6 frames x 2

    # the page loads; the probe (a copy beside it, so links resolve alike) counts images
    probe = page.with_name("report_probe.html")
    probe.write_text(html.replace("</body>", _PROBE + "</body>"), encoding="utf-8")
    dom = _browse(tmp_path, "--dump-dom", probe.as_uri()).stdout
    title = re.search(r"<title>(.*?)</title>", dom)
    assert title is not None, dom[:500]
    m = re.fullmatch(r"images:(\d+) broken:(\d+) fail:([\d,-]+) unchecked:([\d,-]+)", title[1])
    assert m is not None, title[1]
    assert int(m[1]) == len(src.src) and int(m[2]) == 0, title[1]

    # the key numbers and the verdicts are in the loaded DOM, as text
    text = _Text()
    text.feed(dom)
    seen = text.text
    summary = json.loads((rendered / "tiny" / "summary.json").read_text(encoding="utf-8"))
    vis = summary["visibility"]["board"]
    for needle in (
        "FAIL",
        "NOT CHECKED",
        "PASS",  # the check that passed
        "suite suite/: FAIL 1 of 2 shots failed",
        "visibility.board.min 0.9861 >= 0.987 FAIL min visibility of board 0.9861 < 0.987",
        "tiny.yaml:12",
        f"steps {summary['steps']}",
        f"final error {_fmt(summary['final_error'])}",
        f"visibility of board: min {_fmt(vis['min'])} >= {_fmt(vis['threshold'])} counted",
        f"frames under {_fmt(vis['threshold'])} {vis['frames_under']} of {vis['frames']}",
        f"clearance: min (m) {_fmt(summary['clearance']['min'])}",
        f"acceleration, linear (m/s^2): max / p99 {_fmt(summary['motion']['acc_linear']['max'])}",
        "6 of 6 frames",
    ):
        assert needle in seen, needle

    # the screenshot shows the verdicts: the index's FAIL badge is red, NOT CHECKED grey
    shot = tmp_path / "report.png"
    _browse(tmp_path, f"--screenshot={shot}", page.as_uri())
    from matplotlib.image import imread

    img = imread(shot)[..., :3]
    assert img.shape[:2] == (HEIGHT, WIDTH)

    def region(box: str) -> np.ndarray:
        x, y, w, h = (int(v) for v in box.split(","))
        assert w > 20 and h > 10 and y + h < HEIGHT, box  # above the fold
        return img[y : y + h, x : x + w].reshape(-1, 3)

    fail = region(m[3])
    red = (fail[:, 0] > 0.7) & (fail[:, 1] < 0.3) & (fail[:, 2] < 0.3)
    assert red.mean() > 0.6, red.mean()
    grey = region(m[4])
    flat = (np.ptp(grey, axis=1) < 0.08) & (grey[:, 0] > 0.3) & (grey[:, 0] < 0.6)
    assert flat.mean() > 0.6, flat.mean()
    shutil.copy(shot, page.with_name("report_screenshot.png"))  # to look at, on failure
