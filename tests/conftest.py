"""Database fixtures shared by the ledger tests: one SQLite file or one fresh PostgreSQL database.

PostgreSQL comes from FRAME_TEST_PG_URL (default: the `test` database on 127.0.0.1). If it cannot
be reached the PostgreSQL tests fail, unless FRAME_SKIP_PG=1 says to skip them.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import UTC, datetime, timedelta
from pathlib import Path

import pytest
from hypothesis import settings
from sqlalchemy import Engine, create_engine, text
from sqlalchemy.engine import make_url

from app.ledger import Ledger

# No hypothesis example is held to a wall-clock deadline (its default is 200 ms): on a loaded
# 2-core host an example's time says nothing about the code. Timing belongs in bench/.
settings.register_profile("frame", deadline=None)
settings.load_profile("frame")

DEFAULT_PG_URL = "postgresql+psycopg://postgres@127.0.0.1:5432/test"
BACKENDS = [
    pytest.param("sqlite", id="sqlite"),
    pytest.param("postgresql", id="postgresql", marks=pytest.mark.postgres),
]


def pg_server_url() -> str:
    """The PostgreSQL database used to create and drop per-test databases."""
    return os.environ.get("FRAME_TEST_PG_URL", DEFAULT_PG_URL)


@pytest.fixture(scope="session")
def pg_admin() -> Iterator[Engine]:
    """An autocommit engine on the server's maintenance database, or fail/skip if unreachable."""
    if os.environ.get("FRAME_SKIP_PG") == "1":
        pytest.skip("FRAME_SKIP_PG=1: PostgreSQL tests skipped")
    engine = create_engine(pg_server_url(), isolation_level="AUTOCOMMIT", pool_size=1)
    try:
        with engine.connect() as conn:
            conn.execute(text("SELECT 1"))
    except Exception as exc:
        engine.dispose()
        pytest.fail(
            f"PostgreSQL at {pg_server_url()} is unreachable ({exc}); start it, point "
            "FRAME_TEST_PG_URL at one, or set FRAME_SKIP_PG=1 to skip the PostgreSQL tests",
            pytrace=False,
        )
    yield engine
    engine.dispose()


@contextmanager
def new_pg_database(admin: Engine) -> Iterator[str]:
    """URL of a new, empty PostgreSQL database, dropped when the block ends."""
    name = f"frame_t_{uuid.uuid4().hex[:16]}"
    with admin.connect() as conn:
        conn.execute(text(f'CREATE DATABASE "{name}"'))
    url = make_url(pg_server_url()).set(database=name)
    try:
        yield url.render_as_string(hide_password=False)
    finally:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))


@pytest.fixture
def pg_database_url(pg_admin: Engine) -> Iterator[str]:
    """URL of a new, empty PostgreSQL database, dropped after the test."""
    with new_pg_database(pg_admin) as url:
        yield url


@pytest.fixture(scope="module", params=BACKENDS)
def module_database_url(request: pytest.FixtureRequest) -> Iterator[str | None]:
    """One database for a whole module, on each back-end: None (the in-process cell's own
    SQLite file) or a new PostgreSQL database dropped after the module."""
    if request.param == "sqlite":
        yield None
        return
    with new_pg_database(request.getfixturevalue("pg_admin")) as url:
        yield url


@pytest.fixture
def sqlite_database_url(tmp_path: Path) -> str:
    """URL of a new SQLite database file in the test's temporary folder."""
    return f"sqlite:///{tmp_path / 'ledger.db'}"


@pytest.fixture(params=BACKENDS)
def ledger_url(request: pytest.FixtureRequest) -> str:
    """URL of an empty database on each back-end."""
    if request.param == "postgresql":
        return str(request.getfixturevalue("pg_database_url"))
    return str(request.getfixturevalue("sqlite_database_url"))


@pytest.fixture
def ledger(ledger_url: str) -> Iterator[Ledger]:
    """A migrated Ledger on each back-end, disposed after the test."""
    store = Ledger(ledger_url)
    yield store
    store.dispose()


class FakeClock:
    """A settable UTC clock, so lease expiry is tested without sleeping."""

    def __init__(self, start: datetime | None = None) -> None:
        self.now = start or datetime(2030, 1, 1, 12, 0, tzinfo=UTC)

    def __call__(self) -> datetime:
        return self.now

    def advance(self, seconds: float) -> None:
        """Move the clock forward."""
        self.now += timedelta(seconds=seconds)


@pytest.fixture
def clock() -> FakeClock:
    """A FakeClock starting at 2030-01-01 12:00 UTC."""
    return FakeClock()


@pytest.fixture
def clocked_ledger(ledger_url: str, clock: FakeClock) -> Iterator[Ledger]:
    """A Ledger on each back-end whose time is the `clock` fixture."""
    store = Ledger(ledger_url, clock=clock)
    yield store
    store.dispose()
