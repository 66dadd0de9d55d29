"""Independent plan validator: re-checks a plan from the scene alone, in floating point.

It shares no code with the solvers. Geometry follows the scene's documented semantics:
- items keep ``padding`` from the walls and ``2 * padding`` from each other side by side;
  stacked items may touch;
- ``no_contact`` pairs keep ``max(gap, 2 * padding)`` apart side by side or ``gap`` stacked;
- ``no_stack_on(bottom, top)``: where footprints overlap, ``top`` is not above ``bottom``;
- support: an item's bottom lies on the floor or on flat tops (a box's top, an upright
  cylinder's top, of a good stacking base: ``Item.flat_top``) of one or more items, to within
  ``grid`` (the solvers' resolution); the patches they share with its footprint cover at least
  ``min_support`` of it and span a rectangle holding its centre (``support_margin`` inside).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from ipack.errors import PlanInvalidError
from ipack.model import Constraints, Container, Item, Placement, Plan, Scene
from ipack.typed import GEOM_TOL
from ipack.verify.items import check_items
from ipack.verify.load_path import load_path_violations
from ipack.verify.pairs import ClassRules, near_pairs, separations, sorted_pairs, support_of, support_patches


class ViolationKind(StrEnum):
    """Which rule a plan breaks (compares equal to its name as a string)."""

    CONSTRAINT_DROPPED = "constraint_dropped"
    STATUS = "status"
    CONTAINER = "container"
    DUPLICATE = "duplicate"
    UNKNOWN_ITEM = "unknown_item"
    MISSING = "missing"
    ORIENTATION = "orientation"
    DIMS = "dims"
    POSE = "pose"
    SHAPE = "shape"
    CONTAINMENT = "containment"
    OVERLAP = "overlap"
    NO_CONTACT = "no_contact"
    NO_STACK_ON = "no_stack_on"
    SUPPORT = "support"
    MASS = "mass"
    ORDER = "order"


@dataclass(frozen=True)
class Violation:
    """One broken rule: which kind, which items, and a readable message."""

    kind: ViolationKind
    items: tuple[str, ...]
    message: str


@dataclass
class Report:
    """Validator result: ``ok`` is True when there are no violations."""

    violations: list[Violation] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.violations

    def add(self, kind: ViolationKind | str, items: tuple[str, ...], message: str) -> None:
        self.violations.append(Violation(ViolationKind(kind), items, message))

    def summary(self, limit: int = 5) -> str:
        """The first few violation messages on one line."""
        if self.ok:
            return "valid"
        head = "; ".join(v.message for v in self.violations[:limit])
        more = len(self.violations) - limit
        return head + (f"; ... and {more} more" if more > 0 else "")


def validate(scene: Scene, plan: Plan, tol: float = GEOM_TOL) -> Report:
    """Check ``plan`` against ``scene``; returns every violation found."""
    rep = Report()
    _check_constraints_kept(scene, plan, rep)
    box = _container(scene, plan, rep, tol)
    if box is None:
        return rep
    by_id = _placements(scene, plan, rep)
    items = [it for it in scene.items if it.id in by_id]
    pls = [by_id[it.id] for it in items]
    check_items(scene, box, items, pls, tol, rep.add)
    wrong_order = _check_pairs(scene, plan, items, pls, rep, tol) if pls else []
    _check_mass(box, items, rep)
    orders = sorted(p.order for p in pls)
    if orders != list(range(len(pls))):
        rep.add("order", (), f"placement orders are not 0..{len(pls) - 1}: {orders}")
    for lo, hi in wrong_order:
        rep.add("order", (lo, hi), f"item '{hi}' is placed before '{lo}' below it")
    return rep


def _check_constraints_kept(scene: Scene, plan: Plan, rep: Report) -> None:
    kept = set(plan.constraints.all())
    for c in scene.constraints.all():
        if c not in kept:
            rep.add("constraint_dropped", (), f"scene constraint missing from plan: {c.describe()}")
    classes = plan.constraints.members()
    for cls in scene.constraints.classes:
        if classes.get(cls.id) != cls.items:
            rep.add("constraint_dropped", (), f"scene class '{cls.id}' missing from plan or changed")


def _container(scene: Scene, plan: Plan, rep: Report, tol: float) -> Container | None:
    """The plan's container, or None when there is nothing (more) to check."""
    if not plan.status.has_solution:
        if plan.placements:
            rep.add("status", (), f"plan with status '{plan.status.value}' has placements")
        return None
    if plan.container_id is None:
        rep.add("container", (), "plan has a solution status but no container")
        return None
    try:
        box = scene.container(plan.container_id)
    except KeyError:
        if plan.container is None or plan.container.id != plan.container_id:
            rep.add("container", (), f"plan uses unknown container '{plan.container_id}'")
            return None
        box = plan.container  # the plan's own box (a min-box search's): checked like a candidate
    if plan.container_dims is not None and not np.allclose(plan.container_dims, box.dims, atol=tol):
        rep.add("container", (), f"plan's container dims {plan.container_dims} != scene {box.dims}")
    return box


