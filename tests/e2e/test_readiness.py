"""/readyz of a running service: ready once a worker of every role heartbeats, not ready when
one role's last worker stops — the notifier included, which runs its own delivery loop."""

from __future__ import annotations

import time

import httpx

from app.processes import stop
from tests.e2e.conftest import RunningService


def ready(base: str) -> httpx.Response:
    return httpx.get(base + "/readyz", timeout=10)


def wait_for(base: str, status: int, timeout: float = 30) -> httpx.Response:
    deadline = time.monotonic() + timeout
    while True:
        r = ready(base)
        if r.status_code == status or time.monotonic() > deadline:
            return r
        time.sleep(0.25)


def test_ready_with_every_role_and_not_without_the_notifier(service: RunningService) -> None:
    r = wait_for(service.base, 200)
    assert r.status_code == 200, r.text
    workers = r.json()["checks"]["workers"]
    assert workers["status"] == "ok"
    for role in ("robot", "profiler", "model", "notifier"):
        assert role in workers["detail"], workers
    stop(service.workers.pop("notifier"))     # a clean stop removes its heartbeat row
    r = wait_for(service.base, 503)
    assert r.status_code == 503, r.text
    body = r.json()
    assert body["checks"]["workers"]["status"] == "failed"
    assert "notifier" in body["checks"]["workers"]["reason"]
    assert body["checks"]["database"]["status"] == body["checks"]["migrations"]["status"] == "ok"
    service.restart_worker("notifier")
    assert wait_for(service.base, 200).status_code == 200
