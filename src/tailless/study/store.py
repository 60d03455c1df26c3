"""The results store: one SQLite file, one row per finished case, each written in its own
transaction (WAL journal), so a study killed at any moment keeps every case that finished and
never a half-written one."""

from __future__ import annotations

import json
import sqlite3
import time
from contextlib import contextmanager
from pathlib import Path

from ..errors import TaillessError


class StoreError(TaillessError):
    """The results store cannot be opened, read or written; the message names the file and
    what to do."""


class ResultsStore:
    """Finished cases by key: ``get(key)`` -> results or None, ``put(key, label, kind,
    results)``; ``hits``: how many ``get`` calls found their case."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._said("open"):
            self._db = sqlite3.connect(self.path, timeout=30.0)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=NORMAL")
            self._db.execute("CREATE TABLE IF NOT EXISTS cases (key TEXT PRIMARY KEY, "
                             "label TEXT, kind TEXT, results TEXT, finished REAL)")
            self._db.commit()
        self.hits = 0

    @contextmanager
    def _said(self, doing: str):
        """sqlite3's errors as a StoreError naming the file and what to do."""
        try:
            yield
        except (sqlite3.Error, json.JSONDecodeError) as exc:
            text = str(exc)
            advice = ("free disk space and run again: the finished cases are kept"
                      if "full" in text else
                      "make it writable, or move it aside to start afresh (its finished cases "
                      "are then computed again)"
                      if "readonly" in text or "read-only" in text or "permission" in text else
                      "move it aside (or delete it) to start afresh: it is damaged or not a "
                      "results store")
            raise StoreError(f"results store {self.path}: cannot {doing} it ({text}); "
                             f"{advice}") from None

    def get(self, key: str) -> dict | None:
        with self._said("read"):
            row = self._db.execute("SELECT results FROM cases WHERE key = ?",
                                   (key,)).fetchone()
            if row is None:
                return None
            self.hits += 1
            return json.loads(row[0])

    def put(self, key: str, label: str, kind: str, results: dict) -> None:
        text = json.dumps(results, default=float)
        with self._said("write"), self._db:   # one transaction
            self._db.execute("INSERT OR REPLACE INTO cases VALUES (?, ?, ?, ?, ?)",
                             (key, label, kind, text, time.time()))

    def __len__(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM cases").fetchone()[0]

    def close(self) -> None:
        self._db.close()
