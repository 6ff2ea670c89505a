"""PostgreSQL wake-ups: NOTIFY wakes a waiting worker at once; a dead LISTEN falls back to polls."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator

import pytest
from sqlalchemy import Engine, text

from app.ledger import Ledger, NewCommand, NewEvent
from app.ledger.wakeup import LISTENER_APPLICATION_NAME

pytestmark = pytest.mark.postgres


@pytest.fixture
def pg_ledger(pg_database_url: str) -> Iterator[Ledger]:
    ledger = Ledger(pg_database_url)
    ledger.append("ep-1", 0, [NewEvent("WorkOrderAccepted", {})])
    yield ledger
    ledger.dispose()


def enqueue_later(
    ledger: Ledger, delay_s: float, command_id: str
) -> tuple[threading.Thread, list[float]]:
    committed: list[float] = []

    def run() -> None:
        time.sleep(delay_s)
        look = NewCommand(command_id, "ep-1", "robot", "Look", {})
        ledger.append("ep-1", ledger.stream_version("ep-1"), [NewEvent("X", {})], commands=[look])
        committed.append(time.monotonic())

    thread = threading.Thread(target=run)
    thread.start()
    return thread, committed


def listeners(admin: Engine, database: str) -> list[int]:
    with admin.connect() as conn:
        rows = conn.execute(
            text(
                "SELECT pid FROM pg_stat_activity WHERE application_name = :app AND datname = :db"
            ),
            {"app": LISTENER_APPLICATION_NAME, "db": database},
        )
        return [int(pid) for pid in rows.scalars()]


def test_a_notify_wakes_the_waiter_long_before_the_next_poll(pg_ledger: Ledger) -> None:
    pg_ledger._waiter.poll_seconds = 60.0           # type: ignore[attr-defined]
    thread, committed = enqueue_later(pg_ledger, 0.3, "look-1")
    try:
        pg_ledger.wait_for_commands("robot", timeout_s=120)
        woke = time.monotonic()
    finally:
        thread.join()

    # the first poll would come 60 s after the wait began: only the NOTIFY wakes it before,
    # however loaded the host
    assert woke - committed[0] < 30.0


def test_a_notify_for_another_role_does_not_wake_the_waiter(pg_ledger: Ledger) -> None:
    profiler = NewCommand("scan-1", "ep-1", "profiler", "Scan", {})
    timer = threading.Timer(
        0.1, lambda: pg_ledger.append("ep-1", 1, [NewEvent("X", {})], commands=[profiler])
    )
    begin = time.monotonic()
    timer.start()
    try:
        pg_ledger.wait_for_commands("robot", timeout_s=0.6)
    finally:
        timer.join()

    assert time.monotonic() - begin >= 0.55


def test_a_killed_listen_connection_falls_back_to_polling_and_reconnects(
    pg_ledger: Ledger, pg_admin: Engine
) -> None:
    database = pg_ledger.engine.url.database
    assert database is not None
    pg_ledger.wait_for_commands("robot", timeout_s=0.05)
    [pid] = listeners(pg_admin, database)
    with pg_admin.connect() as conn:
        conn.execute(text("SELECT pg_terminate_backend(:pid)"), {"pid": pid})

    thread, _ = enqueue_later(pg_ledger, 0.2, "look-1")
    begin = time.monotonic()
    try:
        pg_ledger.wait_for_commands("robot", timeout_s=120)
    finally:
        thread.join()
    assert time.monotonic() - begin < 60.0          # a poll found it, not the timeout
    claimed = pg_ledger.claim("robot", "w1", 30)
    assert claimed is not None and claimed.command_id == "look-1"

    pg_ledger.wait_for_commands("robot", timeout_s=1.5)
    assert [p for p in listeners(pg_admin, database) if p != pid]
    thread, committed = enqueue_later(pg_ledger, 0.3, "look-2")
    try:
        pg_ledger.wait_for_commands("robot", timeout_s=10)
        woke = time.monotonic()
    finally:
        thread.join()
    assert woke - committed[0] < 0.3
