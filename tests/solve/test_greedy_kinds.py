"""The heuristic's per-kind memory (issue 17.6: copies of a product skip the points where one
of them was kept off for good, and start where the last one went) packs exactly as plain
first fit over every point, with class constraints and with stacking."""

from __future__ import annotations

import pytest

from ipack.bench.time_limits import scale_scene
from ipack.semantics.generators import KnowledgeGenerator, apply_generator
from ipack.solve.greedy import _orders, _Packer
from ipack.solve.problem import build_problem
from tests.conftest import cubes
from tests.solve.test_greedy_index import _reference


@pytest.mark.parametrize(("n", "seed", "padding"), [(60, 0, 0.0), (90, 1, 0.005), (120, 2, 0.0)])
def test_copies_pack_as_plain_first_fit(n, seed, padding):
    sc = scale_scene(n, seed).with_settings(padding=padding)
    run, _ = apply_generator(sc, KnowledgeGenerator(classes=True))
    prob = build_problem(run)
    packer = _Packer(prob, prob.boxes[0])
    assert len(set(packer.kind)) < n  # copies share a kind
    for order in _orders(prob)[:2]:
        assert packer.pack(order) == _reference(packer, order)


def test_stacked_copies_pack_as_plain_first_fit():
    sc = cubes(120, 0.05, (0.3, 0.3, 0.5))
    prob = build_problem(sc)
    packer = _Packer(prob, prob.boxes[0])
    order = _orders(prob)[0]
    got = packer.pack(order)
    assert got is not None and max(p[1][2] for p in got.values()) > 0  # stacked
    assert got == _reference(packer, order)


def test_stacked_products_with_class_constraints_pack_as_plain_first_fit():
    from ipack.model import Container

    sc = scale_scene(100, 4)
    L, W, H = sc.containers[0].dims
    # 0.75 of the sides: at 0.7 the heuristic finds no layout once round items and lying
    # cans rest only wholly on tops (issue 15's load-path rule)
    sc = sc.with_containers([Container(id="tall", dims=(L * 0.75, W * 0.75, 3 * H))])
    run, _ = apply_generator(sc, KnowledgeGenerator(classes=True))
    prob = build_problem(run)
    packer = _Packer(prob, prob.boxes[0])
    stacked = []
    for order in _orders(prob):
        got = packer.pack(order)
        assert got == _reference(packer, order)
        stacked.append(sum(p[1][2] > 0 for p in got.values()) if got else 0)
    assert max(stacked) >= 10  # some layouts rest many items on others
