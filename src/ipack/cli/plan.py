"""Planning commands: plan, minbox, validate, constraints, score, schema, solvers, demo."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from ipack.cli.checks import load_scene  # warns about unit mistakes on load
from ipack.cli.common import (
    BudgetOpt,
    ConstraintsOpt,
    JsonOpt,
    LimitOpt,
    NoCacheOpt,
    PreferGrowthOpt,
    SolverOpt,
    console,
    emit_json,
    finish,
    warn,
    with_settings,
)
from ipack.errors import IpackError
from ipack.model import Plan, Scene, load_plan, save_json
from ipack.model.constraints import ClassPreferBelow, PreferBelow
from ipack.model.io import demo_scene

app = typer.Typer()


@app.command()
def plan(
    scene_path: Path = typer.Argument(..., metavar="SCENE", help="Scene JSON or YAML."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Write PLAN.json here."),
    png: Optional[Path] = typer.Option(None, "--png", help="Also draw the plan to a PNG."),
    constraints: str = ConstraintsOpt,
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    no_cache: bool = NoCacheOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Pack SCENE into the cheapest feasible candidate container."""
    from ipack.pipeline import plan as make_plan

    scene = load_scene(scene_path)
    result = make_plan(scene, constraints, solver=solver, time_limit=time_limit, cache=not no_cache)
    warn(result.derivation, as_json)
    finish(scene, result, output, png, as_json)


@app.command("constraints")
def constraints_cmd(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    generator: str = ConstraintsOpt,
    no_cache: bool = NoCacheOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Print the constraints a generator derives for SCENE, each with its reason."""
    from ipack.pipeline import generator as make_generator

    scene = load_scene(scene_path)
    d = make_generator(generator, cache=not no_cache).generate(scene)
    if as_json:
        emit_json(
            {
                "constraints": d.constraints.model_dump(mode="json"),
                "matches": {k: m.__dict__ for k, m in d.matches.items()},
                "upright": sorted(d.upright),
                "warnings": d.warnings,
                "stats": d.stats,
            }
        )
        return
    for iid, m in d.matches.items():
        cls = m.class_id or "UNKNOWN"
        console.print(
            f"{iid:>16s}: {scene.item(iid).label!r} -> {cls} ({m.method}, confidence {m.confidence:.2f})",
            highlight=False,
        )
    for w in d.warnings:
        console.print(f"[yellow]warning[/]: {w}", highlight=False)
    console.print(f"[bold]{d.constraints.n_hard} constraints[/] from '{generator}':")
    for c in d.constraints.all():
        console.print(f"  - {c.describe()} (rule {c.rule})", highlight=False, markup=False)
    if d.constraints.n_soft:
        console.print(
            f"[bold]{d.constraints.n_soft} soft preferences[/] (never "
            "enforced; decide the order where the box leaves a choice):"
        )
        soft: list[PreferBelow | ClassPreferBelow] = [
            *d.constraints.prefer_below,
            *d.constraints.class_soft(),
        ]
        for s in soft:
            console.print(f"  - {s.describe()} (weight {s.weight})", highlight=False, markup=False)


@app.command()
def score(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    plan_path: Path = typer.Argument(..., metavar="PLAN"),
    prefs: Optional[Path] = typer.Option(
        None, "--prefs", help="Preference CSV (default: the bundled BoxED dev table)."
    ),
    classes: Optional[Path] = typer.Option(
        None,
        "--classes",
        help="CSV item_id,class. Default: the item's category if the table has it, else the nearest "
        "table class through the knowledge base (shown; 'ipack prefs classes' lists them).",
    ),
    theta: float = typer.Option(0.4, help="Violation threshold on P(lower <= upper)."),
    as_json: bool = JsonOpt,
) -> None:
    """Packing Consistency Score C, overlaps N_o and density of PLAN."""
    from ipack.cli.render import print_score
    from ipack.metrics import consistency, density, load_class_mapping, load_preferences

    scene, p = load_scene(scene_path), load_plan(plan_path)
    mapping = load_class_mapping(classes) if classes else None
    rep = consistency(scene, p, load_preferences(prefs), mapping, theta, nearest=True)
    d = density(scene, p)
    if as_json:
        emit_json(
            {
                "C": rep.c,
                "N_o": rep.n_o,
                "density": d,
                "theta": theta,
                "violations": [{"lower": a, "upper": b, "p": v} for a, b, v in rep.violations],
                "unscored_pairs": [list(u) for u in rep.unscored],
                "unscored_items": [list(u) for u in rep.unscored_items],
                "classes": {k: {**m.__dict__, "describe": m.describe()} for k, m in rep.matches.items()},
            }
        )
        return
    print_score(console, rep, d)


@app.command()
def minbox(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    output: Optional[Path] = typer.Option(
        None, "-o", "--output", help="Write the plan of the smallest box here."
    ),
    constraints: str = ConstraintsOpt,
    shape: str = typer.Option(
        "paper",
        help="paper (0.5 m cube, first side floored), cube, "
        "proportional (keeps the first container's proportions) or free "
        "(then every side minimised on its own).",
    ),
    protocol: str = typer.Option(
        "ipack",
        help="ipack (full convergence from the lower bound) or paper (the authors' early-stopping search).",
    ),
    tol: float = typer.Option(0.002, help="Stop when every side's bracket is <= tol (m)."),
    prefer_growth: float = PreferGrowthOpt,
    budget: Optional[float] = BudgetOpt,
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Find the smallest box of a family that holds every item."""
    from ipack.cli.render import print_minbox
    from ipack.pipeline import minbox as search
    from ipack.solve.minbox import parse_search

    shp, proto = parse_search(shape, protocol)
    scene = with_settings(load_scene(scene_path), solver, time_limit)
    res = search(
        scene, constraints, shape=shp, protocol=proto, tol=tol, prefer_growth=prefer_growth, budget=budget
    )
    warn(res.derivation, as_json)
    if output and res.plan is not None:
        save_json(res.plan, output)
    if as_json:
        emit_json(res.model_dump(mode="json"))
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
    physics: bool = typer.Option(
        False,
        "--physics",
        help="Also rebuild the plan in PyBullet with real shapes and masses, settle 2 s and list "
        "every item that moves > 2 cm or tips > 20 deg (extra ipack[sim]).",
    ),
    as_json: bool = JsonOpt,
) -> None:
    """Re-check PLAN against SCENE independently of any solver (exit 1 if invalid or, with
    --physics, if an item moves)."""
    from ipack.verify import validate as check

    scene, plan_ = load_scene(scene_path), load_plan(plan_path)
    rep = check(scene, plan_)
    moved = None
    if physics:
        from ipack.verify.physics import settle

        moved = settle(scene, plan_)
    if as_json:
        out: dict = {"ok": rep.ok, "violations": [v.__dict__ for v in rep.violations]}
        if moved is not None:
            out["physics"] = {"ok": moved.ok, "movers": [m.__dict__ for m in moved.movers]}
        emit_json(out)
    else:
        if rep.ok:
            console.print("[green]valid[/]")
        else:
            console.print(f"[red]invalid[/]: {len(rep.violations)} violation(s)")
            for v in rep.violations:
                console.print(f"  - [{v.kind}] {v.message}")
        if moved is not None:
            colour = "green" if moved.ok else "red"
            console.print(f"[{colour}]physics[/]: {moved.summary()}", highlight=False)
    if not rep.ok or (moved is not None and not moved.ok):
        raise typer.Exit(1)


