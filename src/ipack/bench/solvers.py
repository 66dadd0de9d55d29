"""``ipack bench solvers``: the min-box protocol with every backend on the same scenes."""

from __future__ import annotations

import csv
import statistics
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from ipack.bench.instances import grocery_scenes
from ipack.solve.minbox import minbox


def _median(xs: list[float]) -> float | None:
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def run_solver_bench(n: int = 5, seed: int = 0, solvers: list[str] | None = None,
                     time_limit: float = 30.0, protocol: str = "paper", shape: str = "paper",
                     csv_path: Path | None = None, progress: bool = True,
                     threads: int = 0) -> dict[str, Any]:
    """Run min-box on ``n`` seeded scenes with each solver; return trials and summaries."""
    solvers = solvers or ["cpsat", "scip"]
    scenes = [s.with_settings(time_limit=time_limit, threads=threads)
              for s in grocery_scenes(n, seed)]
    trials: list[dict[str, Any]] = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task("min-box", total=len(scenes) * len(solvers))
        for sc in scenes:
            for name in solvers:
                bar.update(task, description=f"{sc.name} / {name}")
                res = minbox(sc, solver=name, shape=shape, protocol=protocol)
                trials.append({
                    "scene": sc.name, "solver": name, "density": res.density,
                    "dims": res.dims, "gap": res.gap, "total_s": res.total_s,
                    "per_call_s": res.per_call_s, "calls": res.solver_calls,
                    "unknown_calls": sum(c.status.value == "unknown" for c in res.calls),
                    "validated": bool(res.plan and res.plan.validated),
                })
                bar.advance(task)
    summary = {}
    for name in solvers:
        rows = [t for t in trials if t["solver"] == name]
        summary[name] = {
            "median_density": _median([t["density"] for t in rows]),
            "median_gap": _median([t["gap"] for t in rows]),
            "median_total_s": _median([t["total_s"] for t in rows]),
            "median_per_call_s": _median([t["per_call_s"] for t in rows]),
            "unknown_calls": sum(t["unknown_calls"] for t in rows),
            "all_validated": all(t["validated"] for t in rows),
        }
    ratios = []
    if "cpsat" in solvers and "scip" in solvers:
        for sc in scenes:
            a = next(t for t in trials if t["scene"] == sc.name and t["solver"] == "cpsat")
            b = next(t for t in trials if t["scene"] == sc.name and t["solver"] == "scip")
            ratios.append({"scene": sc.name, "scip_over_cpsat_time": b["total_s"] / a["total_s"],
                           "density_cpsat": a["density"], "density_scip": b["density"]})
    if csv_path:
        with open(csv_path, "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=list(trials[0]))
            w.writeheader()
            w.writerows(trials)
    return {"config": {"n": n, "seed": seed, "time_limit": time_limit, "protocol": protocol,
                       "shape": shape, "solvers": solvers, "threads": threads},
            "trials": trials, "summary": summary, "ratios": ratios,
            "median_time_ratio": _median([r["scip_over_cpsat_time"] for r in ratios])}


def _f(v: float | None, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def print_report(console: Console, report: dict[str, Any]) -> None:
    """Tables: per-solver medians and the pairwise time ratio."""
    cfg = report["config"]
    threads = cfg["threads"] or "all"
    t = Table(title=f"bench solvers: {cfg['n']} scenes, seed {cfg['seed']}, protocol "
              f"{cfg['protocol']}, {cfg['time_limit']} s per call, cpsat threads {threads} "
              "(scip is single-threaded)", title_justify="left")
    for col in ("solver", "median density", "median gap to LB", "median total [s]",
                "median per call [s]", "timed-out calls", "all validated"):
        t.add_column(col)
    for name, s in report["summary"].items():
        t.add_row(name, _f(s["median_density"], ".3f"), _f(s["median_gap"], ".1%"),
                  _f(s["median_total_s"], ".2f"), _f(s["median_per_call_s"], ".3f"),
                  str(s["unknown_calls"]), str(s["all_validated"]))
    console.print(t)
    if report["ratios"]:
        r = Table(title="scip / cpsat, scene by scene", title_justify="left")
        for col in ("scene", "time ratio", "density cpsat", "density scip"):
            r.add_column(col)
        for row in report["ratios"]:
            r.add_row(row["scene"], f"{row['scip_over_cpsat_time']:.1f}x",
                      _f(row["density_cpsat"], ".3f"), _f(row["density_scip"], ".3f"))
        console.print(r)
        console.print(f"median time ratio scip/cpsat: {report['median_time_ratio']:.1f}x")
