"""How the written rules and the learned stacking model combine (generator ``knowledge``).

Modes: ``rules`` (the written rules only, ipack's behaviour before the model), ``learned``
(the model's stacking constraints and preferences only) and ``both`` (the default):

* hygiene rules (``condensation``, ``chemical_near_food``, ``raw_meat_near_ready``), the crush
  limit (``heavy_on_fragile``) and the hardware-mode stability rules always hold: the data say
  nothing about them, and no preference may damage a product;
* so do the stacking rules ``hard_on_soft`` and ``poor_base``: where the model says people
  put ``top`` on ``bottom`` and a rule forbids it, the rule wins (letting the model overrule
  them, ``yielding=JUDGEMENT_RULES``, scored worse on held-out participants: aC 0.50 against
  0.20 for the rules alone, ``bench semantics --split participants --n 5 --seed 1``);
* a learned hard constraint is added only where it leaves its pair an allowed order: it
  forbids the way round people reject, so it is dropped where a written rule forbids the other
  way round. Example: the model puts a (heavy-looking) loaf below a can of soup and would keep
  the bread off the can, while ``heavy_on_fragile`` keeps the can off the bread; the rule wins
  and the bread may rest on the can, instead of the two not stacking at all, which costs
  density and can make a scene need a larger box (``dropped_learned`` lists such pairs);
* soft ``prefer_below`` come from the model alone (they replace ``sturdy_below`` and
  ``large_below``, which order items by a hand-written base score), weighted by the risk that
  people reject the stacking they weigh against (``learned.StackingModel.risk_weight``). They
  are kept where a hard constraint leaves the stacking they penalise as the pair's only one
  (``not_moot``): a dropped learned constraint lives on as a soft "rather not stacked" (the
  bread on the can above), which costs no box size.
"""

from __future__ import annotations

from typing import TypeVar

from ipack.errors import IpackError
from ipack.model import Constraints, NoContact, NoStackOn, PreferBelow
from ipack.model.constraints import ClassNoContact, ClassNoStackOn, ClassPreferBelow, ItemClass, class_ends
from ipack.semantics.learned import StackingModel, default_model, derive_learned, group_decisions
from ipack.semantics.profile import Profile
from ipack.semantics.rules import (
    SOURCE,
    contact_answer,
    derive,
    derive_preferences,
    prefer_answer,
    stack_answer,
)
from ipack.typed import DEFAULT_CONTACT_GAP

MODES = ("both", "rules", "learned")
#: rule of a learned preference against a pair's only allowed stacking ("rather not stacked")
UNSURE = "learned_unsure"
#: stacking rules the model could overrule (``derive_constraints(yielding=...)``; off by default)
JUDGEMENT_RULES = frozenset({"hard_on_soft", "poor_base"})

#: a preference between two items or between two classes of items (the same logic holds)
Soft = TypeVar("Soft", PreferBelow, ClassPreferBelow)
Hard = NoStackOn | ClassNoStackOn


def derive_constraints(
    profiles: list[Profile],
    mode: str = "both",
    hardware: bool = False,
    preferences: bool = True,
    model: StackingModel | None = None,
    yielding: frozenset[str] = frozenset(),
) -> tuple[list[NoStackOn], list[NoContact], list[PreferBelow]]:
    """Hard stacking constraints, no-contact constraints and soft preferences for ``mode``;
    in ``both`` a rule named in ``yielding`` is dropped where the model gives P(bottom below
    top) >= ``model.hard_p``."""
    if mode not in MODES:
        raise IpackError(f"unknown knowledge mode '{mode}'; choose one of {list(MODES)}")
    if mode == "rules":
        stacks, contacts = derive(profiles, hardware=hardware)
        return stacks, contacts, agreeing(derive_preferences(profiles) if preferences else [], stacks)
    model = model or default_model()
    learned_hard, learned_soft = derive_learned(profiles, model)
    soft = learned_soft if preferences else []
    if mode == "learned":
        return learned_hard, [], not_moot(soft, learned_hard)
    stacks, contacts = derive(profiles, hardware=hardware)
    by_id = {p.item.id: p for p in profiles}
    kept = [
        c
        for c in stacks
        if c.rule not in yielding or model.p_below(by_id[c.bottom], by_id[c.top]) < model.hard_p
    ]
    have = {(c.bottom, c.top) for c in kept}
    kept += [c for c in learned_hard if not _conflicts(c, have)]
    return kept, contacts, not_moot(soft, kept)


