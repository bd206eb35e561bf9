"""The shotkit command line: a thin typer shell over ``shotkit.api``."""

from __future__ import annotations

from typing import Annotated

import typer

from shotkit import __version__
from shotkit.cli import check as check_cmd
from shotkit.cli import compile as compile_cmd
from shotkit.cli import export as export_cmd
from shotkit.cli import measure as measure_cmd
from shotkit.cli import render as render_cmd
from shotkit.cli import report as report_cmd
from shotkit.cli import schema as schema_cmd
from shotkit.cli import validate as validate_cmd
from shotkit.signals import exit_on_signals


def _print_version(value: bool) -> None:
    if value:
        print(f"shotkit {__version__}")
        raise typer.Exit(0)


def make_app() -> typer.Typer:
    """Build the typer application (no global state: a new app each call)."""
    app = typer.Typer(
        name="shotkit",
        help="Declarative shot scripting for virtual cameras (image-based visual servoing).",
        no_args_is_help=True,
        add_completion=True,
        pretty_exceptions_enable=False,
        # said, not left to typer's default (None in 0.16, "rich" later): help texts are
        # rich markup on every supported typer, so `\\[video]` shows as `[video]`
        rich_markup_mode="rich",
    )

    @app.callback()
    def _root(
        version: Annotated[
            bool,
            typer.Option(
                "--version",
                is_eager=True,
                callback=_print_version,
                help="print shotkit's version and exit",
            ),
        ] = False,
    ) -> None:
        """Declarative shot scripting for virtual cameras (image-based visual servoing)."""

    app.command("render")(render_cmd.render)
    app.command("validate")(validate_cmd.validate)
    app.command("check")(check_cmd.check)
    app.command("compile")(compile_cmd.compile_)
    app.command("schema")(schema_cmd.schema)
    app.command("report")(report_cmd.report)
    app.command("export")(export_cmd.export)
    app.command("measure")(measure_cmd.measure)
    return app


def main() -> None:
    """Console-script entry point."""
    exit_on_signals()  # a signal outside a command's guarded block: still 130 / 143
    make_app()()
