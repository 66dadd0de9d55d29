"""``ipack bench system``: the paper's full-system evaluation in simulation (hardware mode:
5 mm padding, stable orientations, unstable-stacking constraints, two candidate boxes).
Items come from the paper's HOPE set and the BoxED grocery table, restricted to what a Panda
hand can hold across (at most 75 mm when lying flat)."""

from __future__ import annotations

import statistics
import time
from functools import lru_cache

import numpy as np
from pydantic import BaseModel

from ipack.bench.instances import boxed_catalog, hope_catalog
from ipack.model import Container, Item, Scene

#: The two candidate boxes of the full-system runs (inner dims, metres).
SYSTEM_BOXES = (
    Container(id="box-small", dims=(0.30, 0.22, 0.12)),
    Container(id="box-large", dims=(0.36, 0.27, 0.16)),
)
DEFAULT_MASS_DENSITY = 350.0  # kg/m^3 for catalogue items without a mass


class SystemItem(BaseModel):
    """One item of an episode (``ipack.execute.results.ItemResult``)."""

    item_id: str
    picked: bool = False
    placed: bool = False
    success: bool = False
    cause: str = ""
    position_error_m: float | None = None
    yaw_error_deg: float | None = None
    peak_load_n: float = 0.0
    peak_grip_n: float = 0.0
    grip_force_n: float | None = None
    crush_limit_n: float | None = None
    damaged: bool = False
    attempts: int = 0


class SystemRow(BaseModel):
    """One episode: its size and trial, and the episode's result (none when it had no plan)."""

    n: int
    trial: int
    status: str  # ok or error
    error: str = ""
    scene: str | None = None
    container_id: str | None = None
    success_rate: float | None = None
    items: list[SystemItem] = []
    C_plan: int | None = None
    C_settled: int | None = None
    N_o_plan: int | None = None
    N_o_settled: int | None = None
    density_plan: float | None = None
    density_settled: float | None = None
    wall_s: float = 0.0
    sim_s: float = 0.0
    motion_plans: int = 0
    motion_failures: int = 0
    collision_checks: int = 0
    motion_clock_stops: int = 0
    debug_attach: bool = False
    note: str = ""
    episode_wall_s: float = 0.0


class SystemSummary(BaseModel):
    """The episodes of one size: success rate, consistency, density, damage, failure causes."""

    episodes: int
    ok: int
    success_rate: float | None
    C_plan: float | None
    C_settled: float | None
    density_plan: float | None
    density_settled: float | None
    damaged: int
    wall_s_per_episode: float
    failure_causes: dict[str, int]


class SystemConfig(BaseModel):
    sizes: list[int]
    trials: int
    seed: int
    containers: int
    constraints: str
    debug_attach: bool


class SystemBenchReport(BaseModel):
    """``ipack bench system``: every episode, a summary per size and the overall success rates."""

    config: SystemConfig
    rows: list[SystemRow]
    summary: dict[int, SystemSummary]
    #: manipulation success over the executed episodes (the paper's measure) ...
    overall_success_rate: float | None
    #: ... and over every item drawn, counting items of unplanned episodes as failed
    items_total: int
    items_unplanned: int
    success_rate_all_items: float | None


@lru_cache(maxsize=1)
def graspable_catalog() -> tuple[tuple[str, str, tuple[float, float, float], float, str | None], ...]:
    from ipack.execute.task import MAX_GRASP_WIDTH, sim_geometry

    out = []
    for c in (*hope_catalog(), *boxed_catalog()):
        mass = c.mass if c.mass is not None else (c.volume or np.prod(c.dims)) * DEFAULT_MASS_DENSITY
        probe = Item(id="x", name=c.name, dims=c.dims, mass=mass)
        geom, dims = sim_geometry(probe)
        if min(dims[:2]) <= MAX_GRASP_WIDTH - 0.005 and max(dims) <= 0.2:
            out.append((c.key, c.name, c.dims, float(mass), c.pref_class))
    return tuple(out)


def system_scene(n: int, rng: np.random.Generator, name: str) -> Scene:
    """``n`` distinct graspable items (with replacement if the pool is smaller), two boxes."""
    pool = graspable_catalog()
    idx = rng.choice(len(pool), size=n, replace=n > len(pool))
    items = []
    for k, i in enumerate(idx):
        key, label, dims, mass, cls = pool[int(i)]
        items.append(Item(id=f"{key}-{k}", name=label, dims=dims, mass=round(mass, 3), category=cls))
    return Scene(name=name, items=items, containers=SYSTEM_BOXES).with_settings(
        padding=0.005, orientation="stable", time_limit=10.0, deterministic=True
    )


