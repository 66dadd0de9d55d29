"""The indexed validator (sweep + numpy) finds exactly what the all-pairs reference finds, on
random plans with every kind of fault: shifted, lifted, sunk, bridged, reordered, turned."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from ipack.bench.robustness import random_scene
from ipack.model import Plan, Scene
from ipack.solve import plan as solve
from ipack.verify import validate
from tests.verify import bruteforce


def _found(rep) -> Counter:
    return Counter((v.kind.value, v.items, v.message) for v in rep.violations)


def _broken(plan: Plan, rng: np.random.Generator) -> Plan:
    """The plan with a few placements moved, lifted, re-ordered or re-sized at random."""
    pls = list(plan.placements)
    for _ in range(int(rng.integers(1, 4))):
        k = int(rng.integers(len(pls)))
        p = pls[k]
        fault = int(rng.integers(5))
        if fault == 0:  # shift sideways into a neighbour (or out of the box)
            d = tuple(float(v) for v in rng.uniform(-0.08, 0.08, 2))
            pos = (p.position[0] + d[0], p.position[1] + d[1], p.position[2])
        elif fault == 1:  # lift or sink
            pos = (p.position[0], p.position[1], max(0.0, p.position[2] + float(rng.uniform(-0.05, 0.05))))
        elif fault == 2:  # onto another item's top (bridging or overhanging it)
            q = pls[int(rng.integers(len(pls)))]
            pos = (q.position[0] + float(rng.uniform(-0.03, 0.03)), q.position[1], q.top)
        else:
            pos = p.position
        upd: dict = {"position": pos, "center": tuple(pos[a] + p.dims[a] / 2 for a in range(3))}
        if fault == 3:
            j = int(rng.integers(len(pls)))
            upd["order"], pls[j] = pls[j].order, pls[j].model_copy(update={"order": p.order})
        if fault == 4:
            upd = {"dims": (p.dims[1], p.dims[0], p.dims[2])}
        pls[k] = pls[k].model_copy(update=upd)
    return plan.model_copy(update={"placements": tuple(pls)})


def _stacked(rng: np.random.Generator) -> Scene:
    """Equal boxes in a low, narrow container: the solvers stack and bridge them."""
    sc = random_scene(rng, int(rng.integers(4, 12)))
    side = float(rng.uniform(0.05, 0.12))
    items = tuple(it.model_copy(update={"dims": (side, side * 0.8, 0.05)}) for it in sc.items)
    return sc.model_copy(update={"items": items})


@pytest.mark.parametrize("seed", range(6))
def test_indexed_validator_agrees_with_the_all_pairs_reference(seed):
    rng = np.random.default_rng(seed)
    compared = 0
    for k in range(12):
        sc = _stacked(rng) if k % 2 else random_scene(rng, int(rng.integers(3, 14)))
        sc = sc.with_settings(min_support=float(rng.choice([0.3, 0.6, 0.9])), time_limit=1.0, threads=1)
        try:
            p = solve(sc, "greedy", explain=False)
        except Exception:  # an item that fits no container: nothing to validate
            continue
        if not p.status.has_solution:
            continue
        for cand in (p, _broken(p, rng), _broken(p, rng)):
            assert _found(validate(sc, cand)) == _found(bruteforce.validate(sc, cand))
            compared += 1
    assert compared >= 6


def test_faults_are_found_at_all():
    """The comparison above is not vacuous: broken plans do break rules."""
    rng = np.random.default_rng(0)
    kinds: Counter = Counter()
    for _ in range(20):
        sc = _stacked(rng).with_settings(time_limit=1.0, threads=1)
        p = solve(sc, "greedy", explain=False)
        if p.status.has_solution:
            kinds.update(v.kind.value for v in validate(sc, _broken(p, rng)).violations)
    assert {"overlap", "support", "dims"} <= set(kinds)
