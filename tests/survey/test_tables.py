"""Pair counts, the CSV format, merging, and the BoxED importer."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from ipack.errors import SceneError
from ipack.metrics import load_preferences
from ipack.survey import PairCounts, import_boxed, merge_tables, read_counts
from ipack.survey.boxed import class_of
from tests.conftest import run_cli

# the package's copy of shared/data/boxed/preferences_dev.csv (byte-identical)
BUNDLED = Path(__file__).resolve().parents[2] / "src" / "ipack" / "data" / "boxed_preferences_dev.csv"


def test_counts_by_hand(tmp_path):
    pc = PairCounts()
    pc.add_order(["a", "b", "c"])
    pc.add_order(["c", "a", "a"])  # a/a is not counted; c before both a's: 2 pairs
    # pairs: (a,b) 1 of 1; (a,c): a first once (order 1), c first twice -> 1/3; (b,c) 1/1
    assert pc.p("a", "b") == 1.0 and pc.p("b", "a") == 0.0
    assert pc.p("a", "c") == pytest.approx(1 / 3) and pc.n[("a", "c")] == 3
    assert pc.p("c", "a") == pytest.approx(2 / 3)
    path = pc.write(tmp_path / "t.csv")
    rows = list(csv.DictReader(path.read_text().splitlines()))
    assert list(rows[0]) == ["class_a", "class_b", "p_a_below_b", "n", "p_geo_a_below_b", "n_geo"]
    assert len(rows) == 6  # 3 unordered pairs, both orders
    table = load_preferences(path)  # usable by ipack score --prefs
    assert table.below("a", "c") == pytest.approx(0.3333, abs=1e-4)
    back = read_counts(path)
    assert back.first == pc.first and back.n == pc.n


def test_merge_pools_counts(tmp_path):
    a, b = PairCounts(), PairCounts()
    a.add_order(["x", "y"])
    for _ in range(3):
        b.add_order(["y", "x"])
    merged = merge_tables([a.write(tmp_path / "a.csv"), b.write(tmp_path / "b.csv")])
    assert merged.p("x", "y") == 0.25 and merged.n[("x", "y")] == 4  # not (1 + 0) / 2
    r = run_cli(
        "prefs", "merge", str(tmp_path / "a.csv"), str(tmp_path / "b.csv"), "-o", str(tmp_path / "m.csv")
    )
    assert r.returncode == 0, r.stderr
    assert read_counts(tmp_path / "m.csv").n == merged.n


def test_read_counts_rejects_bad_tables(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("class_a,class_b,p_a_below_b,n\nx,y,0.5,4\n")
    with pytest.raises(SceneError, match="complementary"):
        read_counts(p)
    p.write_text("class_a,class_b,p_a_below_b,n\nx,y,abc,4\n")
    with pytest.raises(SceneError, match="bad.csv:2"):
        read_counts(p)


def _write_scene(root: Path, participant: int, scene: int, object_ids: list[str]) -> None:
    d = root / "Dataset" / f"p{participant}_s{scene}"
    d.mkdir(parents=True)
    events = [{"objectName": oid, "placeTranslation": [0.0, 0.0, 0.0]} for oid in object_ids]
    (d / "PickPlace_dataset.json").write_text(json.dumps(events))


def test_boxed_importer_by_hand(tmp_path):
    _write_scene(
        tmp_path,
        1,
        1,
        [
            "004 sugar box(Clone)-1",
            "101 bread(Clone)-2",
            "004 sugar box(Clone)-1",  # re-pick: first placement counts
            "005 tomato soup can-3",
        ],
    )
    _write_scene(tmp_path, 3, 2, ["101 bread(Clone)-9", "004 sugar box(Clone)-8"])
    _write_scene(tmp_path, 2, 1, ["101 bread(Clone)-1", "004 sugar box(Clone)-2"])  # held out
    counts, scenes = import_boxed(tmp_path, "dev")
    assert scenes == 2
    assert counts.n[("004_sugar_box", "101_bread")] == 2
    assert counts.p("004_sugar_box", "101_bread") == 0.5
    assert counts.p("004_sugar_box", "005_tomato_soup_can") == 1.0
    assert counts.p("101_bread", "005_tomato_soup_can") == 1.0
    all_counts, n_all = import_boxed(tmp_path, "all")
    assert n_all == 3 and all_counts.n[("101_bread", "004_sugar_box")] == 3
    assert class_of("004 sugar box(Clone)-8620") == "004_sugar_box"
    with pytest.raises(SceneError, match="no p<participant>"):
        import_boxed(tmp_path / "Dataset" / "p2_s1", "dev")


def test_boxed_importer_reproduces_the_shared_dev_table(tmp_path):
    """Rebuild the dataset layout from scenes_dev.json (classes in packing order), with clone
    suffixes and re-picks as in the real files, import it, and compare with
    preferences_dev.csv: every n equal, every p equal to its 4 printed decimals."""
    meta = json.loads((Path(__file__).parent / "data" / "scenes_dev.json").read_text())
    for sc in meta["scenes"]:
        ids = [f"{c.replace('_', ' ', 1).replace('_', ' ')}(Clone)-{k}" for k, c in enumerate(sc["classes"])]
        if ids:
            ids.insert(min(2, len(ids)), ids[0])  # a re-pick of the first object
        _write_scene(tmp_path, sc["participant"], sc["scene"], ids)
    counts, scenes = import_boxed(tmp_path, "dev")
    assert scenes == len(meta["scenes"])
    out = counts.write(tmp_path / "prefs.csv")
    r = run_cli("prefs", "import-boxed", str(tmp_path), "-o", str(tmp_path / "cli.csv"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cli.csv").read_text() == out.read_text()
    ref = {(r["class_a"], r["class_b"]): r for r in csv.DictReader(BUNDLED.read_text().splitlines())}
    got = {(r["class_a"], r["class_b"]): r for r in csv.DictReader(out.open())}
    assert set(got) == set(ref) and len(ref) == 552
    for key, row in ref.items():
        assert int(got[key]["n"]) == int(row["n"]), key
        assert got[key]["p_a_below_b"] == row["p_a_below_b"], key