def run_system_bench(
    sizes: tuple[int, ...] = (6, 8, 10, 12),
    trials: int = 5,
    seed: int = 0,
    containers: int = 2,
    constraints: str = "knowledge",
    debug_attach: bool = False,
) -> SystemBenchReport:
    """Plan and execute ``trials`` seeded scenes of every size in simulation (see module docstring)."""
    from ipack.errors import IpackError
    from ipack.execute import run_episode
    from ipack.pipeline import derive

    rows = []
    for n in sizes:
        for t in range(trials):
            rng = np.random.default_rng(seed * 100003 + n * 101 + t)
            sc = system_scene(n, rng, f"system-{n}-{t}")
            sc = sc.with_containers(list(SYSTEM_BOXES[:containers]))
            sc, _ = derive(sc, constraints)  # run_episode plans the robot's scene of it
            t0 = time.perf_counter()
            try:
                res, ep = run_episode(sc, seed=seed * 1000 + t, debug_attach=debug_attach)
                ep.close()
                fields = {k: v for k, v in res.to_json().items() if k != "settled_plan"}
                row = SystemRow(n=n, trial=t, status="ok", **fields)
            except IpackError as e:
                row = SystemRow(n=n, trial=t, status="error", error=str(e))
            row.episode_wall_s = time.perf_counter() - t0
            rows.append(row)
    all_items = [it for r in rows if r.status == "ok" for it in r.items]
    unplanned = sum(r.n for r in rows if r.status != "ok")
    return SystemBenchReport(
        config=SystemConfig(
            sizes=list(sizes),
            trials=trials,
            seed=seed,
            containers=containers,
            constraints=constraints,
            debug_attach=debug_attach,
        ),
        rows=rows,
        summary={n: _summary([r for r in rows if r.n == n]) for n in sizes},
        overall_success_rate=(sum(it.success for it in all_items) / len(all_items)) if all_items else None,
        items_total=len(all_items) + unplanned,
        items_unplanned=unplanned,
        success_rate_all_items=(sum(it.success for it in all_items) / (len(all_items) + unplanned))
        if all_items or unplanned
        else None,
    )


def _mean(values: list[float | int | None]) -> float | None:
    """The mean of the values that are not None (None: there are none)."""
    known = [v for v in values if v is not None]
    return statistics.mean(known) if known else None


def _summary(rows: list[SystemRow]) -> SystemSummary:
    """The episodes of one size."""
    ok = [r for r in rows if r.status == "ok"]
    items = [it for r in ok for it in r.items]
    causes: dict[str, int] = {}
    for it in items:
        if not it.success:
            causes[it.cause or "unknown"] = causes.get(it.cause or "unknown", 0) + 1
    return SystemSummary(
        episodes=len(rows),
        ok=len(ok),
        success_rate=(sum(it.success for it in items) / len(items)) if items else None,
        C_plan=_mean([r.C_plan for r in ok]),
        C_settled=_mean([r.C_settled for r in ok]),
        density_plan=_mean([r.density_plan for r in ok]),
        density_settled=_mean([r.density_settled for r in ok]),
        damaged=sum(it.damaged for it in items),
        wall_s_per_episode=statistics.mean(r.episode_wall_s for r in rows),
        failure_causes=causes,
    )


def system_markdown(rep: SystemBenchReport) -> str:
    """The system report as a markdown table plus the overall success rates."""

    def f(v: float | None, fmt: str) -> str:
        return "-" if v is None else format(v, fmt)

    lines = [
        "| items | episodes | success rate | C plan | C settled | density plan | "
        "density settled | damaged | wall s / episode | failure causes |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for n, s in rep.summary.items():
        causes = "; ".join(f"{k} x{v}" for k, v in s.failure_causes.items()) or "-"
        lines.append(
            f"| {n} | {s.ok}/{s.episodes} | {f(s.success_rate, '.1%')} | "
            f"{f(s.C_plan, '.2f')} | {f(s.C_settled, '.2f')} | "
            f"{f(s.density_plan, '.3f')} | {f(s.density_settled, '.3f')} | "
            f"{s.damaged} | {s.wall_s_per_episode:.1f} | {causes} |"
        )
    return (
        "\n".join(lines) + f"\noverall success rate (executed episodes): "
        f"{f(rep.overall_success_rate, '.1%')}; over all "
        f"{rep.items_total} items drawn, the {rep.items_unplanned} of "
        f"episodes without a plan counted as failed: "
        f"{f(rep.success_rate_all_items, '.1%')}\n"
    )
