"""Open-vocabulary matching of free-text item names to knowledge-base classes.

Pipeline: normalise (case, German umlauts, accents, quantities like '450 g' or '1L', marketing
words), singularise tokens, then (1) exact alias match, (2) the most specific alias whose tokens
all occur in the name, (3) fuzzy matching with rapidfuzz. Confidence is in [0, 1]; below
``threshold`` the item is reported as unknown.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from functools import lru_cache

from rapidfuzz import fuzz, process

from ipack.semantics.kb import KnowledgeBase, default_kb

_UMLAUTS = str.maketrans({"ä": "ae", "ö": "oe", "ü": "ue", "ß": "ss", "Ä": "ae", "Ö": "oe", "Ü": "ue"})
_QTY = re.compile(
    r"\b\d+(?:[.,]\d+)?\s*(?:x\s*\d+(?:[.,]\d+)?\s*)?"
    r"(?:kg|mg|g|gr|grams?|ml|cl|dl|l|ltr|liters?|litres?|oz|lbs?|pcs|pc|stk|st|pack|er)?\b"
)
_STOP = {
    "a",
    "an",
    "the",
    "of",
    "in",
    "with",
    "and",
    "for",
    "de",
    "du",
    "des",
    "la",
    "le",
    "les",
    "d",
    "l",
    "au",
    "aux",
    "et",
    "en",
    "von",
    "mit",
    "und",
    "der",
    "die",
    "das",
    "im",
    "x",
    "bio",
    "organic",
    "premium",
    "classic",
    "original",
    "family",
    "value",
    "extra",
    "light",
    "lite",
    "zero",
    "fresh",
    "frisch",
    "frais",
    "fraiche",
    "natural",
    "natur",
    "new",
    "pack",
    "piece",
    "pieces",
    "stueck",
}


def _singular(tok: str) -> str:
    if len(tok) <= 3:
        return tok
    for suf, rep in (
        ("ies", "y"),
        ("oes", "o"),
        ("ches", "ch"),
        ("shes", "sh"),
        ("sses", "ss"),
        ("xes", "x"),
    ):
        if tok.endswith(suf):
            return tok[: -len(suf)] + rep
    if tok.endswith("s") and not tok.endswith(("ss", "us", "is")):
        return tok[:-1]
    return tok


_PREP = re.compile(r"\b(in|with|mit|im|au|aux|a la|en|avec|dans|sur)\b")


def _head_tokens(text: str) -> set[str]:
    """Tokens before a preposition ('tuna in oil' -> {'tuna'}); empty if there is none."""
    t = text.translate(_UMLAUTS).lower()
    t = unicodedata.normalize("NFKD", t).encode("ascii", "ignore").decode()
    parts = _PREP.split(t, maxsplit=1)
    return set(normalize(parts[0]).split()) if len(parts) > 1 else set()


def normalize(text: str) -> str:
    """Lower-case, ASCII, no quantities or filler words, singular tokens."""
    t = text.translate(_UMLAUTS).lower()
    t = unicodedata.normalize("NFKD", t).encode("ascii", "ignore").decode()
    t = _QTY.sub(" ", t)
    t = re.sub(r"[^a-z0-9]+", " ", t)
    toks = [_singular(w) for w in t.split() if w not in _STOP and not w.isdigit()]
    return " ".join(toks)


@dataclass(frozen=True)
class Match:
    """Result of matching one name. ``class_id`` is None for unknown items."""

    name: str
    class_id: str | None
    confidence: float
    method: str  # exact | tokens | fuzzy | embedding | unknown
    alias: str = ""


class Matcher:
    """Matches names against the aliases of a knowledge base."""

    def __init__(
        self, kb: KnowledgeBase | None = None, threshold: float = 0.6, fuzzy_threshold: float = 0.75
    ):
        self.kb = kb or default_kb()
        self.threshold = threshold
        self.fuzzy_threshold = max(threshold, fuzzy_threshold)
        self.aliases: list[tuple[str, str]] = []  # (normalised alias, class id)
        for c in self.kb.classes.values():
            for a in (c.id.replace("_", " "), *c.aliases):
                na = normalize(a)
                if na:
                    self.aliases.append((na, c.id))
        self.exact: dict[str, str] = {}
        for na, cid in self.aliases:
            self.exact.setdefault(na, cid)
        self.alias_tokens = [(set(na.split()), na, cid) for na, cid in self.aliases]
        self.choices = [na for na, _ in self.aliases]
        #: one-word aliases long enough to be the head of a German compound ('...brot')
        self.heads = sorted(
            {na for na, _ in self.aliases if " " not in na and len(na) >= 4}, key=len, reverse=True
        )

    def match(self, name: str) -> Match:
        """Best class for ``name`` with a confidence."""
        norm = normalize(name)
        if not norm:
            return Match(name, None, 0.0, "unknown")
        if norm in self.exact:
            return Match(name, self.exact[norm], 1.0, "exact", norm)
        order = norm.split()
        for w in list(order):  # compounds: 'vollkornbrot' also reads as 'brot'
            if len(w) >= 7:
                suffix = next((h for h in self.heads if w.endswith(h) and w != h), None)
                if suffix and suffix not in order:
                    order.append(suffix)
        toks = set(order)
        head = _head_tokens(name)
        hits = [(atoks, na, cid) for atoks, na, cid in self.alias_tokens if atoks <= toks]
        covered: dict[str, set[str]] = {}
        for atoks, _, cid in hits:
            covered.setdefault(cid, set()).update(atoks)
        best = None
        for atoks, na, cid in hits:
            # most specific alias, then most of the name explained by the class, then a
            # specific class over a packaging fallback, then the later (head) noun
            last = max(order.index(t) for t in atoks)
            in_head = bool(atoks & head)
            key = (len(atoks), len(covered[cid]), not self.kb.classes[cid].generic, in_head, last, len(na))
            if best is None or key > best[0]:
                best = (key, na, cid)
        if best is not None:
            (n_tok, _, specific, _, _, _), na, cid = best
            conf = min(0.95, 0.7 + 0.1 * n_tok + (0.05 if specific else -0.05))
            conf *= 0.85 + 0.15 * n_tok / max(len(toks), n_tok)
            if conf >= self.threshold:
                return Match(name, cid, round(conf, 3), "tokens", na)
            return Match(name, None, 0.0, "unknown", na)
        hit = process.extractOne(norm, self.choices, scorer=fuzz.ratio)
        if hit is not None:
            na, score, idx = hit
            conf = round(0.9 * score / 100, 3)
            if conf >= self.fuzzy_threshold:
                return Match(name, self.aliases[idx][1], conf, "fuzzy", na)
        return Match(name, None, 0.0, "unknown")


@lru_cache(maxsize=1)
def default_matcher() -> Matcher:
    """Matcher over the bundled knowledge base."""
    return Matcher()


def match_name(name: str) -> Match:
    """Match one free-text name with the default matcher."""
    return default_matcher().match(name)
