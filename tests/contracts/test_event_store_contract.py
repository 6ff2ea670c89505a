"""The event store contract, run against SQLite and PostgreSQL through the `ledger` fixture."""

from __future__ import annotations

import math
import uuid
from datetime import UTC

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sqlalchemy import Connection

from app.ledger import (
    ConcurrencyConflict,
    Ledger,
    MemoryBlobStore,
    NewCommand,
    NewEvent,
)
from app.ledger import store as store_module
from app.ledger.canonical import GENESIS_HASH, event_hash


def scan(i: int, key: str | None = None) -> NewEvent:
    return NewEvent("ScanAcquired", {"index": i, "height_um": [1.5, -2.25]}, idempotency_key=key)


def look(command_id: str, stream_id: str = "ep-1") -> NewCommand:
    return NewCommand(command_id, stream_id, "robot", "Look", {"view": "top"})


def test_appended_events_read_back_from_their_stream_and_the_global_log(ledger: Ledger) -> None:
    result = ledger.append("ep-1", 0, [scan(1), scan(2, key="cmd-2")])

    assert not result.already_appended
    assert [e.version for e in result.events] == [1, 2]
    assert ledger.read_stream("ep-1") == list(result.events)
    assert ledger.read_all() == list(result.events)
    stored = ledger.read_stream("ep-1")[1]
    assert (stored.type, stored.schema_version, stored.idempotency_key) == (
        "ScanAcquired",
        1,
        "cmd-2",
    )
    assert stored.payload == {"index": 2, "height_um": [1.5, -2.25]}


def test_positions_are_global_and_versions_per_stream(ledger: Ledger) -> None:
    ledger.append("ep-a", 0, [scan(1)])
    ledger.append("ep-b", 0, [scan(2), scan(3)])
    ledger.append("ep-a", 1, [scan(4)])

    log = ledger.read_all()
    assert [(e.position, e.stream_id, e.version) for e in log] == [
        (1, "ep-a", 1),
        (2, "ep-b", 1),
        (3, "ep-b", 2),
        (4, "ep-a", 2),
    ]
    assert ledger.stream_version("ep-a") == 2
    assert ledger.stream_version("ep-b") == 2
    assert ledger.stream_version("never-written") == 0


def test_reads_resume_after_a_version_or_position_and_honour_the_limit(ledger: Ledger) -> None:
    ledger.append("ep-1", 0, [scan(i) for i in range(1, 6)])

    assert [e.version for e in ledger.read_stream("ep-1", after_version=3)] == [4, 5]
    assert [e.position for e in ledger.read_all(after_position=1, limit=2)] == [2, 3]
    assert ledger.read_all(after_position=5) == []


def test_streams_are_listed_in_order_of_first_event_by_exact_prefix(ledger: Ledger) -> None:
    for stream in ["ep-2", "spec-1", "ep-1", "EP-3", "ep_4"]:
        ledger.append(stream, 0, [scan(1)])
    ledger.append("ep-2", 1, [scan(2)])

    assert ledger.list_streams() == ["ep-2", "spec-1", "ep-1", "EP-3", "ep_4"]
    assert ledger.list_streams("ep-") == ["ep-2", "ep-1"]
    assert ledger.list_streams("ep_") == ["ep_4"]


def test_a_stale_expected_version_raises_a_typed_conflict_and_writes_nothing(
    ledger: Ledger,
) -> None:
    ledger.append("ep-1", 0, [scan(1), scan(2)])

    with pytest.raises(ConcurrencyConflict) as caught:
        ledger.append("ep-1", 1, [scan(3)], commands=[look("cmd-9")])

    conflict = caught.value
    assert (conflict.stream_id, conflict.expected_version, conflict.actual_version) == (
        "ep-1",
        1,
        2,
    )
    assert ledger.stream_version("ep-1") == 2
    assert ledger.pending_commands() == []


def test_a_retry_answers_already_appended_with_the_stored_events(ledger: Ledger) -> None:
    first = ledger.append("ep-1", 0, [scan(1, key="cmd-1")], commands=[look("cmd-2")])

    retry = ledger.append("ep-1", 0, [scan(1, key="cmd-1")], commands=[look("cmd-2")])

    assert retry.already_appended
    assert retry.events == first.events
    assert len(ledger.read_all()) == 1
    assert [c.command_id for c in ledger.pending_commands()] == ["cmd-2"]


def test_a_retry_after_the_stream_moved_on_is_not_a_conflict(ledger: Ledger) -> None:
    first = ledger.append("ep-1", 0, [scan(1, key="cmd-1")])
    ledger.append("ep-1", 1, [scan(2, key="cmd-2")])

    retry = ledger.append("ep-1", 0, [NewEvent("ScanAcquired", {"other": True}, 1, "cmd-1")])

    assert retry.already_appended
    assert retry.events == first.events
    assert ledger.stream_version("ep-1") == 2


