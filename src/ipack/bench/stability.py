"""``ipack bench stability``: do the plans stand? Every method's min-box plan of seeded ordinary
9-item grocery scenes is rebuilt in PyBullet with real shapes (``ipack.verify.physics``) and
left to settle; the table gives the share of plans with a moving item and of items moved."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ipack.bench.instances import check_plan_shapes, grocery_scenes, planned_shapes
from ipack.bench.methods import get_method
from ipack.errors import IpackError
from ipack.model import Scene
from ipack.solve.minbox import minbox
from ipack.verify.physics import MOVE_TOL, SETTLE_S, TILT_TOL_DEG, settle

#: ipack with knowledge constraints, ipack with none (vanilla), greedy, py3dbp
STABILITY_METHODS = "ipack,vanilla,greedy,py3dbp"


@dataclass
class StabilityTrial:
    """One (scene, method): the plan's movers after settling."""

    instance: str
    method: str
    status: str  # ok | no-box | error
    items: int = 0
    movers: list[str] = field(default_factory=list)
    density: float | None = None
    seconds: float = 0.0
    error: str = ""


@dataclass
class StabilityRow:
    """One method over all scenes."""

    method: str
    plans: int
    plans_moving: int
    items: int
    items_moved: int
    no_box: int
    errors: int
    density: float | None = None  # mean density of the plans

    @property
    def share_plans_moving(self) -> float | None:
        return self.plans_moving / self.plans if self.plans else None

    @property
    def share_items_moved(self) -> float | None:
        return self.items_moved / self.items if self.items else None


def stability_trial(
    scene: Scene, method_name: str, protocol: str = "paper", plan_shapes: str = "real"
) -> StabilityTrial:
    """Plan ``scene`` with the method's min-box search and settle the plan; never raises.
    ``plan_shapes`` (``ipack.bench.instances.PLAN_SHAPES``) changes the shapes the planner
    sees; the plan settles with the real ones."""
    t0 = time.perf_counter()
    out = StabilityTrial(scene.name, method_name, "ok")
    try:
        method = get_method(method_name)
        run = method.prepare(scene)
        external = method.backend == "external"
        res = minbox(
            planned_shapes(run, plan_shapes),
            solver=None if external else method.backend,
            protocol=protocol,
            check=method.check if external else None,
        )
        if res.plan is None:
            out.status = "no-box"
        else:
            rep = settle(run, res.plan)
            out.items, out.density = rep.items, res.density
            out.movers = [m.describe() for m in rep.movers]
    except (IpackError, ImportError) as e:
        out.status, out.error = "error", f"{type(e).__name__}: {e}"
    out.seconds = time.perf_counter() - t0
    return out


def run_stability(
    n: int = 50,
    seed: int = 0,
    methods: Sequence[str] = tuple(STABILITY_METHODS.split(",")),
    time_limit: float = 5.0,
    protocol: str = "paper",
    min_support: float | None = None,
    deterministic: bool = False,
    plan_shapes: str = "real",
) -> tuple[list[StabilityTrial], list[StabilityRow]]:
    """Every method on ``n`` seeded grocery scenes (no benchmark fragility labels: each method
    brings its own constraints); returns the trials and one row per method. ``min_support``
    overrides the settings' supported share of a footprint; ``deterministic`` bounds each solve
    by work instead of the clock (same plans on a loaded machine); ``plan_shapes`` plans with
    the proxy shapes ``PLAN_SHAPES`` names (settled with the real ones)."""
    check_plan_shapes(plan_shapes)  # a bad mode fails before any work starts
    extra: dict[str, float | bool] = {"deterministic": deterministic}
    if min_support is not None:
        extra["min_support"] = min_support
    scenes = [
        s.with_settings(time_limit=time_limit, threads=1, **extra) for s in grocery_scenes(n, seed, False)
    ]
    trials = [stability_trial(sc, m, protocol, plan_shapes) for sc in scenes for m in methods]
    return trials, summarise(trials, methods)


def summarise(trials: Sequence[StabilityTrial], methods: Sequence[str]) -> list[StabilityRow]:
    """One row per method."""
    rows = []
    for m in methods:
        ts = [t for t in trials if t.method == m]
        ok = [t for t in ts if t.status == "ok"]
        rows.append(
            StabilityRow(
                method=m,
                plans=len(ok),
                plans_moving=sum(bool(t.movers) for t in ok),
                items=sum(t.items for t in ok),
                items_moved=sum(len(t.movers) for t in ok),
                no_box=sum(t.status == "no-box" for t in ts),
                errors=sum(t.status == "error" for t in ts),
                density=float(np.mean([t.density for t in ok if t.density is not None]))
                if any(t.density is not None for t in ok)
                else None,
            )
        )
    return rows


def stability_table(rows: Sequence[StabilityRow], trials: Sequence[StabilityTrial], title: str) -> str:
    """A markdown table of the rows, then every mover and error."""
    out = [
        f"stability ({title}; settle {SETTLE_S:g} s; "
        f"moves > {100 * MOVE_TOL:g} cm or tips > {TILT_TOL_DEG:g} deg)",
        "",
        "| method | plans | plans with a moving item | items moved | density | no box | errors |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        pm = "-" if r.share_plans_moving is None else f"{r.plans_moving} ({r.share_plans_moving:.0%})"
        im = "-" if r.share_items_moved is None else f"{r.items_moved}/{r.items} ({r.share_items_moved:.1%})"
        dens = "-" if r.density is None else f"{r.density:.3f}"
        out.append(f"| {r.method} | {r.plans} | {pm} | {im} | {dens} | {r.no_box} | {r.errors} |")
    out += [f"- {t.method} {t.instance}: {m}" for t in trials for m in t.movers]
    out += [f"- {t.method} {t.instance}: {t.error}" for t in trials if t.error]
    return "\n".join(out)
