"""On-disk answer cache (SQLite) so that a run can be replayed offline and reproducibly.

Location: ``$IPACK_CACHE_DIR/llm.sqlite``, else the user cache dir (platformdirs). The key is a
SHA-256 over provider, model, base_url, prompt version, answer schema, request options and
the request content (items, image hash); API keys never enter it. ``IPACK_LLM_CACHE=0`` or the
spec option ``cache=0`` (CLI ``--no-cache``) turns it off; entries older than ``ttl`` are
ignored and replaced.
"""

from __future__ import annotations

import hashlib
import json
import os
import sqlite3
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


def cache_dir() -> Path:
    env = os.environ.get("IPACK_CACHE_DIR")
    if env:
        return Path(env)
    try:
        from platformdirs import user_cache_dir
    except ImportError:
        return Path.home() / ".cache" / "ipack"
    return Path(user_cache_dir("ipack"))


def cache_enabled() -> bool:
    return os.environ.get("IPACK_LLM_CACHE", "1").lower() not in ("0", "false", "no", "off")


def cache_key(parts: dict[str, Any]) -> str:
    blob = json.dumps(parts, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


class AnswerCache:
    """key -> (answer text, metadata) with creation time."""

    def __init__(self, path: Path | None = None):
        self.path = path or cache_dir() / "llm.sqlite"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._db() as db:
            db.execute(
                "CREATE TABLE IF NOT EXISTS answers (key TEXT PRIMARY KEY, created REAL,"
                " label TEXT, text TEXT, meta TEXT)"
            )

    @contextmanager
    def _db(self) -> Iterator[sqlite3.Connection]:
        db = sqlite3.connect(self.path, timeout=30)
        try:
            db.execute("PRAGMA journal_mode=WAL")
            with db:
                yield db
        finally:
            db.close()

    def get(self, key: str, ttl: float) -> tuple[str, dict[str, Any]] | None:
        with self._db() as db:
            row = db.execute("SELECT created, text, meta FROM answers WHERE key = ?", (key,)).fetchone()
        if row is None or time.time() - row[0] > ttl:
            return None
        return row[1], json.loads(row[2])

    def put(self, key: str, label: str, text: str, meta: dict[str, Any]) -> None:
        with self._db() as db:
            db.execute(
                "INSERT OR REPLACE INTO answers VALUES (?, ?, ?, ?, ?)",
                (key, time.time(), label, text, json.dumps(meta)),
            )
