"""Functions a reader can hold: none over 80 lines, none with more than 8 parameters.

A typer command is exempt from the parameter count: its parameters are its option
table (one per command-line option, each an ``Annotated`` alias), not a call signature.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "shotkit"
MAX_LINES = 80
MAX_PARAMS = 8


def _functions(source: str) -> list[tuple[str, int, int, int, bool]]:
    """(name, first line, lines, parameters without self/cls, is a typer command)."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        a = node.args
        params = [*a.posonlyargs, *a.args, *a.kwonlyargs]
        n = len(params) + (a.vararg is not None) + (a.kwarg is not None)
        if params and params[0].arg in ("self", "cls"):
            n -= 1
        command = any(isinstance(d, ast.Name) and d.id == "guarded" for d in node.decorator_list)
        out.append((node.name, node.lineno, node.end_lineno - node.lineno + 1, n, command))
    return out


def _over(files: list[tuple[str, str]]) -> tuple[list[str], list[str]]:
    long, wide = [], []
    for name, source in files:
        for fn, line, lines, params, command in _functions(source):
            if lines > MAX_LINES:
                long.append(f"{name}:{line} {fn}: {lines} lines")
            if params > MAX_PARAMS and not command:
                wide.append(f"{name}:{line} {fn}: {params} parameters")
    return long, wide


def test_no_function_is_over_80_lines_or_8_parameters() -> None:
    files = [
        (str(p.relative_to(PACKAGE.parent)), p.read_text(encoding="utf-8"))
        for p in sorted(PACKAGE.rglob("*.py"))
    ]
    long, wide = _over(files)
    assert not long, "functions over 80 lines:\n" + "\n".join(long)
    assert not wide, "functions over 8 parameters:\n" + "\n".join(wide)


def test_the_counter_sees_a_long_function_and_a_wide_one() -> None:
    body = "\n".join(f"    x{i} = {i}" for i in range(80))
    toy = f"def long():\n{body}\n\n\nclass C:\n"
    toy += "    def wide(self, a, b, c, d, e, f, g, h, i):\n        pass\n"
    toy += "\n\n@guarded\ndef command(a, b, c, d, e, f, g, h, i):\n    pass\n"
    long, wide = _over([("toy.py", toy)])
    assert long == ["toy.py:1 long: 81 lines"]
    assert wide == ["toy.py:85 wide: 9 parameters"]  # self not counted; the command exempt
