"""ROS 2 ``moveit_msgs/CollisionObject`` (as JSON) and PyBullet primitive lists of a plan.

CollisionObject layout: ``header.frame_id``, ``id``, ``primitives`` with ``type`` 1 (BOX) and
``dimensions`` = full side lengths [x, y, z] in metres *in the item's own frame*,
``primitive_poses`` with position and orientation as a quaternion x, y, z, w (ROS order),
``operation`` 0 (ADD).
"""

from __future__ import annotations

from typing import Any

from ipack.export.shapes import primitive
from ipack.model import Plan, Scene

BOX = 1  # shape_msgs/SolidPrimitive.BOX
ADD = 0  # moveit_msgs/CollisionObject.ADD


def _xyzw(q: tuple[float, float, float, float]) -> dict[str, float]:
    w, x, y, z = q
    return {"x": x, "y": y, "z": z, "w": w}


def to_collision_objects(
    plan: Plan,
    scene: Scene,
    frame_id: str = "ipack_container",
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> list[dict[str, Any]]:
    """One CollisionObject dict per placed item (order = placement order)."""
    ox, oy, oz = origin
    out = []
    for p in sorted(plan.placements, key=lambda q: q.order):
        it = scene.item(p.item_id)
        out.append(
            {
                "header": {"frame_id": frame_id},
                "id": it.id,
                "primitives": [{"type": BOX, "dimensions": list(it.dims)}],
                "primitive_poses": [
                    {
                        "position": {"x": ox + p.center[0], "y": oy + p.center[1], "z": oz + p.center[2]},
                        "orientation": _xyzw(p.quat_wxyz),
                    }
                ],
                "operation": ADD,
            }
        )
    return out


def from_collision_objects(
    objs: list[dict[str, Any]],
) -> list[tuple[str, tuple[float, ...], tuple[float, ...], tuple[float, ...]]]:
    """(id, dims, centre, quat_wxyz) per object; the inverse of ``to_collision_objects``."""
    rows: list[tuple[str, tuple[float, ...], tuple[float, ...], tuple[float, ...]]] = []
    for o in objs:
        prim, pose = o["primitives"][0], o["primitive_poses"][0]
        if prim["type"] != BOX:
            raise ValueError(f"collision object {o.get('id')!r}: only BOX primitives")
        q = pose["orientation"]
        rows.append(
            (
                o["id"],
                tuple(prim["dimensions"]),
                (pose["position"]["x"], pose["position"]["y"], pose["position"]["z"]),
                (q["w"], q["x"], q["y"], q["z"]),
            )
        )
    return rows


def to_pybullet_primitives(
    plan: Plan, scene: Scene, origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
) -> list[dict[str, Any]]:
    """Arguments for ``createCollisionShape`` (GEOM_BOX with ``halfExtents``; GEOM_CYLINDER with
    ``radius`` and ``height`` along the body's z, which ``baseOrientation`` turns onto the
    cylinder's axis; GEOM_SPHERE with ``radius``) and ``createMultiBody(baseMass, basePosition,
    baseOrientation)`` (orientation x, y, z, w)."""
    ox, oy, oz = origin
    out = []
    for p in sorted(plan.placements, key=lambda q: q.order):
        it = scene.item(p.item_id)
        prim = primitive(it, p)
        w, x, y, z = prim.quat_wxyz
        geom: dict[str, Any]
        if prim.kind == "cylinder":
            geom = {"shape": "GEOM_CYLINDER", "radius": prim.size[0], "height": prim.size[1]}
        elif prim.kind == "sphere":
            geom = {"shape": "GEOM_SPHERE", "radius": prim.size[0]}
        else:
            geom = {"shape": "GEOM_BOX", "halfExtents": [d / 2 for d in it.dims]}
        out.append(
            {
                "id": it.id,
                **geom,
                "baseMass": it.mass if it.mass is not None else 0.2,
                "basePosition": [ox + p.center[0], oy + p.center[1], oz + p.center[2]],
                "baseOrientation": [x, y, z, w],
                "order": p.order,
            }
        )
    return out
