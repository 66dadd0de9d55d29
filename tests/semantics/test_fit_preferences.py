import json

import numpy as np
import pytest

from ipack.semantics.fit_preferences import (
    boxed_profiles,
    csv_table,
    dev_scenes,
    fit_model,
    inner_spread,
    main,
    pair_table,
    residual_tail,
)
from ipack.semantics.learned import StackingModel, default_model


def test_pair_table_from_the_scenes_reproduces_the_dev_table():
    ours, dev = pair_table(dev_scenes()), csv_table()
    assert set(ours) == set(dev) and len(dev) == 552
    for key, (k, n) in dev.items():
        assert ours[key][1] == n
        assert ours[key][0] / n == pytest.approx(k / n, abs=1e-4)


def test_boxed_classes_are_profiled_through_the_knowledge_base():
    prof = boxed_profiles()
    assert len(prof) == 24 and all(p.match.class_id for p in prof.values())
    assert prof["012_strawberry"].match.class_id == "strawberry_loose"  # one berry, not a punnet
    assert prof["002_master_chef_can"].mass_source == "scene"


def test_shipped_model_is_the_fit_of_the_dev_table():
    m = fit_model(csv_table())
    assert np.allclose(m.coef, default_model().coef, atol=1e-4)
    assert np.allclose(m.scale, default_model().scale, atol=1e-4)


def test_held_out_classes_never_reach_the_fit():
    table = csv_table()
    held = {"013_apple", "101_bread"}
    keep = set(boxed_profiles()) - held
    m = fit_model(table, classes=keep)
    # rewrite every pair involving a held-out class: the model must not change
    flipped = {k: ((v[1] - v[0], v[1]) if k[0] in held or k[1] in held else v) for k, v in table.items()}
    m2 = fit_model(flipped, classes=keep)
    assert np.allclose(m.coef, m2.coef) and m.meta["classes"] == 22
    assert not np.allclose(m.coef, fit_model(flipped).coef)  # ... whereas a fit on all classes does


def test_fit_script_writes_a_loadable_model(tmp_path, capsys):
    out = tmp_path / "m.json"
    main(["--out", str(out), "--c", "0.5"])

    m = StackingModel.from_json(json.loads(out.read_text()))
    assert m.meta["C"] == 0.5 and "552 ordered pairs" in capsys.readouterr().out
    assert 0.05 < m.sigma < 0.5 and "inner CV" in m.meta["sigma"]


def test_inner_sigma_reads_only_the_scenes_it_is_given():
    scenes = list(dev_scenes())
    odd = [s for s in scenes if s.participant % 4 == 1]
    rest = [s for s in scenes if s.participant % 4 != 1]
    a = inner_spread(odd, folds=2)[0]
    assert 0.05 < a < 0.5 and a == inner_spread(odd, folds=2)[0]  # deterministic
    assert a != inner_spread(rest, folds=2)[0]
    # unseen classes too: leaves classes out of each inner fit and scores only their pairs
    assert 0.05 < inner_spread(odd, hold_classes=6, folds=2)[0] < 0.5


def test_shipped_model_carries_its_inner_cv_sigma():
    m = default_model()
    assert 0.1 < m.sigma < 0.4 and "inner CV" in m.meta["sigma"]


def test_residual_tail_is_the_symmetric_weighted_spread_of_held_out_residuals():
    tail = residual_tail(np.array([0.3, 0.1]), np.array([1.0, 3.0]), k=4)
    assert list(tail) == sorted(tail) and tail == pytest.approx(tuple(-v for v in reversed(tail)))
    # weighted mid-ranks -0.3: 1/16, -0.1: 5/16, 0.1: 11/16, 0.3: 15/16; levels 1/8 ... 7/8
    assert tail == pytest.approx((-0.25, -1 / 15, 1 / 15, 0.25))
    odd = [s for s in dev_scenes() if s.participant % 4 == 1]
    sigma, inner = inner_spread(odd, folds=2)
    assert 0.05 < sigma < 0.5 and len(inner) == 99
    assert inner != inner_spread([s for s in dev_scenes() if s.participant % 4 != 1], folds=2)[1]


def test_the_shipped_model_file_is_what_the_shipped_script_writes(tmp_path, capsys):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "scripts" / "fit_stacking_model.py"
    spec = importlib.util.spec_from_file_location("fit_stacking_model", path)
    assert spec and spec.loader
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.main(["--check"]) == 0  # a fresh fit gives the shipped file byte for byte
    assert "identical to a fresh fit" in capsys.readouterr().out
    assert script.main(["--check", "--c", "0.5"]) == 1  # ... and the check can fail
