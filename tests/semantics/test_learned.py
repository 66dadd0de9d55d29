import json
from importlib import resources

import numpy as np
import pytest

from ipack import Container, Item, Scene
from ipack.errors import IpackError
from ipack.semantics import KnowledgeGenerator, get_generator
from ipack.semantics.combine import JUDGEMENT_RULES, derive_constraints, dropped_learned
from ipack.semantics.features import BASE_SCORE, FEATURES, item_features
from ipack.semantics.kb import Top, default_kb
from ipack.semantics.learned import HARD_P, THETA, StackingModel, default_model, derive_learned
from ipack.semantics.profile import profile
from ipack.semantics.rules import derive

YOGURT = Item(id="yogurt", name="yogurt cup", dims=(0.07, 0.07, 0.09), mass=0.15)
PEACH = Item(id="peach", name="peach", dims=(0.065, 0.065, 0.06), mass=0.15)
PASTA = Item(id="pasta", name="bag of pasta", dims=(0.25, 0.15, 0.06), mass=0.5)
CAN = Item(id="can", name="can of soup", dims=(0.066, 0.066, 0.101), mass=0.4)
EGGS = Item(id="eggs", name="6 eggs in a carton", dims=(0.155, 0.105, 0.07))
BLEACH = Item(id="bleach", name="Domestos bleach", dims=(0.098, 0.065, 0.25))
APPLE = Item(id="apple", name="apple", dims=(0.075, 0.075, 0.075), mass=0.2)
BREAD = Item(id="bread", name="sliced bread", dims=(0.26, 0.12, 0.12))


def scene(*items):
    return Scene(items=items, containers=[Container(id="b", dims=(0.6, 0.4, 0.4))])


def hard(d):
    return {(c.bottom, c.top): c for c in d.constraints.no_stack_on}


def test_every_class_has_the_model_features():
    kb = default_kb()
    tops = {c.props.top for c in kb.classes.values()}
    assert tops == set(Top)  # every base kind occurs in the knowledge base
    assert kb.get("yogurt_cup").props.top is Top.LIDDED and kb.get("pasta_bag").props.top is Top.DEFORMABLE
    assert BASE_SCORE[Top.LIDDED] < BASE_SCORE[Top.ROUND] < BASE_SCORE[Top.FLAT]
    f = item_features(profile(YOGURT))
    assert f.shape == (len(FEATURES),) and np.all(np.isfinite(f))


def test_probabilities_are_complementary():
    m = default_model()
    a, b = profile(YOGURT), profile(PEACH)
    assert m.p_below(a, b) + m.p_below(b, a) == pytest.approx(1.0)
    assert sum(m.contributions(a, b).values()) == pytest.approx(m.score(a) - m.score(b))


def test_unseen_classes_fruit_on_a_lidded_cup_and_a_can_on_bagged_pasta():
    """Neither a yogurt cup nor a bag of pasta is a BoxED class: the features carry the model."""
    d = KnowledgeGenerator(mode="learned").generate(scene(YOGURT, PEACH, PASTA, CAN))
    stacks = hard(d)
    peach_on_cup = stacks[("yogurt", "peach")]
    assert peach_on_cup.rule == "learned_order" and peach_on_cup.source == "knowledge"
    assert "P(person puts the yogurt cup above)" in peach_on_cup.reason
    assert "the yogurt cup stands upright" in peach_on_cup.reason  # the features that drove it
    assert ("peach", "yogurt") not in stacks  # the way round people accept stays allowed
    can_on_pasta = stacks[("pasta", "can")]
    assert "gives way" in can_on_pasta.reason and ("can", "pasta") not in stacks
    p = float(peach_on_cup.reason.split("above) ")[1].split(";")[0])
    assert p >= default_model().hard_p >= HARD_P
    assert not d.constraints.no_contact  # learned only: no hygiene rules


def test_soft_preferences_follow_the_model():
    m = default_model()
    can, peach = profile(CAN), profile(PEACH)
    q = m.p_below(can, peach)
    _, soft = derive_learned([can, peach], m)
    by_rule = {s.rule: s for s in soft}
    against = by_rule["learned_below"]  # the can rather below the peach
    assert (against.lower, against.upper) == ("can", "peach") and q > 0.5
    assert against.weight == m.risk_weight(1 - q) >= 1
    if "learned_unsure" in by_rule:  # people may reject the peach on the can too
        unsure = by_rule["learned_unsure"]
        assert (unsure.lower, unsure.upper) == ("peach", "can")
        assert unsure.weight == m.risk_weight(q) < against.weight
    assert set(by_rule) <= {"learned_below", "learned_unsure"}


