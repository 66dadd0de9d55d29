"""Semantic reasoning: product-integrity constraints from item names.

The offline ``knowledge`` generator matches names into a bundled knowledge base and applies
rules over the matched properties. Generators are chosen by name via ``get_generator``.
"""

from ipack.semantics.generators import (
    ConstraintGenerator,
    Derivation,
    KnowledgeGenerator,
    NoConstraints,
    apply_generator,
    get_generator,
    register_generator,
)
from ipack.semantics.kb import ItemClass, KnowledgeBase, default_kb
from ipack.semantics.matching import Match, Matcher, match_name, normalize

__all__ = [
    "ConstraintGenerator",
    "Derivation",
    "ItemClass",
    "KnowledgeBase",
    "KnowledgeGenerator",
    "Match",
    "Matcher",
    "NoConstraints",
    "apply_generator",
    "default_kb",
    "get_generator",
    "match_name",
    "normalize",
    "register_generator",
]
