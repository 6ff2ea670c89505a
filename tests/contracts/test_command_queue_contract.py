"""The command queue contract (outbox, leases, re-delivery), run against SQLite and PostgreSQL."""

from __future__ import annotations

import threading
import time
from datetime import timedelta

import pytest

from app.ledger import (
    ConcurrencyConflict,
    DuplicateCommand,
    LeaseKeeper,
    LeaseLost,
    Ledger,
    NewCommand,
    NewEvent,
    UnknownCommand,
)
from tests.conftest import FakeClock


def cmd(command_id: str, role: str = "robot", stream_id: str = "ep-1") -> NewCommand:
    return NewCommand(command_id, stream_id, role, "Look", {"view": command_id})


def outcome(command_id: str) -> NewEvent:
    return NewEvent("LookObserved", {"of": command_id}, idempotency_key=command_id)


def started(ledger: Ledger, *commands: NewCommand) -> None:
    ledger.append("ep-1", 0, [NewEvent("WorkOrderAccepted", {})], commands=list(commands))


def test_commands_are_enqueued_with_their_events_and_claimed_oldest_first(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"), cmd("scan-1", role="profiler"), cmd("look-2"))

    assert [c.command_id for c in ledger.pending_commands()] == ["look-1", "scan-1", "look-2"]
    first = ledger.claim("robot", "w1", 30)
    second = ledger.claim("robot", "w2", 30)
    assert first is not None and second is not None
    assert (first.command_id, first.attempt, first.payload) == ("look-1", 1, {"view": "look-1"})
    assert second.command_id == "look-2"
    assert ledger.claim("robot", "w3", 30) is None
    assert ledger.command_status("look-1") == "claimed"
    assert ledger.command_status("scan-1") == "pending"


def test_a_failing_append_enqueues_nothing(ledger: Ledger) -> None:
    started(ledger)

    with pytest.raises(ConcurrencyConflict):
        ledger.append("ep-1", 0, [NewEvent("Late", {})], commands=[cmd("look-1")])
    with pytest.raises(ValueError):
        ledger.append("ep-1", 1, [NewEvent("Bad", {"x": float("nan")})], commands=[cmd("look-2")])

    assert ledger.pending_commands() == []
    assert ledger.claim("robot", "w1", 30) is None


def test_pending_commands_exclude_done_ones_and_filter_by_stream(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"), cmd("look-2"))
    ledger.append(
        "ep-2", 0, [NewEvent("WorkOrderAccepted", {})], commands=[cmd("look-3", stream_id="ep-2")]
    )
    claimed = ledger.claim("robot", "w1", 30)
    assert claimed is not None
    ledger.append("ep-1", 1, [outcome("look-1")], complete=("look-1", claimed.lease_token))

    assert [c.command_id for c in ledger.pending_commands()] == ["look-2", "look-3"]
    assert [c.command_id for c in ledger.pending_commands("ep-2")] == ["look-3"]
    assert ledger.command_status("look-1") == "done"


def test_completing_with_the_held_token_marks_the_command_done(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"))
    claimed = ledger.claim("robot", "w1", 30)
    assert claimed is not None

    result = ledger.append(
        "ep-1",
        1,
        [outcome("look-1")],
        commands=[cmd("scan-1", role="profiler")],
        complete=("look-1", claimed.lease_token),
    )

    assert not result.already_appended
    assert ledger.command_status("look-1") == "done"
    assert ledger.command_status("scan-1") == "pending"


def test_an_expired_lease_is_redelivered_with_the_next_attempt_and_a_new_token(
    clocked_ledger: Ledger, clock: FakeClock
) -> None:
    started(clocked_ledger, cmd("look-1"))
    first = clocked_ledger.claim("robot", "w1", 10)
    assert first is not None
    clock.advance(9.9)
    assert clocked_ledger.claim("robot", "w2", 10) is None

    clock.advance(0.2)
    again = clocked_ledger.claim("robot", "w2", 10)

    assert again is not None
    assert (again.command_id, again.attempt) == ("look-1", 2)
    assert again.lease_token != first.lease_token
    assert again.lease_expires_at == clock.now + timedelta(seconds=10)
    clock.advance(11)
    third = clocked_ledger.claim("robot", "w3", 10)
    assert third is not None and third.attempt == 3


def test_a_heartbeat_extends_the_lease(clocked_ledger: Ledger, clock: FakeClock) -> None:
    started(clocked_ledger, cmd("look-1"))
    claimed = clocked_ledger.claim("robot", "w1", 10)
    assert claimed is not None

    clock.advance(6)
    expiry = clocked_ledger.heartbeat("look-1", claimed.lease_token, 10)
    clock.advance(6)

    assert (expiry - claimed.lease_expires_at).total_seconds() == pytest.approx(6)
    assert clocked_ledger.claim("robot", "w2", 10) is None
    clock.advance(4.1)
    assert clocked_ledger.claim("robot", "w2", 10) is not None


def test_a_stale_token_can_neither_heartbeat_nor_complete(
    clocked_ledger: Ledger, clock: FakeClock
) -> None:
    started(clocked_ledger, cmd("look-1"))
    slow = clocked_ledger.claim("robot", "slow", 10)
    clock.advance(11)
    fresh = clocked_ledger.claim("robot", "fresh", 10)
    assert slow is not None and fresh is not None

    with pytest.raises(LeaseLost) as caught:
        clocked_ledger.heartbeat("look-1", slow.lease_token, 10)
    assert caught.value.command_id == "look-1"
    with pytest.raises(LeaseLost):
        clocked_ledger.append(
            "ep-1",
            1,
            [outcome("look-1")],
            commands=[cmd("x")],
            complete=("look-1", slow.lease_token),
        )

    assert clocked_ledger.stream_version("ep-1") == 1
    assert [c.command_id for c in clocked_ledger.pending_commands()] == ["look-1"]
    clocked_ledger.append("ep-1", 1, [outcome("look-1")], complete=("look-1", fresh.lease_token))
    assert clocked_ledger.command_status("look-1") == "done"


def test_an_expired_lease_not_yet_reclaimed_may_still_complete(
    clocked_ledger: Ledger, clock: FakeClock
) -> None:
    started(clocked_ledger, cmd("look-1"))
    claimed = clocked_ledger.claim("robot", "w1", 10)
    assert claimed is not None
    clock.advance(60)

    clocked_ledger.append("ep-1", 1, [outcome("look-1")], complete=("look-1", claimed.lease_token))

    assert clocked_ledger.command_status("look-1") == "done"
    assert clocked_ledger.claim("robot", "w2", 10) is None


def test_a_duplicate_completion_is_rejected(clocked_ledger: Ledger, clock: FakeClock) -> None:
    started(clocked_ledger, cmd("look-1"))
    slow = clocked_ledger.claim("robot", "slow", 10)
    clock.advance(11)
    fresh = clocked_ledger.claim("robot", "fresh", 10)
    assert slow is not None and fresh is not None
    clocked_ledger.append("ep-1", 1, [outcome("look-1")], complete=("look-1", fresh.lease_token))

    with pytest.raises(LeaseLost):
        clocked_ledger.append("ep-1", 2, [outcome("look-1")], complete=("look-1", slow.lease_token))
    with pytest.raises(LeaseLost, match="already done"):
        clocked_ledger.append(
            "ep-1", 2, [NewEvent("LookObserved", {})], complete=("look-1", fresh.lease_token)
        )

    assert [e.type for e in clocked_ledger.read_stream("ep-1")] == [
        "WorkOrderAccepted",
        "LookObserved",
    ]


def test_a_completion_retried_after_an_ambiguous_commit_answers_already_appended(
    ledger: Ledger,
) -> None:
    started(ledger, cmd("look-1"))
    claimed = ledger.claim("robot", "w1", 30)
    assert claimed is not None
    first = ledger.append(
        "ep-1",
        1,
        [outcome("look-1")],
        commands=[cmd("scan-1", "profiler")],
        complete=("look-1", claimed.lease_token),
    )

    retry = ledger.append(
        "ep-1",
        1,
        [outcome("look-1")],
        commands=[cmd("scan-1", "profiler")],
        complete=("look-1", claimed.lease_token),
    )

    assert retry.already_appended and retry.events == first.events
    assert ledger.command_status("look-1") == "done"
    assert [c.command_id for c in ledger.pending_commands()] == ["scan-1"]


def test_an_outcome_stored_while_still_claimed_completes_the_command_on_retry(
    ledger: Ledger,
) -> None:
    started(ledger, cmd("look-1"))
    claimed = ledger.claim("robot", "w1", 30)
    assert claimed is not None
    ledger.append("ep-1", 1, [outcome("look-1")])

    retry = ledger.append("ep-1", 1, [outcome("look-1")], complete=("look-1", claimed.lease_token))

    assert retry.already_appended
    assert ledger.command_status("look-1") == "done"


def test_fail_redelivers_at_once_and_keeps_counting_attempts(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"))
    first = ledger.claim("robot", "w1", 30)
    assert first is not None

    ledger.fail("look-1", first.lease_token, "arm fault")

    assert ledger.command_status("look-1") == "pending"
    again = ledger.claim("robot", "w2", 30)
    assert again is not None and (again.command_id, again.attempt) == ("look-1", 2)
    with pytest.raises(LeaseLost):
        ledger.fail("look-1", first.lease_token, "late")
    with pytest.raises(LeaseLost):
        ledger.append("ep-1", 1, [outcome("look-1")], complete=("look-1", first.lease_token))


def test_unknown_commands_are_reported_as_such(ledger: Ledger) -> None:
    with pytest.raises(UnknownCommand):
        ledger.command_status("nope")
    with pytest.raises(UnknownCommand):
        ledger.heartbeat("nope", "token", 10)
    with pytest.raises(UnknownCommand):
        ledger.append("ep-1", 0, [outcome("nope")], complete=("nope", "token"))
    assert ledger.read_all() == []


def test_enqueueing_an_existing_command_id_is_an_error_unless_identical(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"))

    ledger.append("ep-1", 1, [NewEvent("Again", {})], commands=[cmd("look-1")])
    with pytest.raises(DuplicateCommand):
        ledger.append("ep-1", 2, [NewEvent("Changed", {})], commands=[cmd("look-1", "model")])

    assert ledger.stream_version("ep-1") == 2
    assert [c.command_id for c in ledger.pending_commands()] == ["look-1"]


def test_roles_that_cannot_name_a_channel_are_rejected(ledger: Ledger) -> None:
    with pytest.raises(ValueError, match="role"):
        started(ledger, cmd("look-1", role="Robot; DROP"))
    assert ledger.read_all() == []


def test_a_lease_keeper_holds_a_short_lease_past_its_length(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"))
    claimed = ledger.claim("robot", "w1", 0.45)
    assert claimed is not None

    with LeaseKeeper(ledger, claimed, 0.45) as keeper:
        time.sleep(1.0)
        assert ledger.claim("robot", "w2", 0.45) is None
    assert not keeper.lost.is_set()
    assert keeper.expires_at > claimed.lease_expires_at

    time.sleep(0.6)
    assert ledger.claim("robot", "w2", 0.45) is not None


def test_a_lease_keeper_reports_a_lost_lease(ledger: Ledger) -> None:
    started(ledger, cmd("look-1"))
    claimed = ledger.claim("robot", "w1", 0.6)
    assert claimed is not None

    with LeaseKeeper(ledger, claimed, 0.6) as keeper:
        ledger.fail("look-1", claimed.lease_token, "operator abort")
        assert keeper.lost.wait(2.0)


def test_wait_for_commands_returns_early_when_work_arrives(ledger: Ledger) -> None:
    started(ledger)
    timer = threading.Timer(
        0.3, lambda: ledger.append("ep-1", 1, [NewEvent("X", {})], commands=[cmd("look-1")])
    )
    begin = time.monotonic()
    timer.start()
    try:
        ledger.wait_for_commands("robot", timeout_s=120)
    finally:
        timer.join()

    assert time.monotonic() - begin < 60.0          # the work woke it, not the timeout
    assert ledger.claim("robot", "w1", 30) is not None


def test_wait_for_commands_times_out_without_work_for_the_role(ledger: Ledger) -> None:
    started(ledger, cmd("scan-1", role="profiler"))

    begin = time.monotonic()
    ledger.wait_for_commands("robot", timeout_s=0.3)

    # a timeout never ends early; load may only make it late (never by a minute)
    assert 0.25 <= time.monotonic() - begin < 60.0
