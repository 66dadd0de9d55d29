"""Rich tables for plans and search results."""

from __future__ import annotations

from rich.console import Console
from rich.table import Table

from ipack.metrics import density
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
        f"status [bold]{plan.status.value}[/] by {plan.solver}; container "
        f"'{plan.container_id}'; density {d:.3f}; sum z {plan.objective.sum_z:.3f} m; "
        f"{len(plan.constraints)} constraints; validated: {plan.validated}; "
        f"{plan.timings.total_s:.2f} s"
    )


def print_minbox(console: Console, res: MinBoxResult) -> None:
    """Summary of a smallest-box search."""
    t = Table(
        title=f"min-box search ({res.solver}, shape {res.shape.value}, protocol {res.protocol.value})",
        title_justify="left",
    )
    t.add_column("quantity")
    t.add_column("value")
    t.add_row("final box [mm]", _mm(res.dims) if res.dims else "none found")
    t.add_row("density", f"{res.density:.3f}" if res.density is not None else "-")
    t.add_row("lower bound [mm]", _mm(res.lower_bound_dims))
    t.add_row("volume gap to bound", f"{res.gap:.1%}" if res.gap is not None else "-")
    if res.infeasible_below:
        proof = "proven" if res.infeasible_below_proven else "not proven (time limit)"
        t.add_row("largest infeasible [mm]", f"{_mm(res.infeasible_below)} ({proof})")
    t.add_row("solver calls", str(res.solver_calls))
    t.add_row("total time [s]", f"{res.total_s:.2f}")
    t.add_row("time per call [s]", f"{res.per_call_s:.3f}")
    console.print(t)
    if res.message:
        console.print(res.message)
