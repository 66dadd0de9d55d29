"""The ``ipack`` command line (typer + rich), assembled from one module per stage.

User errors print one line and exit 2."""

from __future__ import annotations

import sys

import typer

from ipack.cli import bench, plan, robot, service, survey
from ipack.cli.common import err_console
from ipack.errors import IpackError

app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Constraint-aware packing of groceries into boxes."
)
app.add_typer(plan.app)
app.add_typer(robot.app)
app.add_typer(service.app)
app.add_typer(bench.app, name="bench")
app.add_typer(survey.survey_app, name="survey")
app.add_typer(survey.prefs_app, name="prefs")


def main() -> None:
    """Entry point: run the app, turning ipack errors into one line and exit code 2."""
    try:
        app()
    except IpackError as e:
        err_console.print(f"[bold red]error[/]: {e}", highlight=False, soft_wrap=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
