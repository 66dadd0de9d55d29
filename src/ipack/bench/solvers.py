"""``ipack bench solvers``: the min-box protocol with every backend on the same scenes."""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from ipack.bench.harness import run_trials, summarize, write_csv
from ipack.bench.instances import grocery_scenes


def run_solver_bench(
    n: int = 5,
    seed: int = 0,
    solvers: list[str] | None = None,
    time_limit: float = 30.0,
    protocol: str = "paper",
    shape: str = "paper",
    csv_path: Path | None = None,
    progress: bool = True,
    executor: str = "serial",
) -> dict[str, Any]:
    """Run min-box on ``n`` seeded scenes with each solver (the scenes' own fragile-label
    constraints); return trials, per-solver summaries and the pairwise time ratios."""
    solvers = solvers or ["cpsat", "scip"]
    methods = [f"{s}:scene" for s in solvers]
    trials = run_trials(
        grocery_scenes(n, seed),
        methods,
        protocol=protocol,
        time_limit=time_limit,
        executor=executor,
        progress=progress,
        shape=shape,
    )
    if csv_path:
        write_csv(trials, csv_path)
    summary = summarize(trials, methods)
    ratios = []
    if "cpsat" in solvers and "scip" in solvers:
        for a, b in zip(
            (t for t in trials if t.method == "cpsat:scene"), (t for t in trials if t.method == "scip:scene")
        ):
            ratios.append(
                {
                    "scene": a.instance,
                    "scip_over_cpsat_time": b.total_s / a.total_s,
                    "density_cpsat": a.density,
                    "density_scip": b.density,
                }
            )
    return {
        "config": {
            "n": n,
            "seed": seed,
            "time_limit": time_limit,
            "protocol": protocol,
            "shape": shape,
            "solvers": solvers,
            "executor": executor,
        },
        "trials": [t.__dict__ for t in trials],
        "summary": summary,
        "ratios": ratios,
        "median_time_ratio": statistics.median(r["scip_over_cpsat_time"] for r in ratios) if ratios else None,
    }


def _f(v: float | None, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def print_report(console: Console, report: dict[str, Any]) -> None:
    """Tables: per-solver medians and the pairwise time ratio."""
    cfg = report["config"]
    t = Table(
        title=f"bench solvers: {cfg['n']} scenes, seed {cfg['seed']}, protocol "
        f"{cfg['protocol']}, {cfg['time_limit']} s per call, one thread per solve",
        title_justify="left",
    )
    for col in (
        "solver",
        "median density",
        "median search time [s]",
        "median per call [s]",
        "median calls",
        "valid plans",
    ):
        t.add_column(col)
    for name, s in report["summary"].items():
        t.add_row(
            name.split(":")[0],
            _f(s["median_density"], ".3f"),
            _f(s["median_time_per_box_s"], ".2f"),
            _f(s["median_per_call_s"], ".3f"),
            _f(s["median_calls"], ".0f"),
            f"{s['validated']}/{s['ok']}",
        )
    console.print(t)
    if report["ratios"]:
        r = Table(title="scip / cpsat, scene by scene", title_justify="left")
        for col in ("scene", "time ratio", "density cpsat", "density scip"):
            r.add_column(col)
        for row in report["ratios"]:
            r.add_row(
                row["scene"],
                f"{row['scip_over_cpsat_time']:.1f}x",
                _f(row["density_cpsat"], ".3f"),
                _f(row["density_scip"], ".3f"),
            )
        console.print(r)
        console.print(f"median time ratio scip/cpsat: {report['median_time_ratio']:.1f}x")
