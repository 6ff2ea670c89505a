"""The ledger: an append-only, hash-chained event store with a transactional command outbox.

`append` writes events, enqueues the commands they cause and completes the command whose outcome
they record, all in one transaction; workers `claim` commands under a lease. The same code runs on
SQLite (embedded default) and PostgreSQL.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from typing import Any

from alembic.script import ScriptDirectory
from sqlalchemy import (
    Connection,
    Engine,
    Row,
    create_engine,
    func,
    insert,
    inspect,
    select,
    text,
)
from sqlalchemy.exc import IntegrityError
from sqlalchemy.pool import NullPool

from app.ledger import heartbeats, queue
from app.ledger.blobs import BlobStore
from app.ledger.canonical import GENESIS_HASH, canonical_json, event_hash, parse_utc_iso, utc_iso
from app.ledger.engine import (
    create_ledger_engine,
    is_postgres,
    read_transaction,
    write_transaction,
)
from app.ledger.errors import (
    ConcurrencyConflict,
    DuplicateCommand,
    LeaseLost,
    LedgerError,
    UnknownCommand,
)
from app.ledger.heartbeats import QueueFigures, WorkerHeartbeat
from app.ledger.lease import LeaseKeeper
from app.ledger.migrate import alembic_config, upgrade
from app.ledger.records import (
    AppendResult,
    ClaimedCommand,
    NewCommand,
    NewEvent,
    Problem,
    RecordedEvent,
    VerificationReport,
)
from app.ledger.tables import events
from app.ledger.verify import ChainWalker, check_blobs, report
from app.ledger.wakeup import NotifyWaiter, PollingWaiter, channel_for

__all__ = [
    "AppendResult",
    "ClaimedCommand",
    "ConcurrencyConflict",
    "DuplicateCommand",
    "LeaseKeeper",
    "LeaseLost",
    "Ledger",
    "LedgerError",
    "MigrationStatus",
    "NewCommand",
    "NewEvent",
    "Problem",
    "QueueFigures",
    "RecordedEvent",
    "UnknownCommand",
    "VerificationReport",
    "WorkerHeartbeat",
]

Clock = Callable[[], datetime]
_VERIFY_PAGE = 1000


def _utc_now() -> datetime:
    return datetime.now(UTC)


@dataclass(frozen=True)
class _PreparedEvent:
    event: NewEvent
    payload_json: str


@dataclass(frozen=True)
class MigrationStatus:
    """The database's Alembic revision(s) against the heads this code ships."""

    current: tuple[str, ...]
    heads: tuple[str, ...]

    @property
    def is_current(self) -> bool:
        """True when the schema is exactly what this code expects."""
        return set(self.current) == set(self.heads)


class _VersionRace(Exception):
    """A unique-key conflict on events that slipped past the version check."""


