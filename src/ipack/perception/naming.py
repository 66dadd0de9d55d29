"""Naming detected items without a VLM: names given in the order of the numbered labels on the
annotated image, and a check of each measured size against the named class's typical dims."""

from __future__ import annotations

import numpy as np

from ipack.errors import IpackError

SKIP = {"-", "skip", "none"}  # a label the user says is no item


def parse_names(spec: str | list[str] | None, count: int) -> list[str] | None:
    """``"cracker box, soup can, -, mug"`` -> one name per numbered label ('-' = not an item);
    fewer names than labels leave the rest unnamed; more is an error."""
    if spec is None:
        return None
    names = [n.strip() for n in (spec.split(",") if isinstance(spec, str) else spec)]
    if len(names) > count:
        raise IpackError(f"--names: {len(names)} names for {count} numbered items; give at most {count}")
    if any(not n for n in names):
        raise IpackError("--names: an empty name; use '-' for a label that is not an item")
    return names + [""] * (count - len(names))


def size_conflict(
    measured: tuple[float, float, float], typical: tuple[float, float, float], name: str
) -> str | None:
    """A message when the measured size contradicts the class's typical dims (orientation-free:
    sorted sides compared: a side off by more than 3 cm and by a factor over 1.67, or a volume
    off by a factor over 3), else None."""
    a, b = sorted(measured, reverse=True), sorted(typical, reverse=True)
    bad = [(x, y) for x, y in zip(a, b) if abs(x - y) > 0.03 and not 0.6 <= x / max(y, 1e-9) <= 1.67]
    volume = float(np.prod(a) / max(float(np.prod(b)), 1e-12))
    if not bad and 1 / 3 <= volume <= 3:
        return None
    fmt = lambda d: " x ".join(f"{v * 1000:.0f}" for v in d)
    return f"measured {fmt(a)} mm contradicts a typical '{name}' ({fmt(b)} mm): wrong name or region?"
