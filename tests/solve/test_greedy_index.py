"""The indexed heuristic (issue 17.6) packs exactly as the all-points, all-pairs first fit,
stops at its deadline saying so, and plans large scenes that the validator accepts."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.bench.robustness import random_scene
from ipack.errors import SceneError
from ipack.model import Status
from ipack.solve import plan
from ipack.solve.api import EXACT_MAX_ITEMS, MAX_ITEMS, check_size
from ipack.solve.greedy import DeadlineExceeded, _orders, _Packer, greedy_search
from ipack.solve.problem import build_problem
from tests.conftest import cubes, independent_check


def _reference(packer: _Packer, order: list[int]):
    """First fit over every extreme point (none dropped) against every placed box."""
    prob, p2 = packer.prob, 2 * packer.pad
    placed: list = []
    eps = {(packer.pad, packer.pad, 0)}
    layout = {}
    packer.span = {}  # the supporting tops' spans of this layout's items (the load-path rule)
    for i in order:
        best = None
        for pt in sorted(eps, key=lambda e: (e[2], e[1], e[0])):
            for k, d in prob.items[i].orients:
                if packer.ok(i, *pt, d, placed):
                    best = (pt, k, d)
                    break
            if best:
                break
        if best is None:
            return None
        (x, y, z), k, d = best
        placed.append((i, x, y, z, *d, prob.items[i].flat_of(k)))
        if z > 0 and packer._span is not None:
            packer.span[i] = packer._span
        layout[i] = (k, (float(x), float(y), float(z)))
        eps.discard((x, y, z))
        g = max(p2, packer.gmax.get(i, 0))
        cands = [(x + d[0] + p2, y, z), (x, y + d[1] + p2, z), (x, y, z + d[2])]
        if g > p2:
            cands += [(x + d[0] + g, y, z), (x, y + d[1] + g, z), (x, y, z + d[2] + g)]
        for e in cands:
            eps.add(e)
            if e[2] > 0:
                eps.add((e[0], e[1], 0))
                for _, xk, yk, zk, dxk, dyk, dzk, _f in placed:
                    if xk <= e[0] < xk + dxk and yk <= e[1] < yk + dyk and zk + dzk < e[2]:
                        eps.add((e[0], e[1], zk + dzk))
    return layout


@pytest.mark.parametrize("seed", range(4))
def test_indexed_first_fit_equals_the_all_pairs_first_fit(seed):
    rng = np.random.default_rng(seed)
    compared = 0
    for _ in range(15):
        sc = random_scene(rng, int(rng.integers(2, 25)))
        try:
            prob = build_problem(sc)
        except SceneError:
            continue
        for box in prob.boxes:
            for order in _orders(prob):
                got = _Packer(prob, box).pack(order)
                assert got == _reference(_Packer(prob, box), order)
                compared += got is not None
    assert compared > 0


def test_deadline_stops_the_heuristic_and_says_so():
    prob = build_problem(cubes(40, 0.05, (1.0, 1.0, 0.2)))
    with pytest.raises(DeadlineExceeded, match="of 40 items placed"):
        _Packer(prob, prob.boxes[0]).pack(list(range(40)), deadline=0.0)
    res = greedy_search(prob, deadline=0.0)
    assert res.solution is None and "ran out of time" in res.stopped
    assert greedy_search(prob).solution is not None


def test_large_scene_goes_past_the_exact_backend_and_is_validated():
    n = min(MAX_ITEMS, 4 * EXACT_MAX_ITEMS)
    sc = cubes(n, 0.05, (1.2, 1.2, 0.3), time_limit=30, threads=1)
    p = plan(sc, "cpsat")
    assert p.status is Status.FEASIBLE and p.validated and p.found_by == "greedy"
    assert "heuristic only" in p.message and independent_check(sc, p) == []


def test_two_thousand_cubes_are_packed_and_validated():
    # the heuristic and the validator alone, past MAX_ITEMS (plan() refuses there: the
    # knowledge constraints are what does not scale); 10,000 take minutes (README, limits)
    from ipack.model import Container, Item, Scene
    from ipack.solve.api import solution_to_plan
    from ipack.solve.base import SolveResult
    from ipack.verify import check

    n = 2_000
    items = [Item(id=f"c{i}", dims=(0.02, 0.02, 0.02), shape="box", stack_base=True) for i in range(n)]
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.2, 0.2, 0.41))])
    prob = build_problem(sc)
    res = greedy_search(prob)
    assert res.solution is not None
    out = check(sc, solution_to_plan(sc, prob, SolveResult(Status.FEASIBLE, res.solution), "greedy"))
    assert out.validated and len(out.placements) == n
    assert max(p.position[2] for p in out.placements) > 0.3  # stacked 16+ layers high, each supported


def test_beyond_the_supported_size_is_one_clear_refusal():
    with pytest.raises(SceneError, match=f"at most {MAX_ITEMS:,} items per scene: the heuristic"):
        check_size(cubes(MAX_ITEMS + 1, 0.01, (1.0, 1.0, 1.0)))