class Ledger:
    """Event store and command queue on one SQLite or PostgreSQL database."""

    def __init__(self, url: str, *, create_schema: bool = True, clock: Clock | None = None) -> None:
        self.url = url
        self.engine = create_ledger_engine(url)
        self._clock: Clock = clock or _utc_now
        self._postgres = is_postgres(self.engine)
        self._waiter: NotifyWaiter | PollingWaiter
        self._probe: Engine | None = None
        self._script_heads: tuple[str, ...] | None = None
        if self._postgres:
            conninfo = self.engine.url.set(drivername="postgresql").render_as_string(
                hide_password=False
            )
            self._waiter = NotifyWaiter(conninfo)
        else:
            self._waiter = PollingWaiter()
        try:
            if create_schema:
                upgrade(self.engine)
        except BaseException:
            self.dispose()
            raise

    def __repr__(self) -> str:
        return f"Ledger({self.engine.url.render_as_string(hide_password=True)!r})"

    def _now(self) -> datetime:
        # Round-trip through the stored form so returned values equal what is read back later.
        return parse_utc_iso(utc_iso(self._clock()))

    # --- events ---------------------------------------------------------------------------

    def append(
        self,
        stream_id: str,
        expected_version: int,
        events: Sequence[NewEvent],
        *,
        commands: Sequence[NewCommand] = (),
        complete: tuple[str, str] | None = None,
    ) -> AppendResult:
        """Append events, enqueue `commands` and complete `complete` in one transaction."""
        _check_name("stream_id", stream_id)
        if expected_version < 0:
            raise ValueError("expected_version must be >= 0")
        prepared = [_prepare_event(e) for e in events]
        keys = [e.idempotency_key for e in events if e.idempotency_key is not None]
        if len(set(keys)) != len(keys):
            raise ValueError("idempotency keys repeat within one append")
        new_commands = queue.prepare(commands)
        try:
            with write_transaction(self.engine, lock_events=True) as conn:
                return self._append_in(
                    conn, stream_id, expected_version, prepared, keys, new_commands, complete
                )
        except _VersionRace:
            actual = self.stream_version(stream_id)
            raise ConcurrencyConflict(stream_id, expected_version, actual) from None

    def _append_in(
        self,
        conn: Connection,
        stream_id: str,
        expected_version: int,
        prepared: list[_PreparedEvent],
        keys: list[str],
        new_commands: list[queue.PreparedCommand],
        complete: tuple[str, str] | None,
    ) -> AppendResult:
        now = self._now()
        held = None
        if complete is not None:
            held = queue.held_status(conn, *complete, lock=self._postgres)
        if keys:
            earlier = self._events_with_keys(conn, stream_id, keys)
            if earlier:
                # A retry of an append that did commit: answer with what is stored, and finish
                # the completion the first attempt may not have reported back.
                if complete is not None and held == queue.CLAIMED:
                    queue.mark_done(conn, complete[0], now)
                return AppendResult(tuple(earlier), already_appended=True)
        if complete is not None and held == queue.DONE:
            raise LeaseLost(complete[0], "it is already done")
        actual = _stream_version(conn, stream_id)
        if actual != expected_version:
            raise ConcurrencyConflict(stream_id, expected_version, actual)
        recorded = self._insert_events(conn, stream_id, actual, prepared, now)
        created_position = recorded[-1].position if recorded else None
        roles = queue.enqueue(conn, new_commands, created_position, now)
        if complete is not None:
            queue.mark_done(conn, complete[0], now)
        if self._postgres:
            for role in sorted(roles):
                conn.execute(text("SELECT pg_notify(:channel, '')"), {"channel": channel_for(role)})
        return AppendResult(tuple(recorded), already_appended=False)

    def _insert_events(
        self,
        conn: Connection,
        stream_id: str,
        version: int,
        prepared: list[_PreparedEvent],
        now: datetime,
    ) -> list[RecordedEvent]:
        if not prepared:
            return []
        head = conn.execute(
            select(events.c.position, events.c.hash).order_by(events.c.position.desc()).limit(1)
        ).first()
        position, prev_hash = (int(head.position), str(head.hash)) if head else (0, GENESIS_HASH)
        recorded = []
        for item in prepared:
            position += 1
            version += 1
            fields: dict[str, Any] = {
                "position": position,
                "stream_id": stream_id,
                "version": version,
                "type": item.event.type,
                "schema_version": item.event.schema_version,
                "payload": json.loads(item.payload_json),
                "recorded_at": now,
                "idempotency_key": item.event.idempotency_key,
                "prev_hash": prev_hash,
            }
            prev_hash = event_hash(**fields)
            recorded.append(RecordedEvent(**fields, hash=prev_hash))
        rows = [
            {**vars(r), "payload": p.payload_json, "recorded_at": utc_iso(r.recorded_at)}
            for r, p in zip(recorded, prepared, strict=True)
        ]
        try:
            conn.execute(insert(events), rows)
        except IntegrityError as exc:
            raise _VersionRace() from exc
        return recorded

    @staticmethod
    def _events_with_keys(conn: Connection, stream_id: str, keys: list[str]) -> list[RecordedEvent]:
        query = (
            select(events)
            .where(events.c.stream_id == stream_id, events.c.idempotency_key.in_(keys))
            .order_by(events.c.position)
        )
        return [_to_event(row) for row in conn.execute(query)]

    def read_stream(self, stream_id: str, after_version: int = 0) -> list[RecordedEvent]:
        """Events of one stream with version > `after_version`, in version order."""
        query = (
            select(events)
            .where(events.c.stream_id == stream_id, events.c.version > after_version)
            .order_by(events.c.version)
        )
        with read_transaction(self.engine) as conn:
            return [_to_event(row) for row in conn.execute(query)]

    def stream_version(self, stream_id: str) -> int:
        """The stream's current version; 0 if it has no events."""
        with read_transaction(self.engine) as conn:
            return _stream_version(conn, stream_id)

    def read_all(self, after_position: int = 0, limit: int = 1000) -> list[RecordedEvent]:
        """Up to `limit` events with position > `after_position`, in position order, gap-free."""
        query = (
            select(events)
            .where(events.c.position > after_position)
            .order_by(events.c.position)
            .limit(limit)
        )
        with read_transaction(self.engine) as conn:
            return [_to_event(row) for row in conn.execute(query)]

    def list_streams(self, prefix: str = "") -> list[str]:
        """Stream ids starting with `prefix` (case-sensitive), in order of their first event."""
        first = func.min(events.c.position)
        query = select(events.c.stream_id).group_by(events.c.stream_id).order_by(first)
        if prefix:
            # substr, not LIKE: SQLite's LIKE ignores case and both treat % and _ as wildcards.
            query = query.where(func.substr(events.c.stream_id, 1, len(prefix)) == prefix)
        with read_transaction(self.engine) as conn:
            return [str(s) for s in conn.execute(query).scalars()]

    # --- commands -------------------------------------------------------------------------

    def claim(self, role: str, worker_id: str, lease_seconds: float) -> ClaimedCommand | None:
        """Lease the oldest pending or lease-expired command of `role`; None if there is none.

        Keep the lease with `LeaseKeeper`, which heartbeats every third of `lease_seconds`.
        """
        queue.check_role(role)
        if lease_seconds <= 0:
            raise ValueError("lease_seconds must be positive")
        with write_transaction(self.engine) as conn:
            return queue.claim(
                conn, role, worker_id, lease_seconds, self._now(), skip_locked=self._postgres
            )

    def heartbeat(self, command_id: str, lease_token: str, lease_seconds: float) -> datetime:
        """Extend a held lease by `lease_seconds` from now; return the new expiry."""
        with write_transaction(self.engine) as conn:
            return queue.heartbeat(conn, command_id, lease_token, lease_seconds, self._now())

    def fail(self, command_id: str, lease_token: str, error: str) -> None:
        """Give up this attempt: claimable again at once; the attempt counter keeps counting."""
        with write_transaction(self.engine) as conn:
            role = queue.fail(conn, command_id, lease_token, error)
            if self._postgres:
                conn.execute(text("SELECT pg_notify(:channel, '')"), {"channel": channel_for(role)})

    def command_status(self, command_id: str) -> str:
        """ "pending", "claimed" or "done"; raise UnknownCommand for an unknown id."""
        with read_transaction(self.engine) as conn:
            return queue.status(conn, command_id)

    def pending_commands(self, stream_id: str | None = None) -> list[NewCommand]:
        """Commands not done yet (pending or claimed), in enqueue order."""
        with read_transaction(self.engine) as conn:
            return queue.not_done(conn, stream_id)

    def has_claimable(self, role: str) -> bool:
        """True when `role` has a command it could claim right now."""
        with read_transaction(self.engine) as conn:
            return queue.has_claimable(conn, role, self._now())

    def wait_for_commands(self, role: str, timeout_s: float) -> None:
        """Block until work for `role` may be there, or `timeout_s` passes."""
        queue.check_role(role)
        self._waiter.wait(role, timeout_s, lambda: self.has_claimable(role))

    # --- operations: worker heartbeats, queue figures, schema state -----------------------

    def now(self) -> datetime:
        """The ledger's clock, as its timestamps store it (ages are measured against this)."""
        return self._now()

    def record_heartbeat(self, *, worker_id: str, role: str, host: str, pid: int,
                         started_at: datetime, commands_done: int,
                         current_command_id: str | None) -> WorkerHeartbeat:
        """Insert or refresh a worker's heartbeat row, stamped with the ledger's clock."""
        _check_name("worker_id", worker_id)
        queue.check_role(role)
        with write_transaction(self.engine) as conn:
            return heartbeats.record(conn, worker_id=worker_id, role=role, host=host, pid=pid,
                                     started_at=started_at, now=self._now(),
                                     commands_done=commands_done,
                                     current_command_id=current_command_id)

    def forget_worker(self, worker_id: str) -> None:
        """Remove a cleanly stopped worker's heartbeat row."""
        with write_transaction(self.engine) as conn:
            heartbeats.forget(conn, worker_id)

    def prune_heartbeats(self, older_than_s: float = heartbeats.STALE_AFTER_S) -> int:
        """Remove rows of workers not seen for `older_than_s`; return how many."""
        with write_transaction(self.engine) as conn:
            return heartbeats.prune(conn, self._now() - timedelta(seconds=older_than_s))

    def heartbeats(self) -> list[WorkerHeartbeat]:
        """Every worker's last heartbeat, by role then worker id."""
        with read_transaction(self.engine) as conn:
            return heartbeats.read(conn)

    def queue_figures(self) -> list[QueueFigures]:
        """Per-role depth, held commands, oldest wait and re-deliveries, as of now."""
        with read_transaction(self.engine) as conn:
            return heartbeats.queue_figures(conn, self._now())

    def migration_status(self, timeout_s: float = 2.0) -> MigrationStatus:
        """The database's revision vs the code's heads, asked within about `timeout_s`.

        On PostgreSQL it opens a fresh connection with a connect and statement timeout, so it
        proves the server still accepts connections; the driver's error, wrapped by SQLAlchemy,
        is raised when the database cannot be reached in time.
        """
        if self._script_heads is None:
            script = ScriptDirectory.from_config(alembic_config())
            self._script_heads = tuple(sorted(script.get_heads()))
        if self._postgres:
            if self._probe is None:
                wait = max(2, int(timeout_s + 0.999))  # libpq's minimum, in whole seconds
                self._probe = create_engine(self.engine.url, poolclass=NullPool,
                                            connect_args={"connect_timeout": wait})
            with self._probe.connect() as conn, conn.begin():
                conn.execute(text("SELECT set_config('statement_timeout', :ms, true)"),
                             {"ms": str(int(timeout_s * 1000))})
                current = _schema_revisions(conn)
        else:
            with read_transaction(self.engine) as conn:
                current = _schema_revisions(conn)
        return MigrationStatus(tuple(sorted(current)), self._script_heads)

    # --- audit and lifecycle --------------------------------------------------------------

    def verify(self, blobs: BlobStore | None = None) -> VerificationReport:
        """Re-check positions, the hash chain, stream versions and (given a store) every blob."""
        walker = ChainWalker()
        with read_transaction(self.engine, snapshot=True) as conn:
            while True:
                page = conn.execute(
                    select(events)
                    .where(events.c.position > walker.head_position)
                    .order_by(events.c.position)
                    .limit(_VERIFY_PAGE)
                ).all()
                for row in page:
                    walker.check(row._mapping)
                if len(page) < _VERIFY_PAGE:
                    break
        blob_checks = check_blobs(blobs, walker.blob_refs) if blobs is not None else (0, [])
        return report(walker, blob_checks)

    def dispose(self) -> None:
        """Close the LISTEN connection and every pooled connection."""
        self._waiter.close()
        if self._probe is not None:
            self._probe.dispose()
        self.engine.dispose()


