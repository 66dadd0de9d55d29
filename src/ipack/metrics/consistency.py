"""The Packing Consistency Score C (paper, Sec. IV-C) and the overlap count N_o.

O is the set of ordered pairs (lower, upper) whose xy-footprints overlap with ``upper`` above
``lower``. A pair violates human preference if P(class(lower) <= class(upper)) < theta.
C = number of violations in one box; aC is its mean over boxes.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from ipack.errors import SceneError
from ipack.model import Plan, Scene
from ipack.typed import GEOM_TOL

if TYPE_CHECKING:
    from ipack.metrics.classes import ClassMatch

DEFAULT_THETA = 0.4


@dataclass(frozen=True)
class PreferenceTable:
    """P(a <= b) for ordered class pairs, with their counts."""

    p: dict[tuple[str, str], float]
    n: dict[tuple[str, str], int]
    source: str = ""

    @property
    def classes(self) -> set[str]:
        return {a for a, _ in self.p} | {b for _, b in self.p}

    def below(self, a: str, b: str) -> float | None:
        """P(a placed below b); 0.5 for the same class; None if the table lacks the pair."""
        if a == b:
            return 0.5
        return self.p.get((a, b))


def load_preferences(path: str | Path | None = None) -> PreferenceTable:
    """Read a table in the format of BoxED's ``preferences_dev.csv`` (``class_a, class_b,
    p_a_below_b, n, ...``). Default: the bundled BoxED dev table."""
    if path is None:
        text = resources.files("ipack.data").joinpath("boxed_preferences_dev.csv").read_text("utf-8")
        origin = "bundled BoxED dev preferences"
    else:
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as e:
            raise SceneError(f"{path}: cannot read preference table: {e}") from None
        origin = str(path)
    p: dict[tuple[str, str], float] = {}
    n: dict[tuple[str, str], int] = {}
    for line, row in enumerate(csv.DictReader(text.splitlines()), start=2):
        try:
            key = (row["class_a"], row["class_b"])
            p[key] = float(row["p_a_below_b"])
            n[key] = int(float(row.get("n") or 0))
        except (KeyError, ValueError, TypeError) as e:
            raise SceneError(f"{origin}:{line}: malformed preference row ({e})") from None
    return PreferenceTable(p, n, origin)


@dataclass
class ConsistencyReport:
    """C, N_o and the pairs behind them."""

    c: int
    n_o: int
    theta: float
    violations: list[tuple[str, str, float]] = field(default_factory=list)  # lower, upper, P
    unscored: list[tuple[str, str]] = field(default_factory=list)  # class pair not in table
    matches: dict[str, ClassMatch] = field(default_factory=dict)  # item id -> how its class was found
    unscored_items: list[tuple[str, str]] = field(default_factory=list)  # lower, upper ids behind unscored


def overlap_pairs(plan: Plan, tol: float = GEOM_TOL, z_tol: float = 2e-3) -> list[tuple[str, str]]:
    """Ordered pairs (lower, upper): footprints overlap and ``upper`` is above ``lower``."""
    out = []
    ps = list(plan.placements)
    for a in ps:
        for b in ps:
            if a is b:
                continue
            ox = min(a.position[0] + a.dims[0], b.position[0] + b.dims[0]) - max(a.position[0], b.position[0])
            oy = min(a.position[1] + a.dims[1], b.position[1] + b.dims[1]) - max(a.position[1], b.position[1])
            if ox > tol and oy > tol and b.position[2] >= a.top - z_tol:
                out.append((a.item_id, b.item_id))
    return out


def item_classes(
    scene: Scene, mapping: dict[str, str] | None = None, strict: bool = True
) -> dict[str, str | None]:
    """Preference class of every item: ``mapping`` first, else the item's ``category``.
    An item with neither is an error (never guessed) unless ``strict`` is False, when its
    pairs are reported as unscored."""
    out: dict[str, str | None] = {}
    for it in scene.items:
        cls = (mapping or {}).get(it.id) or it.category
        if not cls and strict:
            raise SceneError(
                f"item '{it.id}' has no preference class: set its 'category' or give a class mapping"
            )
        out[it.id] = cls or None
    return out


def consistency(
    scene: Scene,
    plan: Plan,
    prefs: PreferenceTable | None = None,
    mapping: dict[str, str] | None = None,
    theta: float = DEFAULT_THETA,
    strict: bool = True,
    nearest: bool = False,
) -> ConsistencyReport:
    """C and N_o of one plan (``strict=False``: items without a class are unscored).

    ``nearest=True``: an item with no mapping and no category the table knows gets the nearest
    table class through the knowledge base (``ipack.metrics.classes``; the report's ``matches``
    say how); items that match nothing are unscored, never an error."""
    prefs = prefs or load_preferences()
    rep = ConsistencyReport(c=0, n_o=0, theta=theta)
    if nearest:
        from ipack.metrics.classes import match_classes

        rep.matches = match_classes(scene, prefs.classes, mapping)
        classes = {k: m.pref_class for k, m in rep.matches.items()}
    else:
        classes = item_classes(scene, mapping, strict)
    pairs = overlap_pairs(plan)
    rep.n_o = len(pairs)
    for lo, up in pairs:
        a, b = classes[lo], classes[up]
        if a is None or b is None:
            rep.unscored.append((a or f"<{lo}>", b or f"<{up}>"))
            rep.unscored_items.append((lo, up))
            continue
        p = prefs.below(a, b)
        if p is None:
            rep.unscored.append((a, b))
            rep.unscored_items.append((lo, up))
        elif p < theta:
            rep.c += 1
            rep.violations.append((lo, up, p))
    return rep


def load_class_mapping(path: str | Path) -> dict[str, str]:
    """A CSV ``item_id,class`` (header optional) mapping items to preference classes."""
    out = {}
    for row in csv.reader(Path(path).read_text(encoding="utf-8").splitlines()):
        if len(row) >= 2 and row[0] != "item_id":
            out[row[0].strip()] = row[1].strip()
    return out
