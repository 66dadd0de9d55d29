"""Rules from item properties to product-integrity constraints. Each rule is named and
every constraint it makes carries a readable reason. Deterministic; no network."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import TypeVar

from ipack.model import NoContact, NoStackOn, PreferBelow
from ipack.semantics.kb import Contamination, Rigidity, Temperature
from ipack.semantics.profile import Profile
from ipack.typed import DEFAULT_CONTACT_GAP

SOURCE = "knowledge"
StackRule = Callable[[Profile, Profile], str | None]  # (bottom, top) -> reason or None
ContactRule = Callable[[Profile, Profile], str | None]  # (a, b) -> reason or None
T = TypeVar("T")


def heavy_on_fragile(b: Profile, t: Profile) -> str | None:
    """The top's mass exceeds the load the bottom survives (anything on berries, eggs...)."""
    crush = b.props.crush_kg
    if t.mass > crush:
        if crush == 0:
            return f"nothing may rest on {b.label}"
        return f"{t.label} ({t.mass:.2f} kg) is heavier than {b.label} bears ({crush:g} kg)"
    return None


def hard_on_soft(b: Profile, t: Profile) -> str | None:
    """A rigid or firm item (can, glass, hard fruit, hard plastic) concentrates its weight
    and dents or bruises a soft one (bread, berries, ripe fruit)."""
    if b.props.rigidity is Rigidity.SOFT and t.props.rigidity is not Rigidity.SOFT:
        return f"{t.props.rigidity.value} {t.label} would dent or bruise soft {b.label}"
    return None


def poor_base(b: Profile, t: Profile) -> str | None:
    """Round, irregular or squashy items give no stable base: an item that is heavier or
    wider than them slides or tips off (small, light items may rest among them, as loose
    fruit does in a bag)."""
    if b.props.stack_base == "poor" and (t.mass > b.mass or t.footprint > b.footprint):
        return f"{b.label} ({b.props.shape.value}) gives no stable base for the heavier or wider {t.label}"
    return None


def round_on_round(b: Profile, t: Profile) -> str | None:
    """Hardware mode: cylinders and spheres do not stack stably on each other."""
    round_ = ("cylinder", "sphere")
    if b.props.shape.value in round_ and t.props.shape.value in round_:
        return f"unstable stacking: round {t.label} on round {b.label}"
    return None


def large_on_small(b: Profile, t: Profile) -> str | None:
    """Hardware mode: a much larger item tips over on a small base."""
    if t.footprint > 1.5 * b.footprint:
        return f"unstable stacking: large {t.label} on the small base of {b.label}"
    return None


def condensation(a: Profile, b: Profile) -> str | None:
    """Frozen or wet items make moisture-sensitive ones (bread, paper, cardboard) soggy."""
    if (a.props.temperature is Temperature.FROZEN or a.props.wet) and b.props.moisture_sensitive:
        kind = "frozen" if a.props.temperature is Temperature.FROZEN else "wet"
        label = a.label
        if label.lower().split()[0] in (kind, "chilled"):  # "frozen spinach": not "frozen frozen"
            kind = ""
        return f"condensation from {kind + ' ' if kind else ''}{label} would make {b.label} soggy"
    return None


def chemical_near_food(a: Profile, b: Profile) -> str | None:
    """Cleaning products and chemicals stay away from food."""
    if a.props.contamination is Contamination.CHEMICAL and b.props.food:
        return f"chemical {a.label} must not touch food ({b.label})"
    return None


def raw_meat_near_ready(a: Profile, b: Profile) -> str | None:
    """Raw meat or fish juices must not reach ready-to-eat food."""
    if (
        a.props.contamination is Contamination.RAW_MEAT
        and b.props.ready_to_eat
        and b.props.contamination is not Contamination.RAW_MEAT
    ):
        return f"raw {a.label} could contaminate ready-to-eat {b.label}"
    return None


def base_quality(p: Profile) -> float:
    """How good a base an item makes, from its properties (higher = belongs lower): a good
    stacking base (+1), flat faces (a box +1; a cylinder that stays upright +0.5 -- one that
    may be laid on its side offers a round top), rigidity (rigid +1, firm +0.5), breakable
    (-1). Rigid boxes score 3, firm boxes 2.5, cans 2, eggs 1.5, bottles and fruit 0-1."""
    score = 1.0 if p.props.stack_base == "good" else 0.0
    if p.props.shape.value == "box":
        score += 1.0
    elif p.props.shape.value == "cylinder" and p.props.upright:
        score += 0.5
    score += {Rigidity.RIGID: 1.0, Rigidity.FIRM: 0.5}.get(p.props.rigidity, 0.0)
    return score - (1.0 if p.props.breakable else 0.0)


#: base_quality difference from which the better base is preferred below the other
PREFER_MARGIN = 0.5


#: footprint ratio from which the larger of two equally sturdy items is preferred below
LARGE_RATIO = 1.5


