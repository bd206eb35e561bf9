"""Every import inside a function of ``shotkit`` says why it is there (issue 25, item 1).

An import is kept inside a function for a reason: start-up time (``# start-up: ...``), an
optional extra (``# optional: shotkit[export]``), a name tests replace (``# looked up
here: ...``), an import cycle within a layer (``# import cycle: ...``); one without a
reason goes to the top of its module. The reason is a comment on the import's line; a
multi-line import may carry it on any of its lines or on a comment line just above. A
lint pragma alone (``# noqa: F401``) gives no reason.

The files of :data:`NOT_YET` are still being reworked elsewhere; the list only shrinks:
a listed file with no silent lazy import left fails the test too, so that it is taken
off.
"""

from __future__ import annotations

import ast
import io
import re
import tokenize
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "shotkit"

#: Files (relative to the repository) whose in-function imports do not all say why yet
#: (none: the last went when the branches that reworked them landed).
NOT_YET: set[str] = set()

#: Lint pragmas: a comment made only of these says nothing about why.
_PRAGMA = re.compile(
    r"noqa(:\s*[A-Z]+[0-9]+(\s*,\s*[A-Z]+[0-9]+)*)?|type:\s*ignore(\[[^]]*\])?|pragma:[^#]*"
)


def _reasons(source: str) -> tuple[dict[int, str], set[int]]:
    """The text of each line's comment, pragmas taken out (``{line: text}``, 1-based),
    and the lines that hold nothing but a comment."""
    text: dict[int, str] = {}
    only: set[int] = set()
    lines = source.splitlines()
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT:
            row = tok.start[0]
            said = _PRAGMA.sub("", tok.string.lstrip("#")).strip(" ()")
            text[row] = said
            if lines[row - 1].lstrip().startswith("#"):
                only.add(row)
    return text, only


def _name(node: ast.Import | ast.ImportFrom) -> str:
    if isinstance(node, ast.ImportFrom):
        return "." * node.level + (node.module or "")
    return ", ".join(alias.name for alias in node.names)


def silent_lazy_imports(source: str, filename: str = "<string>") -> list[str]:
    """``file:line module`` of each import inside a function with no reason given.

    Parameters
    ----------
    source : str
        A module's source text.
    filename : str
        The name the findings carry.

    Returns
    -------
    list of str
        One entry per silent import, in the order of the source.
    """
    tree = ast.parse(source, filename)
    text, only = _reasons(source)
    found: dict[int, str] = {}
    for fn in ast.walk(tree):
        if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(fn):
            if not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            first, last = node.lineno, node.end_lineno or node.lineno
            rows = range(first, last + 1)
            if last > first and (first - 1) in only:
                rows = range(first - 1, last + 1)
            if not any(text.get(r) for r in rows):
                found[first] = f"{filename}:{first} {_name(node)}"
    return [found[k] for k in sorted(found)]


def _findings() -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT.parent).as_posix()
        silent = silent_lazy_imports(path.read_text(encoding="utf-8"), rel)
        if silent:
            out[rel] = silent
    return out


def test_the_checker_finds_a_silent_lazy_import() -> None:
    toy = (
        "import os\n"
        "\n"
        "def f():\n"
        "    import json\n"
        "    import csv  # start-up: a reason\n"
        "    from PIL import Image  # noqa: F401\n"
        "    # a comment line does not speak for the single-line import below it\n"
        "    import re\n"
        "    class K:\n"
        "        def m(self):\n"
        "            from . import sibling\n"
        "    s = '# not a comment'; import math\n"
        "    return json, csv, Image, re, K, s, math\n"
    )
    assert silent_lazy_imports(toy, "toy.py") == [
        "toy.py:4 json",
        "toy.py:6 PIL",
        "toy.py:8 re",
        "toy.py:11 .",
        "toy.py:12 math",
    ]


def test_the_checker_takes_a_reason_on_any_line_of_a_multi_line_import() -> None:
    toy = (
        "def f():\n"
        "    from a import (  # optional: shotkit[export]\n"
        "        b,\n"
        "    )\n"
        "    from c import (\n"
        "        d,  # looked up here: tests patch d\n"
        "    )\n"
        "    # import cycle: e imports this module\n"
        "    from e import (\n"
        "        g,\n"
        "    )\n"
        "    from h import (\n"
        "        i,\n"
        "    )\n"
        "    return b, d, g, i\n"
    )
    assert silent_lazy_imports(toy, "toy.py") == ["toy.py:12 h"]


def test_module_level_imports_need_no_reason() -> None:
    toy = "import json\nfrom typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import csv\n"
    assert silent_lazy_imports(toy) == []


def test_every_lazy_import_says_why() -> None:
    found = _findings()
    silent = [line for rel, lines in found.items() if rel not in NOT_YET for line in lines]
    assert silent == [], "say why in a comment, or move the import to the top:\n" + "\n".join(
        silent
    )


def test_not_yet_lists_only_files_still_silent() -> None:
    found = _findings()
    assert sorted(NOT_YET - set(found)) == [], "take these off NOT_YET"
