"""Acceptance: MES callbacks through the outbox, retried until acknowledged, each attempt on record.

The MES is a real HTTP server on loopback that refuses the first deliveries; the service is the
API and one worker per role (the notifier among them) as OS processes, on SQLite and PostgreSQL.
"""

from __future__ import annotations

import json
import signal
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import httpx
import pytest

from app.bootstrap import Settings, bootstrap
from app.domain.episode import events as ev
from app.harness import InProcessCell
from app.ledger import FileBlobStore, Ledger, RecordedEvent, UnknownCommand
from app.mes import callback_stream, delivery_id_for
from app.processes import free_port
from app.service import episode_id_for
from app.sim.world import SimFaults, new_part
from app.workers.notifier import CallbackPolicy, Notifier
from tests.e2e.conftest import RunningService
from tests.factories import spec_document, specimen_document
from tests.http import serve_in_thread

pytestmark = pytest.mark.slow
INSTRUCTION = "Verify the bolt pattern is ready for assembly"


@dataclass
class Delivery:
    """One request the MES received, and what it answered."""

    path: str
    headers: dict[str, str]
    body: bytes
    received: float
    answered: int


@dataclass
class Script:
    """How the MES answers on one path: `refuse` times `status` (with Retry-After), then 200."""

    refuse: int
    status: int = 503
    retry_after: str | None = None