def not_moot(soft: list[Soft], hard: list[NoStackOn] | list[ClassNoStackOn]) -> list[Soft]:
    """The learned preferences a hard constraint does not make moot: 'lower rather below
    upper' weighs against lower resting on upper, so it is dropped only where lower may not
    rest on upper anyway. Where upper may not rest on lower it stays, as rule ``learned_unsure``
    with a reason that says so: it weighs against the one stacking left (a dropped learned
    constraint lives on as 'rather not stacked')."""
    forbidden = {(c.bottom, c.top) for c in hard}
    out = []
    for c in soft:
        if (c.upper, c.lower) in forbidden:
            continue
        if (c.lower, c.upper) in forbidden and c.rule != UNSURE:  # read as what it does
            if isinstance(c, ClassPreferBelow):
                ends = f"items of class '{c.upper}' may not rest on those of '{c.lower}'"
            else:
                ends = f"'{c.upper}' may not rest on '{c.lower}'"
            why = f"rather not stacked: {ends}, people may reject the reverse"
            c = c.model_copy(update={"rule": UNSURE, "reason": f"{why}; {c.reason}"})
        out.append(c)
    return out


def _conflicts(c: Hard, forbidden: set[tuple[str, str]]) -> bool:
    """The learned ``c`` repeats a rule or would leave its pair no stacking order."""
    return (c.bottom, c.top) in forbidden or (c.top, c.bottom) in forbidden


def dropped_learned(rules: list[NoStackOn], learned: list[NoStackOn]) -> list[NoStackOn]:
    """The learned hard constraints that ``both`` drops because a rule forbids the other order."""
    forbidden = {(c.bottom, c.top) for c in rules}
    return [c for c in learned if (c.top, c.bottom) in forbidden]


def agreeing(soft: list[Soft], hard: list[NoStackOn] | list[ClassNoStackOn]) -> list[Soft]:
    """The preferences no hard rule contradicts: 'lower rather below upper' is dropped where
    upper may not rest on lower (e.g. no 'toilet paper rather below eggs' when eggs may not
    go on it)."""
    forbidden = {(c.bottom, c.top) for c in hard}
    return [c for c in soft if (c.lower, c.upper) not in forbidden]


def profile_classes(profiles: list[Profile]) -> list[list[int]]:
    """Indices of ``profiles`` grouped by everything the rules and the model read (label,
    mass, dims, knowledge-base properties), in order of first appearance: the partition that
    both ``rules.ProfileGroups`` and ``learned.feature_groups`` refine to."""
    groups: dict[tuple[object, ...], list[int]] = {}
    for i, p in enumerate(profiles):
        groups.setdefault((p.label, p.mass, tuple(p.item.dims), p.props), []).append(i)
    return list(groups.values())


