"""Operations over real HTTP: /metrics from the ledger, /readyz's checks, heartbeats, JSON logs.

Three set-ups, each as small as its claims allow:
- two episodes the in-process cell really ran (one PASS through a REACQUIRE, one UNRESOLVED),
  per ledger back-end, scraped once for the module;
- a fresh ledger per test for the queue figures and readiness (workers as in-process threads);
- on SQLite, the API and one worker per role as OS processes logging JSON, through one episode.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import httpx
import pytest
from prometheus_client.parser import text_string_to_metric_families

from app.bootstrap import Container, Settings, bootstrap
from app.domain.episode import events as ev
from app.harness import INSTRUCTION, InProcessCell
from app.ledger import Ledger, NewCommand, NewEvent
from app.ledger.migrate import downgrade
from app.observability import (
    ContextFilter,
    JsonFormatter,
    TextFormatter,
    configure_logging,
    log_context,
)
from app.processes import service_env, spawn, start_api, start_worker, stop
from app.service import Episode
from app.sim.world import SimWorld, new_part
from app.workers.main import build_worker
from app.workers.runner import Worker
from tests.factories import SPECS, spec_document, specimen_document
from tests.http import serve_in_thread

CELL_ROLES = ("robot", "profiler", "model")
Samples = dict[tuple[str, frozenset[tuple[str, str]]], float]


def parse(exposition: str) -> Samples:
    """Every sample of a Prometheus text exposition, keyed by name and labels."""
    return {(s.name, frozenset(s.labels.items())): s.value
            for family in text_string_to_metric_families(exposition) for s in family.samples}


def value(samples: Samples, name: str, **labels: str) -> float:
    """One sample's value; KeyError names what is missing."""
    key = (name, frozenset(labels.items()))
    if key not in samples:
        raise KeyError(f"no sample {name}{labels}")
    return samples[key]


def scrape(http: httpx.Client) -> Samples:
    r = http.get("/metrics")
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("text/plain; version=")
    return parse(r.text)


def durations_by_kind(episodes: list[Episode]) -> dict[str, list[float]]:
    """The test's own join of outcome events to their dispatch, by the dispatch's action kind."""
    out: dict[str, list[float]] = {}
    for ep in episodes:
        kinds = {e.command_id: e.request.get("action", e.action) for e in ep.events
                 if isinstance(e, ev.ActionDispatched)}
        for e in ep.events:
            if e.is_input and getattr(e, "command_id", None) in kinds:
                out.setdefault(kinds[e.command_id], []).append(e.duration_s)  # type: ignore
    return out


# --- metrics after real episodes --------------------------------------------------------------


@dataclass
class Scraped:
    """The module's episodes and one scrape taken after they closed."""

    episodes: list[Episode]
    samples: Samples
    head: int


@pytest.fixture(scope="module")
def scraped(module_database_url: str | None,
        tmp_path_factory: pytest.TempPathFactory) -> Iterator[Scraped]:
    cell = InProcessCell(tmp_path_factory.mktemp("ops"), module_database_url)
    try:
        passed = cell.run(cell.start("WO-ops-pass", faults={"z_offset_mm": -3.0}))
        unresolved = cell.run(cell.start("WO-ops-unresolved",
                                         faults={"ambiguous_look_rounds": 99}))
        assert (passed.state.outcome, unresolved.state.outcome) == ("PASS", "UNRESOLVED")
        with serve_in_thread(cell.container) as http:
            samples = scrape(http)
            head = cell.container.ledger.read_all(0, limit=100_000)[-1].position
            assert parse(http.get("/metrics").text) == samples   # nothing new: same figures
        yield Scraped([passed, unresolved], samples, head)
    finally:
        cell.close()


@pytest.mark.slow
def test_episodes_are_counted_by_outcome_and_method(scraped: Scraped) -> None:
    s = scraped.samples
    assert value(s, "frame_episodes_total", outcome="PASS", method="frame") == 1
    assert value(s, "frame_episodes_total", outcome="UNRESOLVED", method="frame") == 1
    assert value(s, "frame_episodes_total", outcome="NO-PASS", method="frame") == 0
    assert value(s, "frame_episodes_open") == 0