def _placements(scene: Scene, plan: Plan, rep: Report) -> dict[str, Placement]:
    """Placements by item id (the last of duplicates), reporting duplicates, unknown and
    missing items."""
    ids = {it.id for it in scene.items}
    by_id: dict[str, Placement] = {}
    for p in plan.placements:
        if p.item_id in by_id:
            rep.add("duplicate", (p.item_id,), f"item '{p.item_id}' is placed twice")
        by_id[p.item_id] = p
    for p in plan.placements:
        if p.item_id not in ids:
            rep.add("unknown_item", (p.item_id,), f"plan places unknown item '{p.item_id}'")
    for it in scene.items:
        if it.id not in by_id:
            rep.add("missing", (it.id,), f"item '{it.id}' is not placed")
    return by_id


def _check_pairs(
    scene: Scene, plan: Plan, items: list[Item], pls: list[Placement], rep: Report, tol: float
) -> list[tuple[str, str]]:
    """Overlap and padding, the constraint rules and support; returns the (lower, upper) pairs
    placed in the wrong order (the upper one first)."""
    s = scene.settings
    pad, stol = s.padding, s.grid + tol  # support / stacking tolerance: the solvers' grid
    ids = [it.id for it in items]
    lo = np.array([p.position for p in pls], dtype=float)
    dims = np.array([p.dims for p in pls], dtype=float)
    hi = lo + dims
    overlaps: list[tuple[np.ndarray, np.ndarray]] = []
    wrong_order: list[tuple[np.ndarray, np.ndarray]] = []
    supports: list[tuple[np.ndarray, np.ndarray]] = []
    flat = np.array([it.flat_top(p.orientation) for it, p in zip(items, pls)], dtype=bool)
    order = np.array([p.order for p in pls])
    classes = ClassRules(_all_constraints(scene, plan), ids, pad, stol, tol)
    for a, b in near_pairs(lo, hi, max(2 * max(pad, 0.0), classes.reach) + tol):
        classes.check(lo, hi, a, b)
        sx, sy, sz = separations(lo, hi, a, b).T
        bad = ~((sx >= 2 * pad - tol) | (sy >= 2 * pad - tol) | (sz >= -tol))
        overlaps.append((a[bad], b[bad]))
        stacked = (sx < -tol) & (sy < -tol)
        low_a = lo[a, 2] < lo[b, 2]
        lo_i, hi_i = np.where(low_a, a, b)[stacked], np.where(low_a, b, a)[stacked]
        late = order[lo_i] > order[hi_i]
        wrong_order.append((lo_i[late], hi_i[late]))
        if s.support:
            supports.append(support_of(lo, hi, flat, a, b, stol, tol))
    for ia, ib in sorted_pairs(*_cat(overlaps)):
        rep.add(
            "overlap",
            (ids[ia], ids[ib]),
            f"items '{ids[ia]}' and '{ids[ib]}' overlap (or are closer than "
            f"2 x padding = {2 * pad} m side by side)",
        )
    _check_constraint_rules(scene, plan, ids, lo, hi, rep, tol)
    classes.report(ids, rep.add)
    if s.support:
        centre = np.array([p.center[:2] for p in pls], dtype=float)
        inset = np.array([it.top_inset(p.orientation) for it, p in zip(items, pls)], dtype=float)
        rolls = np.array([it.rolls(p.orientation) for it, p in zip(items, pls)], dtype=bool)
        geo = (lo, hi, dims[:, 0] * dims[:, 1], centre, inset, rolls)
        _check_support(scene, ids, geo, _cat(supports), rep, tol)
    return [(ids[ia], ids[ib]) for ia, ib in sorted_pairs(*_cat(wrong_order))]


