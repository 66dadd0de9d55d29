"""Seeded benchmark scenes from the bundled item tables (HOPE + extension, BoxED classes)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np

from ipack.errors import IpackError
from ipack.model import Constraints, Container, Item, NoStackOn, Scene
from ipack.model.item import Shape

#: ``planned_shapes`` modes: which of the shape rules of support the planner sees. These are
#: benchmark proxies for rules the solvers have no switch for; plans made with them are still
#: checked (physics) with the items' real shapes.
PLAN_SHAPES = {
    "real": "the items' real shapes (every rule)",
    "no-roll": "round items planned as irregular (no flat top either): the roller rule off for them",
    "box": "every item planned as a box (knowledge-base poor bases kept): the roller rule and "
    "'lying cylinders and round items carry nothing' off",
    "box-base": "every item planned as a box and a good base: every shape rule of support off "
    "(per-item support and 'nothing rests on an overhang' remain)",
}

#: BoxED classes treated as fragile in the grocery set (issue 4 / the paper's protocol).
BOXED_FRAGILE = (
    "100_half_egg_carton",
    "101_bread",
    "011_banana",
    "012_strawberry",
    "015_peach",
    "016_pear",
    "018_plum",
    "025_mug",
)


@dataclass(frozen=True)
class CatalogItem:
    """One row of a bundled table. dims in metres; mass in kg or None; ``pref_class`` is the
    BoxED preference class used to score metric C (None: unscored)."""

    key: str
    name: str
    dims: tuple[float, float, float]
    volume: float | None
    mass: float | None
    fragile: bool
    source: str
    pref_class: str | None = None


def _rows(name: str) -> list[dict[str, str]]:
    text = resources.files("ipack.data").joinpath(name).read_text(encoding="utf-8")
    return list(csv.DictReader(text.splitlines()))


@lru_cache(maxsize=1)
def hope_catalog() -> tuple[CatalogItem, ...]:
    """The 33 items of the paper's benchmark (hull volumes for density; masses unknown)."""
    classes = {r["hope_name"]: r["boxed_class"] for r in _rows("hope_boxed_classes.csv")}
    return tuple(
        CatalogItem(
            r["name"],
            r["description"],
            (float(r["extent_x_m"]), float(r["extent_y_m"]), float(r["extent_z_m"])),
            float(r["hull_volume_m3"]),
            None,
            r["fragile_extension"] == "yes",
            "hope",
            classes.get(r["name"]),
        )
        for r in _rows("hope_objects.csv")
    )


@lru_cache(maxsize=1)
def boxed_catalog() -> tuple[CatalogItem, ...]:
    """The 24 BoxED grocery classes with real dims and masses."""
    return tuple(
        CatalogItem(
            r["class"],
            r["name_readable"],
            (float(r["length_m"]), float(r["width_m"]), float(r["height_m"])),
            None,
            float(r["mass_kg"]),
            r["class"] in BOXED_FRAGILE,
            "boxed",
            r["class"],
        )
        for r in _rows("boxed_objects.csv")
    )


def fragile_constraints(items: list[Item], fragile: set[str]) -> Constraints:
    """Nothing non-fragile rests on a fragile item (from the tables' fragility labels only)."""
    return Constraints(
        no_stack_on=tuple(
            NoStackOn(
                bottom=f.id,
                top=o.id,
                reason="fragile item below a non-fragile one",
                source="benchmark-labels",
                rule="fragile-label",
            )
            for f in items
            if f.id in fragile
            for o in items
            if o.id not in fragile
        )
    )


