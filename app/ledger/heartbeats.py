"""Worker liveness: one heartbeat row per worker process, and the queue figures beside it.

A worker upserts its row every few seconds (who it is, where it runs, what it is doing); readiness
asks "is there a live worker for each role?" and the metrics report heartbeat ages. The rows are
operational state, not audit record: they are overwritten in place, a cleanly stopped worker
deletes its own, and rows of workers not seen for a day are pruned when a worker starts.

`queue_figures` reads the commands table the same way an operator would look at it: how much work
waits per role, how long the oldest has waited, how much is held, how often work was re-delivered.
Every function runs inside the caller's transaction.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime

from sqlalchemy import Connection, and_, case, delete, func, insert, or_, select, update

from app.ledger.canonical import parse_utc_iso, utc_iso
from app.ledger.queue import CLAIMED, PENDING
from app.ledger.tables import commands, worker_heartbeats

STALE_AFTER_S = 86_400.0


@dataclass(frozen=True)
class WorkerHeartbeat:
    """A worker process as it last reported itself."""

    worker_id: str
    role: str
    host: str
    pid: int
    started_at: datetime
    last_seen_at: datetime
    commands_done: int
    current_command_id: str | None


@dataclass(frozen=True)
class QueueFigures:
    """One role's queue: waiting (claimable) and held commands, oldest wait, re-deliveries.

    `redeliveries` sums `attempt - 1` over the role's commands: every claim after a command's
    first is one re-delivery, which happens when a lease expired (the worker died or stalled) or,
    rarely, when a worker gave the attempt back with `Ledger.fail`.
    """

    role: str
    depth: int
    in_flight: int
    oldest_enqueued_at: datetime | None
    redeliveries: int


def record(
    conn: Connection,
    *,
    worker_id: str,
    role: str,
    host: str,
    pid: int,
    started_at: datetime,
    now: datetime,
    commands_done: int,
    current_command_id: str | None,
) -> WorkerHeartbeat:
    """Insert or refresh a worker's row; return it as stored."""
    values = {
        "role": role,
        "host": host,
        "pid": pid,
        "started_at": utc_iso(started_at),
        "last_seen_at": utc_iso(now),
        "commands_done": commands_done,
        "current_command_id": current_command_id,
    }
    # Only the worker itself writes its row, so update-then-insert cannot race with another
    # writer of the same key; it is the one form of upsert both back-ends share.
    result = conn.execute(
        update(worker_heartbeats).where(worker_heartbeats.c.worker_id == worker_id).values(values)
    )
    if result.rowcount == 0:
        conn.execute(insert(worker_heartbeats).values(worker_id=worker_id, **values))
    return WorkerHeartbeat(worker_id, role, host, pid, parse_utc_iso(utc_iso(started_at)),
                           parse_utc_iso(utc_iso(now)), commands_done, current_command_id)


def forget(conn: Connection, worker_id: str) -> None:
    """Delete a worker's row (it stopped cleanly)."""
    conn.execute(delete(worker_heartbeats).where(worker_heartbeats.c.worker_id == worker_id))


def prune(conn: Connection, seen_before: datetime) -> int:
    """Delete rows of workers last seen before `seen_before`; return how many."""
    result = conn.execute(
        delete(worker_heartbeats).where(worker_heartbeats.c.last_seen_at < utc_iso(seen_before))
    )
    return int(result.rowcount)


def read(conn: Connection) -> list[WorkerHeartbeat]:
    """Every worker row, by role then worker id."""
    query = select(worker_heartbeats).order_by(worker_heartbeats.c.role,
                                               worker_heartbeats.c.worker_id)
    return [
        WorkerHeartbeat(
            worker_id=row.worker_id,
            role=row.role,
            host=row.host,
            pid=int(row.pid),
            started_at=parse_utc_iso(row.started_at),
            last_seen_at=parse_utc_iso(row.last_seen_at),
            commands_done=int(row.commands_done),
            current_command_id=row.current_command_id,
        )
        for row in conn.execute(query)
    ]


def queue_figures(conn: Connection, now: datetime) -> list[QueueFigures]:
    """Per-role queue figures at `now`, for every role with unfinished or re-delivered work."""
    stamp = utc_iso(now)
    expired = and_(commands.c.status == CLAIMED, commands.c.lease_expires_at < stamp)
    waiting = or_(commands.c.status == PENDING, expired)
    held = and_(commands.c.status == CLAIMED, commands.c.lease_expires_at >= stamp)
    open_rows = conn.execute(
        select(
            commands.c.role,
            func.sum(case((waiting, 1), else_=0)).label("depth"),
            func.sum(case((held, 1), else_=0)).label("in_flight"),
            func.min(commands.c.enqueued_at).label("oldest"),
        )
        .where(commands.c.status.in_((PENDING, CLAIMED)))
        .group_by(commands.c.role)
    ).all()
    redelivered = {
        str(row.role): int(row.redeliveries or 0)
        for row in conn.execute(
            select(commands.c.role, func.sum(commands.c.attempt - 1).label("redeliveries"))
            .where(commands.c.attempt > 1)
            .group_by(commands.c.role)
        )
    }
    figures = {
        str(row.role): QueueFigures(
            role=str(row.role),
            depth=int(row.depth or 0),
            in_flight=int(row.in_flight or 0),
            oldest_enqueued_at=parse_utc_iso(row.oldest) if row.oldest else None,
            redeliveries=redelivered.get(str(row.role), 0),
        )
        for row in open_rows
    }
    for role, count in redelivered.items():
        if role not in figures:
            figures[role] = QueueFigures(role, 0, 0, None, count)
    return [figures[r] for r in sorted(figures)]
