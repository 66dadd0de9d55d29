"""SQLite storage of the survey (WAL; one write transaction per session and per submission).
No personal data: participants are random ids the browser keeps."""

from __future__ import annotations

import hashlib
import json
import random
import sqlite3
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path
from typing import Any

from ipack.survey.tables import PairCounts

SCHEMA = """
CREATE TABLE IF NOT EXISTS items (id TEXT PRIMARY KEY, name TEXT NOT NULL, image TEXT);
CREATE TABLE IF NOT EXISTS sessions (id TEXT PRIMARY KEY, participant TEXT NOT NULL,
    items TEXT NOT NULL, created REAL NOT NULL);
CREATE TABLE IF NOT EXISTS shown (a TEXT NOT NULL, b TEXT NOT NULL, n INTEGER NOT NULL,
    PRIMARY KEY (a, b));
CREATE TABLE IF NOT EXISTS responses (session_id TEXT PRIMARY KEY REFERENCES sessions(id),
    participant TEXT NOT NULL, ranking TEXT NOT NULL, digest TEXT NOT NULL,
    submitted REAL NOT NULL, seconds REAL NOT NULL);
"""


@dataclass(frozen=True)
class SurveyItem:
    id: str
    name: str
    image: str | None = None


class Rejected(Exception):
    """A submission that cannot be stored; ``status`` is the HTTP code to answer with."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status


class SurveyStore:
    """All reads and writes of one survey database."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        with self.connect() as db:
            db.executescript(SCHEMA)

    @contextmanager
    def connect(self) -> Iterator[sqlite3.Connection]:
        db = sqlite3.connect(self.path, timeout=60, isolation_level=None)
        try:
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA busy_timeout=60000")
            db.execute("PRAGMA foreign_keys=ON")
            yield db
        finally:
            db.close()

    @contextmanager
    def write(self) -> Iterator[sqlite3.Connection]:
        """One write transaction (BEGIN IMMEDIATE ... COMMIT, rolled back on error)."""
        with self.connect() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                yield db
            except BaseException:
                db.execute("ROLLBACK")
                raise
            db.execute("COMMIT")

    def set_items(self, items: list[SurveyItem]) -> None:
        with self.write() as db:
            for it in items:
                db.execute(
                    "INSERT INTO items VALUES (?, ?, ?) ON CONFLICT(id) DO UPDATE SET "
                    "name = excluded.name, image = excluded.image",
                    (it.id, it.name, it.image),
                )

    def items(self) -> list[SurveyItem]:
        with self.connect() as db:
            return [SurveyItem(*r) for r in db.execute("SELECT id, name, image FROM items ORDER BY id")]

    def new_session(
        self, session_id: str, participant: str, size: int, rng: random.Random
    ) -> list[SurveyItem]:
        """A balanced subset: greedily the items whose pairs with the chosen ones were shown
        least often (ties at random); its pair counts are updated in the same transaction."""
        with self.write() as db:
            items = [SurveyItem(*r) for r in db.execute("SELECT id, name, image FROM items")]
            shown = {(a, b): n for a, b, n in db.execute("SELECT a, b, n FROM shown")}
            k = min(size, len(items))

            def seen(a: str, b: str) -> int:
                return shown.get((min(a, b), max(a, b)), 0)

            pool = {it.id: it for it in items}
            appear = {i: sum(seen(i, j) for j in pool if j != i) for i in pool}
            first = min(pool, key=lambda i: (appear[i], rng.random()))
            chosen = [first]
            while len(chosen) < k:
                rest = [i for i in pool if i not in chosen]
                chosen.append(
                    min(rest, key=lambda i: (sum(seen(i, c) for c in chosen), appear[i], rng.random()))
                )
            rng.shuffle(chosen)
            for a, b in combinations(sorted(chosen), 2):
                db.execute(
                    "INSERT INTO shown VALUES (?, ?, 1) ON CONFLICT(a, b) DO UPDATE SET n = n + 1", (a, b)
                )
            db.execute(
                "INSERT INTO sessions VALUES (?, ?, ?, ?)",
                (session_id, participant, json.dumps(chosen), time.time()),
            )
            return [pool[i] for i in chosen]

    def submit(
        self, session_id: str, participant: str, ranking: list[str], min_seconds: float, max_seconds: float
    ) -> dict[str, Any]:
        """Store one ranking; the same ranking again is idempotent, a different one is 409."""
        digest = hashlib.sha256(json.dumps(ranking).encode()).hexdigest()
        with self.write() as db:
            row = db.execute(
                "SELECT participant, items, created FROM sessions WHERE id = ?", (session_id,)
            ).fetchone()
            if row is None:
                raise Rejected(404, f"unknown session '{session_id}'; start a new one")
            owner, items_json, created = row
            if owner != participant:
                raise Rejected(403, "this session belongs to another participant")
            prev = db.execute(
                "SELECT digest, submitted FROM responses WHERE session_id = ?", (session_id,)
            ).fetchone()
            if prev is not None:
                if prev[0] == digest:
                    return {"session_id": session_id, "stored": False, "duplicate": True}
                raise Rejected(409, "this session was already submitted with a different order")
            shown = json.loads(items_json)
            unknown = [i for i in ranking if i not in shown]
            if unknown:
                raise Rejected(422, f"order: items {unknown} were not shown in this session")
            dup = sorted({i for i in ranking if ranking.count(i) > 1})
            if dup:
                raise Rejected(422, f"order: items {dup} appear more than once")
            missing = [i for i in shown if i not in ranking]
            if missing:
                raise Rejected(422, f"order: items {missing} are missing; rank every card")
            elapsed = time.time() - created
            if elapsed < min_seconds:
                raise Rejected(
                    422, f"submitted {elapsed:.1f} s after the start; at least {min_seconds:g} s are expected"
                )
            if elapsed > max_seconds:
                raise Rejected(422, f"the session expired after {max_seconds:g} s; start a new one")
            db.execute(
                "INSERT INTO responses VALUES (?, ?, ?, ?, ?, ?)",
                (session_id, participant, json.dumps(ranking), digest, time.time(), elapsed),
            )
        return {"session_id": session_id, "stored": True, "duplicate": False}

    def rankings(self) -> list[list[str]]:
        with self.connect() as db:
            return [json.loads(r[0]) for r in db.execute("SELECT ranking FROM responses ORDER BY submitted")]

    def counts(self) -> PairCounts:
        pc = PairCounts()
        for r in self.rankings():
            pc.add_order(r)
        return pc

    def stats(self) -> dict[str, Any]:
        with self.connect() as db:
            one = lambda q: db.execute(q).fetchone()[0]
            return {
                "items": one("SELECT COUNT(*) FROM items"),
                "sessions": one("SELECT COUNT(*) FROM sessions"),
                "responses": one("SELECT COUNT(*) FROM responses"),
                "participants": one("SELECT COUNT(DISTINCT participant) FROM responses"),
                "pairs_shown": {
                    f"{a}|{b}": n for a, b, n in db.execute("SELECT a, b, n FROM shown ORDER BY a, b")
                },
            }
