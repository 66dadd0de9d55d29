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
from typing import Any

import numpy as np

from ipack.errors import IpackError
from ipack.model import NoStackOn, PreferBelow
from ipack.semantics.features import FEATURES, feature_phrase, item_features
from ipack.semantics.profile import Profile

MODEL_FILE = "stacking_model.json"
SOURCE = "knowledge"

#: Hard ``no_stack_on`` where the model is this sure which of two items people put below:
#: the other way round has P <= 1 - HARD_P = 0.4, the threshold under which metric C counts a
#: stacking as one people reject.
HARD_P = 0.6
#: Soft ``prefer_below`` from this probability on; weight grows with the margin over 0.5.
SOFT_P = 0.55
#: At most this many features are named in a learned constraint's reason.
TOP_FEATURES = 2


@dataclass(frozen=True)
class StackingModel:
    """Standardisation and coefficients of the pairwise model (order: ``features``)."""

    features: tuple[str, ...]
    mean: np.ndarray
    scale: np.ndarray
    coef: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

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
            "meta": self.meta,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], origin: str = "stacking model") -> StackingModel:
        try:
            feats = tuple(str(f) for f in data["features"])
            arrs = [np.asarray(data[k], dtype=float) for k in ("mean", "scale", "coef")]
        except (KeyError, TypeError, ValueError) as e:
            raise IpackError(f"{origin}: malformed model ({e})") from None
        if feats != FEATURES:
            raise IpackError(f"{origin}: features {list(feats)} differ from ipack's {list(FEATURES)}")
        if any(a.shape != (len(feats),) for a in arrs) or np.any(arrs[1] <= 0):
            raise IpackError(f"{origin}: mean, scale and coef need one value per feature (scale > 0)")
        return cls(feats, arrs[0], arrs[1], arrs[2], dict(data.get("meta", {})))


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


def learned_pairs(profiles: list[Profile], model: StackingModel) -> list[tuple[Profile, Profile, float]]:
    """(below, above, P) for every unordered pair, oriented so that P = P(below below above) >= 0.5."""
    out = []
    scores = [model.score(p) for p in profiles]
    for i, a in enumerate(profiles):
        for j in range(i + 1, len(profiles)):
            b = profiles[j]
            q = 1.0 / (1.0 + math.exp(-(scores[i] - scores[j])))
            out.append((a, b, q) if q >= 0.5 else (b, a, 1.0 - q))
    return out


def derive_learned(
    profiles: list[Profile],
    model: StackingModel | None = None,
    hard_p: float = HARD_P,
    soft_p: float = SOFT_P,
) -> tuple[list[NoStackOn], list[PreferBelow]]:
    """Hard ``no_stack_on`` for pairs with P >= ``hard_p`` (the item people put above must not
    be below) and soft ``prefer_below`` for P >= ``soft_p`` (weight 1 + 10 (P - 0.5), rounded)."""
    model = model or default_model()
    hard: list[NoStackOn] = []
    soft: list[PreferBelow] = []
    for lo, up, q in learned_pairs(profiles, model):
        if q >= hard_p:
            reason = (
                f"{lo.label} on {up.label}: P(person puts the {up.label} above) {q:.2f}; {why(model, lo, up)}"
            )
            hard.append(
                NoStackOn(
                    bottom=up.item.id, top=lo.item.id, reason=reason, source=SOURCE, rule="learned_order"
                )
            )
        if q >= soft_p:
            soft.append(
                PreferBelow(
                    lower=lo.item.id,
                    upper=up.item.id,
                    weight=max(1, round(1 + 10 * (q - 0.5))),
                    reason=f"P(person puts the {lo.label} below) {q:.2f}; {why(model, lo, up)}",
                    source=SOURCE,
                    rule="learned_below",
                )
            )
    return hard, soft
