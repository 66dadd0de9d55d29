"""What each family of knowledge-base constraints costs in density on the paper's HOPE trials.

The knowledge base's constraints are derived once per trial; then each variant leaves one or
more families out and runs the same min-box search (CP-SAT, deterministic work budgets, so the
boxes do not depend on the load). Prints one JSON line per (trial, variant), then the means.

    python scripts/ablate_knowledge.py --protocol ipack --shape free --time-limit 30 \
        --variants all,vanilla,noupright,nostack,nostack+nocontact+nosoft

Variants (join with '+'): all (nothing left out), vanilla (no constraint at all, the scene's
own orientations), nostack (no ``no_stack_on``), nocontact (no ``no_contact``), nosoft (no
``prefer_below``), noupright (the scene's own ``upright`` and allowed orientations back),
nosupport (no support rule at all: items may float, as in the paper's MILP).

Each row says whether the box just below the one found was proven infeasible (``proven``) and
how many checks hit their limit undecided (``undecided``): with ``--protocol ipack``, a row
proven with none undecided is the smallest box of the family under those rules, so its density
bounds what any planner can reach there.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import defaultdict

from ipack.bench.instances import paper_scenes
from ipack.model import Constraints, Scene, Status
from ipack.pipeline import derive, minbox


def leave_out(part: str, scene: Scene, given: Scene) -> Scene:
    """``scene`` (with derived constraints) without the family ``part``; ``given``: as drawn."""
    c = scene.constraints
    if part == "all":
        return scene
    if part == "vanilla":
        return given.with_constraints(Constraints())
    if part == "nostack":
        return scene.with_constraints(c.model_copy(update={"no_stack_on": ()}))
    if part == "nocontact":
        return scene.with_constraints(c.model_copy(update={"no_contact": ()}))
    if part == "nosoft":
        return scene.with_constraints(c.model_copy(update={"prefer_below": ()}))
    if part == "nosupport":
        return scene.with_settings(support=False)
    if part == "noupright":
        orig = {it.id: it for it in given.items}
        items = tuple(
            it.model_copy(
                update={
                    "upright": orig[it.id].upright,
                    "allowed_orientations": orig[it.id].allowed_orientations,
                }
            )
            for it in scene.items
        )
        return scene.model_copy(update={"items": items})
    raise SystemExit(f"unknown variant part '{part}'")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", default="all,vanilla,noupright,nostack")
    ap.add_argument("--protocol", default="ipack")
    ap.add_argument("--shape", default="free")
    ap.add_argument("--time-limit", type=float, default=30.0)
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    variants = args.variants.split(",")
    found: dict[str, list[float]] = defaultdict(list)
    for given in paper_scenes(args.trials, args.seed):
        given = given.with_settings(time_limit=args.time_limit, threads=1, deterministic=True)
        derived, _ = derive(given, "knowledge")
        derived = derived.with_constraints(derived.constraints.expanded())
        for v in variants:
            scene = derived
            for part in v.split("+"):
                scene = leave_out(part, scene, given)
            t0 = time.perf_counter()
            res = minbox(scene, None, solver="cpsat", protocol=args.protocol, shape=args.shape)
            dens = res.density or 0.0
            found[v].append(dens)
            undecided = sum(1 for c in res.calls if c.status is Status.UNKNOWN)
            row = {
                "trial": given.name,
                "variant": v,
                "density": dens,
                "dims": res.dims,
                "proven": res.infeasible_below_proven,
                "undecided": undecided,
            }
            print(json.dumps(row | {"seconds": round(time.perf_counter() - t0, 1)}), flush=True)
    for v, ds in found.items():
        print(f"{v}: mean {statistics.mean(ds):.3f}, median {statistics.median(ds):.3f} ({len(ds)} trials)")


if __name__ == "__main__":
    main()