def draw_scene(
    catalog: tuple[CatalogItem, ...],
    n_fragile: int,
    n_other: int,
    rng: np.random.Generator,
    name: str,
    constrained: bool = True,
) -> Scene:
    """A scene of ``n_fragile`` fragile and ``n_other`` other items drawn without replacement
    (with replacement only if a pool is too small), in one 0.5 m cube container."""
    frag = [c for c in catalog if c.fragile]
    other = [c for c in catalog if not c.fragile]
    picks = [
        *(frag[k] for k in rng.choice(len(frag), n_fragile, replace=n_fragile > len(frag))),
        *(other[k] for k in rng.choice(len(other), n_other, replace=n_other > len(other))),
    ]
    items = [
        Item(
            id=f"{k}_{c.key}".replace(" ", "_"),
            name=c.name,
            dims=c.dims,
            mass=c.mass,
            volume=c.volume,
            category=c.pref_class,
        )
        for k, c in enumerate(picks)
    ]
    fragile_ids = {it.id for it, c in zip(items, picks) if c.fragile}
    cons = fragile_constraints(items, fragile_ids) if constrained else Constraints()
    return Scene(
        name=name,
        items=tuple(items),
        containers=(Container(id="start", dims=(0.5, 0.5, 0.5)),),
        constraints=cons,
    )


def check_plan_shapes(mode: str) -> None:
    """Raise a clear error for an unknown ``PLAN_SHAPES`` mode."""
    if mode not in PLAN_SHAPES:
        raise IpackError(f"unknown plan shapes '{mode}'; choose {', '.join(PLAN_SHAPES)}")


def planned_shapes(scene: Scene, mode: str = "real") -> Scene:
    """``scene`` with the items' shapes (and stack bases) the planner sees under ``mode``
    (``PLAN_SHAPES``); constraints are untouched (the knowledge base matches names, not shapes)."""
    check_plan_shapes(mode)
    if mode == "real":
        return scene

    def one(it: Item) -> Item:
        if mode == "no-roll":
            return (
                it.model_copy(update={"shape": Shape.IRREGULAR}) if it.resolved_shape is Shape.SPHERE else it
            )
        base = True if mode == "box-base" else it.resolved_stack_base
        return it.model_copy(update={"shape": Shape.BOX, "stack_base": base})

    return scene.model_copy(update={"items": tuple(one(it) for it in scene.items)})


def grocery_scenes(n: int, seed: int = 0, constrained: bool = True) -> list[Scene]:
    """``n`` seeded 9-item scenes alternating the paper's HOPE set (5 HOPE + 4 fragile
    extension items) and the BoxED grocery set (4 fragile + 5 non-fragile)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        if k % 2 == 0:
            out.append(draw_scene(hope_catalog(), 4, 5, rng, f"hope-{seed}-{k}", constrained))
        else:
            out.append(draw_scene(boxed_catalog(), 4, 5, rng, f"boxed-{seed}-{k}", constrained))
    return out


def paper_scenes(trials: int = 10, seed: int = 0) -> list[Scene]:
    """The paper's planning set: per trial 5 HOPE items + 4 fragile-extension items."""
    rng = np.random.default_rng(seed)
    return [
        draw_scene(hope_catalog(), 4, 5, rng, f"paper-{seed}-{k}", constrained=False) for k in range(trials)
    ]


def grocery_set(trials: int = 10, seed: int = 0) -> list[Scene]:
    """BoxED grocery set: per trial 4 fragile + 5 non-fragile classes."""
    rng = np.random.default_rng(seed)
    return [
        draw_scene(boxed_catalog(), 4, 5, rng, f"grocery-{seed}-{k}", constrained=False)
        for k in range(trials)
    ]


def random_scenes(n: int, trials: int = 3, seed: int = 0) -> list[Scene]:
    """Scaling study: ``n`` items drawn from both tables (with replacement when n is large),
    fragile share about 40 %."""
    rng = np.random.default_rng(seed * 1000 + n)
    cat = boxed_catalog() + hope_catalog()
    n_frag = round(0.4 * n)
    return [
        draw_scene(cat, n_frag, n - n_frag, rng, f"scale{n}-{seed}-{k}", constrained=False)
        for k in range(trials)
    ]
