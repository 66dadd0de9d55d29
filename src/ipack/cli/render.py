"""Rich tables for plans and search results."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table

from ipack.metrics import ConsistencyReport, density
from ipack.model import Plan, Scene
from ipack.model.orientation import PERMUTATIONS
from ipack.solve.minbox import MinBoxResult

_AXES = "lwh"


def _mm(v: tuple[float, ...]) -> str:
    return " x ".join(f"{c * 1000:.0f}" for c in v)


def plan_table(scene: Scene, plan: Plan) -> Table:
    """One row per item in placement order."""
    t = Table(
        title=f"Plan for '{scene.name or 'scene'}' in '{plan.container_id}' "
        f"[{_mm(plan.container_dims or ())} mm]",
        title_justify="left",
    )
    for col in ("order", "item", "name", "position [mm]", "placed dims [mm]", "orientation"):
        t.add_column(col, justify="right" if col in ("order", "orientation") else "left")
    for p in sorted(plan.placements, key=lambda q: q.order):
        perm = "".join(_AXES[a] for a in PERMUTATIONS[p.orientation])
        t.add_row(
            str(p.order + 1),
            p.item_id,
            scene.item(p.item_id).name,
            _mm(p.position),
            _mm(p.dims),
            f"{p.orientation} ({perm})",
        )
    return t


def print_plan(console: Console, scene: Scene, plan: Plan) -> None:
    """Status line, table and timing summary."""
    if not plan.status.has_solution:
        console.print(f"[bold red]{plan.status.value}[/]: {plan.message}")
        for c in plan.conflict:
            console.print(f"  - {c}", markup=False, highlight=False)
        return
    console.print(plan_table(scene, plan))
    d = density(scene, plan)
    console.print(
        f"status [bold]{plan.status.value}[/] by {_found_by(plan)}; container "
        f"'{plan.container_id}'; density {d:.3f}; sum z {plan.objective.sum_z:.3f} m; "
        f"{plan.constraints.n_hard} constraints, {plan.constraints.n_soft} soft preferences; "
        f"validated: {plan.validated}; "
        f"{plan.timings.total_s:.2f} s"
    )


def _found_by(plan: Plan) -> str:
    """What found the layout: the solver, or the stage that did where it was not the solver
    ("greedy (cpsat skipped)")."""
    if plan.found_by and plan.found_by != plan.solver:
        why = "skipped" if "skipped" in plan.message else "found none in time"
        return f"{plan.found_by} ({plan.solver} {why})"
    return plan.solver


def _litres(d: tuple[float, ...]) -> str:
    return f"{d[0] * d[1] * d[2] * 1000:.1f} L"


def print_minbox(console: Console, res: MinBoxResult) -> None:
    """Summary of a smallest-box search: the family searched, every value with its unit."""
    from ipack.solve.minbox import FAMILIES, BoxShape

    t = Table(
        title=f"min-box search ({res.solver}, shape {res.shape.value}, protocol {res.protocol.value})",
        title_justify="left",
    )
    t.add_column("quantity")
    t.add_column("value")
    t.add_row("searched", FAMILIES[res.shape])
    box = "none found"
    if res.dims:
        own = res.plan is not None and res.plan.container is None and res.plan.container_id
        box = f"{_mm(res.dims)} mm ({_litres(res.dims)})" + (f", the scene's '{own}'" if own else "")
    t.add_row("final box", box)
    t.add_row("density", f"{res.density:.3f}" if res.density is not None else "-")
    t.add_row("lower bound", f"{_mm(res.lower_bound_dims)} mm ({_litres(res.lower_bound_dims)})")
    t.add_row("volume gap to bound", f"{res.gap:.1%}" if res.gap is not None else "-")
    if res.infeasible_below and res.shape is not BoxShape.FREE:  # free: the family's, not the result's
        proof = "proven" if res.infeasible_below_proven else "not proven (time limit)"
        t.add_row("largest infeasible", f"{_mm(res.infeasible_below)} mm ({proof})")
    t.add_row("solver calls", str(res.solver_calls))
    t.add_row("total time", f"{res.total_s:.2f} s")
    t.add_row("time per call", f"{res.per_call_s:.3f} s")
    console.print(t)
    if res.message:
        console.print(res.message, highlight=False, markup=False)


def print_score(console: Console, rep: ConsistencyReport, dens: float | None) -> None:
    """C, N_o and density; how each item got its preference class; violations (P to the
    table's four decimals) and the stacked pairs that could not be scored."""
    console.print(
        f"C = {rep.c}   N_o = {rep.n_o}   density = "
        f"{'-' if dens is None else format(dens, '.3f')}   (theta {rep.theta:g})"
    )
    if rep.matches:
        console.print("preference classes:")
        for m in rep.matches.values():
            console.print(f"  {m.describe()}", highlight=False, markup=False)
    for a, b, v in rep.violations:
        console.print(f"  - '{b}' above '{a}': P = {v:.4f} < {rep.theta:g}", highlight=False)
    if rep.unscored:
        console.print(
            f"[yellow]{len(rep.unscored)} stacked pair(s) not scored[/] (no class or not in the table):"
        )
        for (lo, up), (a, b) in zip(rep.unscored_items or rep.unscored, rep.unscored):
            console.print(f"  - '{up}' above '{lo}' ({b} above {a})", highlight=False, markup=False)
