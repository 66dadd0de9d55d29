"""Shared pieces of the command line: consoles, options and the plan output step."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import typer
from rich.console import Console

from ipack.model import ConstraintDerivation, Plan, Scene, save_json

console = Console()
err_console = Console(stderr=True)

SolverOpt = typer.Option(None, "--solver", "-s", help="cpsat (default), scip or greedy.")
LimitOpt = typer.Option(None, "--time-limit", "-t", help="Seconds per solve.")
JsonOpt = typer.Option(False, "--json", help="Machine-readable JSON on stdout.")
ConstraintsOpt = typer.Option(
    "knowledge",
    "--constraints",
    "-c",
    help="Constraint generator: none, knowledge (offline, default), llm:<provider>/<model> "
    "(e.g. llm:openai/gpt-5, llm:ollama/qwen3), a fallback chain 'a,b', or a vote "
    "'vote:a,b,c'. The scene's own constraints are always kept.",
)
NoCacheOpt = typer.Option(False, "--no-cache", help="Do not read or write the LLM answer cache.")
DeterministicOpt = typer.Option(
    False,
    "--deterministic",
    help="CP-SAT solves stop on a deterministic work budget (--time-limit read as "
    "deterministic seconds, one worker): identical results under any load and executor.",
)
BudgetOpt = typer.Option(
    None,
    "--budget",
    min=0.1,
    help="Seconds for the whole box search (each solve gets at most what is left; the smallest "
    "box found by then is returned). Default: no bound beyond --time-limit per solve.",
)
PreferGrowthOpt = typer.Option(
    0.0,
    "--prefer-growth",
    min=0.0,
    max=1.0,
    help="ipack protocol, cpsat: if the smallest box's plan reverses soft stacking preferences, "
    "accept a box of up to this much more volume (0.1 = 10 %) in which none is reversed.",
)


def emit_json(obj: object) -> None:
    """Indented JSON on stdout."""
    sys.stdout.write(json.dumps(obj, indent=2) + "\n")


def with_settings(scene: Scene, solver: str | None, time_limit: float | None) -> Scene:
    """The scene with the command line's solver and time limit, where given."""
    changes: dict[str, object] = {}
    if solver:
        changes["solver"] = solver
    if time_limit is not None:
        changes["time_limit"] = time_limit
    return scene.with_settings(**changes) if changes else scene


def warn(derivation: ConstraintDerivation | None, quiet: bool = False) -> None:
    """Print the constraint generator's warnings on stderr (unless quiet)."""
    if derivation is None or quiet:
        return
    for w in derivation.warnings:
        err_console.print(f"[yellow]warning[/]: {w}", highlight=False)


def finish(scene: Scene, result: Plan, output: Path | None, png: Path | None, as_json: bool) -> None:
    """Write, draw and print a plan; exit 1 when it has no solution."""
    from ipack.cli.render import print_plan

    if output:
        save_json(result, output)
    if png and result.status.has_solution:
        from ipack.viz import draw_plan

        draw_plan(scene, result, png)
    if as_json:
        emit_json(result.model_dump(mode="json"))
    else:
        print_plan(console, scene, result)
        if output:
            console.print(f"wrote {output}")
        if png and result.status.has_solution:
            console.print(f"wrote {png}")
    if not result.status.has_solution:
        raise typer.Exit(1)
