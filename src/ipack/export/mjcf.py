"""MJCF (MuJoCo XML) of a plan: one body per item (rotated by the placement quaternion, MuJoCo
order w x y z) with a box, cylinder (along the item's axis) or sphere geom as its shape
(``ipack.export.shapes``), optional free joints, and the container's walls."""

from __future__ import annotations

import re
from xml.sax.saxutils import quoteattr

from ipack.export.shapes import primitive
from ipack.model import Plan, Scene

WALL = 0.005  # wall thickness of the exported container, metres


def _name(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", s)


def _f(v: float) -> str:
    return f"{v:.6g}"


def to_mjcf(
    plan: Plan,
    scene: Scene,
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
    free: bool = True,
    walls: bool = True,
    model: str = "ipack_plan",
) -> str:
    """A complete MJCF document. With ``free`` every item gets a free joint (simulate it);
    without, items are welded where the plan puts them."""
    if plan.container_dims is None:
        raise ValueError("plan has no container to export")
    L, W, H = plan.container_dims
    ox, oy, oz = origin
    out = [
        f"<mujoco model={quoteattr(_name(model))}>",
        '  <compiler angle="radian"/>',
        '  <option gravity="0 0 -9.81"/>',
        "  <worldbody>",
        f'    <geom name="floor" type="plane" size="2 2 0.1" pos="0 0 {_f(oz - WALL)}"/>',
    ]
    if walls:
        t = WALL / 2
        cx, cy = ox + L / 2, oy + W / 2
        parts = [
            ("bottom", (cx, cy, oz - t), (L / 2 + WALL, W / 2 + WALL, t)),
            ("wall_x0", (ox - t, cy, oz + H / 2), (t, W / 2 + WALL, H / 2)),
            ("wall_x1", (ox + L + t, cy, oz + H / 2), (t, W / 2 + WALL, H / 2)),
            ("wall_y0", (cx, oy - t, oz + H / 2), (L / 2, t, H / 2)),
            ("wall_y1", (cx, oy + W + t, oz + H / 2), (L / 2, t, H / 2)),
        ]
        cid = _name(plan.container_id or "box")
        for n, centre, extent in parts:
            out.append(
                f'    <geom name="{cid}_{n}" type="box" pos="{" ".join(map(_f, centre))}" '
                f'size="{" ".join(map(_f, extent))}" rgba="0.6 0.45 0.3 0.4"/>'
            )
    for p in sorted(plan.placements, key=lambda q: q.order):
        it = scene.item(p.item_id)
        pos = (ox + p.center[0], oy + p.center[1], oz + p.center[2])
        half = tuple(d / 2 for d in it.dims)
        mass = it.mass if it.mass is not None else 0.2
        out.append(
            f"    <body name={quoteattr('item_' + _name(it.id))} "
            f'pos="{" ".join(map(_f, pos))}" quat="{" ".join(map(_f, p.quat_wxyz))}">'
        )
        if free:
            out.append("      <freejoint/>")
        prim = primitive(it, p)
        if prim.kind == "box":
            geom = f'type="box" size="{" ".join(map(_f, half))}"'
        elif prim.kind == "cylinder":  # MuJoCo cylinders run along the geom's z
            r, length = prim.size
            quat = " ".join(map(_f, prim.local_quat_wxyz))
            geom = f'type="cylinder" size="{_f(r)} {_f(length / 2)}" quat="{quat}"'
        else:
            geom = f'type="sphere" size="{_f(prim.size[0])}"'
        out.append(f'      <geom {geom} mass="{_f(mass)}" friction="0.8 0.01 0.001"/>')
        out.append("    </body>")
    out += ["  </worldbody>", "</mujoco>", ""]
    return "\n".join(out)