@app.command()
def schema(
    which: str = typer.Argument("scene", help="scene or plan"),
    output: Optional[Path] = typer.Option(None, "-o", "--output"),
) -> None:
    """Print the JSON Schema of the scene (input) or plan (output) format."""
    models: dict[str, type[Scene] | type[Plan]] = {"scene": Scene, "plan": Plan}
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
    from ipack.solve.registry import backend_class, registered

    rows = [
        {
            "name": n,
            "installed": backend_class(n).is_installed(),
            "description": backend_class(n).description,
            "extra": backend_class(n).extra,
        }
        for n in registered()
    ]
    if as_json:
        emit_json(rows)
        return
    for r in rows:
        mark = "[green]yes[/]" if r["installed"] else f'[red]no[/] (pip install "ipack[{r["extra"]}]")'
        console.print(f"{r['name']:8s} {mark}  {r['description']}")


@app.command()
def demo(
    out: Path = typer.Option(Path("."), "--out", help="Folder for PLAN.json and PLAN.png."),
    write_scene: Optional[Path] = typer.Option(
        None, "--write-scene", help="Write the demo scene (YAML) here to start from, and exit."
    ),
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Pack the embedded grocery example offline; write PLAN.json and PLAN.png.

    The product-integrity constraints are derived from the item names by the offline
    knowledge base; each is printed with the reason it exists."""
    from importlib import resources

    source = resources.files("ipack.data").joinpath("demo_scene.yaml")
    if write_scene is not None:
        write_scene.write_text(source.read_text("utf-8"), encoding="utf-8")
        console.print(f"wrote the demo scene to {write_scene}", highlight=False)
        return
    from ipack.pipeline import plan as make_plan

    scene = with_settings(demo_scene(), solver, time_limit)
    result = make_plan(scene, "knowledge")
    d = result.derivation
    if not as_json and d is not None:
        console.print(
            f"[bold]ipack demo[/]: {len(scene.items)} groceries, "
            f"{len(scene.containers)} candidate boxes; the offline knowledge base "
            f"derived {d.generated.n_hard} product-integrity constraints"
            f" and {d.generated.n_soft} soft preferences:"
        )
        for c in result.constraints.all():
            console.print(f"  - {c.describe()}", highlight=False, markup=False)
        if d.upright:
            console.print(f"  kept upright: {', '.join(d.upright)}")
    if not as_json:
        console.print(
            f"  scene: {source} (start from a copy: ipack demo --write-scene scene.yaml)",
            highlight=False,
            soft_wrap=True,
        )
    out.mkdir(parents=True, exist_ok=True)
    finish(scene, result, out / "PLAN.json", out / "PLAN.png", as_json)