@pytest.mark.slow
def test_action_durations_come_from_the_outcome_events_by_action_kind(scraped: Scraped) -> None:
    s, expected = scraped.samples, durations_by_kind(scraped.episodes)
    assert {"LOOK", "SCAN", "REACQUIRE", "SORT"} <= set(expected)
    for kind, seconds in expected.items():
        assert value(s, "frame_action_duration_seconds_count", action=kind) == len(seconds)
        assert value(s, "frame_action_duration_seconds_sum", action=kind) == pytest.approx(
            sum(seconds))
        assert value(s, "frame_action_duration_seconds_bucket", action=kind,
                     le="+Inf") == len(seconds)
        assert value(s, "frame_action_duration_seconds_bucket", action=kind, le="5.0") == sum(
            1 for x in seconds if x <= 5.0)
    scans = [e for ep in scraped.episodes for e in ep.events
             if isinstance(e, ev.ScanAcquired | ev.ActionFailed)
             and getattr(e, "action", "Scan") == "Scan"]
    assert (value(s, "frame_action_duration_seconds_count", action="SCAN")
            + value(s, "frame_action_duration_seconds_count", action="REACQUIRE")) == len(scans)


@pytest.mark.slow
def test_reacquires_and_the_ledger_head_are_reported(scraped: Scraped) -> None:
    s = scraped.samples
    reacquires = [e for ep in scraped.episodes for e in ep.events
                  if isinstance(e, ev.ActionDispatched) and e.request.get("action") == "REACQUIRE"]
    assert len(reacquires) >= 1
    assert value(s, "frame_reacquires_total") == len(reacquires)
    assert value(s, "frame_ledger_head_position") == scraped.head
    assert value(s, "frame_ledger_events_total") == scraped.head


@pytest.mark.slow
def test_queues_are_empty_once_the_episodes_closed(scraped: Scraped) -> None:
    s = scraped.samples
    for role in CELL_ROLES:
        assert value(s, "frame_queue_depth", role=role) == 0
        assert value(s, "frame_queue_oldest_age_seconds", role=role) == 0
        assert value(s, "frame_commands_in_flight", role=role) == 0
        assert value(s, "frame_lease_expiries_total", role=role) == 0
        assert value(s, "frame_workers_alive", role=role) == 0   # the cell ran no worker loop


# --- queue figures and readiness on a fresh ledger ----------------------------------------------


@pytest.fixture
def container(tmp_path: Path, ledger_url: str) -> Iterator[Container]:
    created = bootstrap(Settings(data_dir=tmp_path, database_url=ledger_url,
                                 heartbeat_seconds=0.5, poll_seconds=0.1,
                                 ready_roles="robot,profiler"))
    yield created
    created.close()


def test_metrics_need_a_key_with_an_operations_role(container: Container) -> None:
    with serve_in_thread(container, roles=()) as anonymous:
        assert anonymous.get("/metrics").status_code == 401
    with serve_in_thread(container, roles=("mes", "reviewer")) as mes:
        r = mes.get("/metrics")
        assert r.status_code == 403 and "engineer or admin" in r.json()["detail"]
    with serve_in_thread(container, roles=("admin",)) as admin:
        assert admin.get("/metrics").status_code == 200


def test_a_waiting_command_has_depth_and_age_and_a_redelivery_is_a_lease_expiry(
        container: Container) -> None:
    ledger = container.ledger
    ledger.append("episode-q", 0, [NewEvent("Queued", {})], commands=[
        NewCommand("cmd-q1", "episode-q", "robot", "Look", {"episode_id": "q"})])
    with serve_in_thread(container) as http:
        time.sleep(0.05)
        s = scrape(http)
        assert value(s, "frame_queue_depth", role="robot") == 1
        assert value(s, "frame_queue_oldest_age_seconds", role="robot") > 0
        assert value(s, "frame_commands_in_flight", role="robot") == 0
        assert value(s, "frame_queue_depth", role="profiler") == 0   # a required role, idle

        assert ledger.claim("robot", "w-1", lease_seconds=1.0) is not None
        s = scrape(http)
        assert value(s, "frame_queue_depth", role="robot") == 0
        assert value(s, "frame_commands_in_flight", role="robot") == 1
        assert value(s, "frame_lease_expiries_total", role="robot") == 0

        time.sleep(1.1)                      # w-1's lease runs out: the command is claimable
        assert value(scrape(http), "frame_queue_depth", role="robot") == 1
        again = ledger.claim("robot", "w-2", lease_seconds=30)
        assert again is not None and again.attempt == 2
        s = scrape(http)
        assert value(s, "frame_lease_expiries_total", role="robot") == 1
        assert value(s, "frame_commands_in_flight", role="robot") == 1
        assert value(s, "frame_queue_depth", role="robot") == 0

        ledger.append("episode-q", 1, [NewEvent("Done", {})], complete=("cmd-q1",
                                                                         again.lease_token))
        s = scrape(http)
        assert value(s, "frame_queue_oldest_age_seconds", role="robot") == 0
        assert value(s, "frame_lease_expiries_total", role="robot") == 1   # a counter stays
        assert value(s, "frame_ledger_head_position") == ledger.read_all(0)[-1].position