def _check_name(what: str, value: str) -> None:
    if not isinstance(value, str) or not value or "\x00" in value:
        raise ValueError(f"{what} must be a non-empty string without NUL, got {value!r}")


def _prepare_event(event: NewEvent) -> _PreparedEvent:
    _check_name("event type", event.type)
    if event.idempotency_key is not None:
        _check_name("idempotency_key", event.idempotency_key)
    if not isinstance(event.schema_version, int) or event.schema_version < 1:
        raise ValueError(f"schema_version must be a positive int, got {event.schema_version!r}")
    if not isinstance(event.payload, dict):
        raise ValueError(f"payload of {event.type} must be a dict")
    return _PreparedEvent(event, canonical_json(event.payload))


def _schema_revisions(conn: Connection) -> tuple[str, ...]:
    # Alembic's own table, read directly: MigrationContext would log two INFO lines per probe.
    if not inspect(conn).has_table("alembic_version"):
        return ()
    return tuple(str(v) for v in conn.execute(text("SELECT version_num FROM alembic_version"))
                 .scalars())


def _stream_version(conn: Connection, stream_id: str) -> int:
    query = select(func.coalesce(func.max(events.c.version), 0)).where(
        events.c.stream_id == stream_id
    )
    return int(conn.execute(query).scalar_one())


def _to_event(row: Row[Any]) -> RecordedEvent:
    return RecordedEvent(
        position=int(row.position),
        stream_id=row.stream_id,
        version=int(row.version),
        type=row.type,
        schema_version=int(row.schema_version),
        payload=json.loads(row.payload),
        recorded_at=parse_utc_iso(row.recorded_at),
        idempotency_key=row.idempotency_key,
        prev_hash=row.prev_hash,
        hash=row.hash,
    )
