"""The reference: the same machine's raw insert and read rates, measured in the same run.

A bare table with the ledger's row shape (same columns and types, primary key only: none of
the ledger's unique constraints or stream index) is written with precomputed rows, so the
figures carry no hashing, JSON, locking or SQLAlchemy: psycopg 3 `executemany` (pipelined) and
COPY on PostgreSQL, the standard library's sqlite3 `executemany` on SQLite (WAL, as the ledger
opens it), one transaction per batch; single inserts commit one row each. The paged SELECT
reads the rows back by position without decoding them.
"""

from __future__ import annotations

import sqlite3
import statistics
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import psycopg

from app.ledger.canonical import canonical_json
from bench.ledger.workload import REPLAY_PAGE, evidence_payload

Row = tuple[int, str, int, str, int, str, str, None, str, str]
COLUMNS = ("position, stream_id, version, type, schema_version, payload, recorded_at, "
           "idempotency_key, prev_hash, hash")
CREATE = ("CREATE TABLE raw_events (position BIGINT PRIMARY KEY, stream_id TEXT NOT NULL, "
          "version INTEGER NOT NULL, type TEXT NOT NULL, schema_version INTEGER NOT NULL, "
          "payload TEXT NOT NULL, recorded_at VARCHAR(32) NOT NULL, idempotency_key TEXT, "
          "prev_hash VARCHAR(64) NOT NULL, hash VARCHAR(64) NOT NULL)")


def rows(start: int, count: int) -> list[Row]:
    """`count` ledger-shaped rows from position `start` + 1 (payloads as the ledger stores)."""
    return [(p, f"raw-{p // 100}", p % 100 + 1, "EvidenceAdmitted", 1,
             canonical_json(evidence_payload(p)), "2030-01-01T12:00:00.000000+00:00", None,
             f"{p - 1:064x}", f"{p:064x}") for p in range(start + 1, start + count + 1)]


class RawTable:
    """Timed inserts into, and paged reads of, a bare `raw_events` table on either back-end."""

    def __init__(self, conn: psycopg.Connection[tuple[object, ...]] | sqlite3.Connection,
                 marker: str) -> None:
        self.conn, self.marker = conn, marker
        self.position = 0
        self._begin()
        self.conn.execute(CREATE)
        self._commit()

    @classmethod
    def postgres(cls, conninfo: str) -> RawTable:
        """On PostgreSQL, through one psycopg connection."""
        return cls(psycopg.connect(conninfo), "%s")

    @classmethod
    def sqlite(cls, path: Path) -> RawTable:
        """On SQLite, in its own WAL file."""
        conn = sqlite3.connect(path, isolation_level=None)
        conn.execute("PRAGMA journal_mode = WAL")
        return cls(conn, "?")

    @property
    def is_postgres(self) -> bool:
        """True on PostgreSQL (where COPY exists)."""
        return isinstance(self.conn, psycopg.Connection)

    def close(self) -> None:
        """Close the connection."""
        self.conn.close()

    def _begin(self) -> None:
        if not self.is_postgres:    # psycopg opens its transaction implicitly
            self.conn.execute("BEGIN")

    def _commit(self) -> None:
        if self.is_postgres:
            self.conn.commit()
        else:
            self.conn.execute("COMMIT")

    def _next(self, count: int) -> list[Row]:
        batch = rows(self.position, count)
        self.position += count
        return batch

    def _insert_sql(self) -> str:
        marks = ", ".join([self.marker] * 10)
        return f"INSERT INTO raw_events ({COLUMNS}) VALUES ({marks})"

    def single(self, count: int) -> list[float]:
        """Seconds of each of `count` one-row insert + commit transactions."""
        sql, seconds = self._insert_sql(), []
        for row in self._next(count):
            start = time.perf_counter()
            self._begin()
            self.conn.execute(sql, row)
            self._commit()
            seconds.append(time.perf_counter() - start)
        return seconds

    def executemany(self, batches: int, batch: int) -> float:
        """Seconds for `batches` transactions of one `executemany` of `batch` rows each."""
        return self._batched(batches, batch, self._executemany)

    def copy(self, batches: int, batch: int) -> float:
        """Seconds for `batches` transactions of one COPY of `batch` rows (PostgreSQL only)."""
        if not isinstance(self.conn, psycopg.Connection):
            raise ValueError("COPY is PostgreSQL's")
        return self._batched(batches, batch, self._copy)

    def _batched(self, batches: int, batch: int,
                 write: Callable[[Sequence[Row]], None]) -> float:
        prepared = [self._next(batch) for _ in range(batches)]
        start = time.perf_counter()
        for chunk in prepared:
            self._begin()
            write(chunk)
            self._commit()
        return time.perf_counter() - start

    def _executemany(self, chunk: Sequence[Row]) -> None:
        if isinstance(self.conn, psycopg.Connection):
            with self.conn.cursor() as cur:
                cur.executemany(self._insert_sql(), chunk)
        else:
            self.conn.executemany(self._insert_sql(), chunk)

    def _copy(self, chunk: Sequence[Row]) -> None:
        assert isinstance(self.conn, psycopg.Connection)
        with self.conn.cursor() as cur, cur.copy(f"COPY raw_events ({COLUMNS}) FROM STDIN") as cp:
            for row in chunk:
                cp.write_row(row)

    def scan(self, page: int = REPLAY_PAGE) -> tuple[int, float]:
        """Read every row by position in pages of `page`; return (rows read, seconds)."""
        sql = (f"SELECT {COLUMNS} FROM raw_events WHERE position > {self.marker} "
               f"ORDER BY position LIMIT {page}")
        start = time.perf_counter()
        position, count = 0, 0
        while True:
            fetched = self.conn.execute(sql, (position,)).fetchall()
            if not fetched:
                break
            position = int(str(fetched[-1][0]))
            count += len(fetched)
        if self.is_postgres:
            self._commit()
        return count, time.perf_counter() - start

    def round_trip(self, count: int = 200) -> float:
        """Median seconds of `SELECT 1` (the network and protocol floor of one statement)."""
        seconds = []
        for _ in range(count):
            start = time.perf_counter()
            self.conn.execute("SELECT 1").fetchall()
            seconds.append(time.perf_counter() - start)
        if self.is_postgres:
            self._commit()
        return statistics.median(seconds)