def test_readyz_is_503_naming_the_database_when_it_is_unreachable(tmp_path: Path) -> None:
    url = "postgresql+psycopg://postgres@127.0.0.1:1/none?connect_timeout=1"
    container = bootstrap(Settings(data_dir=tmp_path, database_url=url))
    with serve_in_thread(container, roles=()) as client:
        r = client.get("/readyz")
    container.close()
    assert r.status_code == 503
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["status"] == 503 and body["type"] == "urn:frame:problem:not-ready"
    checks = body["checks"]
    assert checks["database"]["status"] == "failed"
    assert "unreachable" in checks["database"]["reason"]
    assert {checks["migrations"]["status"], checks["workers"]["status"]} == {"failed"}
    assert "database" in body["detail"]


def test_readyz_is_503_naming_the_migrations_when_the_schema_is_behind(
        tmp_path: Path, ledger_url: str) -> None:
    container = bootstrap(Settings(data_dir=tmp_path, database_url=ledger_url, ready_roles=""))
    try:
        with serve_in_thread(container, roles=()) as client:
            ready = client.get("/readyz")
            assert ready.status_code == 200, ready.text
            assert ready.json()["status"] == "ready"
            assert ready.json()["checks"]["migrations"]["detail"] == "at 0002_worker_heartbeats"

            downgrade(container.ledger.engine, "-1")
            r = client.get("/readyz")
    finally:
        container.close()
    assert r.status_code == 503, r.text
    checks = r.json()["checks"]
    assert checks["database"]["status"] == "ok" and checks["workers"]["status"] == "ok"
    assert checks["migrations"] == {
        "status": "failed",
        "reason": "database at 0001_ledger, this code expects 0002_worker_heartbeats"}


def start(worker: Worker) -> threading.Thread:
    thread = threading.Thread(target=worker.run, name=worker.worker_id, daemon=True)
    thread.start()
    return thread


def wait_for(client: httpx.Client, status: int, timeout: float = 10) -> dict[str, Any]:
    deadline = time.monotonic() + timeout
    while True:
        r = client.get("/readyz")
        if r.status_code == status or time.monotonic() > deadline:
            assert r.status_code == status, r.text
            return dict(r.json())
        time.sleep(0.05)


def test_readyz_needs_a_heartbeating_worker_of_each_required_role(container: Container) -> None:
    workers = {r: build_worker(r, container, worker_id=f"{r}-t") for r in ("robot", "profiler")}
    threads: dict[str, threading.Thread] = {}
    try:
        with serve_in_thread(container) as http:
            none = wait_for(http, 503)["checks"]["workers"]
            assert none["reason"] == ("no worker heartbeat within 1.5 s for robot (never seen), "
                                      "profiler (never seen)")
            threads["robot"] = start(workers["robot"])
            robot_only = wait_for(http, 503)
            deadline = time.monotonic() + 10
            while "robot" in robot_only["checks"]["workers"]["reason"]:
                assert time.monotonic() < deadline, robot_only
                robot_only = wait_for(http, 503)
            assert robot_only["checks"]["workers"]["reason"].endswith("profiler (never seen)")

            threads["profiler"] = start(workers["profiler"])
            ready = wait_for(http, 200)
            assert ready["checks"]["workers"] == {"status": "ok",
                                                  "detail": "robot: 1 alive, profiler: 1 alive"}
            time.sleep(1.1)                  # a few beats later the rows are still fresh
            s = scrape(http)
            assert value(s, "frame_workers_alive", role="robot") == 1
            age = value(s, "frame_worker_last_heartbeat_age_seconds", role="robot",
                        worker_id="robot-t")
            assert 0 <= age <= 1.5
            [robot] = [b for b in container.ledger.heartbeats() if b.worker_id == "robot-t"]
            assert robot.commands_done == 0 and robot.current_command_id is None
            assert robot.last_seen_at > robot.started_at   # refreshed, not just written once

            workers["robot"].stop.set()      # a clean stop removes the row at once
            threads.pop("robot").join(10)
            gone = wait_for(http, 503)["checks"]["workers"]["reason"]
            assert gone == "no worker heartbeat within 1.5 s for robot (never seen)"

            # A worker that died without cleaning up: its row stays and ages.
            past = Ledger(container.settings.resolved_database_url, create_schema=False,
                          clock=lambda: datetime.now(UTC) - timedelta(seconds=60))
            try:
                past.record_heartbeat(worker_id="robot-dead", role="robot", host="h", pid=9,
                                      started_at=past.now(), commands_done=4,
                                      current_command_id="cmd-x")
            finally:
                past.dispose()
            stale = wait_for(http, 503)["checks"]["workers"]["reason"]
            assert stale == "no worker heartbeat within 1.5 s for robot (last seen 60 s ago)"
            s = scrape(http)
            assert value(s, "frame_worker_last_heartbeat_age_seconds", role="robot",
                         worker_id="robot-dead") == pytest.approx(60, abs=5)
            assert value(s, "frame_workers_alive", role="robot") == 0
            assert value(s, "frame_workers_alive", role="profiler") == 1
    finally:
        for role, thread in threads.items():
            workers[role].stop.set()
            thread.join(10)


