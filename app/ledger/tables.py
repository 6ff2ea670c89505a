"""SQLAlchemy Core tables the ledger queries; the schema itself is made by the Alembic migration."""

from __future__ import annotations

from sqlalchemy import BigInteger, Column, Integer, MetaData, String, Table, Text

metadata = MetaData()

# Timestamps are stored as fixed-width UTC ISO strings (see canonical.utc_iso): the hash covers
# that exact text, it round-trips bit-exactly on both back-ends, and it compares in time order.
events = Table(
    "events",
    metadata,
    Column("position", BigInteger, primary_key=True, autoincrement=False),
    Column("stream_id", String, nullable=False),
    Column("version", Integer, nullable=False),
    Column("type", String, nullable=False),
    Column("schema_version", Integer, nullable=False),
    Column("payload", Text, nullable=False),
    Column("recorded_at", String(32), nullable=False),
    Column("idempotency_key", String, nullable=True),
    Column("prev_hash", String(64), nullable=False),
    Column("hash", String(64), nullable=False),
)

commands = Table(
    "commands",
    metadata,
    Column("command_id", String, primary_key=True),
    Column("seq", BigInteger, nullable=False),
    Column("stream_id", String, nullable=False),
    Column("role", String, nullable=False),
    Column("type", String, nullable=False),
    Column("payload", Text, nullable=False),
    Column("status", String(16), nullable=False),
    Column("lease_token", String, nullable=True),
    Column("lease_expires_at", String(32), nullable=True),
    Column("worker_id", String, nullable=True),
    Column("attempt", Integer, nullable=False),
    Column("created_position", BigInteger, nullable=True),
    Column("enqueued_at", String(32), nullable=False),
    Column("completed_at", String(32), nullable=True),
    Column("last_error", Text, nullable=True),
)

# Operational state, not audited: one row per worker process (migration 0002).
worker_heartbeats = Table(
    "worker_heartbeats",
    metadata,
    Column("worker_id", String, primary_key=True),
    Column("role", String, nullable=False),
    Column("host", String, nullable=False),
    Column("pid", Integer, nullable=False),
    Column("started_at", String(32), nullable=False),
    Column("last_seen_at", String(32), nullable=False),
    Column("commands_done", BigInteger, nullable=False),
    Column("current_command_id", String, nullable=True),
)
