"""The results store of a campaign: one SQLite row per finished job, written at once.

A campaign (:func:`gmaprewrite.smt.campaign.run_campaign`) given a store appends each
job's row the moment the job finishes (one transaction per row, so a killed campaign
loses at most the jobs that were running).  Restarted with the same store, it skips
the jobs whose row is there and redoes only the others.

Tables (SQLite through the standard library's :mod:`sqlite3`):

``rows``
    one row per finished job: ``key`` (the job's identity, :func:`job_key`), ``rule``
    (its reference), ``rule_hash`` (a hash of the rule the worker resolved, so a changed
    library rule is visible), ``check``, ``bound``, ``verdict``, ``seconds``, ``detail``,
    ``counterexample`` (the path of the written counterexample, if any), ``worker``
    (where it finished), ``attempt`` (1 if it ran once; more when a worker died under
    it and it was retried), ``run`` (the campaign run that finished it), ``finished``
    (Unix time) and ``payload`` (JSON, for jobs returning more than a verdict, e.g. the
    census's counts).
``attempts``
    one line per start of a job on a worker (``key``, ``worker``, ``run``, ``started``):
    a job started on a worker that died shows two starts — the retry is recorded, never
    a silent gap.
``runs``
    one line per campaign run (``run``, ``started``, ``jobs``, ``skipped``).
``checkpoints``
    the last saved progress of each *unfinished* job that saves it (``key``, ``run``,
    ``state`` as JSON text, ``seconds`` of the job's work it stands for, ``saved``
    Unix time; :class:`~gmaprewrite.smt.campaign.Checkpoint`): a restarted campaign
    gives it back to the job, which continues from there; the row of the finished job
    replaces it.

A job lost for good (its workers kept dying) gets no row: it is reported by the
campaign as ``lost`` and redone by the next run; an ``error`` row (the job raised) is
kept for the record but redone by the next run, whose row replaces it.

Examples
--------
>>> s = ResultStore(":memory:")
>>> run = s.begin_run(jobs=1, skipped=0)
>>> s.record(StoredRow("k1", "lib:red_face", "h", "topology", 8, "proved", 0.1, run=run))
>>> s.finished_keys()
{'k1'}
>>> s.rows()[0].verdict
'proved'
"""

from __future__ import annotations

import hashlib
import json
import lzma
import shutil
import sqlite3
import tempfile
import threading
import time
from collections.abc import Iterable
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

__all__ = ["ResultStore", "StoredRow", "job_key", "read_rows"]

_SCHEMA = """
CREATE TABLE IF NOT EXISTS rows (
    key TEXT PRIMARY KEY,
    rule TEXT NOT NULL,
    rule_hash TEXT NOT NULL,
    "check" TEXT NOT NULL,
    bound INTEGER NOT NULL,
    verdict TEXT NOT NULL,
    seconds REAL NOT NULL,
    detail TEXT NOT NULL DEFAULT '',
    counterexample TEXT NOT NULL DEFAULT '',
    worker TEXT NOT NULL DEFAULT '',
    attempt INTEGER NOT NULL DEFAULT 1,
    run INTEGER NOT NULL DEFAULT 0,
    finished REAL NOT NULL DEFAULT 0,
    payload TEXT NOT NULL DEFAULT ''
);
CREATE TABLE IF NOT EXISTS attempts (
    key TEXT NOT NULL,
    worker TEXT NOT NULL,
    run INTEGER NOT NULL,
    started REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
    run INTEGER PRIMARY KEY AUTOINCREMENT,
    started REAL NOT NULL,
    jobs INTEGER NOT NULL,
    skipped INTEGER NOT NULL
);
CREATE TABLE IF NOT EXISTS checkpoints (
    key TEXT PRIMARY KEY,
    run INTEGER NOT NULL,
    state TEXT NOT NULL,
    seconds REAL NOT NULL,
    saved REAL NOT NULL
);
"""


