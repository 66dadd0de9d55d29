"""The ``ipack`` command line (typer + rich). User errors print one line and exit 2."""

from __future__ import annotations

import json
import sys
from importlib import resources
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

from ipack.errors import IpackError
from ipack.model import Plan, Scene, load_plan, load_scene, save_json, scene_from_data
from ipack.model.io import read_data

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Constraint-aware packing of groceries into boxes.")
bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks (print tables; not tests).")
app.add_typer(bench_app, name="bench")
console = Console()
err_console = Console(stderr=True)

SolverOpt = typer.Option(None, "--solver", "-s", help="cpsat (default), scip or greedy.")
LimitOpt = typer.Option(None, "--time-limit", "-t", help="Seconds per solve.")
JsonOpt = typer.Option(False, "--json", help="Machine-readable JSON on stdout.")


def _emit_json(obj: object) -> None:
    sys.stdout.write(json.dumps(obj, indent=2) + "\n")


def _settings(scene: Scene, solver: str | None, time_limit: float | None) -> Scene:
    changes: dict[str, object] = {}
    if solver:
        changes["solver"] = solver
    if time_limit is not None:
        changes["time_limit"] = time_limit
    return scene.with_settings(**changes) if changes else scene


@app.command()
def plan(
    scene_path: Path = typer.Argument(..., metavar="SCENE", help="Scene JSON or YAML."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write PLAN.json here."),
    png: Optional[Path] = typer.Option(None, "--png", help="Also draw the plan to a PNG."),
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Pack SCENE into the cheapest feasible candidate container."""
    from ipack.cli.render import print_plan
    from ipack.solve import plan as solve_plan

    scene = _settings(load_scene(scene_path), solver, time_limit)
    result = solve_plan(scene)
    _finish(scene, result, output, png, as_json)


def _finish(scene: Scene, result: Plan, output: Path | None, png: Path | None,
            as_json: bool) -> None:
    from ipack.cli.render import print_plan

    if output:
        save_json(result, output)
    if png and result.status.has_solution:
        from ipack.viz import draw_plan

        draw_plan(scene, result, png)
    if as_json:
        _emit_json(result.model_dump(mode="json"))
    else:
        print_plan(console, scene, result)
        if output:
            console.print(f"wrote {output}")
        if png and result.status.has_solution:
            console.print(f"wrote {png}")
    if not result.status.has_solution:
        raise typer.Exit(1)


@app.command()
def minbox(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    output: Optional[Path] = typer.Option(None, "-o", "--output",
                                          help="Write the plan of the smallest box here."),
    shape: str = typer.Option("paper", help="paper (0.5 m cube, first side floored), cube, "
                              "or proportional (keeps the first container's proportions)."),
    protocol: str = typer.Option("ipack", help="ipack (full convergence from the lower "
                                 "bound) or paper (the authors' early-stopping search)."),
    tol: float = typer.Option(0.002, help="Stop when every side's bracket is <= tol (m)."),
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Find the smallest box of a family that holds every item."""
    from ipack.cli.render import print_minbox
    from ipack.solve.minbox import BoxShape, Protocol, minbox as search

    try:
        shp, proto = BoxShape(shape), Protocol(protocol)
    except ValueError as e:
        raise IpackError(f"{e}; shapes: paper, cube, proportional; protocols: ipack, paper") \
            from None
    scene = _settings(load_scene(scene_path), solver, time_limit)
    res = search(scene, shape=shp, protocol=proto, tol=tol)
    if output and res.plan is not None:
        save_json(res.plan, output)
    if as_json:
        _emit_json(res.model_dump(mode="json"))
    else:
        print_minbox(console, res)
        if output and res.plan is not None:
            console.print(f"wrote {output}")
    if res.plan is None:
        raise typer.Exit(1)


@app.command()
def validate(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    plan_path: Path = typer.Argument(..., metavar="PLAN"),
    as_json: bool = JsonOpt,
) -> None:
    """Re-check PLAN against SCENE independently of any solver (exit 1 if invalid)."""
    from ipack.verify import validate as check

    rep = check(load_scene(scene_path), load_plan(plan_path))
    if as_json:
        _emit_json({"ok": rep.ok, "violations": [v.__dict__ for v in rep.violations]})
    elif rep.ok:
        console.print("[green]valid[/]")
    else:
        console.print(f"[red]invalid[/]: {len(rep.violations)} violation(s)")
        for v in rep.violations:
            console.print(f"  - [{v.kind}] {v.message}")
    if not rep.ok:
        raise typer.Exit(1)


@app.command()
def schema(
    which: str = typer.Argument("scene", help="scene or plan"),
    output: Optional[Path] = typer.Option(None, "-o", "--output"),
) -> None:
    """Print the JSON Schema of the scene (input) or plan (output) format."""
    models = {"scene": Scene, "plan": Plan}
    if which not in models:
        raise IpackError(f"unknown schema '{which}'; choose scene or plan")
    text = json.dumps(models[which].model_json_schema(), indent=2) + "\n"
    if output:
        output.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)


@app.command()
def solvers(as_json: bool = JsonOpt) -> None:
    """List solver backends and whether they are installed."""
    from ipack.solve.registry import _REGISTRY, registered

    rows = [{"name": n, "installed": _REGISTRY[n].is_installed(),
             "description": _REGISTRY[n].description,
             "extra": _REGISTRY[n].extra} for n in registered()]
    if as_json:
        _emit_json(rows)
        return
    for r in rows:
        mark = "[green]yes[/]" if r["installed"] else f'[red]no[/] (pip install "ipack[{r["extra"]}]")'
        console.print(f"{r['name']:8s} {mark}  {r['description']}")


def demo_scene() -> Scene:
    """The embedded offline grocery example."""
    ref = resources.files("ipack.data").joinpath("demo_scene.yaml")
    with resources.as_file(ref) as path:
        return scene_from_data(read_data(path), "demo_scene.yaml")


@app.command()
def demo(
    out: Path = typer.Option(Path("."), "--out", help="Folder for PLAN.json and PLAN.png."),
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Pack the embedded grocery example offline; write PLAN.json and PLAN.png."""
    from ipack.solve import plan as solve_plan

    scene = _settings(demo_scene(), solver, time_limit)
    if not as_json:
        console.print(f"[bold]ipack demo[/]: {len(scene.items)} groceries, "
                      f"{len(scene.containers)} candidate boxes, "
                      f"{len(scene.constraints)} product-integrity constraints")
        for c in scene.constraints.all():
            console.print(f"  - {c.describe()}")
    out.mkdir(parents=True, exist_ok=True)
    result = solve_plan(scene)
    _finish(scene, result, out / "PLAN.json", out / "PLAN.png", as_json)


@bench_app.command("solvers")
def bench_solvers(
    n: int = typer.Option(5, "--n", help="Number of seeded random 9-item scenes."),
    seed: int = typer.Option(0),
    solvers_: str = typer.Option("cpsat,scip", "--solvers", help="Comma-separated backends."),
    time_limit: float = typer.Option(30.0, "--time-limit", help="Seconds per solve."),
    protocol: str = typer.Option("paper"),
    threads: int = typer.Option(0, help="CP-SAT workers (0 = all cores, at most 8)."),
    csv_path: Optional[Path] = typer.Option(None, "--csv", help="Write every trial here."),
    as_json: bool = JsonOpt,
) -> None:
    """Min-box protocol on seeded random grocery scenes, every backend side by side."""
    from ipack.bench.solvers import print_report, run_solver_bench

    report = run_solver_bench(n=n, seed=seed, solvers=solvers_.split(","),
                              time_limit=time_limit, protocol=protocol, csv_path=csv_path,
                              progress=not as_json, threads=threads)
    if as_json:
        _emit_json(report)
    else:
        print_report(console, report)


def main() -> None:
    """Entry point: run the app, turning ipack errors into one line and exit code 2."""
    try:
        app()
    except IpackError as e:
        err_console.print(f"[bold red]error[/]: {e}", highlight=False, soft_wrap=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
