"""Interactive, self-contained HTML viewer of a plan (plotly; plotly.js is embedded, so the
file opens with no network), and step-by-step images for printed packing instructions."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from ipack.errors import MissingDependencyError
from ipack.model import Item, Placement, Plan, Scene
from ipack.viz.instructions import instructions, write_steps
from ipack.viz.shapes import BOX_EDGES, PALETTE, colour, item_mesh, outline

__all__ = [
    "PALETTE",
    "VIEW_DIV",
    "constraint_notes",
    "instructions",
    "plan_figure",
    "write_steps",
    "write_view",
]

VIEW_DIV = "ipack-view"
#: room below the 3D scene for the step slider (px), so it never covers the axes
SLIDER_MARGIN = 140
#: looking from the front-right and above, as the PNG (matplotlib's azimuth -60, elevation 30),
#: far enough that the whole box stays inside the scene
CAMERA_EYE = {"x": 1.05, "y": -1.8, "z": 1.2}


def constraint_notes(plan: Plan, item_id: str) -> list[str]:
    """Human lines for every constraint of the plan that names ``item_id``."""
    out = []
    for c in plan.constraints.no_stack_on:
        if item_id in (c.bottom, c.top):
            why = f": {c.reason}" if c.reason else ""
            out.append(f"'{c.top}' must not rest on '{c.bottom}'{why}")
    for k in plan.constraints.no_contact:
        if item_id in (k.a, k.b):
            why = f": {k.reason}" if k.reason else ""
            out.append(f"'{k.a}' and '{k.b}' must not touch{why}")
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
    L, W, H = (v * 1000 for v in plan.container_dims)
    traces: list[Any] = [_container_trace(plan, (L, W, H))]
    ordered = sorted(plan.placements, key=lambda q: q.order)
    owner: list[int] = [-1]
    for p in ordered:
        traces += _item_traces(go, plan, p, items.get(p.item_id))
        owner += [p.order] * 3
    fig = go.Figure(traces)
    title = (
        f"{plan.scene_name or 'plan'} in {plan.container_id}: "
        f"{L:.0f} x {W:.0f} x {H:.0f} mm, {len(ordered)} items, "
        f"{plan.status.value}{', validated' if plan.validated else ''}"
    )
    fig.update_layout(
        title=title,
        scene={
            "aspectmode": "data",
            "camera": {"eye": CAMERA_EYE},
            "xaxis_title": "x [mm]",
            "yaxis_title": "y [mm]",
            "zaxis_title": "z [mm]",
        },
        sliders=[
            {
                "active": len(ordered),
                "steps": _steps(ordered, owner),
                "currentvalue": {"prefix": "placed items: "},
                "x": 0.05,
                "len": 0.9,
                "y": 0,
                "yanchor": "top",
                "pad": {"t": 10, "b": 10},
            }
        ],
        margin={"l": 0, "r": 0, "t": 50, "b": SLIDER_MARGIN},
        legend={"itemsizing": "constant"},
    )
    return fig


def _item_traces(go: Any, plan: Plan, p: Placement, item: Item | None) -> list[Any]:
    """One placed item's three traces: its mesh, its outline and its label."""
    label = item.label if item is not None else p.item_id
    text = _hover(item, p, plan)
    verts, tris = item_mesh(p, item)
    xs, ys, zs = (list(c) for c in zip(*verts))
    i, j, k = (list(c) for c in zip(*tris))
    mesh = go.Mesh3d(
        x=xs,
        y=ys,
        z=zs,
        i=i,
        j=j,
        k=k,
        color=colour(p.order),
        opacity=0.8,
        flatshading=True,
        name=f"{p.order + 1}. {label}",
        hovertext=text,
        hoverinfo="text",
        showlegend=True,
        meta={"item_id": p.item_id},
    )
    ex: list[float | None] = []
    ey: list[float | None] = []
    ez: list[float | None] = []
    for line in outline(p, item):
        for x, y, z in line:
            ex.append(x)
            ey.append(y)
            ez.append(z)
        ex.append(None)
        ey.append(None)
        ez.append(None)
    edges = go.Scatter3d(
        x=ex, y=ey, z=ez, mode="lines", showlegend=False, line={"color": "#222", "width": 2}, hoverinfo="skip"
    )
    tag = go.Scatter3d(
        x=[p.center[0] * 1000],
        y=[p.center[1] * 1000],
        z=[(p.position[2] + p.dims[2]) * 1000],
        mode="text",
        text=[f"{p.order + 1}. {label}"],
        showlegend=False,
        hovertext=[text],
        hoverinfo="text",
    )
    return [mesh, edges, tag]


def _steps(ordered: list[Placement], owner: list[int]) -> list[dict[str, Any]]:
    """Slider steps: step n shows the container and the first n items placed."""
    steps = []
    for n in range(len(ordered) + 1):
        vis = [o < n for o in owner]
        vis[0] = True
        nxt = f": {ordered[n - 1].item_id}" if n else ""
        steps.append({"method": "restyle", "args": [{"visible": vis}], "label": f"{n}{nxt}"})
    return steps


def _container_trace(plan: Plan, dims: tuple[float, float, float]) -> Any:
    """The container's wireframe (mm)."""
    import plotly.graph_objects as go

    L, W, H = dims
    c = [(x, y, z) for z in (0, H) for y in (0, W) for x in (0, L)]
    xs: list[float | None] = []
    ys: list[float | None] = []
    zs: list[float | None] = []
    for a, b in BOX_EDGES:
        xs += [c[a][0], c[b][0], None]
        ys += [c[a][1], c[b][1], None]
        zs += [c[a][2], c[b][2], None]
    return go.Scatter3d(
        x=xs,
        y=ys,
        z=zs,
        mode="lines",
        name=f"container {plan.container_id}",
        line={"color": "#333", "width": 4},
        hoverinfo="skip",
    )


def write_view(plan: Plan, path: str | Path, scene: Scene | None = None) -> Path:
    """Write the self-contained interactive HTML viewer of ``plan``."""
    fig = plan_figure(plan, scene)
    out = Path(path)
    fig.write_html(out, include_plotlyjs=True, full_html=True, div_id=VIEW_DIV, config={"displaylogo": False})
    return out
