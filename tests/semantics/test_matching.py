"""Open-vocabulary matching on a set of real product names (English, German, French, brands)."""

import csv
from pathlib import Path

import pytest

from ipack.semantics import Matcher, default_kb, match_name, normalize

NAMES = list(csv.DictReader((Path(__file__).parent / "product_names.csv").open(encoding="utf-8")))


def test_test_set_is_large_and_valid():
    assert len(NAMES) >= 100
    kb = default_kb()
    assert all(r["expected"] in kb.classes for r in NAMES)


def test_matching_accuracy(capsys):
    hits = [match_name(r["name"]).class_id == r["expected"] for r in NAMES]
    acc = sum(hits) / len(hits)
    with capsys.disabled():
        print(f"\nopen-vocabulary matching accuracy: {sum(hits)}/{len(hits)} = {acc:.1%}")
    assert acc >= 0.95


@pytest.mark.parametrize(
    "raw,norm",
    [
        ("Bio Vollmilch 1L", "vollmilch"),
        ("frozen spinach 450 g", "frozen spinach"),
        ("Äpfel", "aepfel"),
        ("Lait demi-écrémé", "lait demi ecreme"),
        ("Strawberries", "strawberry"),
        ("Tomatoes 6 x 100g", "tomato"),
    ],
)
def test_normalize(raw, norm):
    assert normalize(raw) == norm


@pytest.mark.parametrize("name", ["", "   ", "???", "zzqx vrrp", "🍌" * 3, "x" * 5000])
def test_unknown_or_odd_names_never_crash(name):
    m = match_name(name)
    assert m.class_id is None or 0 < m.confidence <= 1


def test_confidence_orders_exact_above_fuzzy():
    exact = match_name("strawberries")
    fuzzy = match_name("strawbery")  # typo
    assert exact.method == "exact" and exact.confidence == 1.0
    assert fuzzy.class_id == "strawberries" and fuzzy.method == "fuzzy"
    assert fuzzy.confidence < exact.confidence


def test_threshold_rejects_weak_matches():
    name = "Tiefkühlpizza Margherita"  # a partial (token) match, confidence < 0.9
    assert 0.6 <= match_name(name).confidence < 0.9
    assert Matcher(threshold=0.99).match(name).class_id is None


def test_holdout_accuracy(capsys):
    """Names written after the matcher was tuned and never used to tune it."""
    path = Path(__file__).parent / "product_names_holdout.csv"
    rows = list(csv.DictReader(path.open(encoding="utf-8")))
    hits = sum(match_name(r["name"]).class_id == r["expected"] for r in rows)
    with capsys.disabled():
        print(f"\nhold-out matching accuracy: {hits}/{len(rows)} = {hits / len(rows):.1%}")
    assert len(rows) >= 50 and hits / len(rows) >= 0.8
