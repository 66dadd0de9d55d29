"""Reference for the indexed validator: the all-pairs validator it replaced (issue 17.6),
kept verbatim but for the shared Report types. Slow (every pair in Python); tests only.

Original docstring: independent plan validator: re-checks a plan from the scene alone.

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

import numpy as np

from ipack.model import Placement, Plan, Scene
from ipack.model.orientation import matrix_from_quat_wxyz, placed_dims
from ipack.typed import GEOM_TOL
from ipack.verify.validator import Report


def _sep(lo_a: float, hi_a: float, lo_b: float, hi_b: float) -> float:
    """Signed gap between two intervals along one axis (negative = they overlap)."""
    return max(lo_b - hi_a, lo_a - hi_b)


def validate(scene: Scene, plan: Plan, tol: float = GEOM_TOL) -> Report:
    """Check ``plan`` against ``scene``; returns every violation found."""
    rep = Report()
    constraints = scene.constraints.merged(plan.constraints)
    kept = set(plan.constraints.all())
    missing = [c for c in scene.constraints.all() if c not in kept]
    for c in missing:
        rep.add("constraint_dropped", (), f"scene constraint missing from plan: {c.describe()}")
    if not plan.status.has_solution:
        if plan.placements:
            rep.add("status", (), f"plan with status '{plan.status.value}' has placements")
        return rep
    if plan.container_id is None:
        rep.add("container", (), "plan has a solution status but no container")
        return rep
    try:
        box = scene.container(plan.container_id)
    except KeyError:
        if plan.container is None or plan.container.id != plan.container_id:
            rep.add("container", (), f"plan uses unknown container '{plan.container_id}'")
            return rep
        box = plan.container  # the plan's own box (a min-box search's): checked like a candidate
    if plan.container_dims is not None and not np.allclose(plan.container_dims, box.dims, atol=tol):
        rep.add("container", (), f"plan's container dims {plan.container_dims} != scene {box.dims}")

    s = scene.settings
    pad = s.padding
    stol = s.grid + tol  # support / stacking tolerance: the solvers' grid resolution
    ids = [it.id for it in scene.items]
    by_id = {}
    for p in plan.placements:
        if p.item_id in by_id:
            rep.add("duplicate", (p.item_id,), f"item '{p.item_id}' is placed twice")
        by_id[p.item_id] = p
    for p in plan.placements:
        if p.item_id not in ids:
            rep.add("unknown_item", (p.item_id,), f"plan places unknown item '{p.item_id}'")
    for i in ids:
        if i not in by_id:
            rep.add("missing", (i,), f"item '{i}' is not placed")
    placed = [i for i in ids if i in by_id]

    L, W, H = box.dims
    for i in placed:
        it, p = scene.item(i), by_id[i]
        if p.container_id != box.id:
            rep.add(
                "container", (i,), f"item '{i}' is in container '{p.container_id}', plan chose '{box.id}'"
            )
        if p.orientation not in scene.allowed_orientations(it):
            rep.add(
                "orientation",
                (i,),
                f"item '{i}' uses orientation {p.orientation}, allowed "
                f"{list(scene.allowed_orientations(it))}",
            )
        expect = placed_dims(it.dims, p.orientation)
        if not np.allclose(p.dims, expect, atol=tol):
            rep.add(
                "dims", (i,), f"item '{i}' placed dims {p.dims} != {expect} for orientation {p.orientation}"
            )
        rot = matrix_from_quat_wxyz(p.quat_wxyz)
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-6):
            rep.add("pose", (i,), f"item '{i}' quaternion is not a unit rotation")
        elif not np.allclose(np.abs(rot) @ np.asarray(it.dims), p.dims, atol=tol):
            rep.add("pose", (i,), f"item '{i}' quaternion does not turn dims {it.dims} into {p.dims}")
        if why := _shape_record(scene, p):
            rep.add("shape", (i,), why)
        centre = np.asarray(p.position) + np.asarray(p.dims) / 2
        if not np.allclose(centre, p.center, atol=tol):
            rep.add("pose", (i,), f"item '{i}' centre {p.center} != position + dims/2")
        x, y, z = p.position
        dx, dy, dz = p.dims
        if (
            x < pad - tol
            or y < pad - tol
            or z < -tol
            or x + dx > L - pad + tol
            or y + dy > W - pad + tol
            or z + dz > H + tol
        ):
            rep.add(
                "containment",
                (i,),
                f"item '{i}' at {p.position} size {p.dims} sticks out of "
                f"container '{box.id}' {box.dims} (padding {pad} m)",
            )

    def seps(a: str, b: str) -> tuple[float, float, float]:
        pa, pb = by_id[a], by_id[b]
        return tuple(  # type: ignore[return-value]
            _sep(pa.position[k], pa.position[k] + pa.dims[k], pb.position[k], pb.position[k] + pb.dims[k])
            for k in range(3)
        )

    for ai, a in enumerate(placed):
        for b in placed[ai + 1 :]:
            sx, sy, sz = seps(a, b)
            if not (sx >= 2 * pad - tol or sy >= 2 * pad - tol or sz >= -tol):
                rep.add(
                    "overlap",
                    (a, b),
                    f"items '{a}' and '{b}' overlap (or are closer than "
                    f"2 x padding = {2 * pad} m side by side)",
                )

    for c in constraints.no_contact:
        if c.a not in by_id or c.b not in by_id:
            continue
        sx, sy, sz = seps(c.a, c.b)
        side = max(c.gap, 2 * pad)
        if not (sx >= side - tol or sy >= side - tol or sz >= c.gap - tol):
            rep.add("no_contact", (c.a, c.b), f"violated {c.describe()}")

    for c in constraints.no_stack_on:
        if c.bottom not in by_id or c.top not in by_id:
            continue
        sx, sy, _ = seps(c.bottom, c.top)
        overlap = sx < -tol and sy < -tol
        if overlap and by_id[c.top].position[2] >= by_id[c.bottom].top - stol:
            rep.add("no_stack_on", (c.bottom, c.top), f"violated {c.describe()}")

    if s.support:
        for i in placed:
            why = _unsupported(scene, by_id, i, placed, stol, tol)
            if why:
                rep.add("support", (i,), why)
        for items, why in _load_path(scene, by_id, placed, stol, tol):
            rep.add("support", items, why)

    masses = [scene.item(i).mass for i in placed]
    if box.max_mass is not None:
        if any(m is None for m in masses):
            rep.add("mass", (), f"container '{box.id}' has max_mass but some item masses are unknown")
        elif sum(masses) > box.max_mass + 1e-9:  # type: ignore[arg-type]
            rep.add(
                "mass",
                (),
                f"total mass {sum(masses):.3f} kg exceeds max_mass "  # type: ignore
                f"{box.max_mass} kg of '{box.id}'",
            )

    orders = sorted(by_id[i].order for i in placed)
    if orders != list(range(len(placed))):
        rep.add("order", (), f"placement orders are not 0..{len(placed) - 1}: {orders}")
    for ai, a in enumerate(placed):
        for b in placed[ai + 1 :]:
            sx, sy, _ = seps(a, b)
            if sx < -tol and sy < -tol:
                lo, hi = (a, b) if by_id[a].position[2] < by_id[b].position[2] else (b, a)
                if by_id[lo].order > by_id[hi].order:
                    rep.add("order", (lo, hi), f"item '{hi}' is placed before '{lo}' below it")
    return rep


def _unsupported(
    scene: Scene, by_id: dict[str, Placement], i: str, placed: list[str], stol: float, tol: float
) -> str:
    """Why item ``i`` does not stand ('' when it does): it rests on the floor, or on flat tops
    (box top, upright cylinder top, good stacking base) at its bottom whose patches under its
    footprint cover ``min_support`` of it and span a rectangle holding its centre."""
    s = scene.settings
    p = by_id[i]
    z = p.position[2]
    if z <= stol:
        return ""
    x0, y0 = p.position[0], p.position[1]
    x1, y1 = x0 + p.dims[0], y0 + p.dims[1]
    patches = []
    for j in placed:
        q = by_id[j]
        if j == i or abs(z - q.top) > stol:
            continue
        px0, py0 = max(x0, q.position[0]), max(y0, q.position[1])
        px1, py1 = min(x1, q.position[0] + q.dims[0]), min(y1, q.position[1] + q.dims[1])
        if px1 - px0 <= tol or py1 - py0 <= tol:
            continue
        if not scene.item(j).flat_top(q.orientation):
            continue
        cx, cy = scene.item(j).top_inset(q.orientation)  # a round top holds a centre inside
        span = (
            max(x0, q.position[0] + cx),
            max(y0, q.position[1] + cy),
            min(x1, q.position[0] + q.dims[0] - cx),
            min(y1, q.position[1] + q.dims[1] - cy),
        )
        patches.append(((px0, py0, px1, py1), span))
    where = f"item '{i}' at z = {z:.4f} m"
    if not patches:
        return f"{where} floats: no flat top (box, upright cylinder, good stacking base) below it"
    area = sum((b[2] - b[0]) * (b[3] - b[1]) for b, _ in patches)
    share = area / (p.dims[0] * p.dims[1])
    if share < s.min_support - tol:
        return f"{where} rests {share:.0%} of its footprint on flat tops (min_support {s.min_support:.0%})"
    cx, cy, mg = p.center[0], p.center[1], s.support_margin - tol
    if not (
        min(b[0] for _, b in patches) + mg <= cx <= max(b[2] for _, b in patches) - mg
        and min(b[1] for _, b in patches) + mg <= cy <= max(b[3] for _, b in patches) - mg
    ):
        return f"{where} tips: the centre of its footprint lies outside the tops that carry it"
    return ""


def _carriers(
    scene: Scene, by_id: dict[str, Placement], i: str, placed: list[str], stol: float, tol: float
) -> list[str]:
    """The items whose flat tops carry ``i`` (off the floor): top at its bottom, a patch."""
    p = by_id[i]
    if p.position[2] <= stol:
        return []
    out = []
    for j in placed:
        q = by_id[j]
        if j == i or abs(p.position[2] - q.top) > stol or not scene.item(j).flat_top(q.orientation):
            continue
        lo_a, lo_b = p.position, q.position
        if all(min(lo_a[a] + p.dims[a], lo_b[a] + q.dims[a]) - max(lo_a[a], lo_b[a]) > tol for a in (0, 1)):
            out.append(j)
    return out


def _load_path(
    scene: Scene, by_id: dict[str, Placement], placed: list[str], stol: float, tol: float
) -> list[tuple[tuple[str, ...], str]]:
    """The load-path rule: where an item stands on tops, whatever rests on it rests over the
    rectangle its own supported patches span (a round top's inscribed rectangle), not over its
    overhang; an item that rolls (round, a lying cylinder) lies wholly over that rectangle."""
    span: dict[str, tuple[float, float, float, float]] = {}
    under: dict[str, list[str]] = {}
    for i in placed:
        p = by_id[i]
        under[i] = _carriers(scene, by_id, i, placed, stol, tol)
        if not under[i]:
            continue
        x0, y0 = p.position[0], p.position[1]
        x1, y1 = x0 + p.dims[0], y0 + p.dims[1]
        rects = []
        for j in under[i]:
            q = by_id[j]
            cx, cy = scene.item(j).top_inset(q.orientation)
            rects.append(
                (
                    max(x0, q.position[0] + cx),
                    max(y0, q.position[1] + cy),
                    min(x1, q.position[0] + q.dims[0] - cx),
                    min(y1, q.position[1] + q.dims[1] - cy),
                )
            )
        x0s, y0s, x1s, y1s = zip(*rects)
        span[i] = (min(x0s), min(y0s), max(x1s), max(y1s))

    def inside(rect: tuple[float, float, float, float], of: tuple[float, float, float, float]) -> bool:
        low = of[0] - tol <= rect[0] and of[1] - tol <= rect[1]
        return low and rect[2] <= of[2] + tol and rect[3] <= of[3] + tol

    out: list[tuple[tuple[str, ...], str]] = []
    for i in placed:
        p = by_id[i]
        foot = (p.position[0], p.position[1], p.position[0] + p.dims[0], p.position[1] + p.dims[1])
        for j in under[i]:
            if j not in span:
                continue
            q = by_id[j]
            patch = (
                max(foot[0], q.position[0]),
                max(foot[1], q.position[1]),
                min(foot[2], q.position[0] + q.dims[0]),
                min(foot[3], q.position[1] + q.dims[1]),
            )
            if not inside(patch, span[j]):
                out.append(
                    ((i, j), f"item '{i}' rests on the overhang of '{j}', beyond the tops that carry '{j}'")
                )
        if i in span and scene.item(i).rolls(p.orientation) and not inside(foot, span[i]):
            out.append(((i,), f"item '{i}' rolls and reaches beyond the tops that carry it"))
    return out


def _shape_record(scene: Scene, p: Placement) -> str:
    """A recorded shape or cylinder axis that contradicts the scene ('' when consistent)."""
    it = scene.item(p.item_id)
    if p.shape is not None and p.shape is not it.resolved_shape:
        return f"item '{it.id}' recorded as {p.shape.value}, the scene makes it {it.resolved_shape.value}"
    if p.shape is not None and p.cylinder_axis != it.placed_axis(p.orientation):
        return (
            f"item '{it.id}' records cylinder axis {p.cylinder_axis}, orientation {p.orientation} "
            f"puts it along {it.placed_axis(p.orientation)}"
        )
    return ""
