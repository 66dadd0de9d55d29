"""Static figure of a packed box: 3D boxes coloured per item with labels (matplotlib)."""

from __future__ import annotations

from pathlib import Path

from ipack.model import Plan, Scene


def _faces(x: float, y: float, z: float, dx: float, dy: float, dz: float) -> list:
    v = [
        (x, y, z),
        (x + dx, y, z),
        (x + dx, y + dy, z),
        (x, y + dy, z),
        (x, y, z + dz),
        (x + dx, y, z + dz),
        (x + dx, y + dy, z + dz),
        (x, y + dy, z + dz),
    ]
    idx = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 3, 7, 4)]
    return [[v[k] for k in f] for f in idx]


def draw_plan(scene: Scene, plan: Plan, path: str | Path, title: str | None = None) -> Path:
    """Write a PNG of ``plan``: the container as a wireframe, items as labelled boxes (mm)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if plan.container_dims is None:
        raise ValueError("plan has no container to draw")
    L, W, H = (v * 1000 for v in plan.container_dims)
    fig = plt.figure(figsize=(8, 6.5), dpi=120)
    ax = fig.add_subplot(projection="3d")
    cmap = plt.get_cmap("tab20")
    for p in sorted(plan.placements, key=lambda q: q.order):
        x, y, z = (v * 1000 for v in p.position)
        dx, dy, dz = (v * 1000 for v in p.dims)
        colour = cmap(p.order % 20)
        ax.add_collection3d(
            Poly3DCollection(
                _faces(x, y, z, dx, dy, dz), facecolor=colour, edgecolor="k", linewidths=0.5, alpha=0.75
            )
        )
        label = f"{p.order + 1}. {scene.item(p.item_id).label}"
        ax.text(x + dx / 2, y + dy / 2, z + dz + 4, label, fontsize=7, ha="center", zorder=10)
    for f in _faces(0, 0, 0, L, W, H):
        xs, ys, zs = zip(*(f + [f[0]]))
        ax.plot(xs, ys, zs, color="0.3", linewidth=0.8)
    ax.set_xlim(0, L)
    ax.set_ylim(0, W)
    ax.set_zlim(0, H)
    ax.set_box_aspect((L, W, H))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.set_title(title or f"{plan.container_id}: {L:.0f} x {W:.0f} x {H:.0f} mm ({plan.status.value})")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    plt.close(fig)
    return out