def test_idempotency_keys_are_unique_per_stream_only(ledger: Ledger) -> None:
    ledger.append("ep-1", 0, [scan(1, key="cmd-1"), scan(2)])
    ledger.append("ep-1", 2, [scan(3), scan(4)])

    other = ledger.append("ep-2", 0, [scan(1, key="cmd-1")])

    assert not other.already_appended
    assert [e.idempotency_key for e in ledger.read_stream("ep-1")] == ["cmd-1", None, None, None]


def test_repeated_keys_within_one_append_are_rejected(ledger: Ledger) -> None:
    with pytest.raises(ValueError, match="repeat"):
        ledger.append("ep-1", 0, [scan(1, key="k"), scan(2, key="k")])
    assert ledger.stream_version("ep-1") == 0


def test_each_event_hash_covers_its_content_and_its_predecessor(ledger: Ledger) -> None:
    ledger.append("ep-1", 0, [scan(1)])
    ledger.append("ep-2", 0, [scan(2, key="cmd-7"), scan(3)])

    log = ledger.read_all()
    assert log[0].prev_hash == GENESIS_HASH
    for before, after in zip(log, log[1:], strict=False):
        assert after.prev_hash == before.hash
    for event in log:
        fields = {k: v for k, v in vars(event).items() if k != "hash"}
        assert event_hash(**fields) == event.hash
    assert len({e.hash for e in log}) == 3


def test_recorded_at_is_tz_aware_utc_with_microseconds(ledger: Ledger) -> None:
    event = ledger.append("ep-1", 0, [scan(1)]).events[0]

    assert event.recorded_at.tzinfo is not None
    assert event.recorded_at.utcoffset() == UTC.utcoffset(None)
    assert ledger.read_stream("ep-1")[0].recorded_at == event.recorded_at


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_payload_with_nan_or_infinity_is_rejected_and_nothing_is_written(
    ledger: Ledger, bad: float
) -> None:
    with pytest.raises(ValueError, match="NaN or infinity"):
        ledger.append("ep-1", 0, [NewEvent("ScanAcquired", {"fit": {"residual": [bad]}})])
    assert ledger.read_all() == []


def test_a_payload_that_is_not_json_safe_is_rejected(ledger: Ledger) -> None:
    with pytest.raises(ValueError, match="not JSON-safe"):
        ledger.append("ep-1", 0, [NewEvent("ScanAcquired", {"when": object()})])
    with pytest.raises(ValueError, match="non-string key"):
        ledger.append("ep-1", 0, [NewEvent("ScanAcquired", {"ids": {1: "a"}})])


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(min_value=-(2**63), max_value=2**63)
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=12),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(payload=st.dictionaries(st.text(max_size=8), json_values, max_size=5))
def test_any_json_payload_reads_back_equal_and_verifies(
    ledger: Ledger, payload: dict[str, object]
) -> None:
    stream = f"ep-{uuid.uuid4().hex}"

    stored = ledger.append(stream, 0, [NewEvent("ScopeGrounded", payload)]).events[0]

    assert stored.payload == payload
    assert ledger.read_stream(stream)[0] == stored
    assert ledger.verify().ok


def test_a_version_race_past_the_check_is_still_a_conflict(
    ledger: Ledger, monkeypatch: pytest.MonkeyPatch
) -> None:
    ledger.append("ep-1", 0, [scan(1)])
    # Simulate a writer that read the version before another committed: only the unique
    # (stream_id, version) key can catch it now.
    real = store_module._stream_version
    calls: list[str] = []

    def stale_once(conn: Connection, stream_id: str) -> int:
        calls.append(stream_id)
        return 0 if len(calls) == 1 else real(conn, stream_id)

    monkeypatch.setattr(store_module, "_stream_version", stale_once)

    with pytest.raises(ConcurrencyConflict) as caught:
        ledger.append("ep-1", 0, [scan(2)], commands=[look("cmd-1")])

    assert len(calls) == 2, "the stale read must have been used, then the real one"
    assert caught.value.actual_version == 1
    assert len(ledger.read_all()) == 1
    assert ledger.pending_commands() == []


def test_verify_is_clean_on_untouched_data(ledger: Ledger) -> None:
    blobs = MemoryBlobStore()
    height_map = blobs.put(b"\x00\x01" * 500)
    image = blobs.put(b"png bytes")
    ledger.append("ep-1", 0, [NewEvent("ScanAcquired", {"height_map_sha256": height_map})])
    ledger.append("ep-2", 0, [NewEvent("LookObserved", {"views": [{"image_sha256": image}]})])
    ledger.append("ep-1", 1, [scan(3), scan(4)])

    report = ledger.verify(blobs)

    assert report.ok, report.problems
    assert (report.events_checked, report.blobs_checked) == (4, 2)
    assert report.head_position == 4
    assert report.head_hash == ledger.read_all()[-1].hash


def test_verify_of_an_empty_ledger_reports_the_genesis_head(ledger: Ledger) -> None:
    report = ledger.verify()

    assert report.ok
    assert (report.events_checked, report.head_position, report.head_hash) == (0, 0, GENESIS_HASH)
