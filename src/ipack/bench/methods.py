"""Packing methods the benchmark harness compares, chosen by name.

A method turns a scene (items + one candidate box) into a Plan. Built-ins:

| name | what |
|---|---|
| ``ipack`` | CP-SAT + knowledge-base constraints |
| ``ipack-scip`` | the paper's MILP (SCIP) + knowledge-base constraints |
| ``vanilla`` | CP-SAT without constraints |
| ``greedy`` | ipack's extreme-point heuristic + knowledge-base constraints |
| ``py3dbp`` | Dube & Kanavathy's heuristic via the PyPI package ``py3dbp`` (no constraints) |
| ``paper-milp`` | the paper's MILP exactly as written (SCIP) + knowledge-base constraints |

Spec strings ``<backend>:<constraints>`` (e.g. ``cpsat:scene``, ``scip:none``) name any
combination (``paper-milp:none`` too); ``scene`` keeps the scene's own constraints only.
``register_packer`` plugs in any callable ``(items, box_dims) -> placements | None`` and
measures it with the same harness.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ipack.bench.paper_milp import paper_milp_plan
from ipack.errors import IpackError, MissingDependencyError, PlanInvalidError
from ipack.model import Constraints, Item, Plan, Scene, Status
from ipack.model.orientation import ALL_ORIENTATIONS, placed_dims
from ipack.pipeline import derive
from ipack.solve import plan as solve_plan
from ipack.solve.api import ordered_placements
from ipack.verify import check

#: An external packer: items and inner box dims (m) -> [(item_id, min corner (m), placed dims
#: (m))] for every item, or None when it cannot pack them all.
Packer = Callable[
    [Sequence[Item], tuple[float, float, float]],
    list[tuple[str, tuple[float, float, float], tuple[float, float, float]]] | None,
]


@dataclass(frozen=True)
class Method:
    """How one method prepares a scene and checks one box."""

    name: str
    backend: str  # ipack solver name, or "external"
    constraints: str  # "knowledge", "none", "scene"
    packer: Packer | None = None
    #: a planner of its own (scene with one container -> validated Plan), e.g. the paper's MILP
    planner: Callable[[Scene], Plan] | None = None

    @property
    def external(self) -> bool:
        """True when the method plans by itself (packer or planner), not an ipack backend."""
        return self.packer is not None or self.planner is not None

    @property
    def generator(self) -> str | None:
        """The constraint generator ``ipack.minbox`` runs for this method (None: none)."""
        return None if self.constraints in ("none", "scene") else self.constraints

    def base(self, scene: Scene) -> Scene:
        """The scene before generation: without its own constraints for ``none``."""
        return scene.with_constraints(Constraints()) if self.constraints == "none" else scene

    def prepare(self, scene: Scene) -> Scene:
        """The scene this method solves (constraints added or removed)."""
        return derive(self.base(scene), self.generator)[0]

    def check(self, scene: Scene) -> Plan:
        """Plan ``scene`` (one container). External packers are validated, never trusted."""
        if self.planner is not None:
            return self.planner(scene)
        if self.packer is None:
            return solve_plan(scene, self.backend, explain=False)
        return external_plan(scene, self.name, self.packer)


_PACKERS: dict[str, Packer] = {}


def register_packer(name: str, packer: Packer) -> None:
    """Make an external packer available to the harness as method ``name``."""
    if name in BUILTIN or ":" in name:
        raise IpackError(f"method name '{name}' is taken or contains ':'")
    _PACKERS[name] = packer


def get_method(spec: str) -> Method:
    """A method by name or ``<backend>:<constraints>`` spec."""
    if spec in BUILTIN:
        return BUILTIN[spec]
    if spec in _PACKERS:
        return Method(spec, "external", "none", _PACKERS[spec])
    if spec == "py3dbp":
        return Method("py3dbp", "external", "none", py3dbp_packer)
    if ":" in spec:
        backend, cons = spec.split(":", 1)
        if backend == "paper-milp":
            return Method(spec, "external", cons, planner=paper_milp_plan)
        return Method(spec, backend, cons)
    raise IpackError(
        f"unknown method '{spec}'; built-ins: {sorted([*BUILTIN, 'py3dbp'])}, "
        "registered packers, or '<backend>:<constraints>'"
    )


BUILTIN = {
    "ipack": Method("ipack", "cpsat", "knowledge"),
    "ipack-scip": Method("ipack-scip", "scip", "knowledge"),
    "vanilla": Method("vanilla", "cpsat", "none"),
    "greedy": Method("greedy", "greedy", "knowledge"),
    "paper-milp": Method("paper-milp", "external", "knowledge", planner=paper_milp_plan),
}


def _orientation(item: Item, dims: tuple[float, ...]) -> int:
    """The orientation index that gives ``item`` the placed ``dims`` (0 if none does)."""
    return next((k for k in ALL_ORIENTATIONS if np.allclose(placed_dims(item.dims, k), dims, atol=1e-6)), 0)


def external_plan(scene: Scene, name: str, packer: Packer) -> Plan:
    """Run an external packer on the scene's single container and validate its placements;
    a plan that fails the validator comes back as ``unknown`` (no packing) with the reasons."""
    box = scene.containers[0]
    t0 = time.perf_counter()
    rows = packer(scene.items, box.dims)
    took = time.perf_counter() - t0
    if rows is None:
        return Plan(
            status=Status.UNKNOWN, solver=name, message="packer left items out", constraints=scene.constraints
        )
    placements = ordered_placements(
        scene, box.id, [(iid, pos, dims, _orientation(scene.item(iid), dims)) for iid, pos, dims in rows]
    )
    plan = Plan(
        status=Status.FEASIBLE,
        solver=name,
        container_id=box.id,
        container_dims=box.dims,
        placements=placements,
        constraints=scene.constraints,
    )
    plan.timings.solve_s = plan.timings.total_s = took
    try:
        return check(scene, plan)
    except PlanInvalidError as e:
        # an invalid packing (floating, overlapping, outside) does not show that the box is
        # big enough: the search treats the box as not packed, like any other method's failure
        return Plan(
            status=Status.UNKNOWN,
            solver=name,
            constraints=scene.constraints,
            message=f"packer's plan failed validation: {e}",
        )


def py3dbp_packer(
    items: Sequence[Item], dims: tuple[float, float, float]
) -> list[tuple[str, tuple[float, float, float], tuple[float, float, float]]] | None:
    """Dube & Kanavathy's heuristic as implemented by the PyPI package ``py3dbp``.

    py3dbp's (width, height, depth) axes map to (x, y, z); it fills x, then y, then z, and
    knows no gravity, so its plans may leave items unsupported (the validator says so)."""
    try:
        from py3dbp import Bin
        from py3dbp import Item as _Item
        from py3dbp import Packer as _Packer
    except ImportError:
        raise MissingDependencyError("py3dbp", "bench", "the py3dbp baseline") from None
    p = _Packer()
    p.add_bin(_Bin := Bin("box", dims[0], dims[1], dims[2], 1e9))
    for it in items:
        p.add_item(_Item(it.id, *it.dims, it.mass or 0.5))
    p.pack(bigger_first=True, distribute_items=False, number_of_decimals=6)
    if _Bin.unfitted_items or len(_Bin.items) != len(items):
        return None
    return [
        (
            i.name,
            tuple(float(v) for v in i.position),  # type: ignore[misc]
            tuple(float(v) for v in i.get_dimension()),
        )
        for i in _Bin.items
    ]
