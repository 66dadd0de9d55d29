"""Packing instructions as a person would say them, and one highlighted image per step.

"Lay the 1 L bottle of water on its side, running left to right, in the back-left corner, on
top of the sliced bread loaf." Frame words: looking into the box from its front (y = 0), left is
x = 0, back is y = W, the floor is z = 0.
"""

from __future__ import annotations

from pathlib import Path

from ipack.model import Item, Placement, Plan, Scene, Shape
from ipack.model.orientation import PERMUTATIONS
from ipack.viz.shapes import solid

NEAR = 0.003  #: m: a side this close to a wall (beyond the padding) touches it


def _the(item: Item | None, item_id: str) -> str:
    name = item.label if item is not None else item_id
    for art in ("a ", "an ", "the "):
        if name.lower().startswith(art):
            name = name[len(art) :]
    return f"the {name}"


def _heading(dx: float, dy: float) -> str:
    """Which way the longer horizontal side runs ('' for a square footprint)."""
    if dx > 1.2 * dy:
        return "left to right"
    if dy > 1.2 * dx:
        return "front to back"
    return ""


def how(p: Placement, item: Item | None) -> tuple[str, str]:
    """(verb phrase with '{}' for the item's name, orientation detail) in words."""
    s = solid(p, item)
    if s.shape is Shape.SPHERE:
        return "put {}", ""
    if s.shape is Shape.CYLINDER:
        if s.axis == 2:
            return "stand {} upright", ""
        return "lay {} on its side", "running left to right" if s.axis == 0 else "running front to back"
    run = _heading(p.dims[0], p.dims[1])
    detail = f"long side {run}" if run else ""
    if item is None:
        return "put {}", detail
    up = PERMUTATIONS[p.orientation][2]
    side = sorted(item.dims)
    if up == 2:  # its own height vertical, as it is sold
        if item.dims[2] == side[2] and side[2] > side[1]:
            return "stand {} upright", detail
        if item.upright:
            return "put {} the right way up", detail
        return ("lay {} flat" if item.dims[2] == side[0] else "put {}"), detail
    if item.dims[up] == side[2] and side[2] > side[1]:
        return "stand {} on its end", detail
    if item.dims[up] == side[0]:
        return "lay {} flat", detail
    return "lay {} on its side", detail


def where(p: Placement, box: tuple[float, float, float], padding: float = 0.0) -> str:
    """Where in the box, in words: a corner, along a wall, or a region of the floor plan."""
    L, W, _ = box
    gap = padding + NEAR
    left, right = p.position[0] <= gap, p.position[0] + p.dims[0] >= L - gap
    front, back = p.position[1] <= gap, p.position[1] + p.dims[1] >= W - gap
    x_word = "left" if left and not right else "right" if right and not left else ""
    y_word = "front" if front and not back else "back" if back and not front else ""
    if left and right and front and back:
        return "filling the floor of the box"
    if x_word and y_word:
        return f"in the {y_word}-{x_word} corner"
    cx, cy = p.center[0] / L, p.center[1] / W
    third_x = "left" if cx < 1 / 3 else "right" if cx > 2 / 3 else ""
    third_y = "front" if cy < 1 / 3 else "back" if cy > 2 / 3 else ""
    if left and right:
        return f"across the whole length, {'at the ' + y_word if y_word else 'in the middle'}"
    if front and back:
        return f"across the whole width, {'on the ' + x_word if x_word else 'in the middle'}"
    if x_word:
        along = f"at the {third_y}" if third_y else "halfway along it"
        return f"against the {x_word} wall, {along}"
    if y_word:
        along = f"on the {third_x}" if third_x else "in the middle"
        return f"against the {y_word} wall, {along}"
    if third_x or third_y:
        return f"towards the {'-'.join(w for w in (third_y, third_x) if w)}"
    return "in the middle of the box"


def on_top_of(p: Placement, plan: Plan, items: dict[str, Item], tol: float = 0.003) -> str:
    """'on the floor', or 'on top of the X and the Y' (the items its bottom rests on)."""
    z = p.position[2]
    if z <= tol:
        return "on the floor"
    below = []
    for q in sorted(plan.placements, key=lambda r: r.order):
        if q.item_id == p.item_id or abs(q.position[2] + q.dims[2] - z) > tol:
            continue
        ox = min(p.position[0] + p.dims[0], q.position[0] + q.dims[0]) - max(p.position[0], q.position[0])
        oy = min(p.position[1] + p.dims[1], q.position[1] + q.dims[1]) - max(p.position[1], q.position[1])
        if ox > tol and oy > tol:
            below.append(_the(items.get(q.item_id), q.item_id))
    if not below:
        return f"{z * 1000:.0f} mm above the floor"
    names = below[0] if len(below) == 1 else ", ".join(below[:-1]) + " and " + below[-1]
    return f"on top of {names}"


def step_text(p: Placement, plan: Plan, scene: Scene | None) -> str:
    """One step as a sentence, without its number."""
    items = {it.id: it for it in scene.items} if scene is not None else {}
    item = items.get(p.item_id)
    verb, detail = how(p, item)
    box = plan.container_dims or (1.0, 1.0, 1.0)
    pad = scene.settings.padding if scene is not None else 0.0
    parts = [verb.format(_the(item, p.item_id)), detail, where(p, box, pad), on_top_of(p, plan, items)]
    text = ", ".join(x for x in parts if x)
    return text[0].upper() + text[1:] + "."


def instructions(plan: Plan, scene: Scene | None = None) -> list[str]:
    """One line per placement step, lowest first: the step in words, then its exact pose (mm
    from the box's inner front-left floor corner)."""
    lines = []
    for p in sorted(plan.placements, key=lambda q: q.order):
        at = ", ".join(f"{v * 1000:.0f}" for v in p.position)
        size = " x ".join(f"{v * 1000:.0f}" for v in p.dims)
        lines.append(
            f"{p.order + 1}. {step_text(p, plan, scene)} (Corner at {at} mm from the front-left "
            f"floor corner; {size} mm as placed.)"
        )
    return lines


def write_steps(plan: Plan, scene: Scene, folder: str | Path) -> list[Path]:
    """One PNG per placement step (the items so far, the new one highlighted) plus steps.md."""
    from ipack.viz.figure import draw_plan

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    ordered = sorted(plan.placements, key=lambda q: q.order)
    lines = instructions(plan, scene)
    files = []
    for k, p in enumerate(ordered):
        part = plan.model_copy(update={"placements": tuple(ordered[: k + 1])})
        title = f"{k + 1}. {step_text(p, plan, scene)}"
        files.append(draw_plan(scene, part, out / f"step_{k + 1:02d}.png", title=title, highlight=p.item_id))
    md = out / "steps.md"
    md.write_text(
        "# Packing steps\n\nFront = the side of the box facing you (y = 0); left = x = 0.\n\n"
        + "\n".join(f"{line}\n\n![step {k + 1}](step_{k + 1:02d}.png)\n" for k, line in enumerate(lines)),
        encoding="utf-8",
    )
    return [*files, md]
