"""The global log reads back whole under concurrent writers, and projections rebuild exactly.

A CI-sized run of `bench.log_integrity` (4 writer processes x 150 events, every writer also
racing the others on one shared stream) on each back-end, run once per module and asserted by
the tests below; `python -m bench.log_integrity` is the same workload at 10 x 1,000. Unlike
`test_ledger_concurrency`, writers contend on stream versions, a second reader catches up from
position 0 while they write, and each writer's events must appear in the order it wrote them.
"""

from __future__ import annotations

from collections.abc import Iterator
from datetime import UTC, datetime

import pytest

from app.ledger import RecordedEvent
from app.ledger.canonical import GENESIS_HASH
from bench.log_integrity.projection import LogBreach, LogProjection
from bench.log_integrity.workload import Outcome, Workload, run, violations
from tests.conftest import BACKENDS, new_pg_database

pytestmark = pytest.mark.slow

WORKLOAD = Workload(writers=4, events=150, shared=1, page=25, timeout_s=60)


@pytest.fixture(scope="module", params=BACKENDS)
def outcome(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
            ) -> Iterator[Outcome]:
    """One run of the CI-sized workload on each back-end, shared by this module's tests."""
    if request.param == "sqlite":
        yield run(f"sqlite:///{tmp_path_factory.mktemp('log') / 'ledger.db'}", WORKLOAD)
        return
    with new_pg_database(request.getfixturevalue("pg_admin")) as url:
        yield run(url, WORKLOAD)


def test_a_reader_following_the_log_sees_every_event_once_in_position_order(
    outcome: Outcome
) -> None:
    assert [r.error for r in outcome.writers] == [None] * WORKLOAD.writers
    assert outcome.exit_codes == (0,) * WORKLOAD.writers
    # LogProjection refuses a gap, a repeat or a writer's events out of order; these are the
    # counts it reached, and nothing lies past its head.
    assert outcome.live.position == WORKLOAD.total
    assert outcome.live.events_by_writer() == {n: WORKLOAD.events for n in range(4)}
    assert outcome.beyond_head == 0
    assert outcome.reads_while_writing > 10, "the reader must have tailed while writers wrote"


def test_writers_racing_on_a_shared_stream_retry_their_lost_appends_and_lose_no_event(
    outcome: Outcome
) -> None:
    assert outcome.conflicts > 0, "the writers must have raced on the shared stream"
    assert set(outcome.live.streams) == {"shared-0", *(f"own-{n}" for n in range(4))}
    assert sum(outcome.live.versions.values()) == WORKLOAD.total
    assert outcome.live.versions["shared-0"] > WORKLOAD.total // 3


def test_a_projection_rebuilt_from_position_0_equals_the_live_one_and_the_ledgers_view(
    outcome: Outcome
) -> None:
    assert outcome.rebuilt == outcome.live
    assert outcome.ledger_streams == outcome.live.streams
    assert outcome.ledger_versions == outcome.live.versions
    assert outcome.verified
    assert outcome.verified_head == (outcome.live.position, outcome.live.head_hash)
    assert violations(outcome) == []


def test_a_projection_started_half_way_catches_up_with_the_live_one_while_writers_append(
    outcome: Outcome
) -> None:
    assert outcome.late_started_while_writing
    assert WORKLOAD.total // 2 <= outcome.late_started_at < WORKLOAD.total
    assert outcome.late == outcome.live


def _event(position: int, stream: str, version: int, seq: int, prev: str) -> RecordedEvent:
    return RecordedEvent(position, stream, version, "Tick", 1, {"writer": 0, "seq": seq},
                         datetime(2030, 1, 1, tzinfo=UTC), None, prev, f"h{position}")


FIRST = _event(1, "own-0", 1, 0, GENESIS_HASH)


@pytest.mark.parametrize(("second", "breach"), [
    pytest.param(_event(3, "own-0", 2, 1, "h1"), "expected position 2", id="skipped position"),
    pytest.param(FIRST, "expected position 2", id="repeated event"),
    pytest.param(_event(2, "own-0", 2, 1, "h9"), "does not link", id="broken hash link"),
    pytest.param(_event(2, "own-0", 3, 1, "h1"), "from version 1 to 3", id="version jump"),
    pytest.param(_event(2, "shared-0", 1, 2, "h1"), "writer 0 wrote seq 1 next", id="reordered"),
])
def test_the_projection_refuses_an_event_that_does_not_extend_the_log_exactly(
    second: RecordedEvent, breach: str
) -> None:
    projection = LogProjection()
    projection.apply(FIRST)
    with pytest.raises(LogBreach, match=breach):
        projection.apply(second)
    assert projection.position == 1 and projection.versions == {"own-0": 1}
