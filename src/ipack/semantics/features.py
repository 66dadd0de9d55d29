"""Per-item features for the learned stacking model, from knowledge-base properties and the
item's own dims and mass (never from class ids, so the model applies to any class).

Categorical properties enter as designed scalars rather than one-hot columns: a category that
never occurs in the training data (a lidded cup, a bag of pasta) still gets a meaningful value
(``BASE_SCORE``), whereas a one-hot column it alone used would carry no learned weight.
"""

from __future__ import annotations

import math

import numpy as np

from ipack.semantics.kb import Rigidity, Temperature, Top
from ipack.semantics.profile import Profile

#: How well an item's upper face carries another item (1 = a flat rigid top; a film, foil
#: or snap lid is no base at all; round and deformable tops are poor bases).
BASE_SCORE = {Top.FLAT: 1.0, Top.UNEVEN: 0.5, Top.DEFORMABLE: 0.25, Top.ROUND: 0.25, Top.LIDDED: 0.0}

#: Firmness of the item's outer shell against dents and bruises.
RIGIDITY_SCORE = {Rigidity.SOFT: 0.0, Rigidity.FIRM: 0.5, Rigidity.RIGID: 1.0}

FEATURES: tuple[str, ...] = (
    "log_mass",  # ln(kg)
    "log_volume",  # ln(m^3) of the item's box
    "flatness",  # smallest / largest side (a flat pack 0.2, a cube 1)
    "crush",  # ln(1 + load it bears, kg)
    "rigidity",  # soft 0, firm 0.5, rigid 1
    "base",  # BASE_SCORE of its top
    "rolls",  # sphere 1, cylinder that may lie down 0.5
    "breakable",  # glass, ceramic, shell
    "food",
    "cold",  # chilled or frozen
    "upright",  # must stay upright
)


def item_features(p: Profile) -> np.ndarray:
    """The feature vector of one item (order: ``FEATURES``)."""
    dims = sorted(p.item.dims)
    shape = p.props.shape.value
    rolls = 1.0 if shape == "sphere" else 0.5 if shape == "cylinder" and not p.props.upright else 0.0
    return np.array(
        [
            math.log(max(p.mass, 1e-3)),
            math.log(max(dims[0] * dims[1] * dims[2], 1e-7)),
            dims[0] / dims[2] if dims[2] > 0 else 1.0,
            math.log1p(p.props.crush_kg),
            RIGIDITY_SCORE[p.props.rigidity],
            BASE_SCORE[p.props.top],
            rolls,
            float(p.props.breakable),
            float(p.props.food),
            float(p.props.temperature is not Temperature.AMBIENT),
            float(p.props.upright),
        ]
    )


def _name(p: Profile) -> str:
    return f"the {p.label}"


def _top_phrase(p: Profile) -> str:
    return {
        Top.FLAT: f"{_name(p)} has a flat, firm top",
        Top.LIDDED: f"{_name(p)}'s lid is not a base",
        Top.DEFORMABLE: f"{_name(p)} gives way under a load",
        Top.ROUND: f"{_name(p)} is round: things roll off it",
        Top.UNEVEN: f"{_name(p)} has an uneven top",
    }[p.props.top]


def _vol(p: Profile) -> float:
    a, b, c = p.item.dims
    return a * b * c


def _flat(p: Profile) -> float:
    d = sorted(p.item.dims)
    return d[0] / d[2] if d[2] > 0 else 1.0


def _yes(flag: bool, word: str) -> str:
    return word if flag else f"not {word}"


def feature_phrase(feature: str, below: Profile, above: Profile) -> str:
    """``feature`` as a reason why people put ``below`` under ``above``, in words."""
    lo, up = _name(below), _name(above)
    props_lo, props_up = below.props, above.props
    phrases = {
        "log_mass": lambda: f"{lo} weighs {below.mass:.2f} kg, {up} {above.mass:.2f} kg",
        "log_volume": lambda: f"{lo} is {'larger' if _vol(below) > _vol(above) else 'smaller'} than {up}",
        "flatness": lambda: f"{lo} is {'chunkier' if _flat(below) > _flat(above) else 'flatter'} than {up}",
        "crush": lambda: f"{lo} bears {props_lo.crush_kg:g} kg on top, {up} {props_up.crush_kg:g} kg",
        "rigidity": lambda: f"{lo} is {props_lo.rigidity.value}, {up} {props_up.rigidity.value}",
        "base": lambda: (
            _top_phrase(above) if BASE_SCORE[props_up.top] < BASE_SCORE[props_lo.top] else _top_phrase(below)
        ),
        "rolls": lambda: f"{lo} is a {props_lo.shape.value}, {up} a {props_up.shape.value}",
        "breakable": lambda: (
            f"{lo} is {_yes(props_lo.breakable, 'breakable')}, {up} {_yes(props_up.breakable, 'breakable')}"
        ),
        "food": lambda: f"{lo} is {_yes(props_lo.food, 'food')}, {up} {_yes(props_up.food, 'food')}",
        "cold": lambda: f"{lo} is {props_lo.temperature.value}, {up} {props_up.temperature.value}",
        "upright": lambda: (
            f"{lo} {'stands upright' if props_lo.upright else 'may lie down'}, "
            f"{up} {'stands upright' if props_up.upright else 'may lie down'}"
        ),
    }
    return phrases[feature]() if feature in phrases else feature
