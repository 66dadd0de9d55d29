"""Reduction of a scene to the integer-grid problem every backend solves.

Item dims are rounded *up* and container dims *down* to the grid (``settings.grid``), so any
solution on the grid is valid for the real, unrounded geometry. All lengths here are integers
in grid units; ``Problem.grid`` converts back to metres.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from ipack.errors import ItemFitError, SceneError, short
from ipack.model import Container, Item, Scene
from ipack.model.orientation import placed_dims

_EPS = 1e-9

#: (orientation index, (dx, dy, dz) in grid units)
Orient = tuple[int, tuple[int, int, int]]


def to_grid_up(v: float, grid: float) -> int:
    """Metres -> grid units, rounded up (never shrinks an item)."""
    return max(0, math.ceil(v / grid - _EPS))


def to_grid_down(v: float, grid: float) -> int:
    """Metres -> grid units, rounded down (never enlarges a container)."""
    return math.floor(v / grid + _EPS)


@dataclass(frozen=True)
class GridItem:
    """An item on the grid with its distinct allowed orientations."""

    id: str
    orients: tuple[Orient, ...]
    mass: float | None
    volume: int  # grid units^3 of the rounded box
    #: dims rounded *down*, aligned with ``orients``: support checks use them so that the real
    #: supported area and centre provably meet the rule for the real, unrounded geometry
    down: tuple[tuple[int, int, int], ...] = ()
    #: aligned with ``orients``: whether the top is flat and may carry items in that orientation
    #: (a box's top, an upright cylinder's top, of a good stacking base; ``Item.flat_top``)
    flat: tuple[bool, ...] = ()
    #: aligned with ``orients``: (x, y) grid units, rounded up, by which the top that holds a
    #: resting item's centre lies inside the footprint (an upright cylinder's round top:
    #: ``Item.top_inset``; 0 for a box)
    inset: tuple[tuple[int, int], ...] = ()
    #: aligned with ``orients``: whether the item rolls in that orientation (a round item, a
    #: lying cylinder: ``Item.rolls``); off the floor its footprint lies wholly over its
    #: supporters' tops (the load-path rule, ``ipack.verify.load_path``)
    roll: tuple[bool, ...] = ()

    def down_of(self, k: int) -> tuple[int, int, int]:
        """Rounded-down placed dims of orientation ``k``."""
        for (kk, _), d in zip(self.orients, self.down):
            if kk == k:
                return d
        raise KeyError(k)

    def flat_of(self, k: int) -> bool:
        """Whether orientation ``k`` has a flat top that may carry items."""
        for (kk, _), f in zip(self.orients, self.flat):
            if kk == k:
                return f
        raise KeyError(k)

    def inset_of(self, k: int) -> tuple[int, int]:
        """Grid inset of the centre-holding top in orientation ``k`` ((0, 0) for a box)."""
        for (kk, _), c in zip(self.orients, self.inset):
            if kk == k:
                return c
        return (0, 0)

    def roll_of(self, k: int) -> bool:
        """Whether orientation ``k`` rolls (a round item, a lying cylinder)."""
        for (kk, _), r in zip(self.orients, self.roll):
            if kk == k:
                return r
        return False

    @property
    def ever_rolls(self) -> bool:
        """Whether some allowed orientation rolls."""
        return any(self.roll)

    @property
    def round_top(self) -> bool:
        """Whether some flat top of this item is round (its centre rule needs the inset)."""
        return any(c != (0, 0) for c in self.inset)

    @property
    def ever_flat(self) -> bool:
        """Whether some allowed orientation gives a top that may carry items."""
        return any(self.flat)


#: min_support is enforced in permille (rounded up: never weaker than the setting)
PERMILLE = 1000


@dataclass(frozen=True)
class GridBox:
    """A candidate container on the grid."""

    id: str
    dims: tuple[int, int, int]
    cost: float
    rank: int  # 0 = cheapest cost class


@dataclass(frozen=True)
class Problem:
    """Grid data shared by all backends. Indices refer to ``items``."""

    scene: Scene
    grid: float
    items: tuple[GridItem, ...]
    boxes: tuple[GridBox, ...]  # sorted by cost, then volume
    pad: int  # wall clearance; items keep 2 * pad apart side by side
    support: bool
    no_stack: tuple[tuple[int, int], ...]  # (bottom, top)
    no_contact: tuple[tuple[int, int, int], ...]  # (a, b, gap)
    margin: int = 0  # support margin: the centre lies this far inside the supporter
    prefer: tuple[tuple[int, int, int], ...] = ()  # soft (lower, upper, weight)
    min_support: float = 0.6  # share of the footprint on flat tops (settings.min_support)

    @property
    def support_permille(self) -> int:
        """min_support in permille, rounded up."""
        return math.ceil(self.min_support * PERMILLE - _EPS)

    @property
    def centre_rule(self) -> bool:
        """Whether solvers must state the centre rule: with more than half the footprint
        supported and no margin it holds already (every line through the centre of a rectangle
        halves it, so support on one side only covers at most half)."""
        return self.margin > 0 or self.min_support <= 0.5

    @property
    def n(self) -> int:
        return len(self.items)

    def index(self, item_id: str) -> int:
        for k, it in enumerate(self.items):
            if it.id == item_id:
                return k
        raise KeyError(item_id)

    def box(self, box_id: str) -> GridBox:
        for b in self.boxes:
            if b.id == box_id:
                return b
        raise KeyError(box_id)

    def fits(self, item: GridItem, box: GridBox) -> bool:
        """Whether ``item`` fits alone into ``box`` in some allowed orientation."""
        L, W, H = box.dims
        p2 = 2 * self.pad
        return any(d[0] + p2 <= L and d[1] + p2 <= W and d[2] <= H for _, d in item.orients)

    def plausible(self, box: GridBox) -> bool:
        """Cheap necessary conditions: every item fits alone; total volume fits."""
        if not all(self.fits(it, box) for it in self.items):
            return False
        vol = sum(min(d[0] * d[1] * d[2] for _, d in it.orients) for it in self.items)
        return vol <= box.dims[0] * box.dims[1] * box.dims[2]


#: Largest extent in grid units (10^9 = 1000 km at 1 mm): keeps every sum in the solvers'
#: 64-bit integer range.
MAX_GRID_UNITS = 10**9


def _check_range(what: str, dims: tuple[float, ...], g: float) -> None:
    if max(dims) / g > MAX_GRID_UNITS:
        raise SceneError(
            f"{what}: dims {list(dims)} m are too large for the grid of {g} m "
            f"(at most {MAX_GRID_UNITS * g:g} m); check the units (metres) or use "
            "a coarser settings.grid"
        )


def _grid_item(scene: Scene, it: Item, g: float) -> GridItem:
    """``it`` on the grid: its distinct allowed orientations (dims rounded up, with whether
    the top is flat), dims rounded down, and the insets of its round tops."""
    seen: dict[tuple[tuple[int, int, int], bool, bool], int] = {}
    for k in scene.allowed_orientations(it):
        d = tuple(to_grid_up(v, g) for v in placed_dims(it.dims, k))
        if min(d) <= 0:
            raise SceneError(f"item '{it.id}': dims {it.dims} are below the grid {g} m")
        seen.setdefault((d, it.flat_top(k), it.rolls(k)), k)  # type: ignore[arg-type]
    orients = tuple((k, d) for (d, _, _), k in seen.items())
    flat = tuple(f for (_, f, _) in seen)
    roll = tuple(r for (_, _, r) in seen)
    down = tuple(tuple(to_grid_down(v, g) for v in placed_dims(it.dims, k)) for k, _ in orients)
    vol = min(d[0] * d[1] * d[2] for _, d in orients)
    inset = tuple((to_grid_up(cx, g), to_grid_up(cy, g)) for cx, cy in (it.top_inset(k) for k, _ in orients))
    return GridItem(it.id, orients, it.mass, vol, down, flat, inset, roll)  # type: ignore[arg-type]


def _grid_items(scene: Scene, g: float) -> list[GridItem]:
    """Every item on the grid, reduced once per distinct content: items that differ only in
    id (and perception provenance) share the reduction. The id counts only where it names the
    knowledge-base class (no name)."""
    cache: dict[Item, GridItem] = {}
    out = []
    for it in scene.items:
        key = it.model_copy(update={"id": "-", "name": it.name or it.id, "observed": None})
        if key not in cache:
            cache[key] = _grid_item(scene, it, g)
        out.append(dataclasses.replace(cache[key], id=it.id))
    return out


def build_problem(scene: Scene, containers: tuple[Container, ...] | None = None) -> Problem:
    """Reduce ``scene`` to the grid. Raises ItemFitError if an item fits no container."""
    s = scene.settings
    g = s.grid
    for it in scene.items:
        _check_range(f"item '{it.id}'", it.dims, g)
    for c in containers if containers is not None else scene.containers:
        _check_range(f"container '{c.id}'", c.dims, g)
    for what, v in (
        ("settings.padding", s.padding),
        *((f"no_contact '{c.a}'/'{c.b}' gap", c.gap) for c in scene.constraints.no_contact),
    ):
        if v / g > MAX_GRID_UNITS:
            raise SceneError(f"{what} of {v} m is too large (at most {MAX_GRID_UNITS * g:g} m)")
    conts = containers if containers is not None else scene.containers
    total_mass = scene.total_mass
    for c in conts:
        if c.max_mass is not None and total_mass is None:
            unknown = [it.id for it in scene.items if it.mass is None]
            raise SceneError(
                f"container '{c.id}' has max_mass but item(s) {unknown} have no "
                "mass: give every item a mass or drop max_mass"
            )
    items = _grid_items(scene, g)
    boxes = _grid_boxes(scene, conts)
    pad = to_grid_up(s.padding, g)
    idx = {it.id: k for k, it in enumerate(items)}
    no_stack = tuple(dict.fromkeys((idx[c.bottom], idx[c.top]) for c in scene.constraints.no_stack_on))
    no_contact = tuple(
        dict.fromkeys(
            (min(idx[c.a], idx[c.b]), max(idx[c.a], idx[c.b]), to_grid_up(c.gap, g))
            for c in scene.constraints.no_contact
        )
    )
    hard = set(no_stack)
    prefer: dict[tuple[int, int], int] = {}
    for pb in scene.constraints.prefer_below:
        lo, up = idx[pb.lower], idx[pb.upper]
        if (lo, up) not in prefer and (up, lo) not in hard:
            # moot only where lo may not rest on up; where up may not rest on lo it still
            # weighs against the one stacking left, lo on up (learned "rather not stacked")
            prefer[(lo, up)] = pb.weight
    prob = Problem(
        scene,
        g,
        tuple(items),
        boxes,
        pad,
        s.support,
        no_stack,
        no_contact,
        to_grid_up(s.support_margin, g),
        tuple((lo, up, w) for (lo, up), w in prefer.items()),
        s.min_support,
    )
    _check_fit(prob, conts)
    return prob


def _grid_boxes(scene: Scene, conts: tuple[Container, ...]) -> tuple[GridBox, ...]:
    """The containers on the grid, cheapest first, without those ``max_mass`` excludes."""
    g, total_mass = scene.settings.grid, scene.total_mass
    ordered = sorted(conts, key=lambda c: (c.effective_cost, c.volume, c.id))
    ranks = {cost: r for r, cost in enumerate(sorted({c.effective_cost for c in ordered}))}
    boxes = tuple(
        GridBox(
            c.id,
            tuple(to_grid_down(v, g) for v in c.dims),  # type: ignore[arg-type]
            c.effective_cost,
            ranks[c.effective_cost],
        )
        for c in ordered
        if c.max_mass is None or (total_mass is not None and total_mass <= c.max_mass + 1e-9)
    )
    if conts and not boxes:
        raise SceneError(f"total item mass {total_mass:.3f} kg exceeds max_mass of every container")
    return boxes


def rebox(prob: Problem, scene: Scene) -> Problem:
    """``prob`` in the containers of ``scene``, which differs from ``prob.scene`` only in its
    containers (a search's next box): the items' reduction is reused, only the boxes are new.
    Raises ItemFitError as ``build_problem`` does."""
    for c in scene.containers:
        _check_range(f"container '{c.id}'", c.dims, prob.grid)
    out = dataclasses.replace(prob, scene=scene, boxes=_grid_boxes(scene, scene.containers))
    _check_fit(out, scene.containers)
    return out


def _check_fit(prob: Problem, conts: tuple[Container, ...]) -> None:
    """Raise ItemFitError naming the first item that fits no container."""
    for it, src in zip(prob.items, prob.scene.items, strict=True):
        if not any(prob.fits(it, b) for b in prob.boxes):
            pad = prob.scene.settings.padding
            extra = f" with padding {pad} m" if pad else ""
            kept = {b.id for b in prob.boxes}
            by_mass = [
                c
                for c in conts
                if c.id not in kept
                and prob.fits(it, GridBox(c.id, tuple(to_grid_down(v, prob.grid) for v in c.dims), 0.0, 0))  # type: ignore[arg-type]
            ]
            if by_mass:
                mass = prob.scene.total_mass or 0.0
                limits = ", ".join(f"'{short(c.id)}' (max_mass {c.max_mass} kg)" for c in by_mass[:5])
                raise ItemFitError(
                    f"item '{short(src.id)}' with dims {list(src.dims)} m fits only containers that "
                    f"max_mass excludes: {limits}; the items weigh {mass:.3f} kg in all"
                )
            names = ", ".join(f"'{short(c.id)}' {list(c.dims)}" for c in conts[:10])
            more = f" and {len(conts) - 10} more" if len(conts) > 10 else ""
            raise ItemFitError(
                f"item '{short(src.id)}' with dims {list(src.dims)} m fits no container in any allowed "
                f"orientation{extra} (containers: {names}{more})"
            )
