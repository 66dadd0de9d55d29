"""``derive_learned`` evaluates once per feature group and expands: same result as per pair."""

from ipack import Item
from ipack.model import NoStackOn, PreferBelow
from ipack.semantics.learned import default_model, derive_learned, feature_groups, learned_pairs, why
from ipack.semantics.profile import profile

BASE = [
    Item(id="soup", name="can of soup", dims=(0.066, 0.066, 0.101), mass=0.4),
    Item(id="peach", name="peach", dims=(0.065, 0.065, 0.06), mass=0.15),
    Item(id="yogurt", name="yogurt cup", dims=(0.07, 0.07, 0.09), mass=0.15),
    Item(id="pasta", name="bag of pasta", dims=(0.25, 0.15, 0.06), mass=0.5),
    Item(id="eggs", name="6 eggs in a carton", dims=(0.155, 0.105, 0.07)),
]


def interleaved():
    """Copies of each item in turn (groups interleave in the list), one copy heavier."""
    out = [it.model_copy(update={"id": f"{it.id}{k}"}) for k in range(3) for it in BASE]
    out.append(BASE[0].model_copy(update={"id": "soup-heavy", "mass": 0.8}))
    return [profile(it) for it in out]


def per_pair(profiles, model):
    """The straightforward reference: every item pair evaluated on its own."""
    hard, soft = [], []
    for lo, up, q in learned_pairs(profiles, model):
        if lo.item.id.rstrip("0123456789") == up.item.id.rstrip("0123456789"):
            continue  # copies of one item
        reason, lo_id, up_id = why(model, lo, up), lo.item.id, up.item.id
        if q >= model.hard_p:
            text = f"{lo.label} on {up.label}: P(person puts the {up.label} above) {q:.2f}; {reason}"
            hard.append(
                NoStackOn(bottom=up_id, top=lo_id, reason=text, source="knowledge", rule="learned_order")
            )
        if w := model.risk_weight(1 - q):
            text = f"P(person puts the {lo.label} below) {q:.2f}; {reason}"
            soft.append(
                PreferBelow(
                    lower=lo_id, upper=up_id, weight=w, reason=text, source="knowledge", rule="learned_below"
                )
            )
        if w := model.risk_weight(q):
            text = (
                f"rather not stacked: P(person puts the {lo.label} below the {up.label}) only {q:.2f}, "
                "people may reject either order"
            )
            soft.append(
                PreferBelow(
                    lower=up_id, upper=lo_id, weight=w, reason=text, source="knowledge", rule="learned_unsure"
                )
            )
    return hard, soft


def test_grouped_evaluation_equals_the_per_pair_result():
    profs, m = interleaved(), default_model()
    groups = feature_groups(profs)
    assert len(groups) == len(BASE) + 1 and sorted(i for g in groups for i in g) == list(range(len(profs)))
    hard, soft = derive_learned(profs, m)
    ref_hard, ref_soft = per_pair(profs, m)
    assert hard and {s.rule for s in soft} == {"learned_below", "learned_unsure"}
    assert hard == ref_hard and soft == ref_soft  # same constraints, same order


def test_copies_of_one_item_never_constrain_each_other():
    soup = [profile(BASE[0].model_copy(update={"id": f"s{k}"})) for k in range(4)]
    assert len(feature_groups(soup)) == 1
    assert derive_learned(soup) == ([], [])
