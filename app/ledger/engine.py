"""Engines for the two back-ends and the transactions the ledger writes in.

Writers are serialized so that global positions are assigned in commit order: SQLite takes the
write lock up front with `BEGIN IMMEDIATE`; PostgreSQL takes `LOCK TABLE events IN EXCLUSIVE
MODE` inside the append transaction (plain reads still run beside it).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from sqlalchemy import Connection, Engine, create_engine, event
from sqlalchemy.engine import URL, make_url
from sqlalchemy.pool import StaticPool

SQLITE_BUSY_TIMEOUT_MS = 30_000
_BEGIN_OPTION = "frame_sqlite_begin"


def normalize_url(url: str | URL) -> URL:
    """Parse a database URL, defaulting PostgreSQL to the psycopg 3 driver."""
    parsed = make_url(url)
    if parsed.drivername == "postgresql":
        parsed = parsed.set(drivername="postgresql+psycopg")
    backend = parsed.get_backend_name()
    if backend not in ("sqlite", "postgresql"):
        raise ValueError(
            f"unsupported database {backend!r}: the ledger runs on SQLite or PostgreSQL"
        )
    return parsed


def create_ledger_engine(url: str | URL) -> Engine:
    """Create an engine configured for the ledger (WAL and manual BEGIN on SQLite)."""
    parsed = normalize_url(url)
    if parsed.get_backend_name() == "postgresql":
        return create_engine(parsed, pool_pre_ping=True)
    options: dict[str, Any] = {}
    if parsed.database in (None, "", ":memory:"):
        # One shared connection, or every pooled connection would open its own empty database.
        options = {"poolclass": StaticPool, "connect_args": {"check_same_thread": False}}
    engine = create_engine(parsed, **options)
    event.listen(engine, "connect", _sqlite_on_connect)
    event.listen(engine, "begin", _sqlite_on_begin)
    return engine


def _sqlite_on_connect(dbapi_connection: Any, _record: Any) -> None:
    # pysqlite's own implicit BEGIN is deferred and cannot be made IMMEDIATE; switch it off and
    # emit BEGIN ourselves (the pattern in SQLAlchemy's SQLite dialect documentation).
    dbapi_connection.isolation_level = None
    cursor = dbapi_connection.cursor()
    try:
        cursor.execute(f"PRAGMA busy_timeout = {SQLITE_BUSY_TIMEOUT_MS}")
        cursor.execute("PRAGMA journal_mode = WAL")
    finally:
        cursor.close()


def _sqlite_on_begin(connection: Connection) -> None:
    mode = connection.get_execution_options().get(_BEGIN_OPTION, "DEFERRED")
    connection.exec_driver_sql(f"BEGIN {mode}")


def is_postgres(engine: Engine) -> bool:
    """True when the engine talks to PostgreSQL."""
    return engine.dialect.name == "postgresql"


@contextmanager
def write_transaction(engine: Engine, *, lock_events: bool = False) -> Iterator[Connection]:
    """Open a writer transaction; with `lock_events`, one that serializes event appends."""
    writer = engine.execution_options(**{_BEGIN_OPTION: "IMMEDIATE"})
    with writer.connect() as connection, connection.begin():
        if lock_events and is_postgres(engine):
            connection.exec_driver_sql("LOCK TABLE events IN EXCLUSIVE MODE")
        yield connection


@contextmanager
def read_transaction(engine: Engine, *, snapshot: bool = False) -> Iterator[Connection]:
    """Open a read transaction; with `snapshot`, every statement sees the same committed state."""
    with engine.connect() as connection:
        if snapshot and is_postgres(engine):
            connection.execution_options(isolation_level="REPEATABLE READ")
        with connection.begin():
            yield connection