def job_key(ref: str, check: str, bound: int, options: Iterable[tuple[str, Any]] = ()) -> str:
    """The identity of a job in a store: its rule reference, check, bound and options
    (not its time-out: a job redone with more time is the same job).

    Examples
    --------
    >>> job_key("lib:red_face", "topology", 8) == job_key("lib:red_face", "topology", 8)
    True
    >>> job_key("lib:red_face", "topology", 8) == job_key("lib:red_face", "topology", 16)
    False
    """
    text = json.dumps([ref, check, int(bound), sorted((str(k), repr(v)) for k, v in options)])
    return hashlib.sha256(text.encode()).hexdigest()[:20]


@dataclass(frozen=True)
class StoredRow:
    """One row of the ``rows`` table (see the module docstring)."""

    key: str
    rule: str
    rule_hash: str
    check: str
    bound: int
    verdict: str
    seconds: float
    detail: str = ""
    counterexample: str = ""
    worker: str = ""
    attempt: int = 1
    run: int = 0
    finished: float = 0.0
    payload: str = ""

    def data(self) -> Any:
        """The decoded ``payload`` (``None`` if empty)."""
        return json.loads(self.payload) if self.payload else None


_COLUMNS = [f.name for f in fields(StoredRow)]


class ResultStore:
    """A campaign's SQLite results store at *path* (created if missing; ``":memory:"``
    for a throw-away one).  Safe to use from the campaign's threads (one lock)."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        if self.path != ":memory:":
            Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        self._lock = threading.Lock()
        self._db = sqlite3.connect(self.path, check_same_thread=False, isolation_level=None)
        if self.path != ":memory:":
            self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute("PRAGMA synchronous=NORMAL")
        self._db.executescript(_SCHEMA)

    def __repr__(self) -> str:
        return f"ResultStore({self.path!r})"

    # -- writing ------------------------------------------------------------------------
    def begin_run(self, *, jobs: int, skipped: int) -> int:
        """Register a campaign run; its number."""
        with self._lock:
            cur = self._db.execute(
                "INSERT INTO runs (started, jobs, skipped) VALUES (?, ?, ?)",
                (time.time(), jobs, skipped),
            )
            return int(cur.lastrowid or 0)

    def record(self, row: StoredRow) -> None:
        """Append *row* now (one committed transaction); a row already there for the
        same key is kept (a job finished twice keeps its first row), unless it is an
        ``error`` row: an error (an exception in the job, e.g. a broken install on a
        worker) is not a result, the next run redoes the job and its row replaces it."""
        if not row.finished:
            row = StoredRow(**{**asdict(row), "finished": time.time()})
        cols = ", ".join(map(_quote, _COLUMNS))
        update = ", ".join(f"{_quote(c)} = excluded.{_quote(c)}" for c in _COLUMNS if c != "key")
        with self._lock, self._db:  # one transaction: the row replaces the checkpoint
            self._db.execute("BEGIN")
            self._db.execute(
                f"INSERT INTO rows ({cols}) VALUES ({', '.join('?' * len(_COLUMNS))}) "
                f"ON CONFLICT(key) DO UPDATE SET {update} WHERE rows.verdict = 'error'",
                [getattr(row, c) for c in _COLUMNS],
            )
            if row.verdict != "error":
                self._db.execute("DELETE FROM checkpoints WHERE key = ?", (row.key,))

    def save_checkpoint(self, key: str, run: int, state: str, seconds: float) -> None:
        """Keep *state* (JSON text) as the last checkpoint of the unfinished job *key*,
        standing for *seconds* of its work; ignored once the job has its row (a late
        checkpoint of a finished job).

        Examples
        --------
        >>> s = ResultStore(":memory:")
        >>> s.save_checkpoint("k", 1, "[3]", 2.5)
        >>> s.checkpoints()
        {'k': ('[3]', 2.5)}
        >>> s.record(StoredRow("k", "py:m:f", "", "call", 0, "proved", 4.0, run=1))
        >>> s.checkpoints()
        {}
        """
        with self._lock, self._db:
            self._db.execute("BEGIN")
            if self._db.execute(
                "SELECT 1 FROM rows WHERE key = ? AND verdict != 'error'", (key,)
            ).fetchone():
                return
            self._db.execute(
                "INSERT INTO checkpoints (key, run, state, seconds, saved) VALUES (?, ?, ?, ?, ?) "
                "ON CONFLICT(key) DO UPDATE SET run = excluded.run, state = excluded.state, "
                "seconds = excluded.seconds, saved = excluded.saved",
                (key, run, state, seconds, time.time()),
            )

    def record_start(self, key: str, worker: str, run: int, started: float) -> None:
        """Record that job *key* started on *worker*."""
        with self._lock:
            self._db.execute(
                "INSERT INTO attempts (key, worker, run, started) VALUES (?, ?, ?, ?)",
                (key, worker, run, started),
            )

    # -- reading ------------------------------------------------------------------------
    def finished_keys(self) -> set[str]:
        """The keys of every finished job (a row that is not an ``error``)."""
        with self._lock:
            return {k for (k,) in self._db.execute("SELECT key FROM rows WHERE verdict != 'error'")}

    def rows(self, run: int | None = None) -> list[StoredRow]:
        """Every row (of one *run* if given), in the order they were finished."""
        q = f"SELECT {', '.join(map(_quote, _COLUMNS))} FROM rows"
        args: tuple[Any, ...] = ()
        if run is not None:
            q += " WHERE run = ?"
            args = (run,)
        with self._lock:
            return [StoredRow(*r) for r in self._db.execute(q + " ORDER BY finished", args)]

    def attempts(self, key: str | None = None) -> list[tuple[str, str, int, float]]:
        """``(key, worker, run, started)`` lines (of one job if *key* given)."""
        q = "SELECT key, worker, run, started FROM attempts"
        args: tuple[Any, ...] = ()
        if key is not None:
            q += " WHERE key = ?"
            args = (key,)
        with self._lock:
            return list(self._db.execute(q + " ORDER BY started", args))

    def checkpoints(self) -> dict[str, tuple[str, float]]:
        """``{key: (state, seconds)}``: the last checkpoint of each unfinished job."""
        with self._lock:
            return {
                k: (state, sec)
                for k, state, sec in self._db.execute("SELECT key, state, seconds FROM checkpoints")
            }

    def runs(self) -> list[tuple[int, float, int, int]]:
        """``(run, started, jobs, skipped)`` of every campaign run on this store."""
        with self._lock:
            return list(self._db.execute("SELECT run, started, jobs, skipped FROM runs"))

    def close(self) -> None:
        with self._lock:
            self._db.close()

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _quote(c: str) -> str:
    return f'"{c}"'


def read_rows(path: str | Path) -> list[StoredRow]:
    """Every row of the store at *path*, also of an ``.xz``-compressed store (a
    committed one: read from a decompressed temporary copy, the file is not touched);
    for reports (``--report-only``), not for resuming (a run needs the plain file).

    Examples
    --------
    >>> import lzma, os, tempfile
    >>> d = tempfile.mkdtemp()
    >>> with ResultStore(os.path.join(d, "s.sqlite")) as st:
    ...     st.record(StoredRow("k", "lib:red_face", "h", "topology", 8, "proved", 0.1))
    >>> with open(os.path.join(d, "s.sqlite"), "rb") as f, lzma.open(os.path.join(d, "s.sqlite.xz"), "wb") as z:
    ...     _ = z.write(f.read())
    >>> [r.verdict for r in read_rows(os.path.join(d, "s.sqlite.xz"))]
    ['proved']
    """
    path = str(path)
    if not path.endswith(".xz"):
        if not Path(path).exists():  # a report of a missing store: not an empty one
            raise FileNotFoundError(f"no results store at {path}")
        with ResultStore(path) as st:
            return st.rows()
    with tempfile.TemporaryDirectory() as d:
        plain = Path(d) / "store.sqlite"
        with lzma.open(path) as src, plain.open("wb") as dst:
            shutil.copyfileobj(src, dst)
        with ResultStore(str(plain)) as st:
            return st.rows()