# --- worker processes logging JSON through one episode ------------------------------------------


@dataclass
class ProcessRun:
    """What the processes run wrote and answered."""

    episode_id: str
    events: list[dict[str, Any]]
    ready: dict[str, Any]
    samples: Samples
    after_stop: dict[str, Any]
    logs: dict[str, Path]


@pytest.fixture(scope="module")
def process_run(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ProcessRun]:
    data = tmp_path_factory.mktemp("ops-processes")
    env = service_env(data, None, {"FRAME_LOG_FORMAT": "json", "FRAME_HEARTBEAT_SECONDS": "0.5",
                                   "FRAME_POLL_SECONDS": "0.2", "FRAME_LEASE_SECONDS": "5"})
    api, base = start_api(env, data / "logs" / "api.log")
    logs = {"api": data / "logs" / "api.log"}
    workers = {}
    try:
        for role in (*CELL_ROLES, "notifier"):    # every role /readyz requires by default
            logs[role] = data / "logs" / f"{role}.log"
            if role == "robot":     # the flag; the others take FRAME_LOG_FORMAT
                workers[role] = spawn(["worker", "--role", role, "--log-format", "json"],
                                      {**env, "FRAME_LOG_FORMAT": "text"}, logs[role])
            else:
                workers[role] = start_worker(role, env, logs[role])
        container = bootstrap(Settings(data_dir=data))
        try:
            with serve_in_thread(container) as local:   # only to issue a key into the ledger
                token = local.headers["authorization"]
        finally:
            container.close()
        SimWorld(data / "sim-world.sqlite").place(new_part(
            "P-ops", spec_document(), specimen_document("conforming"), "A-up.E-left", 5, None))
        with httpx.Client(base_url=base, timeout=30,
                          headers={"authorization": token}) as http:
            ready = wait_for(http, 200, timeout=60)
            r = http.post("/v1/specifications", content=(SPECS / "cube-l1.yaml").read_bytes(),
                          headers={"content-type": "application/yaml"})
            r = http.post("/v1/work-orders", json={
                "order_id": "WO-ops-proc", "specification": r.json()["revision"],
                "instruction": INSTRUCTION, "part_serial": "P-ops"})
            assert r.status_code == 201, r.text
            episode = r.json()["episode_id"]
            deadline = time.monotonic() + 120
            while not http.get(f"/v1/episodes/{episode}").json()["closed"]:
                assert time.monotonic() < deadline, "episode did not close"
                time.sleep(0.2)
            events = http.get(f"/v1/episodes/{episode}/events").json()
            samples = scrape(http)
            for proc in workers.values():
                assert stop(proc) == 0
            after_stop = wait_for(http, 503)
        yield ProcessRun(episode, events, ready, samples, after_stop, logs)
    finally:
        for proc in workers.values():
            stop(proc)
        stop(api)


def log_lines(path: Path) -> list[dict[str, Any]]:
    lines = path.read_text(encoding="utf-8").splitlines()
    parsed = []
    for line in lines:
        try:
            parsed.append(json.loads(line))
        except json.JSONDecodeError:
            pytest.fail(f"{path.name}: not a JSON line: {line!r}")
    return parsed


