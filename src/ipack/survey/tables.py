"""Pair counts behind a preference table, and the table's CSV format.

For every packing (a sequence of item classes, first = bottom / packed first) and every pair
of objects of *different* classes a, b in it, the pair counts once; ``p_a_below_b`` is the
share in which the a-object came first. Rows for (a, b) and (b, a) are both written (they are
complements), sorted, in the columns of BoxED's ``preferences_dev.csv``; the geometric columns
stay empty (``n_geo`` = 0) because orders carry no poses.
"""

from __future__ import annotations

import csv
import io
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ipack.errors import SceneError

COLUMNS = ["class_a", "class_b", "p_a_below_b", "n", "p_geo_a_below_b", "n_geo"]


@dataclass
class PairCounts:
    """first[(a, b)]: how often a came before b; n[(a, b)] = n[(b, a)]: pairs seen."""

    first: Counter[tuple[str, str]] = field(default_factory=Counter)
    n: Counter[tuple[str, str]] = field(default_factory=Counter)

    def add_order(self, classes: Sequence[str]) -> None:
        """Count one packing order (every instance pair of different classes once)."""
        for i, a in enumerate(classes):
            for b in classes[i + 1 :]:
                if a == b:
                    continue
                self.first[(a, b)] += 1
                self.n[(a, b)] += 1
                self.n[(b, a)] += 1

    def update(self, other: PairCounts) -> PairCounts:
        self.first.update(other.first)
        self.n.update(other.n)
        return self

    def p(self, a: str, b: str) -> float | None:
        k = self.n.get((a, b), 0)
        return self.first.get((a, b), 0) / k if k else None

    def rows(self) -> list[dict[str, str]]:
        out = []
        for (a, b), k in sorted(self.n.items()):
            if k:
                out.append(
                    {
                        "class_a": a,
                        "class_b": b,
                        "p_a_below_b": f"{self.first.get((a, b), 0) / k:.4f}",
                        "n": str(k),
                        "p_geo_a_below_b": "",
                        "n_geo": "0",
                    }
                )
        return out

    def to_csv(self) -> str:
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(self.rows())
        return buf.getvalue()

    def write(self, path: str | Path) -> Path:
        p = Path(path)
        p.write_text(self.to_csv(), encoding="utf-8")
        return p


def read_counts(path: str | Path) -> PairCounts:
    """Counts back from a table (first = round(p * n)); checks that rows are complements."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise SceneError(f"{path}: cannot read preference table: {e}") from None
    pc = PairCounts()
    for line, row in enumerate(csv.DictReader(text.splitlines()), start=2):
        try:
            a, b = row["class_a"], row["class_b"]
            k = int(float(row["n"]))
            p = float(row["p_a_below_b"])
        except (KeyError, ValueError, TypeError) as e:
            raise SceneError(f"{path}:{line}: malformed preference row ({e})") from None
        if not 0 <= p <= 1 or k < 0:
            raise SceneError(f"{path}:{line}: p_a_below_b must be in [0, 1] and n >= 0")
        pc.first[(a, b)] = round(p * k)
        pc.n[(a, b)] = k
    for (a, b), k in pc.n.items():
        if pc.n.get((b, a)) != k:
            raise SceneError(
                f"{path}: pair ({a}, {b}) has n={k} but ({b}, {a}) has "
                f"n={pc.n.get((b, a))}; rows must come in complementary pairs"
            )
    return pc


def merge_tables(paths: Iterable[str | Path]) -> PairCounts:
    """Pool several tables by their counts (not by averaging their probabilities)."""
    out = PairCounts()
    for p in paths:
        out.update(read_counts(p))
    return out
