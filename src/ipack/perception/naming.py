"""Naming detected items without a VLM: names given in the order of the numbered labels on the
annotated image, and a check of each measured size against the named class's typical dims."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np

from ipack.errors import IpackError

if TYPE_CHECKING:
    from ipack.model import Item, Scene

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


def name_scene(scene: Scene, names: str | list[str]) -> tuple[Scene, list[str]]:
    """A perceived scene with its items named in the order of their label numbers ('-' drops
    an item; in a list, '' keeps the item as it is): the knowledge base supplies the mass where
    the depth gave only a volume estimate, and a measured size that contradicts the named class
    is flagged (``observed.sources['size_conflict']``, confidence halved). Returns the scene
    and warnings."""
    from ipack.perception.pipeline import _kb_estimate

    items = sorted(scene.items, key=label_order)
    if isinstance(names, str):
        given = parse_names(names, len(items)) or []
    else:  # one answer per label, '' = keep
        given = (parse_names([n or "-" for n in names], len(items)) or []) and [n.strip() for n in names]
        given += [""] * (len(items) - len(given))
    dropped = {it.id for it, n in zip(items, given) if n.lower() in SKIP}
    named_in = json.dumps(scene.constraints.model_dump())
    used = {i for i in dropped if json.dumps(i) in named_in}
    if used:
        raise IpackError(f"--names: {', '.join(sorted(used))} appear in constraints; cannot mark them '-'")
    out, warnings = [], []
    for it, name in zip(items, given):
        if it.id in dropped:
            continue
        if not name:
            out.append(it)
            continue
        obs = it.observed
        sources = dict(obs.sources) if obs is not None else {}
        depth = sources.get("depth_dims", list(it.dims))
        measured = tuple(float(v) for v in depth) if isinstance(depth, list) else tuple(it.dims)
        kb_dims, kb_mass, _ = _kb_estimate(name)
        update: dict = {"name": name}
        if kb_mass is not None and sources.get("mass_used") in (None, "volume_estimate"):
            update["mass"], sources["mass_used"] = max(round(kb_mass, 4), 0.001), "kb"
        conflict = size_conflict(measured, kb_dims, name) if kb_dims is not None else None  # type: ignore[arg-type]
        sources.pop("size_conflict", None)
        if conflict:
            sources["size_conflict"] = conflict
            warnings.append(f"{it.id} ({name}): {conflict}")
        if obs is not None:
            conf = obs.confidence * (0.5 if conflict else 1.0)
            update["observed"] = obs.model_copy(update={"sources": sources, "confidence": conf})
        out.append(it.model_copy(update=update))
    if not out:
        raise IpackError("--names: every item is marked '-'; nothing left to pack")
    return type(scene)(**{**dict(scene), "items": tuple(out)}), warnings


def label_order(item: Item) -> int:
    """Sort key: the item's label number (unnumbered items last)."""
    n = item.observed.label_number if item.observed is not None else None
    return n if n is not None else 10**6
