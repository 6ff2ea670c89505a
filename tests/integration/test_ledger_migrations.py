"""The Alembic migration upgrades and downgrades on both back-ends, from code and from the CLI."""

from __future__ import annotations

import multiprocessing as mp
import os
import subprocess
import sys
from multiprocessing.synchronize import Barrier
from pathlib import Path

import pytest
from sqlalchemy import Engine, create_engine, inspect, text
from sqlalchemy.exc import IntegrityError, OperationalError, ProgrammingError

from app.ledger import Ledger, NewEvent
from app.ledger.engine import create_ledger_engine
from app.ledger.migrate import downgrade, repo_root, upgrade

LEDGER_TABLES = {"events", "commands", "worker_heartbeats"}
HEAD = "0002_worker_heartbeats"
EVENT = {
    "type": "T",
    "schema_version": 1,
    "payload": "{}",
    "recorded_at": "2030-01-01T00:00:00.000000+00:00",
    "prev_hash": "0" * 64,
    "hash": "0" * 64,
}


def tables(url: str) -> set[str]:
    engine = create_engine(url)
    try:
        return set(inspect(engine).get_table_names())
    finally:
        engine.dispose()


def revision(url: str) -> str | None:
    engine = create_engine(url)
    try:
        with engine.connect() as conn:
            return conn.execute(text("SELECT version_num FROM alembic_version")).scalar()
    finally:
        engine.dispose()


@pytest.fixture
def engine(ledger_url: str) -> Engine:
    created = create_ledger_engine(ledger_url)
    yield created  # type: ignore[misc]
    created.dispose()


def test_upgrade_creates_the_ledger_tables_and_downgrade_removes_them(
    engine: Engine, ledger_url: str
) -> None:
    assert not LEDGER_TABLES & tables(ledger_url)

    upgrade(engine)
    assert LEDGER_TABLES <= tables(ledger_url)
    assert revision(ledger_url) == HEAD

    downgrade(engine)
    assert not LEDGER_TABLES & tables(ledger_url)
    assert revision(ledger_url) is None

    upgrade(engine)
    ledger = Ledger(ledger_url)
    try:
        ledger.append("ep-1", 0, [NewEvent("WorkOrderAccepted", {})])
        assert ledger.verify().ok
    finally:
        ledger.dispose()


def test_0002_adds_and_removes_worker_heartbeats_and_keeps_the_ledger_rows(
    engine: Engine, ledger_url: str
) -> None:
    upgrade(engine, "0001_ledger")
    assert "worker_heartbeats" not in tables(ledger_url)
    ledger = Ledger(ledger_url, create_schema=False)
    try:
        ledger.append("ep-1", 0, [NewEvent("WorkOrderAccepted", {"n": 1})])
        with pytest.raises(OperationalError if "sqlite" in ledger_url else ProgrammingError):
            ledger.heartbeats()

        upgrade(engine)
        assert revision(ledger_url) == HEAD
        started = ledger.now()
        ledger.record_heartbeat(worker_id="robot@h:1", role="robot", host="h", pid=1,
                                started_at=started, commands_done=3, current_command_id="c-9")
        [beat] = ledger.heartbeats()
        assert (beat.role, beat.pid, beat.commands_done, beat.current_command_id) == (
            "robot", 1, 3, "c-9")
        assert beat.started_at == started and beat.last_seen_at >= started
        with engine.begin() as conn, pytest.raises(IntegrityError):
            conn.execute(text(
                "INSERT INTO worker_heartbeats (worker_id, role, host, pid, started_at, "
                "last_seen_at, commands_done) VALUES ('w', 'robot', 'h', 1, 's', 's', -1)"))

        downgrade(engine, "-1")
        assert revision(ledger_url) == "0001_ledger"
        assert "worker_heartbeats" not in tables(ledger_url)
        assert [e.payload for e in ledger.read_stream("ep-1")] == [{"n": 1}]
        assert ledger.verify().ok
    finally:
        ledger.dispose()


def test_the_schema_enforces_stream_versions_and_idempotency_keys(engine: Engine) -> None:
    upgrade(engine)

    def insert(position: int, version: int, key: str | None) -> None:
        with engine.begin() as conn:
            conn.execute(
                text(
                    "INSERT INTO events (position, stream_id, version, type, schema_version, "
                    "payload, recorded_at, idempotency_key, prev_hash, hash) VALUES (:position, "
                    "'s', :version, :type, :schema_version, :payload, :recorded_at, :key, "
                    ":prev_hash, :hash)"
                ),
                {**EVENT, "position": position, "version": version, "key": key},
            )

    insert(1, 1, None)
    insert(2, 2, None)
    insert(3, 3, "cmd-1")
    with pytest.raises(IntegrityError):
        insert(4, 3, None)
    with pytest.raises(IntegrityError):
        insert(4, 4, "cmd-1")
    with pytest.raises(IntegrityError):
        insert(3, 4, None)


def test_opening_a_ledger_twice_migrates_once(ledger_url: str) -> None:
    for _ in range(2):
        Ledger(ledger_url).dispose()
    assert revision(ledger_url) == HEAD


def test_the_migrations_are_found_whatever_the_working_directory(
    ledger_url: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)

    Ledger(ledger_url).dispose()

    assert LEDGER_TABLES <= tables(ledger_url)


def test_the_alembic_cli_takes_the_url_from_frame_database_url(ledger_url: str) -> None:
    env = {**os.environ, "FRAME_DATABASE_URL": ledger_url}

    def alembic(*args: str) -> None:
        subprocess.run(
            [sys.executable, "-m", "alembic", *args],
            cwd=repo_root(),
            env=env,
            check=True,
            capture_output=True,
            timeout=60,
        )

    alembic("upgrade", "head")
    assert revision(ledger_url) == HEAD
    alembic("downgrade", "base")
    assert not LEDGER_TABLES & tables(ledger_url)


def open_ledger(url: str, start: Barrier) -> None:
    """Open (and so migrate) a ledger, as a worker process does at start-up."""
    start.wait(60)
    Ledger(url).dispose()


@pytest.mark.slow
def test_processes_starting_together_on_an_empty_database_all_open_it(ledger_url: str) -> None:
    spawn = mp.get_context("spawn")
    start = spawn.Barrier(4)
    processes = [spawn.Process(target=open_ledger, args=(ledger_url, start)) for _ in range(4)]
    for process in processes:
        process.start()
    for process in processes:
        process.join(60)

    assert [p.exitcode for p in processes] == [0, 0, 0, 0]
    assert revision(ledger_url) == HEAD
