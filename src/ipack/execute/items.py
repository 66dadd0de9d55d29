"""Items as the robot handles them: the primitive each is simulated as, the scene the robot can
execute (items stay as they lie, only yaw turns), grip forces and crush limits."""

from __future__ import annotations

import numpy as np

from ipack.model import Item, Scene, Shape
from ipack.model.orientation import UPRIGHT_ORIENTATIONS

G = 9.81
#: Widest footprint side the Panda hand closes across (m).
MAX_GRASP_WIDTH = 0.075


def sim_geometry(item: Item) -> tuple[str, tuple[float, float, float]]:
    """Primitive and (l, w, h) as simulated. Items lie flat (shortest side up, as the paper
    assumes): round-section items whose axis is their shortest side (tins, tubs) become
    upright cylinders, near-round items spheres, everything else boxes (e.g. a bottle lying
    on its side is simulated by its bounding box, which cannot roll)."""
    shape = item.resolved_shape  # the planner's and the physics check's shape
    d = sorted(item.dims, reverse=True)
    if shape is not None and shape.value == "sphere" and d[2] >= 0.8 * d[0]:
        s = float(np.mean(d))
        return "sphere", (s, s, s)
    if shape is not None and shape.value == "cylinder":
        a, b, c = item.dims
        diffs = [abs(a - (b + c) / 2), abs(b - (a + c) / 2), abs(c - (a + b) / 2)]
        ax = int(np.argmax(diffs))
        others = [v for k, v in enumerate(item.dims) if k != ax]
        # round cross-section, and standing on its end keeps it low enough to lie flat
        if abs(others[0] - others[1]) <= 0.15 * max(others) and item.dims[ax] <= max(others):
            dia = float(np.mean(others))
            return "cylinder", (dia, dia, item.dims[ax])
    return "box", (d[0], d[1], d[2])


def sim_scene(scene: Scene) -> Scene:
    """The scene as the robot can execute it: items in their simulated dims, only yaw
    rotations allowed (they stay as they lie), hardware settings (5 mm padding, stable)."""
    items = []
    for it in scene.items:
        geom, dims = sim_geometry(it)
        shape = {"box": Shape.BOX, "cylinder": Shape.CYLINDER, "sphere": Shape.SPHERE}[geom]
        items.append(
            it.model_copy(
                update={
                    "dims": dims,
                    "shape": shape,
                    "allowed_orientations": UPRIGHT_ORIENTATIONS,
                    "upright": False,
                }
            )
        )
    s = scene.settings
    return scene.model_copy(update={"items": tuple(items)}).with_settings(
        padding=max(s.padding, 0.005), orientation="stable"
    )


def crush_limit(item: Item) -> float:
    """Load on top (N) the item survives, from the knowledge base (at least 0.05 kg)."""
    from ipack.semantics.profile import profile

    return max(profile(item).props.crush_kg, 0.05) * G


def grip_force(item: Item, friction: float = 1.5) -> float:
    """Per-finger force: six times what holds the weight by friction, 8..30 N."""
    return float(np.clip(6 * (item.mass or 0.3) * G / (2 * friction), 8.0, 30.0))
