"""The learned stacking model: P(a below b) from item features, and the constraints it implies.

A logistic model over feature differences, P(a below b) = sigmoid(w . (z(a) - z(b))), with
z the standardised ``features.item_features``. It has no class ids, so it applies to classes
the data never had. Coefficients ship as package data (``ipack/data/stacking_model.json``,
written by ``python -m ipack.semantics.fit_preferences``) and are evaluated with numpy: the
core needs no scikit-learn, and planning never reads a preference table.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from statistics import NormalDist
from typing import Any

import numpy as np

from ipack.errors import IpackError
from ipack.model import NoStackOn, PreferBelow
from ipack.semantics.features import FEATURES, feature_phrase, item_features
from ipack.semantics.profile import Profile

MODEL_FILE = "stacking_model.json"
SOURCE = "knowledge"

#: The least P for a hard ``no_stack_on``: the other way round then has P <= 1 - HARD_P = 0.4,
#: the threshold under which metric C counts a stacking as one people reject.
HARD_P = 0.6
#: A learned hard ``no_stack_on`` only where the chance that people the fit never saw reject
#: the stacking it forbids, ``risk(1 - P)``, is at least this (``StackingModel.hard_p``; 0.5
#: gives HARD_P for any sigma or symmetric tail). 0.8 (P >= 0.78 with the bundled sigma 0.214) won on the
#: development seed (``bench semantics --split participants --n 5 --seed 1 --deterministic``:
#: both aC 0.20 -> 0.15, density loss 8.3 -> 8.1 %) but lost on the checks (seed 2 aC 0.10 ->
#: 0.15, seed 7 0.05 -> 0.15, densities +0.4-0.5 %). 0.65 (P >= 0.648 for the bundled model)
#: against 0.5 (session 12, 40-scene runs, --time-limit 10 --deterministic): dev splits the same
#: violations, loss 5.69 -> 5.63 % (participants seed 1), 2.26 -> 2.16 % (classes seed 0 --n 8);
#: then once on the check seeds 2, 7, 11, 13, 17 (200 scenes): the same violations on every seed
#: (aC 0.045), loss 5.43 -> 5.25 %; classes seed 17 --n 4: 9.00 -> 8.64 %, aC 0.083 both.
HARD_RISK = 0.65
#: Metric C's threshold: a stacking people accept with P below it counts as rejected.
THETA = 0.4
#: Spread of a group of people's P around the model's, when the model was fitted without
#: them (``sigma`` in the model file, from inner cross-validation; this if the file has none).
DEFAULT_SIGMA = 0.15
#: Soft weight per unit of risk: ``prefer_below`` weight round(RISK_WEIGHT x risk), where
#: risk is the chance that people reject the stacking the preference penalises
#: (``StackingModel.risk``); none under weight 1 (risk < 2.5 %). 100 (none under 0.5 %: a
#: weight on nearly every pair) fixed the same dev-seed violation but cost the paper bench
#: (``bench paper --trials 10 --deterministic``: density 0.417 -> 0.407; measured while the
#: preference-growth step still ran under the paper protocol, before 519e31a); 20 with the
#: empirical ``tail``: 0.422 then.
RISK_WEIGHT = 20
#: At most this many features are named in a learned constraint's reason.
TOP_FEATURES = 2


def tail_levels(k: int) -> np.ndarray:
    """The probability levels of a ``StackingModel.tail`` of ``k`` quantiles: (i + 0.5) / k."""
    return (np.arange(k) + 0.5) / k


@dataclass(frozen=True)
class StackingModel:
    """Standardisation and coefficients of the pairwise model (order: ``features``)."""

    features: tuple[str, ...]
    mean: np.ndarray
    scale: np.ndarray
    coef: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)
    sigma: float = DEFAULT_SIGMA
    #: sorted quantiles of P(group) - P(model) over held-out groups of people (inner cross-
    #: validation, both orders of each pair, so symmetric): the spread ``risk`` reads; empty:
    #: a normal spread of ``sigma``
    tail: tuple[float, ...] = ()

    def z(self, p: Profile) -> np.ndarray:
        """Standardised features of one item."""
        return (item_features(p) - self.mean) / self.scale

    def score(self, p: Profile) -> float:
        """How strongly people put this item low (higher = earlier, lower in the box)."""
        return float(self.coef @ self.z(p))

    def p_below(self, a: Profile, b: Profile) -> float:
        """P(a person places ``a`` below ``b``)."""
        return 1.0 / (1.0 + math.exp(-(self.score(a) - self.score(b))))

    def contributions(self, a: Profile, b: Profile) -> dict[str, float]:
        """Each feature's share of the log-odds of ``a`` below ``b``."""
        c = self.coef * (self.z(a) - self.z(b))
        return dict(zip(self.features, (float(v) for v in c)))

    def to_json(self) -> dict[str, Any]:
        return {
            "version": 1,
            "model": "logistic regression on feature differences, no intercept",
            "features": list(self.features),
            "mean": [round(float(v), 6) for v in self.mean],
            "scale": [round(float(v), 6) for v in self.scale],
            "coef": [round(float(v), 6) for v in self.coef],
            "sigma": round(float(self.sigma), 6),
            "tail": [round(float(v), 6) for v in self.tail],
            "meta": self.meta,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], origin: str = "stacking model") -> StackingModel:
        try:
            feats = tuple(str(f) for f in data["features"])
            arrs = [np.asarray(data[k], dtype=float) for k in ("mean", "scale", "coef")]
            sigma = float(data.get("sigma", DEFAULT_SIGMA))
            tail = tuple(float(v) for v in data.get("tail", ()))
        except (KeyError, TypeError, ValueError) as e:
            raise IpackError(f"{origin}: malformed model ({e})") from None
        if feats != FEATURES:
            raise IpackError(f"{origin}: features {list(feats)} differ from ipack's {list(FEATURES)}")
        if any(a.shape != (len(feats),) for a in arrs) or np.any(arrs[1] <= 0):
            raise IpackError(f"{origin}: mean, scale and coef need one value per feature (scale > 0)")
        if not 0 < sigma < 10:
            raise IpackError(f"{origin}: sigma must be a positive spread of probabilities, got {sigma}")
        if any(b < a for a, b in zip(tail, tail[1:])) or any(abs(v) > 1 for v in tail):
            raise IpackError(f"{origin}: tail must be sorted differences of probabilities")
        return cls(feats, arrs[0], arrs[1], arrs[2], dict(data.get("meta", {})), sigma, tail)

    @property
    def hard_p(self) -> float:
        """The P from which a verdict is a hard constraint: where unseen people, spread by
        ``sigma`` around the model, reject the other way round with a chance of at least
        ``HARD_RISK`` (1 - THETA + the HARD_RISK quantile of the spread: of ``tail``, or
        sigma * Phi^-1(HARD_RISK)), and never under HARD_P."""
        if self.tail:
            q = float(np.interp(HARD_RISK, tail_levels(len(self.tail)), self.tail))
        else:
            q = self.sigma * NormalDist().inv_cdf(HARD_RISK)
        return min(0.999, max(HARD_P, 1.0 - THETA + q))

    def risk(self, p: float) -> float:
        """The chance that people reject a stacking the model accepts with P = ``p``: that
        their P falls under THETA, read from ``tail`` (the empirical spread of held-out groups
        around the model, heavier-tailed than a normal one) or, without it, a normal spread
        of ``sigma``."""
        if self.tail:
            return float(np.interp(THETA - p, self.tail, tail_levels(len(self.tail)), left=0.0, right=1.0))
        return 0.5 * (1.0 + math.erf((THETA - p) / (self.sigma * math.sqrt(2.0))))

    def risk_weight(self, p: float) -> int:
        """Soft weight against a stacking the model accepts with P = ``p`` (0: none)."""
        return min(1000, round(RISK_WEIGHT * self.risk(p)))


