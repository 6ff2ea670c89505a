"""Concurrent MES clients lose and duplicate no work order, retries included.

A CI-sized run of `bench.load` (10 clients sharing 200 posts, 10 % of them retries of an
earlier order) against the real API process on a fresh PostgreSQL database; the full run is
`python -m bench.load` (100 clients x 10,000 posts).
"""

from __future__ import annotations

from collections import Counter

import pytest
from sqlalchemy import Engine

from app.service import episode_id_for, stream_of
from bench.load.run import LoadOutcome, run, violations
from bench.load.traffic import Latency
from tests.conftest import new_pg_database

pytestmark = [pytest.mark.slow, pytest.mark.postgres]

CLIENTS, POSTS, RETRIES = 10, 200, 20


@pytest.fixture(scope="module")
def outcome(pg_admin: Engine, tmp_path_factory: pytest.TempPathFactory) -> LoadOutcome:
    """One CI-sized load run on a fresh PostgreSQL database, shared by this module's tests."""
    with new_pg_database(pg_admin) as url:
        return run(url, tmp_path_factory.mktemp("load"), CLIENTS, POSTS)


def test_every_post_is_answered_and_exactly_one_per_order_creates_its_episode(
    outcome: LoadOutcome
) -> None:
    assert len(outcome.posts) == POSTS
    assert sum(p.retry for p in outcome.posts) == RETRIES
    assert len(outcome.orders) == POSTS - RETRIES
    assert Counter(p.status for p in outcome.posts) == {201: POSTS - RETRIES, 200: RETRIES}
    created = Counter(p.order_id for p in outcome.posts if p.created)
    assert set(created.values()) == {1} and set(created) == set(outcome.orders)


def test_a_retry_is_answered_with_the_episode_of_its_order(outcome: LoadOutcome) -> None:
    retries = [p for p in outcome.posts if p.retry]
    assert retries
    for p in retries:
        assert p.episode_id == episode_id_for(p.order_id)
    first = {p.order_id: p.episode_id for p in outcome.posts if p.created}
    assert all(first[p.order_id] == p.episode_id for p in retries)


def test_the_ledger_holds_one_episode_per_order_id_and_verifies(outcome: LoadOutcome) -> None:
    census = outcome.census
    assert census.accepted == {o: [stream_of(episode_id_for(o))] for o in outcome.orders}
    assert census.episode_streams == len(outcome.orders)
    assert census.verified
    assert violations(outcome) == []


def test_every_orders_report_is_served_and_names_it(outcome: LoadOutcome) -> None:
    assert sorted(f.order_id for f in outcome.reports) == sorted(outcome.orders)
    assert all(f.status == 200 and f.names_it for f in outcome.reports)
    for latency in (outcome.post_latency(), outcome.get_latency()):
        assert 0 < latency.p50_ms <= latency.p99_ms <= latency.max_ms


def test_latency_percentiles_are_nearest_rank() -> None:
    figures = Latency.of([i / 1000 for i in range(100, 0, -1)])
    assert (figures.count, figures.p50_ms, figures.p99_ms, figures.max_ms) == (100, 50, 99, 100)
