"""``ipack bench stability``: do the plans stand? Every method's min-box plan of seeded ordinary
9-item grocery scenes is rebuilt in PyBullet with real shapes (``ipack.verify.physics``) and
left to settle; the table gives the share of plans with a moving item and of items moved, then
the same after a horizontal jolt (``JOLT_G``: a car braking), which the static settle lacks."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ipack.bench.instances import check_plan_shapes, grocery_scenes, planned_shapes
from ipack.bench.methods import get_method
from ipack.errors import IpackError
from ipack.model import Plan, Scene
from ipack.solve.minbox import minbox
from ipack.verify.physics import (
    MOVE_TOL,
    SETTLE_S,
    STEP_HZ,
    TILT_TOL_DEG,
    _pybullet,
    build_world,
    pose_change,
    settle,
)

#: The jolt: after settling, a horizontal acceleration of JOLT_G g for JOLT_S seconds (a car
#: braking or turning gently), once along each of +x, -x, +y, -y in a fresh world, then
#: JOLT_REST_S seconds to come to rest; a mover as in the settle (from the planned pose).
#: Bullet multiplies the two friction coefficients (0.5 x 0.5 = 0.25), so at 0.3 g every item
#: slides into the box's slack; at 0.2 g flat-bottomed items hold and what rolls or tips shows.
JOLT_G = 0.2
JOLT_S = 0.5
JOLT_REST_S = 1.0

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
    #: items that do not stand a jolt (``JOLT_G``) along some horizontal direction
    jolt_movers: list[str] = field(default_factory=list)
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
    plans_jolt: int = 0  # plans with an item that does not stand a jolt
    items_jolt: int = 0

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
            out.jolt_movers = jolt_movers(run, res.plan)
    except (IpackError, ImportError) as e:
        out.status, out.error = "error", f"{type(e).__name__}: {e}"
    out.seconds = time.perf_counter() - t0
    return out


def jolt_movers(scene: Scene, plan: Plan) -> list[str]:
    """Every item that moves more than ``MOVE_TOL`` or tips more than ``TILT_TOL_DEG`` from its
    planned pose when the settled plan (``SETTLE_S``) is jolted by ``JOLT_G`` g horizontally
    for ``JOLT_S`` s, along each horizontal direction in turn, and left ``JOLT_REST_S`` s."""
    if not plan.status.has_solution or plan.container_id is None:
        return []
    pb = _pybullet()
    worst: dict[str, tuple[float, float, str]] = {}
    g = 9.81
    cid = pb.connect(pb.DIRECT)
    try:
        bodies = build_world(pb, cid, scene, plan)
        _steps(pb, cid, SETTLE_S, (0.0, 0.0, -g))
        settled = pb.saveState(physicsClientId=cid)  # settle once; every jolt starts from here
        for name, (ax, ay) in {"+x": (1, 0), "-x": (-1, 0), "+y": (0, 1), "-y": (0, -1)}.items():
            pb.restoreState(stateId=settled, physicsClientId=cid)
            # the box accelerates along +dir: the items feel -dir
            _steps(pb, cid, JOLT_S, (-JOLT_G * g * ax, -JOLT_G * g * ay, -g))
            _steps(pb, cid, JOLT_REST_S, (0.0, 0.0, -g))
            for iid, (body, it, p) in bodies.items():
                moved, tilt = pose_change(pb, cid, body, it, p)
                fails = moved > MOVE_TOL or tilt > TILT_TOL_DEG
                if fails and (iid not in worst or moved > worst[iid][0]):
                    worst[iid] = (moved, tilt, name)
    finally:
        pb.disconnect(physicsClientId=cid)
    return [
        f"item '{iid}' moved {100 * m:.1f} cm and tipped {t:.0f} deg (jolt {d})"
        for iid, (m, t, d) in sorted(worst.items())
    ]


def _steps(pb: Any, cid: int, seconds: float, gravity: tuple[float, float, float]) -> None:
    """Simulate ``seconds`` under ``gravity`` (m/s^2, world frame = container frame)."""
    pb.setGravity(*gravity, physicsClientId=cid)
    for _ in range(int(round(seconds * STEP_HZ))):
        pb.stepSimulation(physicsClientId=cid)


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
                plans_jolt=sum(bool(t.jolt_movers) for t in ok),
                items_jolt=sum(len(t.jolt_movers) for t in ok),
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
        "| method | plans | plans with a moving item | items moved | density | no box | errors "
        f"| plans with a mover after a {JOLT_G:g} g jolt | items moved by it |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        pm = "-" if r.share_plans_moving is None else f"{r.plans_moving} ({r.share_plans_moving:.0%})"
        im = "-" if r.share_items_moved is None else f"{r.items_moved}/{r.items} ({r.share_items_moved:.1%})"
        dens = "-" if r.density is None else f"{r.density:.3f}"
        jp = "-" if not r.plans else f"{r.plans_jolt} ({r.plans_jolt / r.plans:.0%})"
        ji = "-" if not r.items else f"{r.items_jolt}/{r.items} ({r.items_jolt / r.items:.1%})"
        out.append(
            f"| {r.method} | {r.plans} | {pm} | {im} | {dens} | {r.no_box} | {r.errors} | {jp} | {ji} |"
        )
    out += [f"- {t.method} {t.instance}: {m}" for t in trials for m in t.movers]
    out += [f"- {t.method} {t.instance}, jolted: {m}" for t in trials for m in t.jolt_movers]
    out += [f"- {t.method} {t.instance}: {t.error}" for t in trials if t.error]
    return "\n".join(out)
