"""SQLite persistence: the KB state journal and the message store, in one database file.

The state is kept as records ``(collection, rid, payload)`` mirroring the in-memory collections
(see ``state.KnowledgeState``), not as a log of operations, so the file stays as large as the state
and a restart reads it back in one ordered query.  Changes reported during one service call are
coalesced and written in ONE transaction by ``commit()``, before the service answers: an
``update_array`` of 1,000 facts costs one commit, a single update one small one.

Durability: the database runs in WAL mode with ``synchronous=NORMAL``.  A committed transaction is
then in the WAL file, i.e. handed to the operating system, before ``commit()`` returns, so it
survives the KB process being killed at any moment (SIGKILL included).  What NORMAL does not give is
survival of an operating-system crash or power cut within the last few commits (the database stays
consistent, it may roll back to an earlier commit); ``synchronous=FULL`` would add an fsync to every
update, which on ordinary disks costs milliseconds, far more than the whole service call.
``durable=True`` (the node's ``~persist_fsync``) selects FULL for a deployment that needs it.

Payloads are JSON: readable with the ``sqlite3`` shell, and independent of Python's pickle format.
"""

from __future__ import annotations

import hashlib
import json
import os
import sqlite3
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any
from urllib.parse import quote

from plp_rosplan.kb.items import KnowledgeItem
from plp_rosplan.kb.state import KnowledgeState
from plp_rosplan.pddl.rosplan_formulas import ExprToken, FormulaRef, Inequality

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS state (
    collection TEXT NOT NULL, rid INTEGER NOT NULL, payload TEXT NOT NULL,
    PRIMARY KEY (collection, rid)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS messages (
    name TEXT PRIMARY KEY, type TEXT NOT NULL, md5sum TEXT NOT NULL, data BLOB NOT NULL,
    stamp REAL NOT NULL, seq INTEGER NOT NULL);
"""


class StoreError(RuntimeError):
    """The database could not be opened, read or written; the message says which file and why."""


def open_database(path: str, durable: bool = False) -> sqlite3.Connection:
    """Open (creating if needed) a KB database; ``":memory:"`` gives a private in-memory one."""
    try:
        db = sqlite3.connect(path, isolation_level=None, check_same_thread=False)
        if path != ":memory:":
            db.execute("PRAGMA journal_mode=WAL")
            db.execute(f"PRAGMA synchronous={'FULL' if durable else 'NORMAL'}")
        db.executescript(_SCHEMA)
        return db
    except sqlite3.Error as exc:
        raise StoreError(f"{path}: cannot open the KB database: {exc}") from exc


# ---------------------------------------------------------------- state journal


class StateStore:
    """Journal for ``KnowledgeState`` (attach with ``state.journal = store``)."""

    def __init__(self, db: sqlite3.Connection, path: str = ""):
        self.db = db
        self.path = path
        self._pending: dict[tuple[str, int], object] = {}  # payload, or None for a delete
        self._cleared: list[str] = []

    # Journal protocol
    def put(self, collection: str, rid: int, payload: object) -> None:
        self._pending[(collection, rid)] = payload

    def delete(self, collection: str, rid: int) -> None:
        self._pending[(collection, rid)] = None

    def clear(self, collection: str) -> None:
        self._pending = {k: v for k, v in self._pending.items() if k[0] != collection}
        self._cleared.append(collection)

    @property
    def dirty(self) -> bool:
        return bool(self._pending or self._cleared)

    def commit(self, meta: dict[str, str] | None = None) -> None:
        """Write every pending change in one transaction; on failure nothing is written."""
        if not self.dirty and not meta:
            return
        puts = [
            (c, rid, json.dumps(_encode(c, p), separators=(",", ":")))
            for (c, rid), p in self._pending.items()
            if p is not None
        ]
        deletes = [(c, rid) for (c, rid), p in self._pending.items() if p is None]
        cleared, self._cleared, self._pending = self._cleared, [], {}
        db = self.db
        try:
            if len(puts) + len(deletes) == 1 and not cleared and not meta:
                # One statement in autocommit mode is one transaction: no BEGIN/COMMIT round.
                if puts:
                    db.execute("INSERT OR REPLACE INTO state VALUES (?, ?, ?)", puts[0])
                else:
                    db.execute("DELETE FROM state WHERE collection = ? AND rid = ?", deletes[0])
                return
            db.execute("BEGIN")
            for collection in cleared:
                db.execute("DELETE FROM state WHERE collection = ?", (collection,))
            if deletes:
                db.executemany("DELETE FROM state WHERE collection = ? AND rid = ?", deletes)
            if puts:
                db.executemany("INSERT OR REPLACE INTO state VALUES (?, ?, ?)", puts)
            for key, value in (meta or {}).items():
                db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))
            db.execute("COMMIT")
        except sqlite3.Error as exc:
            if db.in_transaction:
                db.execute("ROLLBACK")
            raise StoreError(f"{self.path}: could not write the KB state: {exc}") from exc

    def discard(self) -> None:
        self._pending, self._cleared = {}, []

    def meta(self, key: str) -> str | None:
        row = self.db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return row[0] if row else None

    def load(self, state: KnowledgeState) -> int:
        """Restore every record into ``state`` in insertion order; returns the number of records."""
        try:
            rows = self.db.execute(
                "SELECT collection, rid, payload FROM state ORDER BY collection, rid"
            ).fetchall()
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path}: cannot read the KB state: {exc}") from exc
        for collection, rid, payload in rows:
            state.restore(collection, rid, _decode(collection, json.loads(payload)))
        return len(rows)


def _encode(collection: str, payload: Any) -> object:
    if collection in ("instance", "sensed"):
        return list(payload)
    if collection == "oneof":
        return [item_to_json(i) for i in payload]
    return item_to_json(payload)


def _decode(collection: str, data: Any) -> object:
    if collection in ("instance", "sensed"):
        return tuple(data)
    if collection == "oneof":
        return [item_from_json(i) for i in data]
    return item_from_json(data)


def item_to_json(item: KnowledgeItem) -> list:
    return [
        item.knowledge_type,
        item.initial_time,
        item.is_negative,
        item.instance_type,
        item.instance_name,
        item.attribute_name,
        [list(v) for v in item.values],
        item.function_value,
        item.assign_op,
        item.optimization,
        _tokens_to_json(item.expr),
        [
            item.ineq.comparison_type,
            _tokens_to_json(item.ineq.lhs),
            _tokens_to_json(item.ineq.rhs),
            item.ineq.grounded,
        ],
    ]


def item_from_json(data: list) -> KnowledgeItem:
    (kind, stamp, negative, itype, iname, attr, values, fvalue, op, optimization, expr, ineq) = data
    return KnowledgeItem(
        kind,
        stamp,
        negative,
        itype,
        iname,
        attr,
        tuple(tuple(v) for v in values),
        fvalue,
        op,
        optimization,
        _tokens_from_json(expr),
        Inequality(ineq[0], _tokens_from_json(ineq[1]), _tokens_from_json(ineq[2]), ineq[3]),
    )


def _tokens_to_json(tokens: Sequence[ExprToken]) -> list[object]:
    return [
        [
            t.expr_type,
            t.constant,
            t.function.name,
            [list(p) for p in t.function.typed_parameters],
            t.op,
            t.special_type,
        ]
        for t in tokens
    ]


def _tokens_from_json(data: list) -> tuple[ExprToken, ...]:
    return tuple(
        ExprToken(kind, constant, FormulaRef(name, tuple(tuple(p) for p in params)), op, special)
        for kind, constant, name, params, op, special in data
    )


# ---------------------------------------------------------------- message store


@dataclass(frozen=True)
class StoredMessage:
    name: str
    type: str  # e.g. "geometry_msgs/Pose"
    md5sum: str
    data: bytes  # the message serialized by genpy
    stamp: float  # wall time of the last put


class MessageStore:
    """Named ROS messages of any type, kept serialized with their type name and md5.

    Replaces mongodb_store's ``update_named``/``query_named``: a put under an existing name replaces
    the message (and moves it to the end of ``list``).  Each put or delete is its own transaction.
    """

    def __init__(self, db: sqlite3.Connection, path: str = ""):
        self.db = db
        self.path = path

    def put(self, name: str, type_name: str, md5sum: str, data: bytes) -> None:
        try:
            seq = self.db.execute("SELECT COALESCE(MAX(seq), 0) + 1 FROM messages").fetchone()[0]
            self.db.execute(
                "INSERT OR REPLACE INTO messages VALUES (?, ?, ?, ?, ?, ?)",
                (name, type_name, md5sum, bytes(data), time.time(), seq),
            )
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path or 'message store'}: could not store '{name}': {exc}") from exc

    def get(self, name: str) -> StoredMessage | None:
        row = self.db.execute(
            "SELECT name, type, md5sum, data, stamp FROM messages WHERE name = ?", (name,)
        ).fetchone()
        return None if row is None else StoredMessage(row[0], row[1], row[2], bytes(row[3]), row[4])

    def list(self, type_name: str = "") -> list[StoredMessage]:
        """All messages (of one type if given) in put order, without their data."""
        rows = self.db.execute(
            "SELECT name, type, md5sum, stamp FROM messages WHERE ? = '' OR type = ? ORDER BY seq",
            (type_name, type_name),
        )
        return [StoredMessage(n, t, m, b"", s) for n, t, m, s in rows]

    def delete(self, name: str) -> bool:
        try:
            return self.db.execute("DELETE FROM messages WHERE name = ?", (name,)).rowcount > 0
        except sqlite3.Error as exc:
            raise StoreError(f"{self.path or 'message store'}: could not delete '{name}': {exc}") from exc


# ---------------------------------------------------------------- a saved state, seen from outside


@dataclass(frozen=True)
class SavedState:
    """What a KB database holds, read without starting a KB: a restart resumes exactly this."""

    path: str
    records: dict[str, int]  # records per collection ("fact", "goal", "instance", ...)
    domain_sha256: str

    def count(self, collection: str) -> int:
        return self.records.get(collection, 0)


def domain_digest(domain_text: str) -> str:
    """How a saved state names the domain it was saved with, so that a restart tells a change."""
    return hashlib.sha256(domain_text.encode()).hexdigest()


def saved_state(path: str) -> SavedState | None:
    """The state a KB started with ``persist_path`` = ``path`` would resume; None when it would
    start from its problem instead (no file, or a file no KB has initialised).  Opened read-only,
    so looking never changes the file."""
    if not os.path.isfile(path):
        return None
    try:
        db = sqlite3.connect(f"file:{quote(path)}?mode=ro", uri=True)
        try:
            tables = {row[0] for row in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
            if not {"meta", "state"} <= tables:
                return None
            meta = dict(db.execute("SELECT key, value FROM meta").fetchall())
            rows = db.execute("SELECT collection, COUNT(*) FROM state GROUP BY collection").fetchall()
        finally:
            db.close()
    except sqlite3.Error as exc:
        raise StoreError(f"{path}: cannot read the KB state: {exc}") from exc
    if not meta.get("initialised"):
        return None
    return SavedState(path, {collection: count for collection, count in rows}, meta.get("domain_sha256", ""))


def remove_database(path: str) -> list[str]:
    """Deletes a KB database with its write-ahead log and shared-memory files (a stale log would be
    replayed into a new database of the same name); returns the files removed."""
    removed = []
    for name in (path, path + "-wal", path + "-shm"):
        try:
            os.remove(name)
        except FileNotFoundError:
            continue
        except OSError as exc:
            raise StoreError(f"{name}: cannot remove the saved KB state: {exc}") from exc
        removed.append(name)
    return removed
