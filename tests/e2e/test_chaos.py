"""Acceptance (CI-sized chaos run): SIGKILLed workers and API change no verdict and no evidence.

Three concurrent episodes on a fresh PostgreSQL database while ten processes of random roles
(and the API) are SIGKILLed and restarted; `python -m bench.chaos` is the full-size run. The
PostgreSQL restart would cut every other client of the shared server, so here it is opt-in:
FRAME_CHAOS_PG_RESTART=1 adds it (CI runs the suite serially, so it may set it).
"""

from __future__ import annotations

import os
from collections import Counter
from pathlib import Path

import pytest
from sqlalchemy import Engine

from bench.chaos.audit import EpisodeSummary, compare
from bench.chaos.plan import POSTGRES, TARGETS, make_plan
from bench.chaos.run import run_chaos

# Its ten kills: robot 3, profiler 3, API 2, model 1, notifier 1 (test_a_plan_is_reproducible...).
SEED = 20240803


def test_a_plan_is_reproducible_from_its_seed_and_restarts_postgres_once() -> None:
    plan = make_plan(SEED, episodes=5, kills=12, window_s=30, restart_postgres=True)
    assert plan == make_plan(SEED, episodes=5, kills=12, window_s=30, restart_postgres=True)
    assert plan != make_plan(SEED + 1, episodes=5, kills=12, window_s=30, restart_postgres=True)
    assert plan.kills == 12 and [f.target for f in plan.faults].count(POSTGRES) == 1
    assert {f.target for f in plan.faults} <= {*TARGETS, POSTGRES}
    ci = make_plan(SEED, episodes=3, kills=10, window_s=24, restart_postgres=False)
    assert Counter(f.target for f in ci.faults) == {"robot": 3, "profiler": 3, "api": 2,
                                                    "model": 1, "notifier": 1}
    times = [f.at_s for f in plan.faults]
    assert times == sorted(times) and 0 < times[0] and times[-1] <= 30
    assert all(p.post_at_s <= 15 for p in plan.episodes)
    assert len({p.order_id for p in plan.episodes}) == 5


def summary(outcome: str, evidence: dict[str, list[float]], *, reason: str | None = None,
            uncovered: tuple[str, ...] = (), faults: int = 0) -> EpisodeSummary:
    """An episode summary whose conformance statuses all hold."""
    return EpisodeSummary(outcome, reason, evidence,
                          {r: True for r in evidence} if outcome != "UNRESOLVED" else {},
                          len(evidence), list(uncovered), faults)


def test_the_comparison_names_duplicated_missing_and_changed_evidence() -> None:
    ref = summary("PASS", {"A": [1.0], "B": [2.0]})
    dup = summary("PASS", {"A": [1.0, 1.0], "B": [2.0]})
    lost = summary("NO-PASS", {"A": [1.0]})
    c = compare({"o1": dup, "o2": lost, "o3": ref}, {"o1": ref, "o2": ref, "o3": ref, "o4": ref})
    assert c.duplicated_evidence == {"o1": ["A"]}
    assert c.missing_evidence == {"o2": ["B"]}
    assert c.verdict_mismatch == ["o2"] and c.status_mismatch == {"o2": ["B"]}
    assert c.unclosed == ["o4"] and c.identical_values == 1 and not c.holds
    assert compare({"o3": ref}, {"o3": ref}).holds


def test_an_unresolved_episode_is_excused_only_by_a_fault_and_its_own_uncovered_list() -> None:
    ref = summary("PASS", {"A": [1.0], "B": [2.0]})
    budget = "reorientation budget exhausted with 1 requirement(s) uncovered"
    excused = summary("UNRESOLVED", {"A": [1.0]}, reason=budget, uncovered=("B",), faults=1)
    c = compare({"o1": excused}, {"o1": ref})
    assert c.holds and c.unresolved == {"o1": budget} and c.faulted == ["o1"]
    no_fault = summary("UNRESOLVED", {"A": [1.0]}, reason=budget, uncovered=("B",))
    hides_more = summary("UNRESOLVED", {}, reason=budget, uncovered=("B",), faults=1)
    c = compare({"o1": no_fault, "o2": hides_more}, {"o1": ref, "o2": ref})
    assert c.verdict_mismatch == ["o1", "o2"]
    assert c.missing_evidence == {"o1": ["B"], "o2": ["A", "B"]}


@pytest.mark.slow
@pytest.mark.postgres
def test_sigkills_during_concurrent_episodes_lose_and_duplicate_nothing(
        tmp_path: Path, pg_database_url: str, pg_admin: Engine) -> None:
    restart_pg = os.environ.get("FRAME_CHAOS_PG_RESTART") == "1"
    plan = make_plan(SEED, episodes=3, kills=10, window_s=24, restart_postgres=restart_pg)
    try:
        # a worker found idle gets up to 10 s to claim a command before it is killed: on a
        # busy host the default 2 s let every kill land between commands (SEED=43601917 run)
        report = run_chaos(plan, tmp_path, pg_database_url, time_scale=0.15,
                           drain_timeout_s=120, aim_s=10.0, echo=lambda line: None)
    finally:
        # A PostgreSQL restart killed the admin engine's pooled connection: drop it, so the
        # fixture can still drop this test's database.
        pg_admin.dispose()
    figures = "\n".join(report.lines())
    print(figures)
    assert not report.problems, figures + "\n" + "\n".join(report.problems)
    assert len(report.kills) == 10 and len(report.mes.closed) == 3, figures
    assert any(k.interrupted for k in report.kills), figures   # a kill landed mid-command
    # Over HTTP, each episode ended as its reference did (or UNRESOLVED, excused by the audit).
    unresolved = report.comparison.unresolved
    assert {o: v for o, v in report.mes.closed.items() if o not in unresolved} == {
        o: s.outcome for o, s in report.reference.items() if o not in unresolved}, figures
    assert report.completions.outcome_events == report.completions.by_status["done"], figures
    assert report.verify.passed and "no tampering found" in report.verify.output
    if restart_pg:
        assert report.postgres is not None and report.postgres.api_reconnected_s is not None