def _cat(chunks: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    if not chunks:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    return np.concatenate([c[0] for c in chunks]), np.concatenate([c[1] for c in chunks])


def _all_constraints(scene: Scene, plan: Plan) -> Constraints:
    """The scene's constraints and the plan's; the scene's alone where the plan redefines a
    class (reported as a dropped constraint)."""
    try:
        return scene.constraints.merged(plan.constraints)
    except ValueError:
        return scene.constraints


def _check_constraint_rules(
    scene: Scene, plan: Plan, ids: list[str], lo: np.ndarray, hi: np.ndarray, rep: Report, tol: float
) -> None:
    """``no_contact`` and ``no_stack_on`` of scene and plan, each constraint once."""
    constraints = _all_constraints(scene, plan)
    pad, stol = scene.settings.padding, scene.settings.grid + tol
    idx = {i: n for n, i in enumerate(ids)}
    nc = [c for c in constraints.no_contact if c.a in idx and c.b in idx]
    if nc:
        a = np.array([idx[c.a] for c in nc])
        b = np.array([idx[c.b] for c in nc])
        gap = np.array([c.gap for c in nc], dtype=float)
        sx, sy, sz = separations(lo, hi, a, b).T
        side = np.maximum(gap, 2 * pad)
        bad = ~((sx >= side - tol) | (sy >= side - tol) | (sz >= gap - tol))
        for k in np.flatnonzero(bad).tolist():
            rep.add("no_contact", (nc[k].a, nc[k].b), f"violated {nc[k].describe()}")
    ns = [c for c in constraints.no_stack_on if c.bottom in idx and c.top in idx]
    if ns:
        b = np.array([idx[c.bottom] for c in ns])
        t = np.array([idx[c.top] for c in ns])
        sx, sy, _ = separations(lo, hi, b, t).T
        bad = (sx < -tol) & (sy < -tol) & (lo[t, 2] >= hi[b, 2] - stol)
        for k in np.flatnonzero(bad).tolist():
            rep.add("no_stack_on", (ns[k].bottom, ns[k].top), f"violated {ns[k].describe()}")


def _check_support(
    scene: Scene,
    ids: list[str],
    geo: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    pairs: tuple[np.ndarray, np.ndarray],
    rep: Report,
    tol: float,
) -> None:
    """Every item off the floor stands on flat tops at its bottom whose patches under its
    footprint cover ``min_support`` of it and span a rectangle holding its centre
    (``support_margin`` inside; a round top holds it only over its inscribed rectangle).
    ``geo``: per item, lower and upper corners, footprint area, footprint centre, top inset,
    whether it rolls. Then the load-path rule (``ipack.verify.load_path``)."""
    s = scene.settings
    stol = s.grid + tol
    lo, hi, foot, centre, inset, rolls = geo
    count, area, span = support_patches(lo, hi, *pairs, inset=inset)
    mg = s.support_margin - tol
    for n in np.flatnonzero(lo[:, 2] > stol).tolist():
        where = f"item '{ids[n]}' at z = {lo[n, 2]:.4f} m"
        if not count[n]:
            why = f"{where} floats: no flat top (box, upright cylinder, good stacking base) below it"
        elif (share := area[n] / foot[n]) < s.min_support - tol:
            why = f"{where} rests {share:.0%} of its footprint on flat tops (min_support {s.min_support:.0%})"
        elif not (
            span[n, 0] + mg <= centre[n, 0] <= span[n, 2] - mg
            and span[n, 1] + mg <= centre[n, 1] <= span[n, 3] - mg
        ):
            why = f"{where} tips: the centre of its footprint lies outside the tops that carry it"
        else:
            continue
        rep.add("support", (ids[n],), why)
    carried = (lo[:, 2] > stol) & (count > 0)
    for items, why in load_path_violations(ids, lo, hi, pairs, span, carried, rolls, tol):
        rep.add("support", items, why)


def _check_mass(box: Container, items: list[Item], rep: Report) -> None:
    masses = [it.mass for it in items]
    if box.max_mass is None:
        return
    if any(m is None for m in masses):
        rep.add("mass", (), f"container '{box.id}' has max_mass but some item masses are unknown")
    elif (total := sum(m for m in masses if m is not None)) > box.max_mass + 1e-9:
        rep.add("mass", (), f"total mass {total:.3f} kg exceeds max_mass {box.max_mass} kg of '{box.id}'")


def check(scene: Scene, plan: Plan) -> Plan:
    """Validate and return the plan marked ``validated``; raise PlanInvalidError otherwise."""
    rep = validate(scene, plan)
    if not rep.ok:
        raise PlanInvalidError(f"plan from '{plan.solver}' is invalid: {rep.summary()}", rep.violations)
    return plan.model_copy(update={"validated": True})