def prefer_answer(lo: Profile, up: Profile) -> tuple[str, int, str] | None:
    """(reason, weight, rule) where ``lo`` is rather below ``up`` (``derive_preferences``)."""
    d = base_quality(lo) - base_quality(up)
    if d >= PREFER_MARGIN:
        why = f"{lo.label} makes a sturdier, more level base than {up.label}"
        return why, max(1, round(2 * d)), "sturdy_below"
    if d >= 0 and lo.footprint >= LARGE_RATIO * up.footprint:
        return (
            f"the larger {lo.label} is a wider base; {up.label} would not overhang it",
            1,
            "large_below",
        )
    return None


def derive_preferences(profiles: list[Profile]) -> list[PreferBelow]:
    """Soft 'sturdy, level, large items first' preferences: where one item makes a clearly
    better base than another (base_quality higher by at least PREFER_MARGIN), prefer it below
    (weight 2 x the difference); between equally good bases, prefer the one with a clearly
    larger footprint (LARGE_RATIO) below, as a wide item overhangs a small one (weight 1).
    Computed once per pair of distinct profiles (``ProfileGroups``), then given to every pair
    of their items."""

    groups = ProfileGroups(profiles)
    out: list[PreferBelow] = []
    for i, j, (why, weight, rule) in groups.ordered_pairs(prefer_answer):
        out.append(
            PreferBelow(
                lower=profiles[i].item.id,
                upper=profiles[j].item.id,
                weight=weight,
                reason=why,
                source=SOURCE,
                rule=rule,
            )
        )
    return out


class ProfileGroups:
    """Profiles grouped by what the rules read (properties, label, mass, footprint): a rule is
    evaluated once per pair of groups and its answer holds for every pair of their items, so
    the work grows with the distinct products, not with the square of the items."""

    def __init__(self, profiles: list[Profile]):
        keys: dict[tuple, int] = {}
        self.of = [keys.setdefault((p.props, p.label, p.mass, p.footprint), len(keys)) for p in profiles]
        self.members: list[list[int]] = [[] for _ in keys]
        for i, g in enumerate(self.of):
            self.members[g].append(i)
        self.first = [m[0] for m in self.members]
        self.profiles = profiles

    def table(self, rule: Callable[[Profile, Profile], T | None]) -> list[list[tuple[int, T]]]:
        """Per group: the (other group, answer) where ``rule(group's item, other's item)`` answers."""
        reps = [self.profiles[k] for k in self.first]
        rows: list[list[tuple[int, T]]] = []
        for a in reps:
            row = []
            for g, b in enumerate(reps):
                why = rule(a, b)
                if why is not None:
                    row.append((g, why))
            rows.append(row)
        return rows

    def ordered_pairs(
        self, rule: Callable[[Profile, Profile], T | None], after: bool = False
    ) -> Iterator[tuple[int, int, T]]:
        """(i, j, answer) for every pair of distinct items where ``rule`` answers, in the order
        of a double loop over the items (i outer, j inner); ``after``: only j > i."""
        tab = self.table(rule)
        for i, g in enumerate(self.of):
            hits = [(j, why) for h, why in tab[g] for j in self.members[h]]
            hits.sort(key=lambda jw: jw[0])
            for j, why in hits:
                if j != i and (j > i or not after):
                    yield i, j, why


STACK_RULES: tuple[StackRule, ...] = (heavy_on_fragile, hard_on_soft, poor_base)
HARDWARE_STACK_RULES: tuple[StackRule, ...] = (round_on_round, large_on_small)
CONTACT_RULES: tuple[ContactRule, ...] = (condensation, chemical_near_food, raw_meat_near_ready)


def stack_answer(hardware: bool = False) -> Callable[[Profile, Profile], tuple[str, str] | None]:
    """(bottom, top) -> (reason, rule) of the first stacking rule that fires, or None."""
    stack_rules = STACK_RULES + (HARDWARE_STACK_RULES if hardware else ())

    def stack(b: Profile, t: Profile) -> tuple[str, str] | None:
        for rule in stack_rules:
            if why := rule(b, t):
                return why, rule.__name__
        return None

    return stack


def contact_answer(a: Profile, b: Profile) -> tuple[str, str] | None:
    """(reason, rule) of the first contact rule that fires either way round, or None."""
    for rule in CONTACT_RULES:
        if why := rule(a, b) or rule(b, a):
            return why, rule.__name__
    return None


def derive(
    profiles: list[Profile], hardware: bool = False, gap: float = DEFAULT_CONTACT_GAP
) -> tuple[list[NoStackOn], list[NoContact]]:
    """Apply every rule to every pair (once per pair of distinct profiles); the first rule
    that fires gives the reason."""
    groups = ProfileGroups(profiles)
    ids = [p.item.id for p in profiles]
    stacks = [
        NoStackOn(bottom=ids[b], top=ids[t], reason=why, source=SOURCE, rule=rule)
        for b, t, (why, rule) in groups.ordered_pairs(stack_answer(hardware))
    ]
    contacts = [
        NoContact(a=ids[a], b=ids[b], gap=gap, reason=why, source=SOURCE, rule=rule)
        for a, b, (why, rule) in groups.ordered_pairs(contact_answer, after=True)
    ]
    return stacks, contacts
