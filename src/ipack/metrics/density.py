"""Packing density: summed item volumes over container volume."""

from __future__ import annotations

from ipack.model import Plan, Scene


def density(scene: Scene, plan: Plan) -> float | None:
    """Sum of item volumes (``volume`` if given, else l*w*h) / container volume; None if no plan."""
    if plan.container_dims is None:
        return None
    L, W, H = plan.container_dims
    return scene.item_volume / (L * W * H)
