"""``ipack bench ...``: benchmark commands (they print tables; they are not tests)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ipack.cli import bench_stages
from ipack.cli.common import BudgetOpt, DeterministicOpt, JsonOpt, console, emit_json
from ipack.errors import IpackError
from ipack.model import Scene

app = typer.Typer(no_args_is_help=True, help="Benchmarks (print tables; not tests).")
app.add_typer(bench_stages.app)  # semantics, llms, perception, system, service, robustness

PAPER_METHODS = "ipack,ipack-scip,vanilla,greedy,py3dbp"


def _share(v: Optional[float]) -> Optional[float]:
    """``--min-support`` lies in (0, 1] like ``settings.min_support``."""
    if v is not None and not 0 < v <= 1:
        raise typer.BadParameter(f"{v:g} is not in (0, 1]")
    return v


#: ``--plan-shapes``: a benchmark proxy for the shape rules of support (no solver switch)
PlanShapesOpt = typer.Option(
    "real",
    "--plan-shapes",
    help="Shapes the planner sees (proxy for the shape rules of support): real, no-roll (round "
    "items as irregular), box (every item a box), box-base (every item a box and a good base).",
)

#: ``--min-support``: overrides every scene's ``settings.min_support``
MinSupportOpt = typer.Option(
    None,
    "--min-support",
    callback=_share,
    help="Supported share of a footprint, 0 < s <= 1 (default: the scenes' settings).",
)


@app.command("solvers")
def bench_solvers(
    n: int = typer.Option(5, "--n", "--trials", help="Number of seeded random 9-item scenes."),
    seed: int = typer.Option(0),
    solvers_: str = typer.Option(
        "ipack,paper-milp,vanilla,paper-milp:none",
        "--solvers",
        "--methods",
        help="Comma-separated methods (a bare backend name means <backend>:scene).",
    ),
    time_limit: float = typer.Option(10.0, "--time-limit", help="Seconds per solve (authors': 10)."),
    protocol: str = typer.Option("paper"),
    csv_path: Optional[Path] = typer.Option(None, "--csv", help="Write every trial here."),
    as_json: bool = JsonOpt,
) -> None:
    """Min-box protocol on seeded random grocery scenes: ipack against the paper's MILP
    (knowledge constraints on and off), serially, one thread per solve, so the timings compare."""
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
        emit_json(report.model_dump(mode="json"))
    else:
        print_report(console, report)


def _bench_run(
    scenes: list[Scene],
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
    min_support: Optional[float] = None,
    plan_shapes: str = "real",
) -> None:
    from ipack.bench.harness import run_trials, summarize, write_outputs
    from ipack.solve.minbox import parse_search

    parse_search(shape, protocol)  # bad names fail here, before any trial starts
    if budget:
        title += f", {budget:g} s per search"
    if deterministic:
        title += ", deterministic"
    if min_support is not None:
        title += f", min_support {min_support:g}"
    if plan_shapes != "real":
        title += f", planned as shapes '{plan_shapes}' (proxy)"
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
        min_support=min_support,
        plan_shapes=plan_shapes,
    )
    md, files = write_outputs(trials, names, out, title, scaling=scaling)
    if as_json:
        emit_json(
            {
                "summary": {m: s.model_dump(mode="json") for m, s in summarize(trials, names).items()},
                "files": [str(f) for f in files],
                "trials": [t.model_dump(mode="json") for t in trials],
            }
        )
        return
    console.print(md, markup=False, highlight=False)
    console.print("wrote " + ", ".join(str(f) for f in files), highlight=False)


@app.command("paper")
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
    min_support: Optional[float] = MinSupportOpt,
    plan_shapes: str = PlanShapesOpt,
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
        min_support=min_support,
        plan_shapes=plan_shapes,
    )


@app.command("stability")
def bench_stability(
    n: int = typer.Option(50, "--n", min=1, help="Seeded 9-item grocery scenes."),
    seed: int = typer.Option(0, "--seed"),
    methods: str = typer.Option("ipack,vanilla,greedy,py3dbp", "--methods", help="Comma-separated methods."),
    time_limit: float = typer.Option(5.0, "--time-limit", help="Seconds per solver call."),
    min_support: Optional[float] = MinSupportOpt,
    plan_shapes: str = PlanShapesOpt,
    deterministic: bool = DeterministicOpt,
    as_json: bool = JsonOpt,
) -> None:
    """Do the plans stand? Each method's min-box plan settles 2 s in PyBullet with real shapes;
    prints the share of plans with a moving item and of items moved, then the same after a
    0.2 g horizontal jolt along each side (extra ipack[sim])."""
    from ipack.bench.stability import run_stability, stability_table

    names = [m.strip() for m in methods.split(",") if m.strip()]
    trials, rows = run_stability(
        n=n,
        seed=seed,
        methods=names,
        time_limit=time_limit,
        min_support=min_support,
        deterministic=deterministic,
        plan_shapes=plan_shapes,
    )
    if as_json:
        emit_json({"rows": [r.__dict__ for r in rows], "trials": [t.__dict__ for t in trials]})
        return
    title = f"{n} grocery scenes, seed {seed}, {time_limit:g} s per call" + (
        f", min_support {min_support:g}" if min_support is not None else ""
    )
    if plan_shapes != "real":
        title += f", planned as shapes '{plan_shapes}' (proxy; settled with the real shapes)"
    console.print(stability_table(rows, trials, title), markup=False, highlight=False)


@app.command("scale")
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
