"""Ledger: the append-only events table and the commands queue.

Revision ID: 0001_ledger
Revises:
Create Date: 2024-06-01
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0001_ledger"
down_revision = None
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "events",
        sa.Column("position", sa.BigInteger, primary_key=True, autoincrement=False),
        sa.Column("stream_id", sa.String, nullable=False),
        sa.Column("version", sa.Integer, nullable=False),
        sa.Column("type", sa.String, nullable=False),
        sa.Column("schema_version", sa.Integer, nullable=False),
        sa.Column("payload", sa.Text, nullable=False),
        sa.Column("recorded_at", sa.String(32), nullable=False),
        sa.Column("idempotency_key", sa.String, nullable=True),
        sa.Column("prev_hash", sa.String(64), nullable=False),
        sa.Column("hash", sa.String(64), nullable=False),
        sa.CheckConstraint("position >= 1", name="ck_events_position_positive"),
        sa.CheckConstraint("version >= 1", name="ck_events_version_positive"),
        # A concurrent write to the same stream version is a key conflict, never a lost event.
        sa.UniqueConstraint("stream_id", "version", name="uq_events_stream_version"),
        # Durable duplicate detection; NULL keys are distinct on both back-ends.
        sa.UniqueConstraint(
            "stream_id", "idempotency_key", name="uq_events_stream_idempotency_key"
        ),
    )
    op.create_index("ix_events_stream_id", "events", ["stream_id"])

    op.create_table(
        "commands",
        sa.Column("command_id", sa.String, primary_key=True),
        sa.Column("seq", sa.BigInteger, nullable=False),
        sa.Column("stream_id", sa.String, nullable=False),
        sa.Column("role", sa.String, nullable=False),
        sa.Column("type", sa.String, nullable=False),
        sa.Column("payload", sa.Text, nullable=False),
        sa.Column("status", sa.String(16), nullable=False),
        sa.Column("lease_token", sa.String, nullable=True),
        sa.Column("lease_expires_at", sa.String(32), nullable=True),
        sa.Column("worker_id", sa.String, nullable=True),
        sa.Column("attempt", sa.Integer, nullable=False, server_default="0"),
        sa.Column("created_position", sa.BigInteger, nullable=True),
        sa.Column("enqueued_at", sa.String(32), nullable=False),
        sa.Column("completed_at", sa.String(32), nullable=True),
        sa.Column("last_error", sa.Text, nullable=True),
        sa.CheckConstraint(
            "status IN ('pending', 'claimed', 'done')", name="ck_commands_status"
        ),
        sa.UniqueConstraint("seq", name="uq_commands_seq"),
    )
    op.create_index("ix_commands_role_status", "commands", ["role", "status", "seq"])
    op.create_index("ix_commands_stream_id", "commands", ["stream_id"])


def downgrade() -> None:
    op.drop_index("ix_commands_stream_id", table_name="commands")
    op.drop_index("ix_commands_role_status", table_name="commands")
    op.drop_table("commands")
    op.drop_index("ix_events_stream_id", table_name="events")
    op.drop_table("events")
