"""Run the Alembic migrations in `migrations/` programmatically, one process at a time."""

from __future__ import annotations

import os
from pathlib import Path

from alembic import command
from alembic.config import Config
from sqlalchemy import Connection, Engine, text

from app.ledger.engine import is_postgres, write_transaction
from app.ledger.errors import LedgerError

# Any constant will do; it only has to be the same in every process migrating one database.
_MIGRATION_LOCK_KEY = 0x4652414D45


def repo_root() -> Path:
    """The checkout that holds the `app` package (works for an editable install too)."""
    return Path(__file__).resolve().parents[2]


def migrations_dir() -> Path:
    """The Alembic script directory; `FRAME_MIGRATIONS_DIR` overrides the checkout's."""
    override = os.environ.get("FRAME_MIGRATIONS_DIR")
    location = Path(override) if override else repo_root() / "migrations"
    if not (location / "env.py").is_file():
        raise LedgerError(
            f"Alembic migrations not found at {location}: run from a checkout or an editable "
            "install, or set FRAME_MIGRATIONS_DIR"
        )
    return location


def alembic_config(connection: Connection | None = None) -> Config:
    """An Alembic config pointing at `migrations/`, bound to `connection` when given."""
    config = Config()
    config.set_main_option("script_location", str(migrations_dir()))
    if connection is not None:
        config.attributes["connection"] = connection
    return config


def upgrade(engine: Engine, revision: str = "head") -> None:
    """Migrate the database up to `revision`, serialized against other migrating processes."""
    with write_transaction(engine) as connection:
        _lock(connection)
        command.upgrade(alembic_config(connection), revision)


def downgrade(engine: Engine, revision: str = "base") -> None:
    """Migrate the database down to `revision`."""
    with write_transaction(engine) as connection:
        _lock(connection)
        command.downgrade(alembic_config(connection), revision)


def _lock(connection: Connection) -> None:
    # SQLite is already serialized by BEGIN IMMEDIATE; PostgreSQL needs an explicit lock or two
    # workers starting together both try to create the tables.
    if is_postgres(connection.engine):
        connection.execute(text("SELECT pg_advisory_xact_lock(:key)"), {"key": _MIGRATION_LOCK_KEY})
