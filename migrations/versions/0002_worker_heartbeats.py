"""Worker heartbeats: one row per running worker process, refreshed every few seconds.

Readiness (`/readyz`) and the `frame_worker_*` metrics read it; it is operational state, not part
of the audited record, so it lives beside the events instead of in them (a heartbeat every five
seconds per worker would otherwise drown the hash chain).

Revision ID: 0002_worker_heartbeats
Revises: 0001_ledger
Create Date: 2026-12-13
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002_worker_heartbeats"
down_revision = "0001_ledger"
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "worker_heartbeats",
        sa.Column("worker_id", sa.String, primary_key=True),
        sa.Column("role", sa.String, nullable=False),
        sa.Column("host", sa.String, nullable=False),
        sa.Column("pid", sa.Integer, nullable=False),
        sa.Column("started_at", sa.String(32), nullable=False),
        sa.Column("last_seen_at", sa.String(32), nullable=False),
        sa.Column("commands_done", sa.BigInteger, nullable=False, server_default="0"),
        sa.Column("current_command_id", sa.String, nullable=True),
        sa.CheckConstraint("commands_done >= 0", name="ck_worker_heartbeats_commands_done"),
    )
    op.create_index("ix_worker_heartbeats_role", "worker_heartbeats", ["role", "last_seen_at"])


def downgrade() -> None:
    op.drop_index("ix_worker_heartbeats_role", table_name="worker_heartbeats")
    op.drop_table("worker_heartbeats")
