"""Fit the learned stacking model on human packing data (needs ``pip install -e ".[fit]"``).

``python -m ipack.semantics.fit_preferences [--out FILE] [--c C]`` refits the bundled model
``ipack/data/stacking_model.json`` on the BoxED dev table. The benchmark
(``ipack bench semantics --split ...``) refits it per fold with ``fit_model`` on the training
part only. Planning never imports this module.

Data: ``boxed_preferences_dev.csv`` (P(a below b) from packing order, BoxED dev participants)
or, for any subset of participants or classes, ``pair_table`` over the dev scenes
(``boxed_scenes_dev.json``); both count instance pairs the same way.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, replace
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ipack.errors import MissingDependencyError
from ipack.model import Item
from ipack.semantics.features import FEATURES, item_features
from ipack.semantics.learned import DEFAULT_SIGMA, MODEL_FILE, StackingModel, tail_levels
from ipack.semantics.profile import Profile, profile

#: Names under which BoxED objects are matched into the knowledge base where the readable
#: name would pick the wrong product (BoxED's strawberry is one berry, not a punnet).
BOXED_NAMES = {"012_strawberry": "single strawberry"}

#: L2 regularisation of the logistic regression (scikit-learn's C, on standardised features).
DEFAULT_C = 1.0
#: Quantiles of the held-out residuals kept in a model's ``tail``.
TAIL_POINTS = 99

#: (a, b) -> (instance pairs with a packed first, instance pairs of a and b)
PairTable = dict[tuple[str, str], tuple[float, int]]


@dataclass(frozen=True)
class DevScene:
    """One BoxED dev scene: participant number and classes in packing order."""

    participant: int
    classes: tuple[str, ...]


def _data_text(name: str) -> str:
    return resources.files("ipack.data").joinpath(name).read_text("utf-8")


@lru_cache(maxsize=1)
def dev_scenes() -> tuple[DevScene, ...]:
    """The bundled BoxED dev scenes."""
    data = json.loads(_data_text("boxed_scenes_dev.json"))
    return tuple(DevScene(int(s["participant"]), tuple(s["classes"])) for s in data["scenes"])


def pair_table(scenes: Iterable[DevScene]) -> PairTable:
    """Order counts over ``scenes``: every instance pair of different classes counts once,
    the earlier-packed object counts as below (as in BoxED's ``preferences_dev.csv``)."""
    first: dict[tuple[str, str], int] = {}
    for sc in scenes:
        for i, a in enumerate(sc.classes):
            for b in sc.classes[i + 1 :]:
                if a != b:
                    first[(a, b)] = first.get((a, b), 0) + 1
    out: PairTable = {}
    for a, b in {k for k in first} | {(b, a) for a, b in first}:
        k_ab, k_ba = first.get((a, b), 0), first.get((b, a), 0)
        out[(a, b)] = (float(k_ab), k_ab + k_ba)
    return out


def csv_table(name: str = "boxed_preferences_dev.csv") -> PairTable:
    """A bundled preference CSV as a PairTable."""
    out: PairTable = {}
    for row in csv.DictReader(_data_text(name).splitlines()):
        n = int(float(row["n"]))
        out[(row["class_a"], row["class_b"])] = (float(row["p_a_below_b"]) * n, n)
    return out


@lru_cache(maxsize=1)
def boxed_profiles() -> dict[str, Profile]:
    """Each BoxED class as an item (real dims and mass) profiled through the knowledge base,
    exactly as the generator profiles a scene item of that name."""
    out = {}
    for r in csv.DictReader(_data_text("boxed_objects.csv").splitlines()):
        name = BOXED_NAMES.get(r["class"], r["name_readable"])
        dims = (float(r["length_m"]), float(r["width_m"]), float(r["height_m"]))
        item = Item(id=r["class"], name=name, dims=dims, mass=float(r["mass_kg"]))
        out[r["class"]] = profile(item)
    return out


def design(
    table: PairTable, profiles: dict[str, Profile], classes: set[str] | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows (feature difference a - b, label, weight) for logistic regression with soft labels:
    each ordered pair with n instance pairs gives a positive row of weight k and a negative
    one of weight n - k. Only pairs with both classes in ``classes`` (default: all)."""
    feats = {c: item_features(p) for c, p in profiles.items()}
    xs, ys, ws = [], [], []
    for (a, b), (k, n) in sorted(table.items()):
        if n == 0 or a not in feats or b not in feats:
            continue
        if classes is not None and (a not in classes or b not in classes):
            continue
        d = feats[a] - feats[b]
        xs += [d, d]
        ys += [1, 0]
        ws += [k, n - k]
    return np.array(xs), np.array(ys), np.array(ws, dtype=float)


def fit_model(
    table: PairTable,
    profiles: dict[str, Profile] | None = None,
    classes: set[str] | None = None,
    c: float = DEFAULT_C,
    meta: dict[str, Any] | None = None,
) -> StackingModel:
    """Fit P(a below b) on the pairs of ``table`` among ``classes`` (all if None)."""
    try:
        from sklearn.linear_model import LogisticRegression
    except ImportError:
        raise MissingDependencyError("scikit-learn", "fit", "fitting the stacking model") from None
    profiles = profiles or boxed_profiles()
    used = sorted(set(profiles) if classes is None else set(profiles) & classes)
    f = np.array([item_features(profiles[k]) for k in used])
    mean, scale = f.mean(axis=0), f.std(axis=0)
    scale = np.where(scale > 1e-9, scale, 1.0)
    x, y, w = design(table, profiles, set(used))
    reg = LogisticRegression(C=c, fit_intercept=False, max_iter=1000)
    # rows are differences, so standardising them is dividing by the scale (the mean cancels)
    reg.fit(x / scale, y, sample_weight=w / w.mean())
    info = {"classes": len(used), "pairs": int(len(x) // 2), "C": c} | (meta or {})
    return StackingModel(FEATURES, mean, scale, reg.coef_[0].copy(), info)


def inner_residuals(
    scenes: list[DevScene],
    classes: set[str] | None = None,
    hold_classes: int = 0,
    folds: int = 3,
    seed: int = 0,
    c: float = DEFAULT_C,
) -> tuple[np.ndarray, np.ndarray]:
    """Cross-validation inside ``scenes`` (a training part only): the participants in
    ``folds`` groups; each is scored against a model fitted on the others' scenes. Returns
    P(group) - P(model) for every class pair among ``classes`` the group has, with its weight
    (instance pairs). With ``hold_classes`` > 0 the fits also leave that many classes out at a
    time and only pairs involving them count (unseen classes)."""
    profiles = boxed_profiles()
    used = sorted(set(profiles) if classes is None else set(profiles) & classes)
    rng = np.random.default_rng(seed)
    people = [int(p) for p in rng.permutation(sorted({s.participant for s in scenes}))]
    order = [str(x) for x in rng.permutation(used)]
    n_groups = -(-len(order) // hold_classes) if hold_classes else 1
    res: list[float] = []
    wts: list[float] = []
    for f in range(folds):
        test_p = set(people[f::folds])
        train = pair_table(s for s in scenes if s.participant not in test_p)
        test = pair_table(s for s in scenes if s.participant in test_p)
        for g in range(n_groups):
            held = set(order[g::n_groups]) if hold_classes else set()
            model = fit_model(train, profiles, set(used) - held, c)
            for (a, b), (k, n) in test.items():
                if a >= b or n == 0 or a not in used or b not in used:
                    continue
                if held and a not in held and b not in held:
                    continue
                res.append(k / n - model.p_below(profiles[a], profiles[b]))
                wts.append(float(n))
    return np.array(res), np.array(wts)


def residual_tail(res: np.ndarray, wts: np.ndarray, k: int = TAIL_POINTS) -> tuple[float, ...]:
    """``k`` weighted quantiles (levels (i + 0.5) / k) of the residuals and their negatives
    (a pair's residual, seen from its other order): ``StackingModel.tail``."""
    if not len(res):
        return ()
    r = np.concatenate([res, -res])
    w = np.concatenate([wts, wts])
    order = np.argsort(r)
    r, w = r[order], w[order]
    cum = (np.cumsum(w) - 0.5 * w) / w.sum()
    return tuple(float(v) for v in np.interp(tail_levels(k), cum, r))


def inner_spread(
    scenes: list[DevScene],
    classes: set[str] | None = None,
    hold_classes: int = 0,
    folds: int = 3,
    seed: int = 0,
    c: float = DEFAULT_C,
) -> tuple[float, tuple[float, ...]]:
    """(``sigma``, ``tail``) of the model by cross-validation inside ``scenes``
    (``inner_residuals``): the weighted root mean square of the residuals and their
    quantiles (``residual_tail``)."""
    res, wts = inner_residuals(scenes, classes, hold_classes, folds, seed, c)
    if not wts.sum():
        return DEFAULT_SIGMA, ()
    return math.sqrt(float((wts * res * res).sum() / wts.sum())), residual_tail(res, wts)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help=f"output JSON (default: the bundled {MODEL_FILE})")
    ap.add_argument("--c", type=float, default=DEFAULT_C, help="inverse L2 regularisation strength")
    args = ap.parse_args(argv)
    out = args.out or Path(str(resources.files("ipack.data").joinpath(MODEL_FILE)))
    model = fit_model(csv_table(), c=args.c, meta={"data": "BoxED dev table (boxed_preferences_dev.csv)"})
    # unseen people and unseen classes, as in use: 4 participant groups x 4 classes left out
    sigma, tail = inner_spread(list(dev_scenes()), hold_classes=4, folds=4, c=args.c)
    model = replace(
        model,
        sigma=sigma,
        tail=tail,
        meta=model.meta | {"sigma": "inner CV, 4 participant folds x 4 classes out (sigma and tail)"},
    )
    out.write_text(json.dumps(model.to_json(), indent=1) + "\n", encoding="utf-8")
    print(
        f"wrote {out}: {model.meta['pairs']} ordered pairs over {model.meta['classes']} classes, "
        f"sigma {sigma:.3f}"
    )
    for name, w in sorted(zip(model.features, model.coef), key=lambda t: -abs(t[1])):
        print(f"  {name:>10s} {w:+.3f}")


if __name__ == "__main__":
    main()