def test_soft_weights_grow_with_the_risk_that_people_reject_a_stacking():
    m = default_model()
    ws = [m.risk_weight(p) for p in (0.1, 0.3, 0.4, 0.5, 0.6, 0.99)]
    assert ws == sorted(ws, reverse=True) and ws[-1] == 0 and ws[2] == 10  # at P = THETA: 50 %
    normal = StackingModel(m.features, m.mean, m.scale, m.coef, sigma=m.sigma)  # no tail
    wide = StackingModel(m.features, m.mean, m.scale, m.coef, sigma=2 * m.sigma)
    assert wide.risk_weight(0.7) > normal.risk_weight(0.7)  # a less certain model weighs more orders
    spread = StackingModel(m.features, m.mean, m.scale, m.coef, tail=tuple(2 * v for v in m.tail))
    assert spread.risk_weight(0.7) > m.risk_weight(0.7)


def test_risk_reads_the_empirical_spread_of_held_out_people():
    m = default_model()
    # symmetric (both orders of every pair), sorted, with tails heavier than a normal spread
    assert len(m.tail) == 99 and list(m.tail) == sorted(m.tail)
    assert all(a == pytest.approx(-b, abs=1e-6) for a, b in zip(m.tail, reversed(m.tail)))
    normal = StackingModel(m.features, m.mean, m.scale, m.coef, sigma=m.sigma)
    assert m.risk(0.85) > normal.risk(0.85) > 0  # a confident verdict is wrong more often
    # risk(p) is the share of held-out residuals under THETA - p
    flat = StackingModel(m.features, m.mean, m.scale, m.coef, tail=tuple((i - 49) / 100 for i in range(99)))
    assert flat.risk(THETA) == pytest.approx(0.5) and flat.risk(THETA + 0.2) == pytest.approx(0.3, abs=0.011)
    assert flat.risk(THETA + 0.6) == 0 and flat.risk(THETA - 0.6) == 1
    back = StackingModel.from_json(m.to_json())
    assert back.tail == pytest.approx(m.tail) and back.risk(0.7) == pytest.approx(m.risk(0.7))
    bad = m.to_json() | {"tail": [0.1, -0.1]}
    with pytest.raises(IpackError, match="tail"):
        StackingModel.from_json(bad)


def test_rules_mode_is_the_written_rules_only():
    sc = scene(EGGS, CAN, BREAD, BLEACH, APPLE)
    profs = [profile(it) for it in sc.items]
    stacks, contacts = derive(profs)
    d = get_generator("knowledge:rules").generate(sc)
    assert list(d.constraints.no_stack_on) == stacks and list(d.constraints.no_contact) == contacts
    assert {s.rule for s in d.constraints.prefer_below} <= {"sturdy_below", "large_below"}
    assert get_generator("knowledge:rules").name == "knowledge:rules"


def test_both_keeps_every_rule_and_adds_the_learned_constraints():
    sc = scene(EGGS, CAN, BREAD, BLEACH, APPLE, YOGURT, PEACH, PASTA)
    profs = [profile(it) for it in sc.items]
    rules, contacts = derive(profs)
    m = default_model()
    stacks, cont, soft = derive_constraints(profs, "both", model=m)
    pairs = {(c.bottom, c.top) for c in stacks}
    assert cont == contacts and all((c.bottom, c.top) in pairs for c in rules)  # rules win
    learned, _ = derive_learned(profs, m)
    dropped = dropped_learned(rules, learned)  # would leave their pair no order (rule wins)
    rule_pairs = {(c.bottom, c.top) for c in rules}
    assert all((c.bottom, c.top) in pairs for c in learned if c not in dropped)
    assert len(stacks) > len(rules)
    assert all((c.bottom, c.top) not in pairs - rule_pairs for c in dropped)
    assert {s.rule for s in soft} <= {"learned_below", "learned_unsure"}
    forbidden = pairs
    assert not any((s.upper, s.lower) in forbidden for s in soft)  # none weighs against a forbidden order
    assert get_generator("knowledge").generate(sc).constraints.no_stack_on == tuple(stacks)


def test_judgement_rules_can_be_let_yield_to_a_confident_model():
    sc = scene(EGGS, CAN, BREAD, BLEACH, APPLE, YOGURT, PEACH, PASTA)
    profs = [profile(it) for it in sc.items]
    rules, _ = derive(profs)
    m = default_model()
    stacks, _, _ = derive_constraints(profs, "both", model=m, yielding=JUDGEMENT_RULES)
    kept = {(c.bottom, c.top, c.rule) for c in stacks}
    by_id = {p.item.id: p for p in profs}
    overruled = 0
    for c in rules:
        drop = c.rule in JUDGEMENT_RULES and m.p_below(by_id[c.bottom], by_id[c.top]) >= m.hard_p
        overruled += drop
        assert ((c.bottom, c.top, c.rule) in kept) != drop
    assert overruled > 0  # the scene exercises the branch


def test_unknown_mode_is_one_clear_error():
    with pytest.raises(IpackError, match="unknown knowledge mode 'bogus'"):
        get_generator("knowledge:bogus")


