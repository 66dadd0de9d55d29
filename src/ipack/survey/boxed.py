"""Preference table from the public BoxED dataset's folder layout.

Layout: ``<DATASET_DIR>/**/p<participant>_s<scene>/PickPlace_dataset.json``, each a JSON list
(or an object with one list) of pick-and-place events in chronological order. The object id
of an event is read from the first of ``OBJECT_KEYS`` it has (e.g. ``"004 sugar box(Clone)-8620"``);
the class is the id cut at its first ``(`` or ``-``, spaces as underscores (``004_sugar_box``).
An object's place in the packing order is its first placement (re-picks of the same id are
ignored), as in ``shared/data/boxed/README.md``. Splits: odd participants = dev, even = held out.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ipack.errors import SceneError
from ipack.survey.tables import PairCounts

OBJECT_KEYS = ("objectName", "object_name", "objectId", "object_id", "object", "name", "id")
_FOLDER = re.compile(r"^p(\d+)_s(\d+)$")


def class_of(object_id: str) -> str:
    """``"004 sugar box(Clone)-8620"`` -> ``"004_sugar_box"``."""
    head = re.split(r"[(\-]", object_id, maxsplit=1)[0].strip()
    return re.sub(r"\s+", "_", head)


def _events(path: Path) -> list[dict]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as e:
        raise SceneError(f"{path}: cannot read pick-and-place events: {e}") from None
    if isinstance(data, dict):
        lists = [v for v in data.values() if isinstance(v, list)]
        if len(lists) != 1:
            raise SceneError(f"{path}: expected a list of events (or an object holding one)")
        data = lists[0]
    if not isinstance(data, list) or not all(isinstance(e, dict) for e in data):
        raise SceneError(f"{path}: expected a list of event objects")
    return data


def scene_order(path: Path) -> list[str]:
    """Classes in packing order (first placement of each object id)."""
    seen: dict[str, str] = {}
    for k, ev in enumerate(_events(path)):
        oid = next((ev[key] for key in OBJECT_KEYS if isinstance(ev.get(key), str)), None)
        if oid is None:
            raise SceneError(f"{path}: event {k} has no object id (looked for {', '.join(OBJECT_KEYS)})")
        seen.setdefault(oid, class_of(oid))
    return list(seen.values())


def import_boxed(dataset_dir: str | Path, split: str = "dev") -> tuple[PairCounts, int]:
    """Pair counts over every scene of the split (``dev`` | ``heldout`` | ``all``) and the
    number of scenes read."""
    if split not in ("dev", "heldout", "all"):
        raise SceneError(f"unknown split '{split}'; choose dev, heldout or all")
    root = Path(dataset_dir)
    if not root.is_dir():
        raise SceneError(f"{root}: not a folder")
    counts, scenes = PairCounts(), 0
    for f in sorted(root.rglob("PickPlace_dataset.json")):
        m = _FOLDER.match(f.parent.name)
        if m is None:
            continue
        participant = int(m.group(1))
        if split == "dev" and participant % 2 == 0 or split == "heldout" and participant % 2:
            continue
        counts.add_order(scene_order(f))
        scenes += 1
    if scenes == 0:
        raise SceneError(
            f"{root}: no p<participant>_s<scene>/PickPlace_dataset.json found for split '{split}'"
        )
    return counts, scenes
