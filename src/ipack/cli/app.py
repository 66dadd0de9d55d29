"""The ``ipack`` command line (typer + rich). User errors print one line and exit 2."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console

from ipack.errors import IpackError
from ipack.model import Plan, Scene, load_plan, load_scene, save_json
from ipack.model.io import demo_scene

app = typer.Typer(
    add_completion=False, no_args_is_help=True, help="Constraint-aware packing of groceries into boxes."
)
bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks (print tables; not tests).")
app.add_typer(bench_app, name="bench")
survey_app = typer.Typer(no_args_is_help=True, help="Human packing-preference survey.")
app.add_typer(survey_app, name="survey")
prefs_app = typer.Typer(no_args_is_help=True, help="Preference tables: import and merge.")
app.add_typer(prefs_app, name="prefs")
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


ConstraintsOpt = typer.Option(
    "knowledge",
    "--constraints",
    "-c",
    help="Constraint generator: none, knowledge (offline, default), llm:<provider>/<model> "
    "(e.g. llm:openai/gpt-5, llm:ollama/qwen3), a fallback chain 'a,b', or a vote "
    "'vote:a,b,c'. The scene's own constraints are always kept.",
)
NoCacheOpt = typer.Option(False, "--no-cache", help="Do not read or write the LLM answer cache.")


def _no_cache(flag: bool) -> None:
    if flag:
        os.environ["IPACK_LLM_CACHE"] = "0"


def _with_generated(scene: Scene, spec: str, quiet: bool = False) -> Scene:
    from ipack.semantics import apply_generator

    out, derivation = apply_generator(scene, spec)
    if not quiet:
        for w in derivation.warnings:
            err_console.print(f"[yellow]warning[/]: {w}", highlight=False)
    return out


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
    from ipack.solve import plan as solve_plan

    _no_cache(no_cache)
    scene = _with_generated(_settings(load_scene(scene_path), solver, time_limit), constraints, as_json)
    result = solve_plan(scene)
    _finish(scene, result, output, png, as_json)


@app.command("constraints")
def constraints_cmd(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    generator: str = ConstraintsOpt,
    no_cache: bool = NoCacheOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Print the constraints a generator derives for SCENE, each with its reason."""
    from ipack.semantics import get_generator

    _no_cache(no_cache)
    scene = load_scene(scene_path)
    d = get_generator(generator).generate(scene)
    if as_json:
        _emit_json(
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
    console.print(f"[bold]{len(d.constraints)} constraints[/] from '{generator}':")
    for c in d.constraints.all():
        console.print(f"  - {c.describe()} (rule {c.rule})", highlight=False, markup=False)
    if d.constraints.prefer_below:
        console.print(
            f"[bold]{len(d.constraints.prefer_below)} soft preferences[/] (never "
            "enforced; decide the order where the box leaves a choice):"
        )
        for s in d.constraints.prefer_below:
            console.print(f"  - {s.describe()} (weight {s.weight})", highlight=False, markup=False)


@app.command()
def score(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    plan_path: Path = typer.Argument(..., metavar="PLAN"),
    prefs: Optional[Path] = typer.Option(
        None, "--prefs", help="Preference CSV (default: the bundled BoxED dev table)."
    ),
    classes: Optional[Path] = typer.Option(
        None, "--classes", help="CSV item_id,class; default: each item's category."
    ),
    theta: float = typer.Option(0.4, help="Violation threshold on P(lower <= upper)."),
    as_json: bool = JsonOpt,
) -> None:
    """Packing Consistency Score C, overlaps N_o and density of PLAN."""
    from ipack.metrics import consistency, density, load_class_mapping, load_preferences

    scene, p = load_scene(scene_path), load_plan(plan_path)
    mapping = load_class_mapping(classes) if classes else None
    rep = consistency(scene, p, load_preferences(prefs), mapping, theta)
    out = {
        "C": rep.c,
        "N_o": rep.n_o,
        "density": density(scene, p),
        "theta": theta,
        "violations": [{"lower": a, "upper": b, "p": v} for a, b, v in rep.violations],
        "unscored_pairs": [list(u) for u in rep.unscored],
    }
    if as_json:
        _emit_json(out)
        return
    d = out["density"]
    console.print(
        f"C = {rep.c}   N_o = {rep.n_o}   density = "
        f"{'-' if d is None else format(d, '.3f')}   (theta {theta})"
    )
    for a, b, v in rep.violations:
        console.print(f"  - '{b}' above '{a}': P = {v:.2f} < {theta}", highlight=False)
    if rep.unscored:
        console.print(f"[yellow]{len(rep.unscored)} stacked pair(s) not in the table[/]: {rep.unscored}")


def _finish(scene: Scene, result: Plan, output: Path | None, png: Path | None, as_json: bool) -> None:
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
    from ipack.solve.minbox import minbox as search
    from ipack.solve.minbox import parse_search

    shp, proto = parse_search(shape, protocol)
    scene = _with_generated(_settings(load_scene(scene_path), solver, time_limit), constraints, as_json)
    res = search(scene, shape=shp, protocol=proto, tol=tol, prefer_growth=prefer_growth, budget=budget)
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

    rows = [
        {
            "name": n,
            "installed": _REGISTRY[n].is_installed(),
            "description": _REGISTRY[n].description,
            "extra": _REGISTRY[n].extra,
        }
        for n in registered()
    ]
    if as_json:
        _emit_json(rows)
        return
    for r in rows:
        mark = "[green]yes[/]" if r["installed"] else f'[red]no[/] (pip install "ipack[{r["extra"]}]")'
        console.print(f"{r['name']:8s} {mark}  {r['description']}")


@app.command()
def demo(
    out: Path = typer.Option(Path("."), "--out", help="Folder for PLAN.json and PLAN.png."),
    solver: Optional[str] = SolverOpt,
    time_limit: Optional[float] = LimitOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Pack the embedded grocery example offline; write PLAN.json and PLAN.png.

    The product-integrity constraints are derived from the item names by the offline
    knowledge base; each is printed with the reason it exists."""
    from ipack.semantics import apply_generator
    from ipack.solve import plan as solve_plan

    scene, d = apply_generator(_settings(demo_scene(), solver, time_limit), "knowledge")
    if not as_json:
        console.print(
            f"[bold]ipack demo[/]: {len(scene.items)} groceries, "
            f"{len(scene.containers)} candidate boxes; the offline knowledge base "
            f"derived {len(d.constraints)} product-integrity constraints:"
        )
        for c in scene.constraints.all():
            console.print(f"  - {c.describe()}", highlight=False, markup=False)
        if d.upright:
            console.print(f"  kept upright: {', '.join(sorted(d.upright))}")
    out.mkdir(parents=True, exist_ok=True)
    result = solve_plan(scene)
    _finish(scene, result, out / "PLAN.json", out / "PLAN.png", as_json)


@bench_app.command("solvers")
def bench_solvers(
    n: int = typer.Option(5, "--n", "--trials", help="Number of seeded random 9-item scenes."),
    seed: int = typer.Option(0),
    solvers_: str = typer.Option("cpsat,scip", "--solvers", help="Comma-separated backends."),
    time_limit: float = typer.Option(30.0, "--time-limit", help="Seconds per solve."),
    protocol: str = typer.Option("paper"),
    csv_path: Optional[Path] = typer.Option(None, "--csv", help="Write every trial here."),
    as_json: bool = JsonOpt,
) -> None:
    """Min-box protocol on seeded random grocery scenes, every backend side by side
    (serially, one thread per solve, so the timings compare)."""
    from ipack.bench.solvers import print_report, run_solver_bench

    report = run_solver_bench(
        n=n,
        seed=seed,
        solvers=solvers_.split(","),
        time_limit=time_limit,
        protocol=protocol,
        csv_path=csv_path,
        progress=not as_json,
    )
    if as_json:
        _emit_json(report)
    else:
        print_report(console, report)


PAPER_METHODS = "ipack,ipack-scip,vanilla,greedy,py3dbp"


def _bench_run(
    scenes: list,
    methods: str,
    protocol: str,
    shape: str,
    time_limit: float,
    executor: str,
    prefs: Optional[str],
    out: Path,
    title: str,
    as_json: bool,
    scaling: bool = False,
    prefer_growth: float = 0.0,
    budget: Optional[float] = None,
    deterministic: bool = False,
) -> None:
    from ipack.bench.harness import run_trials, summarize, write_outputs
    from ipack.solve.minbox import parse_search

    parse_search(shape, protocol)  # bad names fail here, before any trial starts
    if budget:
        title += f", {budget:g} s per search"
    if deterministic:
        title += ", deterministic"
    names = [m.strip() for m in methods.split(",") if m.strip()]
    trials = run_trials(
        scenes,
        names,
        protocol=protocol,
        time_limit=time_limit,
        executor=executor,
        prefs=prefs,
        progress=not as_json,
        shape=shape,
        prefer_growth=prefer_growth,
        budget=budget,
        deterministic=deterministic,
    )
    md, files = write_outputs(trials, names, out, title, scaling=scaling)
    if as_json:
        _emit_json(
            {
                "summary": summarize(trials, names),
                "files": [str(f) for f in files],
                "trials": [t.__dict__ for t in trials],
            }
        )
        return
    console.print(md, markup=False, highlight=False)
    console.print("wrote " + ", ".join(str(f) for f in files), highlight=False)


@bench_app.command("paper")
def bench_paper(
    trials: int = typer.Option(10, "--trials"),
    seed: int = typer.Option(0, "--seed"),
    methods: str = typer.Option(PAPER_METHODS, "--methods", help="Comma-separated methods."),
    dataset: str = typer.Option("hope", "--set", help="hope (the paper's set) or grocery."),
    protocol: str = typer.Option("paper", help="paper or ipack (full convergence)."),
    shape: str = typer.Option(
        "paper",
        help="paper (the authors' box family) or free (ipack: every side shrunk on its own afterwards).",
    ),
    time_limit: float = typer.Option(30.0, "--time-limit"),
    prefer_growth: float = typer.Option(
        0.1,
        "--prefer-growth",
        min=0.0,
        max=1.0,
        help="ipack protocol, cpsat methods: box volume growth (relative) accepted to honour "
        "the soft stacking preferences; 0 = always the smallest box.",
    ),
    budget: Optional[float] = BudgetOpt,
    deterministic: bool = DeterministicOpt,
    executor: str = typer.Option(
        "process", help="process (local pool), serial, or ray (ipack[ray]; RAY_ADDRESS picks a cluster)."
    ),
    prefs: Optional[str] = typer.Option(None, "--prefs", help="Preference CSV for aC."),
    out: Path = typer.Option(Path("bench-out/paper"), "--out"),
    as_json: bool = JsonOpt,
) -> None:
    """Reproduce the paper's Table I: every method on the same seeded trials."""
    from ipack.bench.instances import grocery_set, paper_scenes

    if dataset not in ("hope", "grocery"):
        raise IpackError(f"unknown set '{dataset}'; choose hope or grocery")
    scenes = paper_scenes(trials, seed) if dataset == "hope" else grocery_set(trials, seed)
    title = (
        f"{dataset} set, {trials} trials, seed {seed}, protocol {protocol}, shape {shape}, "
        f"{time_limit:g} s per call"
    )
    if protocol == "ipack" and prefer_growth > 0:
        title += f", preference growth <= {prefer_growth:g}"
    _bench_run(
        scenes,
        methods,
        protocol,
        shape,
        time_limit,
        executor,
        prefs,
        out,
        title,
        as_json,
        prefer_growth=prefer_growth,
        budget=budget,
        deterministic=deterministic,
    )


@bench_app.command("scale")
def bench_scale(
    sizes: str = typer.Option("6,8,10,12,16,20,30", "--sizes"),
    trials: int = typer.Option(3, "--trials"),
    seed: int = typer.Option(0, "--seed"),
    methods: str = typer.Option("ipack,greedy", "--methods"),
    protocol: str = typer.Option("paper"),
    shape: str = typer.Option("paper", help="paper (the authors' box family) or free."),
    time_limit: float = typer.Option(10.0, "--time-limit"),
    budget: Optional[float] = BudgetOpt,
    deterministic: bool = DeterministicOpt,
    executor: str = typer.Option("process", help="process, serial or ray."),
    prefs: Optional[str] = typer.Option(None, "--prefs"),
    out: Path = typer.Option(Path("bench-out/scale"), "--out"),
    as_json: bool = JsonOpt,
) -> None:
    """Scaling study: density, aC and time against the number of items."""
    from ipack.bench.instances import random_scenes

    scenes = [sc for n in (int(v) for v in sizes.split(",")) for sc in random_scenes(n, trials, seed)]
    title = (
        f"scaling, n = {sizes}, {trials} trials each, protocol {protocol}, shape {shape}, "
        f"{time_limit:g} s per call"
    )
    _bench_run(
        scenes,
        methods,
        protocol,
        shape,
        time_limit,
        executor,
        prefs,
        out,
        title,
        as_json,
        scaling=True,
        budget=budget,
        deterministic=deterministic,
    )


@bench_app.command("semantics")
def bench_semantics(
    n: int = typer.Option(10, "--n", help="Number of seeded BoxED scenes."),
    seed: int = typer.Option(0),
    solver: str = typer.Option("cpsat", "--solver"),
    time_limit: float = typer.Option(30.0, "--time-limit"),
    protocol: str = typer.Option("paper"),
    theta: float = typer.Option(0.4),
    prefs: Optional[str] = typer.Option(None, "--prefs", help="Evaluation preference CSV."),
    as_json: bool = JsonOpt,
) -> None:
    """Vanilla vs knowledge-base vs oracle constraints: median density and aC."""
    from ipack.bench.semantics import print_semantics, run_semantics_bench

    report = run_semantics_bench(
        n=n,
        seed=seed,
        solver=solver,
        time_limit=time_limit,
        protocol=protocol,
        theta=theta,
        prefs_path=prefs,
        progress=not as_json,
    )
    if as_json:
        _emit_json(report)
    else:
        print_semantics(console, report)


def _scene_for(plan_obj: Plan, scene_path: Path | None) -> Scene:
    """The scene given, or one rebuilt from the plan (ids as names, no masses)."""
    from ipack.model import Container, Item

    if scene_path is not None:
        return load_scene(scene_path)
    if plan_obj.container_dims is None or not plan_obj.placements:
        raise IpackError(f"the plan has no placements to show (status {plan_obj.status.value})")
    items = [
        Item(id=p.item_id, dims=tuple(sorted(p.dims, reverse=True)))  # type: ignore[arg-type]
        for p in plan_obj.placements
    ]
    return Scene(
        name=plan_obj.scene_name,
        items=items,
        containers=[Container(id=plan_obj.container_id or "box", dims=plan_obj.container_dims)],
    )


@app.command()
def view(
    plan_path: Path = typer.Argument(..., metavar="PLAN", help="Plan JSON."),
    scene_path: Optional[Path] = typer.Argument(None, metavar="[SCENE]", help="Scene (names, masses)."),
    output: Path = typer.Option(Path("VIEW.html"), "-o", "--output", help="HTML file to write."),
    png: Optional[Path] = typer.Option(None, "--png", help="Also a static PNG."),
    steps: Optional[Path] = typer.Option(None, "--steps", help="Folder for one PNG per step and steps.md."),
) -> None:
    """Write an interactive, self-contained HTML viewer of PLAN (hover, step slider)."""
    from ipack.viz.viewer import write_steps, write_view

    plan_obj = load_plan(plan_path)
    scene = _scene_for(plan_obj, scene_path)
    _check_plan_matches(plan_obj, scene)
    console.print(f"wrote {write_view(plan_obj, output, scene)}", highlight=False)
    if png is not None:
        from ipack.viz import draw_plan

        console.print(f"wrote {draw_plan(scene, plan_obj, png)}", highlight=False)
    if steps is not None:
        files = write_steps(plan_obj, scene, steps)
        console.print(f"wrote {len(files) - 1} step images and {files[-1]}", highlight=False)


def _check_plan_matches(plan_obj: Plan, scene: Scene) -> None:
    ids = {it.id for it in scene.items}
    missing = [p.item_id for p in plan_obj.placements if p.item_id not in ids]
    if missing:
        raise IpackError(f"the plan places items that are not in the scene: {missing[:5]}")


@app.command()
def export(
    plan_path: Path = typer.Argument(..., metavar="PLAN"),
    scene_path: Optional[Path] = typer.Argument(None, metavar="[SCENE]"),
    fmt: str = typer.Option(
        "mjcf",
        "--format",
        "-f",
        help="mjcf (MuJoCo / pybullet.loadMJCF), moveit (ROS 2 "
        "CollisionObject JSON, quaternion xyzw) or pybullet (JSON).",
    ),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="File (default stdout)."),
    frame_id: str = typer.Option(
        "ipack_container", "--frame-id", help="moveit: header.frame_id of every object."
    ),
    origin: str = typer.Option(
        "0,0,0", "--origin", help="Container frame origin in the target frame, metres x,y,z."
    ),
    fixed: bool = typer.Option(False, "--fixed", help="mjcf: no free joints (items welded)."),
) -> None:
    """Export PLAN's poses for robotics tools (frames and quaternion order documented)."""
    from ipack.export import to_collision_objects, to_mjcf, to_pybullet_primitives

    try:
        o = tuple(float(v) for v in origin.split(","))
    except ValueError:
        o = ()
    if len(o) != 3:
        raise IpackError(f"--origin must be three numbers x,y,z in metres, got '{origin}'")
    plan_obj = load_plan(plan_path)
    scene = _scene_for(plan_obj, scene_path)
    _check_plan_matches(plan_obj, scene)
    if fmt == "mjcf":
        text = to_mjcf(plan_obj, scene, origin=o, free=not fixed)  # type: ignore[arg-type]
    elif fmt == "moveit":
        text = json.dumps(
            to_collision_objects(plan_obj, scene, frame_id, o),  # type: ignore[arg-type]
            indent=2,
        )
    elif fmt == "pybullet":
        text = json.dumps(to_pybullet_primitives(plan_obj, scene, o), indent=2)  # type: ignore[arg-type]
    else:
        raise IpackError(f"unknown format '{fmt}'; choose mjcf, moveit or pybullet")
    if output is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
    else:
        output.write_text(text, encoding="utf-8")
        console.print(f"wrote {output}", highlight=False)


@app.command()
def serve(
    host: str = typer.Option("127.0.0.1", "--host"),
    port: int = typer.Option(8080, "--port"),
    workers: int = typer.Option(0, "--workers", help="Solver threads (0 = min(4, cores))."),
    max_items: int = typer.Option(60, "--max-items"),
    max_time_limit: float = typer.Option(
        30.0, "--max-time-limit", help="Seconds per solve (scenes asking more are clamped)."
    ),
    api_key_env: Optional[str] = typer.Option(
        None, "--api-key-env", help="Require X-API-Key equal to this environment variable's value."
    ),
) -> None:
    """Serve the planner over HTTP (FastAPI + uvicorn); OpenAPI at /docs and /openapi.json."""
    try:
        import uvicorn
    except ImportError:
        from ipack.errors import MissingDependencyError

        raise MissingDependencyError("uvicorn", "service", "ipack serve") from None
    from ipack.service import ServiceConfig, create_app

    key = None
    if api_key_env:
        key = os.environ.get(api_key_env)
        if not key:
            raise IpackError(f"--api-key-env {api_key_env}: the variable is not set")
    kw: dict = {"max_items": max_items, "max_time_limit": max_time_limit, "api_key": key}
    if workers:
        kw["workers"] = workers
    uvicorn.run(create_app(ServiceConfig(**kw)), host=host, port=port, log_level="info")


@bench_app.command("service")
def bench_service(
    requests_: int = typer.Option(100, "--requests", help="Concurrent plan requests."),
    items: int = typer.Option(6, "--items", help="Items per scene."),
    time_limit: float = typer.Option(5.0, "--time-limit"),
    workers: int = typer.Option(0, "--workers"),
    seed: int = typer.Option(0, "--seed"),
    as_json: bool = JsonOpt,
) -> None:
    """Start the service on loopback and send N plan requests at once; report p95."""
    from ipack.bench.instances import random_scenes
    from ipack.service import ServiceConfig
    from ipack.service.loadtest import load_test
    from ipack.service.testing import running_server

    scenes = [sc.with_settings(time_limit=time_limit) for sc in random_scenes(items, requests_, seed)]
    cfg = ServiceConfig(**({"workers": workers} if workers else {}))
    with running_server(cfg) as base:
        report = load_test(base, scenes)
    report["workers"] = cfg.workers
    if as_json:
        _emit_json(report)
        return
    console.print(
        f"{report['requests']} concurrent plan requests ({items} items each, {cfg.workers} "
        f"solver threads): {report['ok']} ok, {report['errors']} errors, "
        f"{report['validated']} validated; throughput {report['throughput_rps']:.1f} req/s; "
        f"latency p50 {report['p50_s']:.2f} s, p95 {report['p95_s']:.2f} s, "
        f"max {report['max_s']:.2f} s",
        highlight=False,
    )


def _perceive_files(
    rgb: Path,
    depth: Path,
    intrinsics: Path,
    detector: str,
    vlm: str | None,
    containers: Path | None,
    options: dict | None = None,
) -> object:
    from ipack.perception import Camera, perceive, read_depth, read_rgb

    cam = Camera.from_json(intrinsics)
    conts = None
    if containers is not None:
        conts = list(load_scene(containers).containers)
    return perceive(
        read_rgb(rgb),
        read_depth(depth, cam),
        cam,
        detector=detector,
        vlm=vlm,
        containers=conts,
        name=rgb.stem,
        detector_options=options,
    )


PerceiveArgs = {
    "intrinsics": typer.Option(
        ...,
        "--intrinsics",
        "-K",
        help='K.json: {"K": 3x3, "depth_scale": m per unit, "width", "height", "T_world_camera"?: 4x4}.',
    ),
    "detector": typer.Option("depth", "--detector", help="depth (no weights) or a registered detector."),
    "vlm": typer.Option(
        None, "--vlm", help="provider/model that picks and names the items (e.g. openai/gpt-5)."
    ),
    "containers": typer.Option(
        None, "--containers", help="Scene file whose containers to use (default: the demo's two boxes)."
    ),
    "detector_model": typer.Option(None, "--detector-model", help="grounding-dino: model folder or hub id."),
    "segmenter": typer.Option("sam", "--segmenter", help="grounding-dino: sam or sam2."),
    "segmenter_model": typer.Option(None, "--segmenter-model", help="SAM / SAM 2 model folder or hub id."),
}


def _detector_options(detector: str, model: str | None, segmenter: str, seg_model: str | None) -> dict | None:
    if detector != "grounding-dino":
        return None
    return {"detector_model": model, "segmenter": segmenter, "segmenter_model": seg_model}


@app.command()
def perceive(
    rgb: Path = typer.Argument(..., metavar="RGB", help="Colour PNG/JPEG."),
    depth: Path = typer.Argument(..., metavar="DEPTH", help="16-bit depth PNG."),
    intrinsics: Path = PerceiveArgs["intrinsics"],
    detector: str = PerceiveArgs["detector"],
    vlm: Optional[str] = PerceiveArgs["vlm"],
    containers: Optional[Path] = PerceiveArgs["containers"],
    detector_model: Optional[str] = PerceiveArgs["detector_model"],
    segmenter: str = PerceiveArgs["segmenter"],
    segmenter_model: Optional[str] = PerceiveArgs["segmenter_model"],
    output: Path = typer.Option(Path("SCENE.json"), "-o", "--output"),
    annotated: Optional[Path] = typer.Option(
        None, "--annotated", help="Annotated PNG (default: next to -o)."
    ),
) -> None:
    """Detect, measure and name the items of an RGB-D frame; write a plannable scene."""
    res = _perceive_files(
        rgb,
        depth,
        intrinsics,
        detector,
        vlm,
        containers,
        _detector_options(detector, detector_model, segmenter, segmenter_model),
    )
    save_json(res.scene, output)  # type: ignore[attr-defined]
    ann = annotated or output.with_name(output.stem + "_annotated.png")
    ann.write_bytes(res.annotated_png)  # type: ignore[attr-defined]
    for w in res.warnings:  # type: ignore[attr-defined]
        err_console.print(f"[yellow]warning[/]: {w}", highlight=False)
    for it in res.scene.items:  # type: ignore[attr-defined]
        dims = " x ".join(f"{v * 1000:.0f}" for v in it.dims)
        console.print(
            f"{it.id}: {it.label!r} {dims} mm, {it.mass:.3f} kg "
            f"({it.observed.sources.get('dims_used')}, "
            f"mass {it.observed.sources.get('mass_used')})",
            highlight=False,
        )
    console.print(f"wrote {output} and {ann}", highlight=False)


@app.command()
def run(
    rgb: Path = typer.Argument(..., metavar="RGB"),
    depth: Path = typer.Argument(..., metavar="DEPTH"),
    intrinsics: Path = PerceiveArgs["intrinsics"],
    detector: str = PerceiveArgs["detector"],
    vlm: Optional[str] = PerceiveArgs["vlm"],
    containers: Optional[Path] = PerceiveArgs["containers"],
    constraints: str = ConstraintsOpt,
    out: Path = typer.Option(Path("."), "--out", help="Folder for SCENE.json, PLAN.json, PNGs."),
    as_json: bool = JsonOpt,
) -> None:
    """Perceive, reason and plan in one go: RGB-D frame in, validated plan out."""
    from ipack.solve import plan as solve_plan

    out.mkdir(parents=True, exist_ok=True)
    res = _perceive_files(rgb, depth, intrinsics, detector, vlm, containers)
    save_json(res.scene, out / "SCENE.json")  # type: ignore[attr-defined]
    (out / "SCENE_annotated.png").write_bytes(res.annotated_png)  # type: ignore[attr-defined]
    scene = _with_generated(res.scene, constraints, as_json)  # type: ignore[attr-defined]
    _finish(scene, solve_plan(scene), out / "PLAN.json", out / "PLAN.png", as_json)


@bench_app.command("perception")
def bench_perception(
    scenes: int = typer.Option(20, "--scenes"),
    items: int = typer.Option(6, "--items"),
    noise: str = typer.Option(
        "0,0.001,0.002,0.005,0.01", "--noise", help="Depth noise levels (std, metres)."
    ),
    seed: int = typer.Option(0, "--seed"),
    as_json: bool = JsonOpt,
) -> None:
    """Recall, precision and dims error of the depth detector against depth noise."""
    from ipack.bench.perception import run_perception_bench

    levels = tuple(float(v) for v in noise.split(","))
    rep = run_perception_bench(scenes, items, levels, seed)
    if as_json:
        _emit_json(rep)
        return
    f = lambda v, k=1000: "-" if v is None else f"{v * k:.1f}"
    lines = [
        "| depth noise [mm] | recall | precision | median dims error [mm] | p95 [mm] | max [mm] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rep["rows"]:
        lines.append(
            f"| {r['noise_m'] * 1000:.1f} | {r['recall']:.3f} | {r['precision']:.3f} | "
            f"{f(r['median_dims_error_m'])} | {f(r['p95_dims_error_m'])} | "
            f"{f(r['max_dims_error_m'])} |"
        )
    sys.stdout.write(
        f"{scenes} scenes x {items} items ({rep['config']['camera']})\n" + "\n".join(lines) + "\n"
    )


@app.command()
def sim(
    scene_path: Path = typer.Argument(..., metavar="SCENE"),
    plan_path: Optional[Path] = typer.Option(
        None, "--plan", help="Plan to execute (default: plan the robot-executable scene first)."
    ),
    constraints: str = ConstraintsOpt,
    seed: int = typer.Option(0, "--seed", help="Start poses on the table."),
    gui: bool = typer.Option(False, "--gui", help="PyBullet's window instead of headless."),
    out: Optional[Path] = typer.Option(
        None, "--out", help="Folder for result.json, final.png (and episode.gif with --gif)."
    ),
    gif: bool = typer.Option(False, "--gif", help="Record an animated GIF (slower)."),
    debug_attach: bool = typer.Option(
        False, "--debug-attach", help="DEBUG ONLY: attach objects to the hand by a constraint (not a result)."
    ),
    as_json: bool = JsonOpt,
) -> None:
    """Pick and place the plan with a simulated Franka Panda (PyBullet, OMPL)."""
    from ipack.execute.task import Episode, sim_scene
    from ipack.solve import plan as solve_plan

    scene = sim_scene(_with_generated(load_scene(scene_path), constraints, as_json))
    if plan_path is not None:
        the_plan = load_plan(plan_path)
        from ipack.verify import validate

        rep = validate(scene, the_plan)
        if not rep.ok:
            raise IpackError(
                "the plan cannot be executed as given (the robot keeps items as "
                "they lie, shortest side up, and turns them only about z): "
                + "; ".join(v.message for v in rep.violations[:3])
            )
    else:
        the_plan = solve_plan(scene)
        if not the_plan.status.has_solution:
            raise IpackError(f"no plan to execute: {the_plan.message}")
    ep = Episode(scene, the_plan, seed=seed, gui=gui, debug_attach=debug_attach, gif_every=24 if gif else 0)
    try:
        res = ep.run()
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            (out / "result.json").write_text(json.dumps(res.to_json(), indent=2), encoding="utf-8")
            ep.snapshot(str(out / "final.png"))
            if gif and ep.frames:
                from PIL import Image

                frames = [Image.fromarray(f) for f in ep.frames]
                frames[0].save(
                    out / "episode.gif", save_all=True, append_images=frames[1:], duration=100, loop=0
                )
    finally:
        ep.close()
    if as_json:
        _emit_json(res.to_json())
        return
    console.print(
        f"[bold]{scene.name or scene_path.name}[/]: {res.success_rate:.0%} of "
        f"{len(res.items)} items packed into '{res.container_id}' "
        f"({res.wall_s:.1f} s wall, {res.sim_s:.0f} s simulated); C plan "
        f"{res.C_plan} / settled {res.C_settled}; density plan "
        f"{res.density_plan:.3f} / settled {res.density_settled:.3f}"
        + ("  [DEBUG ATTACH: not a manipulation result]" if debug_attach else ""),
        highlight=False,
    )
    for it in res.items:
        err = "-" if it.position_error_m is None else f"{it.position_error_m * 1000:.0f} mm"
        console.print(
            f"  {'ok  ' if it.success else 'FAIL'} {it.item_id}: error {err}, "
            f"load {it.peak_load_n:.1f} N / limit {it.crush_limit_n:.1f} N"
            + (f"  ({it.cause})" if it.cause else ""),
            highlight=False,
        )


@bench_app.command("system")
def bench_system(
    sizes: str = typer.Option("6,8,10,12", "--sizes"),
    trials: int = typer.Option(5, "--trials"),
    containers: int = typer.Option(2, "--containers", help="Candidate boxes (1 or 2)."),
    seed: int = typer.Option(0, "--seed"),
    constraints: str = typer.Option("knowledge", "--constraints"),
    out: Optional[Path] = typer.Option(None, "--out", help="Write results.json here."),
    as_json: bool = JsonOpt,
) -> None:
    """The paper's full-system evaluation in simulation: success rate and C per size."""
    from ipack.bench.system import run_system_bench

    rep = run_system_bench(tuple(int(v) for v in sizes.split(",")), trials, seed, containers, constraints)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(rep, indent=2, default=str), encoding="utf-8")
    if as_json:
        _emit_json(rep)
        return
    lines = [
        "| items | episodes | success rate | C plan | C settled | density plan | "
        "density settled | damaged | wall s / episode | failure causes |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    f = lambda v, fmt: "-" if v is None else format(v, fmt)
    for n, s in rep["summary"].items():
        causes = "; ".join(f"{k} x{v}" for k, v in s["failure_causes"].items()) or "-"
        lines.append(
            f"| {n} | {s['ok']}/{s['episodes']} | {f(s['success_rate'], '.1%')} | "
            f"{f(s['C_plan'], '.2f')} | {f(s['C_settled'], '.2f')} | "
            f"{f(s['density_plan'], '.3f')} | {f(s['density_settled'], '.3f')} | "
            f"{s['damaged']} | {s['wall_s_per_episode']:.1f} | {causes} |"
        )
    sys.stdout.write(
        "\n".join(lines) + f"\noverall success rate (executed episodes): "
        f"{f(rep['overall_success_rate'], '.1%')}; over all "
        f"{rep['items_total']} items drawn, the {rep['items_unplanned']} of "
        f"episodes without a plan counted as failed: "
        f"{f(rep['success_rate_all_items'], '.1%')}\n"
    )


@bench_app.command("llms")
def bench_llms(
    models: str = typer.Option(
        "knowledge",
        "--models",
        help="Comma-separated: knowledge, "
        "provider/model specs (openai/gpt-5, anthropic/claude-sonnet-4-5, "
        "openai-compatible/<m>?base_url=...), vote:... ensembles.",
    ),
    trials: int = typer.Option(10, "--trials"),
    seed: int = typer.Option(0, "--seed"),
    dataset: str = typer.Option("hope", "--set", help="hope (the paper's set) or grocery."),
    time_limit: float = typer.Option(30.0, "--time-limit"),
    protocol: str = typer.Option("paper"),
    prefs: Optional[str] = typer.Option(None, "--prefs", help="Preference CSV for aC."),
    no_cache: bool = NoCacheOpt,
    out: Optional[Path] = typer.Option(None, "--out", help="Write table.md and trials.json."),
    as_json: bool = JsonOpt,
) -> None:
    """The paper's Table II: density, aC, N_o and time per constraint generator / model."""
    from ipack.bench.llms import llm_table_markdown, run_llm_bench

    _no_cache(no_cache)
    names = _split_models(models)
    report = run_llm_bench(
        names,
        trials=trials,
        seed=seed,
        dataset=dataset,
        time_limit=time_limit,
        protocol=protocol,
        prefs_path=prefs,
        progress=not as_json,
    )
    md = llm_table_markdown(report)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "table.md").write_text(md, encoding="utf-8")
        (out / "trials.json").write_text(json.dumps(report, indent=2, default=str), encoding="utf-8")
    if as_json:
        _emit_json(report)
        return
    console.print(
        f"[bold]bench llms[/]: {trials} trials, set {dataset}, seed {seed}; "
        "Time = min-box optimisation without API latency",
        highlight=False,
    )
    sys.stdout.write(md)
    for m, s in report["summary"].items():
        for e in s["errors"]:
            err_console.print(f"{m}: {e}", highlight=False, markup=False, soft_wrap=True)


def _split_models(models: str) -> list[str]:
    """Split on commas, except inside a vote:... member list (which runs to the end)."""
    out: list[str] = []
    parts = models.split(",")
    for k, p in enumerate(parts):
        if p.strip().startswith(("vote:", "vote-union:")):
            out.append(",".join(parts[k:]))
            break
        if p.strip():
            out.append(p.strip())
    return out


@survey_app.command("serve")
def survey_serve(
    db: Path = typer.Option(Path("survey.sqlite"), "--db", help="SQLite file (created)."),
    items: Path = typer.Option(..., "--items", help="YAML/JSON list of {id, name, image?}."),
    host: str = typer.Option("127.0.0.1", "--host"),
    port: int = typer.Option(8000, "--port"),
    subset: int = typer.Option(6, "--subset", help="Cards per participant."),
    consent: Optional[str] = typer.Option(None, "--consent", help="Consent text shown first."),
    admin_token_env: Optional[str] = typer.Option(
        None,
        "--admin-token-env",
        help="Environment variable with the admin token (default: a random token, printed).",
    ),
    min_seconds: float = typer.Option(2.0, "--min-seconds", help="Earliest submission after the start."),
    max_seconds: float = typer.Option(3600.0, "--max-seconds", help="Session lifetime."),
) -> None:
    """Serve the survey: participants click cards bottom-first; admin view at /admin/."""
    try:
        import uvicorn
    except ImportError:
        from ipack.errors import MissingDependencyError

        raise MissingDependencyError("uvicorn", "survey", "ipack survey serve") from None
    from ipack.survey.app import create_survey_app, load_items

    token = os.environ.get(admin_token_env) if admin_token_env else None
    if admin_token_env and not token:
        raise IpackError(f"--admin-token-env {admin_token_env}: the variable is not set")
    web = create_survey_app(
        db,
        load_items(items),
        subset=subset,
        consent=consent,
        admin_token=token,
        min_seconds=min_seconds,
        max_seconds=max_seconds,
    )
    if token is None:
        err_console.print(
            f"admin: http://{host}:{port}/admin/?token={web.state.admin_token}",
            highlight=False,
            soft_wrap=True,
        )
    uvicorn.run(web, host=host, port=port, log_level="info")


@survey_app.command("export")
def survey_export(
    db: Path = typer.Option(Path("survey.sqlite"), "--db"),
    output: Path = typer.Option(..., "-o", "--output", help="Preference CSV to write."),
) -> None:
    """Write the survey's preference table (BoxED preferences_dev.csv format)."""
    from ipack.survey.store import SurveyStore

    if not db.is_file():
        raise IpackError(f"{db}: no survey database")
    store = SurveyStore(db)
    store.counts().write(output)
    st = store.stats()
    console.print(f"wrote {output} from {st['responses']} responses", highlight=False)


@prefs_app.command("import-boxed")
def prefs_import_boxed(
    dataset: Path = typer.Argument(..., metavar="DATASET_DIR"),
    output: Path = typer.Option(..., "-o", "--output"),
    split: str = typer.Option("dev", "--split", help="dev (odd participants), heldout, all."),
) -> None:
    """P(a below b) from the BoxED dataset's p<N>_s<M>/PickPlace_dataset.json files."""
    from ipack.survey import import_boxed

    counts, scenes = import_boxed(dataset, split)
    counts.write(output)
    console.print(f"wrote {output}: {len(counts.rows())} rows from {scenes} scenes", highlight=False)


@prefs_app.command("merge")
def prefs_merge(
    tables: list[Path] = typer.Argument(..., metavar="TABLE..."),
    output: Path = typer.Option(..., "-o", "--output"),
) -> None:
    """Pool preference tables by their counts."""
    from ipack.survey import merge_tables

    merged = merge_tables(tables)
    merged.write(output)
    console.print(f"wrote {output}: {len(merged.rows())} rows from {len(tables)} tables", highlight=False)


def main() -> None:
    """Entry point: run the app, turning ipack errors into one line and exit code 2."""
    try:
        app()
    except IpackError as e:
        err_console.print(f"[bold red]error[/]: {e}", highlight=False, soft_wrap=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
