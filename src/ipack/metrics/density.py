"""Packing density: summed item volumes over container volume."""

from __future__ import annotations

from ipack.model import Plan, Scene


def density(scene: Scene, plan: Plan) -> float | None:
    """Sum of item volumes (``volume`` if given, else l*w*h) / container volume; None if the
    plan has no container or a container without volume."""
    if plan.container_dims is None:
        return None
    L, W, H = plan.container_dims
    vol = L * W * H
    return scene.item_volume / vol if vol > 0 else None