def derive_classes(
    profiles: list[Profile],
    mode: str = "both",
    hardware: bool = False,
    preferences: bool = True,
    model: StackingModel | None = None,
    yielding: frozenset[str] = frozenset(),
) -> Constraints:
    """``derive_constraints`` between classes of items (``profile_classes``): the same
    constraints, each stored once per pair of classes instead of once per item pair, so the
    work and the output grow with the distinct products, not with the square of the items
    (``Constraints.expanded`` gives the item pairs)."""
    if mode not in MODES:
        raise IpackError(f"unknown knowledge mode '{mode}'; choose one of {list(MODES)}")
    groups = profile_classes(profiles)
    reps = [profiles[g[0]] for g in groups]
    cid = [f"c{k + 1}:{p.label}" for k, p in enumerate(reps)]
    classes = tuple(
        ItemClass(id=cid[k], items=tuple(profiles[i].item.id for i in g)) for k, g in enumerate(groups)
    )
    # class pairs with at least one pair of distinct items: (g, h) with g != h, or a class of copies
    pairs = [(g, h) for g in range(len(groups)) for h in range(len(groups)) if g != h or len(groups[g]) > 1]
    rule_stacks: list[ClassNoStackOn] = []
    contacts: list[ClassNoContact] = []
    rule_soft: list[ClassPreferBelow] = []
    if mode != "learned":
        stack = stack_answer(hardware)
        for g, h in pairs:
            if (st := stack(reps[g], reps[h])) is not None:
                rule_stacks.append(
                    ClassNoStackOn(bottom=cid[g], top=cid[h], reason=st[0], source=SOURCE, rule=st[1])
                )
            if g <= h and (ct := contact_answer(reps[g], reps[h])) is not None:
                contacts.append(
                    ClassNoContact(
                        a=cid[g], b=cid[h], gap=DEFAULT_CONTACT_GAP, reason=ct[0], source=SOURCE, rule=ct[1]
                    )
                )
            if mode == "rules" and preferences and (pf := prefer_answer(reps[g], reps[h])) is not None:
                rule_soft.append(
                    ClassPreferBelow(
                        lower=cid[g], upper=cid[h], weight=pf[1], reason=pf[0], source=SOURCE, rule=pf[2]
                    )
                )
    if mode == "rules":
        return _class_constraints(classes, [*rule_stacks, *contacts, *agreeing(rule_soft, rule_stacks)])
    m = model or default_model()
    learned_hard, learned_soft = _learned_classes(profiles, groups, cid, m)
    kept_soft = learned_soft if preferences else []
    if mode == "learned":
        return _class_constraints(classes, [*learned_hard, *not_moot(kept_soft, learned_hard)])
    index = {c: k for k, c in enumerate(cid)}
    kept = [
        c
        for c in rule_stacks
        if c.rule not in yielding or m.p_below(reps[index[c.bottom]], reps[index[c.top]]) < m.hard_p
    ]
    have = {(c.bottom, c.top) for c in kept}
    kept += [c for c in learned_hard if not _conflicts(c, have)]
    return _class_constraints(classes, [*kept, *contacts, *not_moot(kept_soft, kept)])


def _learned_classes(
    profiles: list[Profile], groups: list[list[int]], cid: list[str], model: StackingModel
) -> tuple[list[ClassNoStackOn], list[ClassPreferBelow]]:
    """The learned model's constraints and preferences between classes (``derive_learned``)."""
    of = {g[0]: k for k, g in enumerate(groups)}
    hard: list[ClassNoStackOn] = []
    soft: list[ClassPreferBelow] = []
    for g in group_decisions(profiles, model, None, groups):
        lo, up = profiles[g.lower[0]], profiles[g.upper[0]]
        clo, cup = cid[of[g.lower[0]]], cid[of[g.upper[0]]]
        if g.hard:
            text = f"{lo.label} on {up.label}: P(person puts the {up.label} above) {g.p:.2f}; {g.reason}"
            hard.append(ClassNoStackOn(bottom=cup, top=clo, reason=text, source=SOURCE, rule="learned_order"))
        if g.against:
            text = f"P(person puts the {lo.label} below) {g.p:.2f}; {g.reason}"
            soft.append(
                ClassPreferBelow(
                    lower=clo, upper=cup, weight=g.against, reason=text, source=SOURCE, rule="learned_below"
                )
            )
        if g.unsure:
            text = (
                f"rather not stacked: P(person puts the {lo.label} below the {up.label}) only {g.p:.2f}, "
                f"people may reject either order"
            )
            soft.append(
                ClassPreferBelow(
                    lower=cup, upper=clo, weight=g.unsure, reason=text, source=SOURCE, rule=UNSURE
                )
            )
    return hard, soft


def _class_constraints(
    classes: tuple[ItemClass, ...], between: list[ClassNoStackOn | ClassNoContact | ClassPreferBelow]
) -> Constraints:
    """The classes that ``between`` names, and ``between``."""
    used = {e for c in between for e in class_ends(c)}
    return Constraints(classes=tuple(c for c in classes if c.id in used), class_constraints=tuple(between))
