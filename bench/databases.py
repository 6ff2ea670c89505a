"""Scratch databases for one benchmark run, so figures never depend on what a table held before
(shared by every bench that needs a ledger of its own).

SQLite is a fresh file in the run's temporary folder. PostgreSQL is a new database created on
the server named by FRAME_BENCH_PG_URL (else FRAME_TEST_PG_URL, else the local `test`
database) and dropped WITH (FORCE) when the run ends, as the test fixtures do.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url
from sqlalchemy.pool import NullPool

BACKENDS = ("sqlite", "postgresql")
DEFAULT_PG_URL = "postgresql+psycopg://postgres@127.0.0.1:5432/test"


def pg_server_url() -> str:
    """The PostgreSQL database from which scratch databases are created and dropped."""
    return os.environ.get("FRAME_BENCH_PG_URL") or os.environ.get(
        "FRAME_TEST_PG_URL", DEFAULT_PG_URL)


def libpq_url(url: str) -> str:
    """A SQLAlchemy PostgreSQL URL as a libpq conninfo URL for psycopg."""
    return make_url(url).set(drivername="postgresql").render_as_string(hide_password=False)


@contextmanager
def scratch_database(backend: str, folder: Path) -> Iterator[str]:
    """URL of an empty database on `backend` ("sqlite" or "postgresql"), removed afterwards."""
    if backend == "sqlite":
        yield f"sqlite:///{folder / f'bench-{uuid.uuid4().hex[:12]}.sqlite'}"
        return
    if backend != "postgresql":
        raise ValueError(f"unknown backend {backend!r}; expected one of {', '.join(BACKENDS)}")
    admin = create_engine(pg_server_url(), isolation_level="AUTOCOMMIT", poolclass=NullPool)
    name = f"frame_bench_{uuid.uuid4().hex[:12]}"
    try:
        with admin.connect() as conn:
            conn.execute(text(f'CREATE DATABASE "{name}"'))
        try:
            yield make_url(pg_server_url()).set(database=name).render_as_string(
                hide_password=False)
        finally:
            with admin.connect() as conn:
                conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
    finally:
        admin.dispose()