@dataclass
class Receiver:
    """A loopback MES that refuses the first deliveries of each scripted path."""

    scripts: dict[str, Script]
    received: list[Delivery] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)
    base: str = ""

    def on(self, path: str) -> list[Delivery]:
        """Requests received on one path, in arrival order."""
        with self.lock:
            return [d for d in self.received if d.path == path]

    def wait_accepted(self, path: str, timeout: float = 60) -> list[Delivery]:
        """Wait until a delivery on `path` was answered 200."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            got = self.on(path)
            if any(d.answered == 200 for d in got):
                return got
            time.sleep(0.05)
        raise AssertionError(f"no accepted delivery on {path} within {timeout} s: {self.on(path)}")


@pytest.fixture
def mes() -> Iterator[Receiver]:
    """The receiver, serving on an ephemeral loopback port for one test."""
    receiver = Receiver({"/mes/refuse-three": Script(3),
                         "/mes/slow": Script(2, 503, "3"),
                         "/mes/gone": Script(1_000, 410),
                         "/mes/later": Script(1, 429, "2")})

    class Handler(BaseHTTPRequestHandler):
        def do_POST(self) -> None:  # noqa: N802 - the http.server hook name
            body = self.rfile.read(int(self.headers.get("content-length", "0")))
            with receiver.lock:
                script = receiver.scripts.get(self.path, Script(0, 404))
                before = sum(1 for d in receiver.received if d.path == self.path)
                status = script.status if before < script.refuse or script.status == 404 else 200
                receiver.received.append(Delivery(
                    self.path, {k.lower(): v for k, v in self.headers.items()}, body,
                    time.monotonic(), status))
            self.send_response(status)
            if status != 200 and script.retry_after:
                self.send_header("Retry-After", script.retry_after)
            payload = b'{"ok":true}' if status == 200 else b"busy, try later"
            self.send_header("content-length", str(len(payload)))
            self.end_headers()
            self.wfile.write(payload)

        def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 - base signature
            return

    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    receiver.base = f"http://127.0.0.1:{server.server_address[1]}"
    try:
        yield receiver
    finally:
        server.shutdown()
        server.server_close()
        thread.join()


def _order(http: Any, order_id: str, rev: str, serial: str, callback: str | None) -> str:
    body: dict[str, Any] = {"order_id": order_id, "specification": rev,
                            "instruction": INSTRUCTION, "part_serial": serial}
    if callback is not None:
        body["callback_url"] = callback
    r = http.post("/v1/work-orders", json=body)
    assert r.status_code == 201, r.text
    return str(r.json()["episode_id"])


def _attempts(ledger: Ledger, episode: str) -> list[RecordedEvent]:
    return ledger.read_stream(callback_stream(episode))


def test_a_receiver_refusing_three_deliveries_gets_the_outcome_once_and_the_ledger_shows_each(
        service: RunningService, mes: Receiver) -> None:
    service.place("S001-cb", "conforming")
    service.place("S001-plain", "conforming")
    path = "/mes/refuse-three"
    ledger = Ledger(service.database_url, create_schema=False)
    try:
        with service.client() as http:
            rev = service.register(http, "cube-l1")
            episode = _order(http, "WO-CB/1", rev, "S001-cb", mes.base + path)
            plain = _order(http, "WO-PLAIN", rev, "S001-plain", None)
            state = service.wait_closed(http, episode)
            service.wait_closed(http, plain)
            got = mes.wait_accepted(path)
            time.sleep(2.0)       # several backoff periods: nothing may follow the acceptance
            got = mes.on(path)

            assert [d.answered for d in got] == [503, 503, 503, 200]
            assert [d.headers["x-frame-delivery"] for d in got] == ["1", "2", "3", "4"]
            assert {d.headers["idempotency-key"] for d in got} == {delivery_id_for(episode)}
            assert len({d.body for d in got}) == 1, "every attempt POSTs the same body"
            body = json.loads(got[-1].body)
            assert body["event"] == "inspection.completed"
            assert (body["order_id"], body["episode_id"]) == ("WO-CB/1", episode)
            assert body["delivery_id"] == delivery_id_for(episode)
            assert body["outcome"] == state["outcome"] == "PASS"
            assert body["verdict"]["verdict"] == "PASS" and body["verdict"]["authorized_by"]
            assert body["sorted_to"] == state["sorted_to"] and body["part_serial"] == "S001-cb"
            assert body["specification"] == rev
            assert body["report_url"] == f"{service.base}/v1/episodes/{episode}/report"
            report = http.get(body["report_url"])
            assert report.status_code == 200 and report.json()["outcome"] == "PASS"

            recorded = _attempts(ledger, episode)
            assert [e.type for e in recorded] == ["CallbackAttemptFailed"] * 3 + [
                "CallbackDelivered"]
            assert [e.payload["attempt"] for e in recorded] == [1, 2, 3, 4]
            assert [e.payload["status_code"] for e in recorded] == [503, 503, 503, 200]
            assert [e.payload["next_attempt_in_s"] for e in recorded[:3]] == [0.2, 0.4, 0.8]
            assert all("503" in e.payload["error"] for e in recorded[:3])
            assert ledger.command_status(delivery_id_for(episode)) == "done"

            order = http.get("/v1/work-orders/WO-CB/1")
            assert order.status_code == 200, order.text
            detail = order.json()
            assert (detail["episode_id"], detail["outcome"], detail["closed"]) == (
                episode, "PASS", True)
            assert detail["callback_url"] == mes.base + path
            assert detail["callback_state"] == "delivered"
            assert [(c["attempt"], c["result"], c["status_code"]) for c in detail["callbacks"]] == [
                (1, "failed", 503), (2, "failed", 503), (3, "failed", 503),
                (4, "delivered", 200)]
            assert [c["position"] for c in detail["callbacks"]] == [e.position for e in recorded]
            listed = http.get(f"/v1/episodes/{episode}/callbacks").json()
            assert listed["state"] == "delivered" and listed["attempts"] == detail["callbacks"]

            without = http.get("/v1/work-orders/WO-PLAIN").json()
            assert (without["callback_state"], without["callbacks"]) == ("none", [])
            assert _attempts(ledger, plain) == []
            with pytest.raises(UnknownCommand):
                ledger.command_status(delivery_id_for(plain))
            # keys, orders, callback attempts and blobs: the whole ledger still proves itself
            verified = ledger.verify(FileBlobStore(service.data_dir / "blobs"))
            assert verified.ok, verified.problems
    finally:
        ledger.dispose()
    assert len(mes.received) == 4, "the order without a callback_url was never POSTed"


def test_a_notifier_killed_mid_backoff_is_replaced_and_still_delivers_exactly_once(
        service: RunningService, mes: Receiver) -> None:
    service.place("S001-kill", "conforming")
    path = "/mes/slow"       # refuses twice with Retry-After: 3, so the notifier waits 3 s
    ledger = Ledger(service.database_url, create_schema=False)
    try:
        with service.client() as http:
            rev = service.register(http, "cube-l1")
            episode = _order(http, "WO-CB-KILL", rev, "S001-kill", mes.base + path)
            service.wait_closed(http, episode)
            deadline = time.monotonic() + 60
            while not _attempts(ledger, episode):
                assert time.monotonic() < deadline, "no delivery attempt recorded"
                time.sleep(0.02)
            service.workers["notifier"].send_signal(signal.SIGKILL)
            service.workers["notifier"].wait()
            assert len(mes.on(path)) == 1, "killed within the 3 s backoff after attempt 1"
            service.restart_worker("notifier")

            got = mes.wait_accepted(path)
            time.sleep(1.5)
            got = mes.on(path)
            recorded = _attempts(ledger, episode)
            detail = http.get("/v1/work-orders/WO-CB-KILL").json()
    finally:
        ledger.dispose()
    assert [d.answered for d in got] == [503, 503, 200]
    assert [d.headers["x-frame-delivery"] for d in got] == ["1", "2", "3"]
    assert got[1].received - got[0].received >= 2.9, "the replacement honoured Retry-After"
    assert [e.type for e in recorded] == ["CallbackAttemptFailed"] * 2 + ["CallbackDelivered"]
    assert [e.payload["attempt"] for e in recorded] == [1, 2, 3]
    assert [e.payload["next_attempt_in_s"] for e in recorded[:2]] == [3.0, 3.0]
    assert detail["callback_state"] == "delivered" and len(detail["callbacks"]) == 3


@pytest.fixture
def api(tmp_path: Path, ledger_url: str) -> Iterator[tuple[httpx.Client, str]]:
    """The API alone over real HTTP, with an allow-list of callback hosts; (client, revision)."""
    container = bootstrap(Settings(data_dir=tmp_path, database_url=ledger_url,
                                   callback_allowed_hosts="mes.plant.example, *.cells.example"))
    try:
        rev = container.catalog.register(spec_document())[0].revision
        with serve_in_thread(container) as http:
            yield http, rev
    finally:
        container.close()


def test_bad_callback_urls_and_unknown_orders_are_problems(api: tuple[httpx.Client, str]
                                                           ) -> None:
    http, rev = api
    order = {"order_id": "WO-URL", "specification": rev, "instruction": INSTRUCTION,
             "part_serial": "S-url"}
    for url, says in (("ftp://mes.plant.example/cb", "scheme"),
                      ("not a url", "URL"),
                      ("http://user:secret@mes.plant.example/cb", "credentials"),
                      ("http://mes.plant.example/" + "x" * 2000, "2000"),
                      ("http://127.0.0.1:9/cb", "127.0.0.1"),
                      ("https://cells.example/cb", "cells.example")):
        r = http.post("/v1/work-orders", json={**order, "callback_url": url})
        assert r.status_code == 422, (url, r.text)
        assert r.headers["content-type"] == "application/problem+json"
        problem = r.json()
        assert problem["errors"][0]["field"] == "callback_url", problem
        assert says in problem["detail"], problem
    assert http.get("/v1/work-orders/WO-URL").status_code == 404, "nothing was accepted"
    for n, url in enumerate(("https://mes.plant.example/cb?line=4",
                             "http://a.cells.example:8080/cb")):
        accepted = http.post("/v1/work-orders", json={
            **order, "order_id": f"WO-URL-{n}", "callback_url": url})
        assert accepted.status_code == 201, accepted.text
        detail = http.get(f"/v1/work-orders/WO-URL-{n}").json()
        assert detail["callback_url"] == url and detail["callback_state"] == "awaiting-close"
        assert detail["closed"] is False and detail["callbacks"] == []
    changed = http.post("/v1/work-orders", json={
        **order, "order_id": "WO-URL-0", "callback_url": "https://mes.plant.example/other"})
    assert changed.status_code == 409, "a repeated order id with another callback conflicts"
    missing = http.get("/v1/work-orders/WO-NEVER/POSTED")
    assert missing.status_code == 404
    assert missing.json()["type"] == "urn:frame:problem:work-order-not-found"
    assert "WO-NEVER/POSTED" in missing.json()["detail"]
    no_episode = http.get("/v1/episodes/00000000-0000-0000-0000-000000000000/callbacks")
    assert no_episode.status_code == 404


# ---- the notifier's policy, in-process on a real ledger and a real receiver ---------------------


@pytest.fixture
def cell(tmp_path: Path, ledger_url: str) -> Iterator[InProcessCell]:
    """An in-process cell whose own notifier is left out: each test runs its own policy."""
    cell = InProcessCell(tmp_path, ledger_url)
    own = cell.workers.pop("notifier")
    assert isinstance(own, Notifier)
    own.close()
    try:
        yield cell
    finally:
        cell.close()


def _closed_with_callback(cell: InProcessCell, order_id: str, url: str) -> str:
    rev = cell.register()
    serial = f"P-{order_id}"
    cell.world.place(new_part(serial, spec_document(), specimen_document(), "A-up.E-left", 11,
                              SimFaults()))
    episode, _ = cell.container.service.accept(ev.WorkOrderAccepted(
        episode_id=episode_id_for(order_id), order_id=order_id, specification=rev,
        specification_id="cube-l1", instruction=INSTRUCTION, part_serial=serial,
        callback_url=url))
    cell.run(episode)
    return episode


def _notifier(cell: InProcessCell, **policy: Any) -> Notifier:
    return Notifier("test-notifier", cell.container.ledger, cell.container.service,
                    CallbackPolicy(**{"backoff_base_s": 0.1, "backoff_max_s": 5.0, **policy}),
                    lease_seconds=3, poll_seconds=0.1)


def test_410_gone_abandons_at_once_and_completes_the_command(cell: InProcessCell,
                                                             mes: Receiver) -> None:
    episode = _closed_with_callback(cell, "WO-GONE", mes.base + "/mes/gone")
    notifier = _notifier(cell)
    try:
        assert notifier.run_once() and not notifier.run_once()
    finally:
        notifier.close()
    recorded = _attempts(cell.container.ledger, episode)
    assert [(e.type, e.payload["status_code"]) for e in recorded] == [("CallbackAbandoned", 410)]
    assert recorded[0].payload["reason"] == "the receiver answered 410 Gone"
    assert "busy" in recorded[0].payload["error"], "the refusal's body is kept, cut short"
    assert cell.container.ledger.command_status(delivery_id_for(episode)) == "done"
    assert len(mes.on("/mes/gone")) == 1


def test_an_unreachable_receiver_is_retried_until_the_callback_is_too_old(
        cell: InProcessCell) -> None:
    dead = f"http://127.0.0.1:{free_port()}/cb"      # nothing listens there
    episode = _closed_with_callback(cell, "WO-DEAD", dead)
    notifier = _notifier(cell, max_age_s=1.5, timeout_s=1.0)
    try:
        assert notifier.run_once()
    finally:
        notifier.close()
    recorded = _attempts(cell.container.ledger, episode)
    assert len(recorded) >= 2, "retried before giving up"
    assert [e.type for e in recorded] == ["CallbackAttemptFailed"] * (len(recorded) - 1) + [
        "CallbackAbandoned"]
    assert [e.payload["attempt"] for e in recorded] == list(range(1, len(recorded) + 1))
    assert all(e.payload["status_code"] is None and "Connect" in e.payload["error"]
               for e in recorded)
    assert "within 1.5 s" in recorded[-1].payload["reason"]
    assert cell.container.ledger.command_status(delivery_id_for(episode)) == "done"


def test_a_stopped_notifier_hands_back_its_delivery_and_the_next_honours_retry_after(
        cell: InProcessCell, mes: Receiver) -> None:
    episode = _closed_with_callback(cell, "WO-LATER", mes.base + "/mes/later")
    ledger = cell.container.ledger
    first, second = _notifier(cell), _notifier(cell)
    try:
        worker = threading.Thread(target=first.run_once)
        worker.start()
        deadline = time.monotonic() + 20
        while not _attempts(ledger, episode):
            assert time.monotonic() < deadline
            time.sleep(0.02)
        first.stop.set()                       # as SIGTERM does, in the 2 s Retry-After wait
        worker.join(10)
        assert not worker.is_alive()
        assert ledger.command_status(delivery_id_for(episode)) == "pending"
        assert second.run_once()
    finally:
        first.close()
        second.close()
    got = mes.on("/mes/later")
    assert [d.answered for d in got] == [429, 200]
    assert got[1].received - got[0].received >= 1.9
    recorded = _attempts(ledger, episode)
    assert [(e.type, e.payload["attempt"]) for e in recorded] == [
        ("CallbackAttemptFailed", 1), ("CallbackDelivered", 2)]
    assert recorded[0].payload["next_attempt_in_s"] == 2.0
    assert ledger.command_status(delivery_id_for(episode)) == "done"


def test_a_host_struck_off_the_allow_list_is_abandoned_without_a_post(
        cell: InProcessCell, mes: Receiver) -> None:
    episode = _closed_with_callback(cell, "WO-STRUCK", mes.base + "/mes/refuse-three")
    notifier = _notifier(cell, allowed=("mes.plant.example",))
    try:
        assert notifier.run_once()
    finally:
        notifier.close()
    recorded = _attempts(cell.container.ledger, episode)
    assert [(e.type, e.payload["attempt"]) for e in recorded] == [("CallbackAbandoned", 0)]
    assert "callback_allowed_hosts" in recorded[0].payload["reason"]
    assert mes.received == []
