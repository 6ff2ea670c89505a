"""The commands table as a leased work queue; every function runs inside the caller's transaction.

A command is `pending` (claimable), `claimed` (held by a lease token until `lease_expires_at`)
or `done`. A claimed command whose lease expired is claimable again: that re-delivery gives it a
new token and bumps `attempt`, so the old holder's completion is rejected with LeaseLost.
"""

from __future__ import annotations

import json
import re
import uuid
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from datetime import datetime, timedelta

from sqlalchemy import ColumnElement, Connection, and_, func, insert, or_, select, update

from app.ledger.canonical import canonical_json, parse_utc_iso, utc_iso
from app.ledger.errors import DuplicateCommand, LeaseLost, UnknownCommand
from app.ledger.records import ClaimedCommand, NewCommand
from app.ledger.tables import commands

PENDING, CLAIMED, DONE = "pending", "claimed", "done"

# Roles become PostgreSQL channel names (frame_cmd_<role>), which must stay short identifiers.
_ROLE = re.compile(r"[a-z][a-z0-9_]{0,39}")


@dataclass(frozen=True)
class PreparedCommand:
    """A command validated and serialized before its transaction opens."""

    command: NewCommand
    payload_json: str


def check_role(role: str) -> None:
    """Reject a role that cannot name a notification channel."""
    if not isinstance(role, str) or not _ROLE.fullmatch(role):
        raise ValueError(f"role {role!r} must match {_ROLE.pattern}")


def prepare(new_commands: Sequence[NewCommand]) -> list[PreparedCommand]:
    """Validate commands and serialize their payloads."""
    seen: set[str] = set()
    prepared = []
    for cmd in new_commands:
        if not cmd.command_id or cmd.command_id in seen:
            raise ValueError(f"command id {cmd.command_id!r} is empty or repeated in one append")
        seen.add(cmd.command_id)
        check_role(cmd.role)
        prepared.append(PreparedCommand(cmd, canonical_json(cmd.payload)))
    return prepared


def enqueue(
    conn: Connection,
    prepared: Sequence[PreparedCommand],
    created_position: int | None,
    now: datetime,
) -> set[str]:
    """Insert commands as pending; return the roles that got new work."""
    if not prepared:
        return set()
    ids = [p.command.command_id for p in prepared]
    existing = {
        row.command_id: row
        for row in conn.execute(select(commands).where(commands.c.command_id.in_(ids)))
    }
    next_seq = conn.execute(select(func.coalesce(func.max(commands.c.seq), 0))).scalar_one() + 1
    rows: list[dict[str, object]] = []
    for p in prepared:
        cmd = p.command
        old = existing.get(cmd.command_id)
        if old is not None:
            same = (old.stream_id, old.role, old.type, old.payload) == (
                cmd.stream_id,
                cmd.role,
                cmd.type,
                p.payload_json,
            )
            if not same:
                raise DuplicateCommand(cmd.command_id)
            continue
        rows.append(
            {
                "command_id": cmd.command_id,
                "seq": next_seq + len(rows),
                "stream_id": cmd.stream_id,
                "role": cmd.role,
                "type": cmd.type,
                "payload": p.payload_json,
                "status": PENDING,
                "attempt": 0,
                "created_position": created_position,
                "enqueued_at": utc_iso(now),
            }
        )
    if rows:
        conn.execute(insert(commands), rows)
    return {str(row["role"]) for row in rows}


def held_status(conn: Connection, command_id: str, lease_token: str, *, lock: bool) -> str:
    """Return the status of a command this token holds (claimed or done); else raise."""
    query = select(commands.c.status, commands.c.lease_token).where(
        commands.c.command_id == command_id
    )
    if lock:
        query = query.with_for_update()
    row = conn.execute(query).one_or_none()
    if row is None:
        raise UnknownCommand(command_id)
    if row.lease_token != lease_token:
        raise LeaseLost(command_id, _LOST_REASON.get(str(row.status), str(row.status)))
    return str(row.status)


def mark_done(conn: Connection, command_id: str, now: datetime) -> None:
    """Mark a held command done."""
    conn.execute(
        update(commands)
        .where(commands.c.command_id == command_id)
        .values(status=DONE, completed_at=utc_iso(now))
    )