def test_bundled_model_file_is_valid_and_bad_files_are_rejected():
    data = json.loads(resources.files("ipack.data").joinpath("stacking_model.json").read_text("utf-8"))
    m = StackingModel.from_json(data)
    assert m.features == FEATURES and "BoxED" in m.meta["data"]
    with pytest.raises(IpackError, match="differ from ipack's"):
        StackingModel.from_json({**data, "features": data["features"][:-1]})
    with pytest.raises(IpackError, match="one value per feature"):
        StackingModel.from_json({**data, "coef": data["coef"][:-1]})
    with pytest.raises(IpackError, match="malformed"):
        StackingModel.from_json({"features": data["features"]})


def test_constraints_command_shows_probability_and_features(tmp_path):
    from tests.conftest import run_cli

    path = tmp_path / "s.yaml"
    path.write_text(
        "items:\n"
        "  - {id: yogurt, name: yogurt cup, dims: [0.07, 0.07, 0.09], mass: 0.15}\n"
        "  - {id: peach, name: peach, dims: [0.065, 0.065, 0.06], mass: 0.15}\n"
        "  - {id: pasta, name: bag of pasta, dims: [0.25, 0.15, 0.06], mass: 0.5}\n"
        "  - {id: soup, name: can of tomato soup, dims: [0.066, 0.066, 0.101], mass: 0.35}\n"
        "containers:\n  - {id: box, dims: [0.4, 0.3, 0.25]}\n"
    )

    def learned(spec):
        r = run_cli("constraints", str(path), "-c", spec, "--json")
        assert r.returncode == 0, r.stderr
        out = json.loads(r.stdout)["constraints"]["no_stack_on"]
        return {(c["bottom"], c["top"]): c["reason"] for c in out if c["rule"] == "learned_order"}

    alone, both = learned("knowledge:learned"), learned("knowledge")
    assert "P(person puts the yogurt cup above) 0." in alone[("yogurt", "peach")]
    # the written rules keep the firm cup off the soft peach, so 'knowledge' lets the peach
    # rest on the cup rather than forbid both orders (the rule wins)
    assert ("yogurt", "peach") not in both
    assert "gives way under a load" in both[("pasta", "soup")]


def test_hard_constraints_only_where_unseen_people_likely_reject_the_other_order(monkeypatch):
    import ipack.semantics.learned as learned

    m = default_model()
    monkeypatch.setattr(learned, "HARD_RISK", 0.5)
    assert m.hard_p == pytest.approx(HARD_P)  # HARD_RISK 0.5: P >= 0.6 whatever sigma
    monkeypatch.setattr(learned, "HARD_RISK", 0.8)
    HARD_RISK = learned.HARD_RISK
    # the hard threshold grows with the spread of unseen people's P: 1 - THETA + sigma z
    assert HARD_P < m.hard_p < 1
    assert m.risk(1 - m.hard_p) == pytest.approx(HARD_RISK, abs=1e-6)
    normal = StackingModel(m.features, m.mean, m.scale, m.coef, sigma=m.sigma)  # no tail
    assert normal.risk(1 - normal.hard_p) == pytest.approx(HARD_RISK, abs=1e-9)
    sure = StackingModel(m.features, m.mean, m.scale, m.coef, sigma=1e-3)
    assert sure.hard_p == pytest.approx(HARD_P, abs=0.01)  # a model people never stray from
    wide = StackingModel(m.features, m.mean, m.scale, m.coef, sigma=2 * m.sigma)
    assert wide.hard_p > m.hard_p
    # between HARD_P and hard_p a verdict is a soft weight only
    profs = [profile(it) for it in scene(EGGS, CAN, BREAD, APPLE, YOGURT, PEACH, PASTA).items]
    hard_default, soft_default = derive_learned(profs, m)
    hard_low, _ = derive_learned(profs, m, hard_p=HARD_P)
    assert len(hard_default) < len(hard_low)
    by_id = {p.item.id: p for p in profs}
    assert all(m.p_below(by_id[c.top], by_id[c.bottom]) >= m.hard_p for c in hard_default)
    moved = {(c.top, c.bottom) for c in hard_low} - {(c.top, c.bottom) for c in hard_default}
    assert moved and moved <= {(c.lower, c.upper) for c in soft_default}  # still weighed against


def test_a_verdict_people_may_well_reverse_is_a_soft_weight_not_a_hard_constraint():
    # the bundled model puts the soup can below the coffee can with P 0.63: unseen people
    # reject the coffee can below with a chance under HARD_RISK 0.65, so no hard constraint,
    # only a weight against it (HARD_RISK 0.5 made it hard: P >= 0.6)
    soup = Item(id="soup", name="can of tomato soup", dims=(0.1, 0.08, 0.06))
    coffee = Item(id="coffee", name="coffee can", dims=(0.1, 0.08, 0.06))
    m = default_model()
    a, b = (profile(it) for it in (soup, coffee))
    q = max(m.p_below(a, b), 1 - m.p_below(a, b))
    assert HARD_P <= q < m.hard_p
    hard, soft = derive_learned([a, b], m)
    assert not hard and soft