@lru_cache(maxsize=1)
def default_model() -> StackingModel:
    """The bundled model (fitted on the BoxED dev table by ``fit_preferences``)."""
    text = resources.files("ipack.data").joinpath(MODEL_FILE).read_text("utf-8")
    return StackingModel.from_json(json.loads(text), MODEL_FILE)


def why(model: StackingModel, below: Profile, above: Profile) -> str:
    """The features that most push ``below`` under ``above``, in words."""
    contrib = model.contributions(below, above)
    top = [f for f, v in sorted(contrib.items(), key=lambda kv: -kv[1]) if v > 0][:TOP_FEATURES]
    return "; ".join(feature_phrase(f, below, above) for f in top) or "no single feature stands out"


def _sigmoid(x: float) -> float:
    return 1.0 / (1.0 + math.exp(-x))


def learned_pairs(profiles: list[Profile], model: StackingModel) -> list[tuple[Profile, Profile, float]]:
    """(below, above, P) for every unordered pair, oriented so that P = P(below below above) >= 0.5
    (the per-pair reference: ``derive_learned`` evaluates one pair of feature groups instead)."""
    out = []
    scores = [model.score(p) for p in profiles]
    for i, a in enumerate(profiles):
        for j in range(i + 1, len(profiles)):
            b, d = profiles[j], scores[i] - scores[j]
            out.append((a, b, _sigmoid(d)) if d >= 0 else (b, a, _sigmoid(-d)))
    return out


def feature_groups(profiles: list[Profile]) -> list[list[int]]:
    """Indices of ``profiles`` grouped by everything the model and its reasons read (label,
    mass, dims, knowledge-base properties), in order of first appearance: items of one group
    get the same probability against any other item, so the model runs once per group."""
    groups: dict[tuple[Any, ...], list[int]] = {}
    for i, p in enumerate(profiles):
        groups.setdefault((p.label, p.mass, tuple(p.item.dims), p.props), []).append(i)
    return list(groups.values())


