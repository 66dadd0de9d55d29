"""Figures of plans (matplotlib, imported lazily)."""

from ipack.viz.figure import draw_plan

__all__ = ["draw_plan"]
