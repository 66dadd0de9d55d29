"""Interactive, self-contained HTML viewer of a plan (plotly; plotly.js is embedded, so the
file opens with no network), and step-by-step images for printed packing instructions."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from ipack.errors import MissingDependencyError
from ipack.model import Item, Plan, Scene

PALETTE = [
    "#4e79a7",
    "#f28e2b",
    "#e15759",
    "#76b7b2",
    "#59a14f",
    "#edc948",
    "#b07aa1",
    "#ff9da7",
    "#9c755f",
    "#bab0ac",
    "#1f77b4",
    "#2ca02c",
    "#d62728",
    "#9467bd",
]
VIEW_DIV = "ipack-view"


def _box_mesh(pos: tuple[float, ...], dims: tuple[float, ...]) -> dict[str, list[float]]:
    x, y, z = pos
    dx, dy, dz = dims
    xs = [x, x + dx, x + dx, x, x, x + dx, x + dx, x]
    ys = [y, y, y + dy, y + dy, y, y, y + dy, y + dy]
    zs = [z, z, z, z, z + dz, z + dz, z + dz, z + dz]
    i = [0, 0, 4, 4, 0, 0, 1, 1, 3, 3, 0, 0]
    j = [1, 2, 5, 6, 1, 5, 2, 6, 2, 6, 3, 7]
    k = [2, 3, 6, 7, 5, 4, 6, 5, 6, 7, 7, 4]
    return {"x": xs, "y": ys, "z": zs, "i": i, "j": j, "k": k}


def _edges(pos: tuple[float, ...], dims: tuple[float, ...]) -> tuple[list, list, list]:
    x, y, z = pos
    dx, dy, dz = dims
    c = [
        (x, y, z),
        (x + dx, y, z),
        (x + dx, y + dy, z),
        (x, y + dy, z),
        (x, y, z + dz),
        (x + dx, y, z + dz),
        (x + dx, y + dy, z + dz),
        (x, y + dy, z + dz),
    ]
    segs = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
    xs: list = []
    ys: list = []
    zs: list = []
    for a, b in segs:
        xs += [c[a][0], c[b][0], None]
        ys += [c[a][1], c[b][1], None]
        zs += [c[a][2], c[b][2], None]
    return xs, ys, zs


def constraint_notes(plan: Plan, item_id: str) -> list[str]:
    """Human lines for every constraint of the plan that names ``item_id``."""
    out = []
    for c in plan.constraints.no_stack_on:
        if item_id in (c.bottom, c.top):
            why = f": {c.reason}" if c.reason else ""
            out.append(f"'{c.top}' must not rest on '{c.bottom}'{why}")
    for c in plan.constraints.no_contact:
        if item_id in (c.a, c.b):
            why = f": {c.reason}" if c.reason else ""
            out.append(f"'{c.a}' and '{c.b}' must not touch{why}")
    return out


def _hover(item: Item | None, p: Any, plan: Plan) -> str:
    mm = lambda v: f"{v * 1000:.0f}"
    name = item.label if item is not None else p.item_id
    lines = [
        f"<b>{p.order + 1}. {html.escape(name)}</b> (id {html.escape(p.item_id)})",
        f"placed size: {' x '.join(mm(v) for v in p.dims)} mm",
        f"position (min corner): ({', '.join(mm(v) for v in p.position)}) mm",
    ]
    if item is not None and item.mass is not None:
        lines.append(f"mass: {item.mass:.3f} kg")
    notes = constraint_notes(plan, p.item_id)
    if notes:
        lines += ["constraints:", *(html.escape(n) for n in notes)]
    return "<br>".join(lines)


def plan_figure(plan: Plan, scene: Scene | None = None) -> Any:
    """A plotly Figure: container wireframe, one labelled mesh per item, a step slider."""
    try:
        import plotly.graph_objects as go
    except ImportError:
        raise MissingDependencyError("plotly", "view", "the HTML viewer") from None
    if plan.container_dims is None:
        raise ValueError("plan has no container to show")
    items = {it.id: it for it in scene.items} if scene is not None else {}
    L, W, H = plan.container_dims
    traces: list[Any] = []
    cx, cy, cz = _edges((0.0, 0.0, 0.0), (L, W, H))
    traces.append(
        go.Scatter3d(
            x=cx,
            y=cy,
            z=cz,
            mode="lines",
            name=f"container {plan.container_id}",
            line={"color": "#333", "width": 4},
            hoverinfo="skip",
        )
    )
    ordered = sorted(plan.placements, key=lambda q: q.order)
    owner: list[int] = [-1]
    for p in ordered:
        colour = PALETTE[p.order % len(PALETTE)]
        label = items[p.item_id].label if p.item_id in items else p.item_id
        text = _hover(items.get(p.item_id), p, plan)
        traces.append(
            go.Mesh3d(
                **_box_mesh(p.position, p.dims),
                color=colour,
                opacity=0.8,
                flatshading=True,
                name=f"{p.order + 1}. {label}",
                hovertext=text,
                hoverinfo="text",
                showlegend=True,
                meta={"item_id": p.item_id},
            )
        )
        ex, ey, ez = _edges(p.position, p.dims)
        traces.append(
            go.Scatter3d(
                x=ex,
                y=ey,
                z=ez,
                mode="lines",
                showlegend=False,
                line={"color": "#222", "width": 2},
                hoverinfo="skip",
            )
        )
        traces.append(
            go.Scatter3d(
                x=[p.center[0]],
                y=[p.center[1]],
                z=[p.position[2] + p.dims[2]],
                mode="text",
                text=[f"{p.order + 1}. {label}"],
                showlegend=False,
                hovertext=[text],
                hoverinfo="text",
            )
        )
        owner += [p.order] * 3
    steps = []
    for k in range(len(ordered) + 1):
        vis = [o < k for o in owner]
        vis[0] = True
        nxt = f": {ordered[k - 1].item_id}" if k else ""
        steps.append({"method": "restyle", "args": [{"visible": vis}], "label": f"{k}{nxt}"})
    fig = go.Figure(traces)
    title = (
        f"{plan.scene_name or 'plan'} in {plan.container_id}: "
        f"{L * 1000:.0f} x {W * 1000:.0f} x {H * 1000:.0f} mm, {len(ordered)} items, "
        f"{plan.status.value}{', validated' if plan.validated else ''}"
    )
    fig.update_layout(
        title=title,
        scene={"aspectmode": "data", "xaxis_title": "x [m]", "yaxis_title": "y [m]", "zaxis_title": "z [m]"},
        sliders=[
            {
                "active": len(ordered),
                "steps": steps,
                "currentvalue": {"prefix": "placed items: "},
                "pad": {"t": 30},
            }
        ],
        margin={"l": 0, "r": 0, "t": 50, "b": 0},
        legend={"itemsizing": "constant"},
    )
    return fig


def write_view(plan: Plan, path: str | Path, scene: Scene | None = None) -> Path:
    """Write the self-contained interactive HTML viewer of ``plan``."""
    fig = plan_figure(plan, scene)
    out = Path(path)
    fig.write_html(out, include_plotlyjs=True, full_html=True, div_id=VIEW_DIV, config={"displaylogo": False})
    return out


def instructions(plan: Plan, scene: Scene | None = None) -> list[str]:
    """One line per placement step, lowest first (container frame, mm)."""
    items = {it.id: it for it in scene.items} if scene is not None else {}
    lines = []
    for p in sorted(plan.placements, key=lambda q: q.order):
        label = items[p.item_id].label if p.item_id in items else p.item_id
        size = " x ".join(f"{v * 1000:.0f}" for v in p.dims)
        at = ", ".join(f"{v * 1000:.0f}" for v in p.position)
        lines.append(
            f"{p.order + 1}. Place {label} ({size} mm as placed) with its corner at "
            f"({at}) mm from the box's inner front-left floor corner."
        )
    return lines


def write_steps(plan: Plan, scene: Scene, folder: str | Path) -> list[Path]:
    """One PNG per placement step (items so far, the new one named) plus steps.md."""
    from ipack.viz.figure import draw_plan

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    ordered = sorted(plan.placements, key=lambda q: q.order)
    lines = instructions(plan, scene)
    files = []
    for k in range(len(ordered)):
        part = plan.model_copy(update={"placements": tuple(ordered[: k + 1])})
        files.append(draw_plan(scene, part, out / f"step_{k + 1:02d}.png", title=lines[k][:90]))
    md = out / "steps.md"
    md.write_text(
        "# Packing steps\n\n"
        + "\n".join(f"{line}\n\n![step {k + 1}](step_{k + 1:02d}.png)\n" for k, line in enumerate(lines)),
        encoding="utf-8",
    )
    return [*files, md]
