"""The ``ipack`` command line (typer + rich), assembled from one module per stage.

User errors print one line and exit 2."""

from __future__ import annotations

import json
import sys
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import typer
from rich.markup import escape
from typer.core import TyperArgument, TyperOption

from ipack.cli import bench, plan, robot, service, survey
from ipack.cli.common import err_console
from ipack.errors import InfeasibleError, IpackError, PlanInvalidError, SimulationError

try:  # typer >= 0.25 vendors click: its usage errors derive from TyperException
    from typer import TyperException as UsageError
except ImportError:  # pragma: no cover - older typer on click
    from click import ClickException as UsageError  # type: ignore[assignment]

app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Constraint-aware packing of groceries into boxes."
)
app.add_typer(plan.app)
app.add_typer(robot.app)
app.add_typer(service.app)
app.add_typer(bench.app, name="bench")
app.add_typer(survey.survey_app, name="survey")
app.add_typer(survey.prefs_app, name="prefs")


def ipack_version() -> str:
    """The installed package's version."""
    try:
        return version("ipack")
    except PackageNotFoundError:  # running from a source tree that is not installed
        return "unknown"


def _print_version(flag: bool) -> None:
    if flag:
        typer.echo(f"ipack {ipack_version()}")
        raise typer.Exit()


@app.callback()
def _root(
    show_version: bool = typer.Option(
        False, "--version", is_eager=True, callback=_print_version, help="Print the version and exit."
    ),
) -> None:
    """Constraint-aware packing of groceries into boxes."""


def _type_column(self: Any, ctx: Any) -> str | None:
    """The help's type column: nothing for flags and arguments (their name says it), a plain
    word (TEXT, NUMBER, INTEGER, PATH) for option values, instead of '<bool>' / '<str>'."""
    if isinstance(self, TyperArgument) or getattr(self, "is_flag", False) or getattr(self, "count", False):
        return None
    if self.metavar is not None:
        return str(self.metavar)
    label = str(self.display_type(ctx)).strip("<>")
    return _PLAIN.get(label, label)


_PLAIN = {"str": "TEXT", "int": "INTEGER", "float": "NUMBER", "path": "PATH", "bool": "BOOLEAN"}
TyperOption.display_type_rich = _type_column  # type: ignore[method-assign]
TyperArgument.display_type_rich = _type_column  # type: ignore[method-assign]


def _fail(message: str, code: int, as_json: bool) -> None:
    """One line on stderr, or under --json one JSON object on stdout; then exit ``code``."""
    if as_json:
        sys.stdout.write(json.dumps({"error": message, "exit_code": code}) + "\n")
    else:
        err_console.print(f"[bold red]error[/]: {escape(message)}", highlight=False, soft_wrap=True)
    sys.exit(code)


def exit_code(e: IpackError) -> int:
    """2 for bad input; 1 when the input is fine but no plan exists, the simulator failed or a
    plan failed validation (a bug), as for an infeasible plan."""
    return 1 if isinstance(e, (InfeasibleError, SimulationError, PlanInvalidError)) else 2


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the app; an ipack error is one line (JSON under --json) and exit 2, a
    usage error JSON under --json too."""
    args = sys.argv[1:] if argv is None else argv
    as_json = "--json" in args
    cmd = typer.main.get_command(app)
    try:
        if not as_json:
            cmd.main(args=args, prog_name="ipack")
            return
        code = cmd.main(args=args, prog_name="ipack", standalone_mode=False)
    except IpackError as e:
        _fail(str(e), exit_code(e), as_json)
    except UsageError as e:  # raised only without standalone mode, i.e. under --json
        _fail(e.format_message(), e.exit_code, as_json)
    except typer.Abort:
        _fail("aborted", 1, as_json)
    sys.exit(code if isinstance(code, int) else 0)


if __name__ == "__main__":
    main()
