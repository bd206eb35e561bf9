"""The declared dependency floors are the ones CI tests (``.ci/floors.txt``)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - the oldest Python reads the file by hand
    tomllib = None


def _declared(extra: str = "test") -> dict[str, str]:
    """The floors of the dependencies and of ``extra`` (``test``: with them; ``docs``:
    that extra alone)."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    if tomllib is not None:
        project = tomllib.loads(text)["project"]
        extras = list(project["optional-dependencies"][extra])
        reqs = extras if extra != "test" else list(project["dependencies"]) + extras
    else:  # the lists by hand: `name = [` up to its `]`
        lists = dict(re.findall(r"^(\w+) = \[\n(.*?)^\]", text, flags=re.M | re.S))
        body = lists[extra] if extra != "test" else lists["dependencies"] + lists["test"]
        reqs = re.findall(r'^\s*"([A-Za-z0-9_.\-]+>=[^"]+)",?\s*$', body, flags=re.M)
    floors = {}
    for r in reqs:
        m = re.match(r"^([A-Za-z0-9_.\-]+)>=([0-9][^,;]*)", r)
        if m:
            floors[m[1].lower()] = m[2]
    return floors


def _pinned(name: str = "floors.txt") -> dict[str, str]:
    out = {}
    for line in (ROOT / ".ci" / name).read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, version = line.split("==")
            out[name.lower()] = version
    return out


def _norm(v: str) -> tuple[int, ...]:
    parts = [int(p) for p in v.split(".")]
    while len(parts) < 3:
        parts.append(0)
    return tuple(parts)


def test_ci_installs_exactly_the_declared_floors() -> None:
    declared, pinned = _declared(), _pinned()
    tools = {"ruff", "mypy"}  # linters: not run by the suite, so not pinned to their floor
    assert set(pinned) == set(declared) - tools
    for name, version in pinned.items():
        assert _norm(version) == _norm(declared[name]), name


def test_ci_builds_the_site_with_exactly_the_docs_floors() -> None:
    declared, pinned = _declared("docs"), _pinned("docs-floors.txt")
    assert set(pinned) == set(declared) and len(pinned) >= 5
    for name, version in pinned.items():
        assert _norm(version) == _norm(declared[name]), name


@pytest.mark.skipif(tomllib is None, reason="reads pyproject with tomllib")
def test_version_is_not_written_twice() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert "version" not in project and "version" in project["dynamic"]
    assert project["license"] == "MIT"


@pytest.mark.slow
def test_public_names_load_on_first_use() -> None:
    """``import shotkit`` is light; every public name resolves to the real object."""
    import subprocess

    code = (
        "import sys, shotkit\n"
        "assert 'scipy' not in sys.modules and 'shotkit.api' not in sys.modules\n"
        "from shotkit.api import load_shot\n"
        "assert shotkit.load_shot is load_shot\n"
        "for name in shotkit.__all__: getattr(shotkit, name)\n"
        "print(len(shotkit.__all__))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert int(result.stdout) >= 16


@pytest.mark.slow
def test_validate_loads_no_lapack_plots_or_gl() -> None:
    """``shotkit validate`` of a shot (and its scene) parses, checks and compiles, and
    loads neither scipy's LAPACK wrappers, matplotlib, pyrender nor OpenGL: start-up
    is what a user waits for there (scipy.linalg alone cost 150 ms)."""
    import subprocess

    root = Path(__file__).resolve().parents[1]
    code = (
        "import sys\n"
        "from shotkit.cli import main\n"
        f"sys.argv = ['shotkit', 'validate', {str(root / 'shots' / 'positioning.yaml')!r}]\n"
        "try:\n    main()\nexcept SystemExit as exc:\n    assert not exc.code, exc.code\n"
        "heavy = ('scipy.linalg', 'scipy.spatial', 'matplotlib', 'pyrender', 'OpenGL')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == "[]"