@pytest.mark.slow
def test_readyz_is_ready_with_worker_processes_and_not_once_they_stop(
        process_run: ProcessRun) -> None:
    assert process_run.ready["status"] == "ready"
    assert process_run.ready["checks"]["workers"]["status"] == "ok"
    reason = process_run.after_stop["checks"]["workers"]["reason"]
    assert "robot (never seen)" in reason and "model (never seen)" in reason


@pytest.mark.slow
def test_metrics_from_worker_processes_count_the_episode(process_run: ProcessRun) -> None:
    s = process_run.samples
    assert value(s, "frame_episodes_total", outcome="PASS", method="frame") == 1
    assert value(s, "frame_episodes_open") == 0
    for role in CELL_ROLES:
        assert value(s, "frame_workers_alive", role=role) == 1
        assert value(s, "frame_queue_depth", role=role) == 0
    looks = [e for e in process_run.events if e["type"] == "LookObserved"]
    assert value(s, "frame_action_duration_seconds_count", action="LOOK") == len(looks)


@pytest.mark.slow
def test_every_log_line_is_json_and_a_commands_lines_carry_its_ids(
        process_run: ProcessRun) -> None:
    for name, path in process_run.logs.items():
        for line in log_lines(path):
            assert {"ts", "level", "logger", "message"} <= set(line), (name, line)
            assert datetime.fromisoformat(line["ts"]).utcoffset() == timedelta(0)
    dispatched = {e["payload"]["command_id"]: e["payload"]["role"] for e in process_run.events
                  if e["type"] == "ActionDispatched"}
    assert set(dispatched.values()) == set(CELL_ROLES)
    by_command: dict[str, list[dict[str, Any]]] = {}
    for role in CELL_ROLES:
        for line in log_lines(process_run.logs[role]):
            assert line.get("role") in (role, None)
            if "command_id" in line:
                by_command.setdefault(line["command_id"], []).append(line)
    assert set(by_command) == set(dispatched)
    for command_id, lines in by_command.items():
        assert {ln["episode_id"] for ln in lines} == {process_run.episode_id}
        assert {ln["role"] for ln in lines} == {dispatched[command_id]}
        messages = " | ".join(ln["message"] for ln in lines)
        assert "claimed" in messages and "recorded" in messages, messages


# --- the formatters themselves ------------------------------------------------------------------


def record(message: str, exc: BaseException | None = None) -> logging.LogRecord:
    """A record as a logger makes it, passed through the context filter."""
    info = (type(exc), exc, exc.__traceback__) if exc else None
    rec = logging.LogRecord("app.test", logging.ERROR, __file__, 1, message, (), info)
    ContextFilter().filter(rec)
    return rec


def test_a_json_line_holds_the_context_ids_and_the_traceback_on_one_line() -> None:
    try:
        raise ValueError("bad\nscan")
    except ValueError as exc:
        with log_context(episode_id="ep-1", command_id="ep-1.c0003"):
            with log_context(role="profiler"):
                inner = record("two\nlines", exc)
            outer = record("after")
    line = JsonFormatter().format(inner)
    assert "\n" not in line
    doc = json.loads(line)
    assert doc["message"] == "two\nlines" and doc["level"] == "ERROR"
    assert doc["logger"] == "app.test" and doc["ts"].endswith("Z")
    assert (doc["episode_id"], doc["command_id"], doc["role"]) == ("ep-1", "ep-1.c0003",
                                                                   "profiler")
    assert "worker_id" not in doc
    assert "ValueError: bad\nscan" in doc["exc_info"] and "Traceback" in doc["exc_info"]
    assert "role" not in json.loads(JsonFormatter().format(outer))     # the inner block ended
    assert "episode_id" not in json.loads(JsonFormatter().format(record("later")))


def test_a_text_line_appends_the_context_ids_and_bad_settings_are_refused() -> None:
    with log_context(command_id="c-1", worker_id="robot@h:1"):
        line = TextFormatter().format(record("claimed"))
    assert line.endswith("ERROR app.test claimed [command_id=c-1 worker_id=robot@h:1]")
    assert TextFormatter().format(record("plain")).endswith("ERROR app.test plain")
    with pytest.raises(ValueError, match="'json' or 'text'"):
        configure_logging("xml")
    with pytest.raises(ValueError, match="unknown log level"):
        configure_logging("json", "LOUD")
    with pytest.raises(ValueError, match="unknown log context fields: order"), log_context(
            order="WO-1"):
        raise AssertionError("a log context took a field it does not know")