def claim(
    conn: Connection,
    role: str,
    worker_id: str,
    lease_seconds: float,
    now: datetime,
    *,
    skip_locked: bool,
) -> ClaimedCommand | None:
    """Lease the oldest claimable command of `role` to `worker_id`."""
    query = (
        select(commands)
        .where(commands.c.role == role, _claimable(now))
        .order_by(commands.c.seq)
        .limit(1)
    )
    if skip_locked:
        query = query.with_for_update(skip_locked=True)
    row = conn.execute(query).one_or_none()
    if row is None:
        return None
    token = uuid.uuid4().hex
    expires = now + timedelta(seconds=lease_seconds)
    attempt = int(row.attempt) + 1
    conn.execute(
        update(commands)
        .where(commands.c.command_id == row.command_id)
        .values(
            status=CLAIMED,
            lease_token=token,
            lease_expires_at=utc_iso(expires),
            worker_id=worker_id,
            attempt=attempt,
        )
    )
    return ClaimedCommand(
        command_id=row.command_id,
        stream_id=row.stream_id,
        role=row.role,
        type=row.type,
        payload=json.loads(row.payload),
        lease_token=token,
        lease_expires_at=parse_utc_iso(utc_iso(expires)),
        attempt=attempt,
    )


def has_claimable(conn: Connection, role: str, now: datetime) -> bool:
    """True when `role` has a command it could claim now."""
    query = select(commands.c.command_id).where(commands.c.role == role, _claimable(now)).limit(1)
    return conn.execute(query).first() is not None


def _claimable(now: datetime) -> ColumnElement[bool]:
    return or_(
        commands.c.status == PENDING,
        and_(commands.c.status == CLAIMED, commands.c.lease_expires_at < utc_iso(now)),
    )


def heartbeat(
    conn: Connection, command_id: str, lease_token: str, lease_seconds: float, now: datetime
) -> datetime:
    """Extend the lease this token holds; return the new expiry."""
    expires = now + timedelta(seconds=lease_seconds)
    _update_held(conn, command_id, lease_token, {"lease_expires_at": utc_iso(expires)})
    return parse_utc_iso(utc_iso(expires))


def fail(conn: Connection, command_id: str, lease_token: str, error: str) -> str:
    """Release a held command back to pending; return its role."""
    values = {
        "status": PENDING,
        "lease_token": None,
        "lease_expires_at": None,
        "worker_id": None,
        "last_error": error,
    }
    _update_held(conn, command_id, lease_token, values)
    role = conn.execute(
        select(commands.c.role).where(commands.c.command_id == command_id)
    ).scalar_one()
    return str(role)


def _update_held(
    conn: Connection, command_id: str, lease_token: str, values: Mapping[str, object]
) -> None:
    # One conditional UPDATE, so the check and the write cannot be split by a concurrent claim.
    result = conn.execute(
        update(commands)
        .where(
            commands.c.command_id == command_id,
            commands.c.lease_token == lease_token,
            commands.c.status == CLAIMED,
        )
        .values(**values)
    )
    if result.rowcount == 1:
        return
    status = conn.execute(
        select(commands.c.status).where(commands.c.command_id == command_id)
    ).scalar_one_or_none()
    if status is None:
        raise UnknownCommand(command_id)
    raise LeaseLost(command_id, _LOST_REASON.get(str(status), str(status)))


_LOST_REASON = {
    PENDING: "it was released by fail() and awaits a new claim",
    CLAIMED: "another worker reclaimed it after the lease expired",
    DONE: "it is already done",
}


def status(conn: Connection, command_id: str) -> str:
    """Return pending, claimed or done."""
    value = conn.execute(
        select(commands.c.status).where(commands.c.command_id == command_id)
    ).scalar_one_or_none()
    if value is None:
        raise UnknownCommand(command_id)
    return str(value)


def not_done(conn: Connection, stream_id: str | None) -> list[NewCommand]:
    """Commands not yet done, in enqueue order, optionally of one stream."""
    query = select(commands).where(commands.c.status != DONE).order_by(commands.c.seq)
    if stream_id is not None:
        query = query.where(commands.c.stream_id == stream_id)
    return [
        NewCommand(
            command_id=row.command_id,
            stream_id=row.stream_id,
            role=row.role,
            type=row.type,
            payload=json.loads(row.payload),
        )
        for row in conn.execute(query)
    ]
