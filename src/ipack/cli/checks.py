"""Warnings a new user needs before trusting a result: unit mistakes, made-up masses."""

from __future__ import annotations

from pathlib import Path

from ipack.cli.common import err_console
from ipack.model import Scene

#: what the exporters give an item with no mass (``ipack.export``)
DEFAULT_EXPORT_MASS = 0.2


#: unit warnings printed per scene; the rest are counted (10,000 copies of a product would
#: otherwise print 10,000 lines)
MAX_PRINTED = 20


def warn_units(scene: Scene, quiet: bool = False) -> list[str]:
    """Print (on stderr, unless quiet; the first ``MAX_PRINTED``, then how many more) and
    return every unit warning of ``scene``: lengths outside 1 mm - 5 m, dims or masses far from
    the knowledge base's class."""
    from ipack.metrics.units import unit_warnings

    found = unit_warnings(scene)
    if not quiet:
        for w in found[:MAX_PRINTED]:
            err_console.print(f"[yellow]warning[/]: {w}", highlight=False, soft_wrap=True)
        if len(found) > MAX_PRINTED:
            more = len(found) - MAX_PRINTED
            err_console.print(f"[yellow]warning[/]: ... and {more:,} more unit warnings", highlight=False)
    return found


def warn_no_scene(what: str, masses: bool = True) -> None:
    """Say on stderr that a command without SCENE makes up the items' names (and masses)."""
    made_up = f" and gives every item {DEFAULT_EXPORT_MASS:g} kg" if masses else ""
    err_console.print(
        f"[yellow]warning[/]: no SCENE given: {what} uses each item's id as its name{made_up}; "
        "pass the scene for real names and masses",
        highlight=False,
        soft_wrap=True,
    )


def load_scene(path: str | Path) -> Scene:
    """``ipack.model.load_scene`` that also prints the scene's unit warnings on stderr."""
    from ipack.model import load_scene as load

    scene = load(path)
    warn_units(scene)
    return scene
