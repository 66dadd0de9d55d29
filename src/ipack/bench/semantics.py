"""``ipack bench semantics``: density and aC of vanilla, knowledge-base and oracle constraints.

Without a split it compares vanilla, the written rules (``knowledge:rules``, never fitted to
any table) and the oracle on the bundled dev table. The learned model is fitted on that table,
so it is scored only with ``--split`` (``ipack.bench.semantics_split``), on participants or
classes the fit never saw.

The oracle derives constraints from the evaluation preference table itself. It is an upper
bound on what any constraint generator could reach on metric C, is clearly labelled, and lives
only here: no generator in ``ipack.semantics`` ever reads a preference table.
"""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np
from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from ipack.bench.instances import boxed_catalog, draw_scene
from ipack.metrics import PreferenceTable, consistency, load_preferences
from ipack.model import Constraints, NoStackOn, Scene
from ipack.semantics import apply_generator
from ipack.solve.minbox import minbox

METHODS = ("vanilla", "knowledge:rules", "oracle")


def oracle_constraints(scene: Scene, prefs: PreferenceTable, theta: float) -> Constraints:
    """ORACLE (evaluation table as input): forbid every stacking people clearly disfavour."""
    out = []
    for b in scene.items:
        for t in scene.items:
            if b is t or b.category is None or t.category is None:
                continue
            p = prefs.below(b.category, t.category)
            if p is not None and p < theta:
                out.append(
                    NoStackOn(
                        bottom=b.id,
                        top=t.id,
                        source="oracle:preference-table",
                        reason=f"P({b.category} below {t.category}) = {p:.2f}",
                    )
                )
    return Constraints(no_stack_on=tuple(out))


def semantic_scenes(n: int, seed: int) -> list[Scene]:
    """Seeded BoxED scenes: 4 fragile + 5 non-fragile classes, category = BoxED class."""
    rng = np.random.default_rng(seed)
    return [draw_scene(boxed_catalog(), 4, 5, rng, f"boxed-{seed}-{k}", constrained=False) for k in range(n)]


def solve_settings(time_limit: float, deterministic: bool) -> dict[str, Any]:
    """Scene settings of a semantics bench's solves: ``time_limit`` seconds, or with
    ``deterministic`` that many deterministic seconds of work on one worker (the same boxes
    under any load)."""
    out: dict[str, Any] = {"time_limit": time_limit}
    if deterministic:
        out |= {"deterministic": True, "threads": 1}
    return out


def run_semantics_bench(
    n: int = 10,
    seed: int = 0,
    solver: str = "cpsat",
    time_limit: float = 30.0,
    protocol: str = "paper",
    theta: float = 0.4,
    prefs_path: str | None = None,
    progress: bool = True,
    deterministic: bool = False,
    prefer_growth: float = 0.0,
) -> dict[str, Any]:
    """Min-box each scene under each method; score density, C and N_o. ``deterministic``:
    CP-SAT work budgets instead of the clock; ``prefer_growth``: as ``minbox``'s."""
    prefs = load_preferences(prefs_path)
    scenes = [s.with_settings(**solve_settings(time_limit, deterministic)) for s in semantic_scenes(n, seed)]
    trials = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task("semantics", total=len(scenes) * len(METHODS))
        for sc in scenes:
            for method in METHODS:
                bar.update(task, description=f"{sc.name} / {method}")
                if method == "vanilla":
                    run = sc
                elif method == "knowledge:rules":
                    run, _ = apply_generator(sc, "knowledge:rules")
                else:
                    run = sc.with_constraints(oracle_constraints(sc, prefs, theta))
                res = minbox(run, solver=solver, protocol=protocol, prefer_growth=prefer_growth)
                row: dict[str, Any] = {
                    "scene": sc.name,
                    "method": method,
                    "constraints": run.constraints.n_hard,
                    "density": res.density,
                    "total_s": res.total_s,
                }
                if res.plan is not None:
                    rep = consistency(run, res.plan, prefs, theta=theta)
                    row |= {"C": rep.c, "N_o": rep.n_o, "unscored": len(rep.unscored)}
                else:
                    row |= {"C": None, "N_o": None, "unscored": None}
                trials.append(row)
                bar.advance(task)
    summary = {}
    for m in METHODS:
        rows = [t for t in trials if t["method"] == m]
        dens = [t["density"] for t in rows if t["density"] is not None]
        cs = [t["C"] for t in rows if t["C"] is not None]
        summary[m] = {
            "median_density": statistics.median(dens) if dens else None,
            "aC": statistics.mean(cs) if cs else None,
            "mean_N_o": statistics.mean(t["N_o"] for t in rows if t["N_o"] is not None) if cs else None,
            "median_total_s": statistics.median(t["total_s"] for t in rows),
            "mean_constraints": statistics.mean(t["constraints"] for t in rows),
            "failed": sum(t["density"] is None for t in rows),
        }
    v, k = summary["vanilla"]["median_density"], summary["knowledge:rules"]["median_density"]
    return {
        "config": {
            "n": n,
            "seed": seed,
            "solver": solver,
            "time_limit": time_limit,
            "protocol": protocol,
            "theta": theta,
            "deterministic": deterministic,
            "prefer_growth": prefer_growth,
            "prefs": prefs.source,
        },
        "trials": trials,
        "summary": summary,
        "knowledge_density_loss": (1 - k / v) if v and k else None,
    }


def print_semantics(console: Console, report: dict[str, Any]) -> None:
    cfg = report["config"]
    t = Table(
        title=f"bench semantics: {cfg['n']} BoxED scenes (4 fragile + 5 other), seed "
        f"{cfg['seed']}, {cfg['solver']}, protocol {cfg['protocol']}, theta {cfg['theta']}"
        + (", deterministic" if cfg.get("deterministic") else "")
        + (f", prefer-growth {cfg['prefer_growth']:g}" if cfg.get("prefer_growth") else ""),
        title_justify="left",
    )
    for col in (
        "method",
        "median density",
        "aC",
        "mean N_o",
        "mean #constraints",
        "median time [s]",
        "failed",
    ):
        t.add_column(col)
    labels = {"oracle": "oracle (reads the eval table; bound only)"}
    for m, s in report["summary"].items():
        f = lambda v, fmt: "-" if v is None else format(v, fmt)
        t.add_row(
            labels.get(m, m),
            f(s["median_density"], ".3f"),
            f(s["aC"], ".2f"),
            f(s["mean_N_o"], ".1f"),
            f(s["mean_constraints"], ".1f"),
            f(s["median_total_s"], ".2f"),
            str(s["failed"]),
        )
    console.print(t)
    loss = report["knowledge_density_loss"]
    if loss is not None:
        console.print(f"knowledge:rules vs vanilla density loss: {loss:.1%}  (preferences: {cfg['prefs']})")
