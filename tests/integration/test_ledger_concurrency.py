"""Many OS processes on one ledger: gap-free tailing, one winner per race, no double claims.

The worker functions live at module level so `spawn` children can import them; each child opens
its own Ledger, as a real worker process would.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from multiprocessing.queues import Queue
from multiprocessing.synchronize import Barrier

import pytest

from app.ledger import ConcurrencyConflict, Ledger, NewCommand, NewEvent, RecordedEvent

pytestmark = pytest.mark.slow

WRITERS = 8
EVENTS_PER_WRITER = 150
SPAWN = mp.get_context("spawn")
TIMEOUT_S = 60


def append_many(url: str, stream: str, count: int, start: Barrier) -> None:
    """Append `count` events to `stream` in batches of 1-3, as fast as the ledger allows."""
    ledger = Ledger(url, create_schema=False)
    try:
        start.wait(TIMEOUT_S)
        written = 0
        while written < count:
            batch = min(1 + written % 3, count - written)
            events = [NewEvent("Tick", {"i": written + k}) for k in range(batch)]
            ledger.append(stream, written, events)
            written += batch
    finally:
        ledger.dispose()


def race(url: str, name: str, rounds: int, start: Barrier, results: Queue[object]) -> None:
    """Append to a fresh stream at version 0 once per round, in lock-step with a rival."""
    ledger = Ledger(url, create_schema=False)
    outcomes = []
    try:
        for round_ in range(rounds):
            start.wait(TIMEOUT_S)
            try:
                ledger.append(f"race-{round_}", 0, [NewEvent("Claimed", {"by": name})])
                outcomes.append("won")
            except ConcurrencyConflict:
                outcomes.append("conflict")
    finally:
        results.put((name, outcomes))
        ledger.dispose()


def claim_all(url: str, name: str, start: Barrier, results: Queue[object],
              held: Barrier | None = None) -> None:
    """Claim and complete robot commands until none is left; report the ids this worker got.

    With `held`, every claimer holds its first claim until all have one: they compete for the
    same queue by construction, however the host schedules them."""
    ledger = Ledger(url, create_schema=False)
    got: list[str] = []
    try:
        start.wait(TIMEOUT_S)
        while (claimed := ledger.claim("robot", name, 60)) is not None:
            if held is not None and not got:
                held.wait(TIMEOUT_S)
            got.append(claimed.command_id)
            outcome = NewEvent("LookObserved", {"by": name}, idempotency_key=claimed.command_id)
            ledger.append(
                claimed.stream_id, 1, [outcome], complete=(claimed.command_id, claimed.lease_token)
            )
    finally:
        results.put((name, got))
        ledger.dispose()


def finish(processes: list[mp.process.BaseProcess]) -> None:
    for process in processes:
        process.join(TIMEOUT_S)
    assert [p.exitcode for p in processes] == [0] * len(processes)


def test_a_tailing_reader_sees_every_event_once_in_order_while_8_processes_append(
    ledger: Ledger, ledger_url: str
) -> None:
    start = SPAWN.Barrier(WRITERS + 1)
    writers = [
        SPAWN.Process(target=append_many, args=(ledger_url, f"ep-{n}", EVENTS_PER_WRITER, start))
        for n in range(WRITERS)
    ]
    for process in writers:
        process.start()
    start.wait(TIMEOUT_S)

    seen: list[RecordedEvent] = []
    reads_while_writing = 0
    deadline = time.monotonic() + TIMEOUT_S
    while len(seen) < WRITERS * EVENTS_PER_WRITER and time.monotonic() < deadline:
        batch = ledger.read_all(after_position=seen[-1].position if seen else 0, limit=25)
        for event in batch:
            expected = seen[-1].position + 1 if seen else 1
            assert event.position == expected, f"reader skipped to {event.position} from {expected}"
            seen.append(event)
        writing = any(p.is_alive() for p in writers)
        if batch and writing:
            reads_while_writing += 1
        if not batch:
            if not writing and not ledger.read_all(seen[-1].position if seen else 0):
                break  # every writer has exited and nothing more is coming
            time.sleep(0.001)  # leave the CPU to the writers
    finish(writers)

    assert [e.position for e in seen] == list(range(1, WRITERS * EVENTS_PER_WRITER + 1))
    written = {(f"ep-{n}", i) for n in range(WRITERS) for i in range(EVENTS_PER_WRITER)}
    assert {(e.stream_id, e.payload["i"]) for e in seen} == written
    assert reads_while_writing > 10, "the reader must have tailed while writers were appending"
    assert ledger.read_all(after_position=seen[-1].position) == []
    assert ledger.verify().ok


def test_two_writers_racing_on_one_stream_version_have_exactly_one_winner(
    ledger: Ledger, ledger_url: str
) -> None:
    rounds = 25
    start = SPAWN.Barrier(2)
    results: Queue[object] = SPAWN.Queue()
    rivals = [
        SPAWN.Process(target=race, args=(ledger_url, name, rounds, start, results))
        for name in ("left", "right")
    ]
    for process in rivals:
        process.start()
    outcomes = dict(results.get(timeout=TIMEOUT_S) for _ in rivals)  # type: ignore[misc]
    finish(rivals)

    for round_ in range(rounds):
        by_name = {name: outcomes[name][round_] for name in outcomes}
        assert sorted(by_name.values()) == ["conflict", "won"], (round_, by_name)
        winner = next(name for name, result in by_name.items() if result == "won")
        assert [e.payload["by"] for e in ledger.read_stream(f"race-{round_}")] == [winner]


def test_claimers_in_separate_processes_never_get_the_same_command(
    ledger: Ledger, ledger_url: str
) -> None:
    commands = 160
    for i in range(commands):
        look = NewCommand(f"look-{i}", f"ep-{i}", "robot", "Look", {"i": i})
        ledger.append(f"ep-{i}", 0, [NewEvent("WorkOrderAccepted", {})], commands=[look])
    claimers = 4
    start, held = SPAWN.Barrier(claimers), SPAWN.Barrier(claimers)
    results: Queue[object] = SPAWN.Queue()
    workers = [
        SPAWN.Process(target=claim_all, args=(ledger_url, f"w{n}", start, results, held))
        for n in range(claimers)
    ]
    for process in workers:
        process.start()
    got = dict(results.get(timeout=TIMEOUT_S) for _ in workers)  # type: ignore[misc]
    finish(workers)

    claimed = [command_id for ids in got.values() for command_id in ids]
    assert len(claimed) == len(set(claimed)), "a command was handed to two claimers"
    assert set(claimed) == {f"look-{i}" for i in range(commands)}
    # each held a claim of its own at once, so four distinct commands were out together
    assert all(got.values()), "every claimer must have held a claim while the others did"
    assert ledger.pending_commands() == []
    assert all(ledger.stream_version(f"ep-{i}") == 2 for i in range(commands))
