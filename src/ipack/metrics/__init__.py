"""Evaluation metrics: density, the Packing Consistency Score C and the overlap count N_o."""

from ipack.metrics.consistency import (
    ConsistencyReport,
    PreferenceTable,
    consistency,
    item_classes,
    load_class_mapping,
    load_preferences,
    overlap_pairs,
)
from ipack.metrics.density import density

__all__ = [
    "ConsistencyReport",
    "PreferenceTable",
    "consistency",
    "density",
    "item_classes",
    "load_class_mapping",
    "load_preferences",
    "overlap_pairs",
]
