"""What every command shares: error reporting to stderr with the documented exit codes."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from typing import Any, TypeVar

import typer

from shotkit.errors import ShotkitError

F = TypeVar("F", bound=Callable[..., Any])


def report(lines: list[str]) -> None:
    for line in lines:
        print(line, file=sys.stderr)


def guarded(fn: F) -> F:
    """Turn ShotkitError into one-line messages on stderr and its exit code; Ctrl-C into 130."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except ShotkitError as exc:
            report(exc.lines())
            raise typer.Exit(exc.exit_code) from None
        except KeyboardInterrupt:
            print("shotkit: interrupted; nothing was written", file=sys.stderr)
            raise typer.Exit(130) from None

    return wrapper  # type: ignore[return-value]