@dataclass(frozen=True)
class GroupDecision:
    """The model's verdict on one pair of feature groups: people put ``lower`` (item indices)
    below ``upper`` with probability ``p`` >= 0.5. ``hard``: ``lower`` must not rest on
    ``upper``; ``against``: soft weight against ``lower`` on ``upper``; ``unsure``: soft weight
    against ``upper`` on ``lower`` too (the order people prefer, where they may reject it)."""

    lower: list[int]
    upper: list[int]
    p: float
    hard: bool
    against: int
    unsure: int
    reason: str

    def pairs(self) -> list[tuple[int, int]]:
        """The (lower, upper) item index pairs it covers."""
        return [(a, b) for a in self.lower for b in self.upper]


def group_decisions(
    profiles: list[Profile],
    model: StackingModel,
    hard_p: float | None = None,
    groups: list[list[int]] | None = None,
) -> list[GroupDecision]:
    """The model once per pair of ``feature_groups`` (or of ``groups``, a partition at least as
    fine; the cost grows with the number of distinct items, not of item pairs); pairs within
    one group (copies of an item) get nothing. ``hard_p``: default ``model.hard_p``."""
    hard_p = model.hard_p if hard_p is None else hard_p
    groups = feature_groups(profiles) if groups is None else groups
    reps = [profiles[g[0]] for g in groups]
    scores = [model.score(p) for p in reps]
    out = []
    for gi in range(len(groups)):
        for gj in range(gi + 1, len(groups)):
            d = scores[gi] - scores[gj]
            q = _sigmoid(abs(d))
            against, unsure = model.risk_weight(1.0 - q), model.risk_weight(q)
            if q < hard_p and not against and not unsure:
                continue
            lo, up = (gi, gj) if d >= 0 else (gj, gi)
            reason = why(model, reps[lo], reps[up])
            out.append(GroupDecision(groups[lo], groups[up], q, q >= hard_p, against, unsure, reason))
    return out


def derive_learned(
    profiles: list[Profile], model: StackingModel | None = None, hard_p: float | None = None
) -> tuple[list[NoStackOn], list[PreferBelow]]:
    """Hard ``no_stack_on`` for pairs with P >= ``hard_p`` (default ``model.hard_p``; the item
    people put above must not be below) and soft ``prefer_below`` weighted by the risk that
    people reject a stacking (``StackingModel.risk_weight``): against the order people
    disfavour (rule ``learned_below``) and, where even the order they favour is at risk,
    against that one too (rule ``learned_unsure``: rather not stacked at all).

    ``group_decisions`` expanded to the item pairs, in the order of the per-pair loop over
    ``learned_pairs`` (same constraints, same order). The output has one constraint per item
    pair, so it grows with the square of the scene's size."""
    # (lower item index, higher item index, constraint): sorted into the per-pair loop's order
    hard: list[tuple[int, int, NoStackOn]] = []
    soft: list[tuple[int, int, PreferBelow]] = []
    for g in group_decisions(profiles, model or default_model(), hard_p):
        lo, up = profiles[g.lower[0]], profiles[g.upper[0]]
        pairs = [(min(a, b), max(a, b), profiles[a].item.id, profiles[b].item.id) for a, b in g.pairs()]
        if g.hard:
            text = f"{lo.label} on {up.label}: P(person puts the {up.label} above) {g.p:.2f}; {g.reason}"
            hard += [(i, j, _no_stack(b, a, text, "learned_order")) for i, j, a, b in pairs]
        if g.against:
            text = f"P(person puts the {lo.label} below) {g.p:.2f}; {g.reason}"
            soft += [(i, j, _prefer(a, b, g.against, text, "learned_below")) for i, j, a, b in pairs]
        if g.unsure:
            text = (
                f"rather not stacked: P(person puts the {lo.label} below the {up.label}) only {g.p:.2f}, "
                f"people may reject either order"
            )
            soft += [(i, j, _prefer(b, a, g.unsure, text, "learned_unsure")) for i, j, a, b in pairs]
    hard.sort(key=lambda t: (t[0], t[1]))
    soft.sort(key=lambda t: (t[0], t[1]))
    return [c for _, _, c in hard], [c for _, _, c in soft]


def _no_stack(bottom: str, top: str, reason: str, rule: str) -> NoStackOn:
    return NoStackOn(bottom=bottom, top=top, reason=reason, source=SOURCE, rule=rule)


def _prefer(lower: str, upper: str, weight: int, reason: str, rule: str) -> PreferBelow:
    return PreferBelow(lower=lower, upper=upper, weight=weight, reason=reason, source=SOURCE, rule=rule)
