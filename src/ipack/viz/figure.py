"""Static figure of a packed box (matplotlib, millimetres): items as their solids (boxes,
cylinders, ellipsoids) in the viewer's colours, labelled, optionally one item highlighted."""

from __future__ import annotations

import textwrap
from pathlib import Path

from ipack.model import Plan, Scene
from ipack.viz.shapes import BOX_EDGES, HIGHLIGHT, box_mesh, colour, item_mesh, outline


def draw_plan(
    scene: Scene,
    plan: Plan,
    path: str | Path,
    title: str | None = None,
    highlight: str | None = None,
) -> Path:
    """Write a PNG of ``plan`` (axes in mm): the container as a wireframe, each item as its
    solid in the HTML viewer's colour. ``highlight``: the id of an item drawn opaque with a
    thick red outline while the others fade (the step images of packing instructions)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if plan.container_dims is None:
        raise ValueError("plan has no container to draw")
    L, W, H = (v * 1000 for v in plan.container_dims)
    items = {it.id: it for it in scene.items}
    fig = plt.figure(figsize=(8, 6.5), dpi=120)
    ax = fig.add_subplot(projection="3d")
    for p in sorted(plan.placements, key=lambda q: q.order):
        item = items.get(p.item_id)
        new = highlight == p.item_id
        faded = highlight is not None and not new
        verts, tris = item_mesh(p, item)
        ax.add_collection3d(
            Poly3DCollection(
                [[verts[a], verts[b], verts[c]] for a, b, c in tris],
                facecolor=colour(p.order),
                edgecolor="none",
                linewidths=0,
                alpha=0.3 if faded else 0.95 if new else 0.75,
            )
        )
        for line in outline(p, item):
            xs, ys, zs = zip(*line)
            ax.plot(
                xs,
                ys,
                zs,
                color=HIGHLIGHT if new else "0.6" if faded else "k",
                linewidth=2.5 if new else 0.5,
            )
        x, y, z = (v * 1000 for v in p.center)
        top = (p.position[2] + p.dims[2]) * 1000
        label = f"{p.order + 1}. {item.label if item is not None else p.item_id}"
        ax.text(
            x,
            y,
            top + 4,
            label,
            fontsize=8 if new else 7,
            fontweight="bold" if new else "normal",
            color=HIGHLIGHT if new else "0.45" if faded else "k",
            ha="center",
            zorder=10,
        )
    v, _ = box_mesh((0.0, 0.0, 0.0), (L, W, H))
    for a, b in BOX_EDGES:
        xs, ys, zs = zip(v[a], v[b])
        ax.plot(xs, ys, zs, color="0.3", linewidth=0.8)
    ax.set_xlim(0, L)
    ax.set_ylim(0, W)
    ax.set_zlim(0, H)
    ax.set_box_aspect((L, W, H))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    head = title or f"{plan.container_id}: {L:.0f} x {W:.0f} x {H:.0f} mm ({plan.status.value})"
    ax.set_title("\n".join(textwrap.wrap(head, 80)), fontsize=10)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out
