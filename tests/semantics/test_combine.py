"""How written rules and learned constraints combine in ``knowledge`` (the rule wins)."""

import ipack
from ipack import Container, Item, Scene
from ipack.semantics.combine import derive_constraints, dropped_learned
from ipack.semantics.learned import default_model, derive_learned
from ipack.semantics.profile import profile
from ipack.semantics.rules import derive

# the CLI score test's scene: the model puts the (heavier-looking) bread below the can, the
# crush rule keeps the can off the bread
CAN = Item(id="can", name="tomato soup can", category="005_tomato_soup_can", dims=(0.1, 0.1, 0.1))
BREAD = Item(id="bread", name="bread", category="101_bread", dims=(0.1, 0.1, 0.05))
MIXED = [
    Item(id="eggs", name="6 eggs in a carton", dims=(0.155, 0.105, 0.07)),
    Item(id="soup", name="can of soup", dims=(0.066, 0.066, 0.101), mass=0.4),
    Item(id="loaf", name="sliced bread", dims=(0.26, 0.12, 0.12)),
    Item(id="apple", name="apple", dims=(0.075, 0.075, 0.075), mass=0.2),
    Item(id="yogurt", name="yogurt cup", dims=(0.07, 0.07, 0.09), mass=0.15),
    Item(id="peach", name="peach", dims=(0.065, 0.065, 0.06), mass=0.15),
    Item(id="pasta", name="bag of pasta", dims=(0.25, 0.15, 0.06), mass=0.5),
    Item(id="golf", name="golf ball", dims=(0.043, 0.043, 0.043), mass=0.046),
    Item(id="orange", name="orange", dims=(0.073, 0.073, 0.073), mass=0.14),
]


def pairs(cs):
    return {(c.bottom, c.top) for c in cs}


def test_a_learned_constraint_that_would_forbid_both_orders_is_dropped(monkeypatch):
    # the bundled model's P for this pair lies under its hard threshold: use the lowest one
    monkeypatch.setattr("ipack.semantics.learned.HARD_RISK", 0.5)
    profs = [profile(CAN), profile(BREAD)]
    rules, _ = derive(profs)
    learned, _ = derive_learned(profs)
    assert pairs(rules) == {("bread", "can")}  # the can may not rest on the bread
    assert pairs(learned) == {("can", "bread")}  # the model would keep the bread off the can
    stacks, _, soft = derive_constraints(profs, "both")
    assert stacks == rules  # the rule wins: the bread may rest on the can
    assert dropped_learned(rules, learned) == learned
    # ... and the model's objection lives on as a soft weight against the bread on the can
    assert [(s.lower, s.upper, s.rule) for s in soft] == [("bread", "can", "learned_unsure")]
    assert soft[0].weight >= 1 and soft[0].reason.startswith(
        "rather not stacked: 'can' may not rest on 'bread'"
    )


def test_both_never_forbids_more_orders_of_a_pair_than_the_rules_do():
    profs = [profile(it) for it in MIXED]
    rules, _ = derive(profs)
    learned, _ = derive_learned(profs, default_model())
    stacks, _, soft = derive_constraints(profs, "both")
    got, rule_pairs = pairs(stacks), pairs(rules)
    assert rule_pairs <= got  # every rule holds
    for b, t in got:
        if (t, b) in got:  # no allowed order left: only where the rules alone say so
            assert (b, t) in rule_pairs and (t, b) in rule_pairs
    dropped = dropped_learned(rules, learned)
    assert dropped and not pairs(dropped) & (got - rule_pairs)  # the scene exercises the policy
    kept = [c for c in learned if c not in dropped and (c.bottom, c.top) not in rule_pairs]
    assert got == rule_pairs | pairs(kept)  # every other learned constraint is added
    assert not {(s.upper, s.lower) for s in soft} & got  # none weighs against a forbidden order


def test_the_rule_winning_lets_the_pair_share_a_small_box():
    """With both orders forbidden the two items could not share the 0.16 m tall box."""
    sc = Scene(items=[CAN, BREAD], containers=[Container(id="box", dims=(0.1, 0.1, 0.16))])
    p = ipack.plan(sc, "knowledge", solver="cpsat", time_limit=10)
    assert p.status.has_solution
    z = {pl.item_id: pl.position[2] for pl in p.placements}
    assert z["bread"] > z["can"]  # bread on the can, as the rule allows
