"""A running service: the API server and one worker per role as real OS processes."""

from __future__ import annotations

import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import pytest

from app.access import LOCAL_OPERATOR, ROLES, AccessService
from app.ledger import Ledger
from app.processes import free_port, service_env, start_api, start_worker, stop
from app.sim.world import SimFaults, SimWorld, new_part
from tests.factories import SPECS, spec_document, specimen_document


@dataclass
class RunningService:
    """Handles on a running service for one test."""

    base: str
    env: dict[str, str]
    data_dir: Path
    database_url: str
    api: subprocess.Popen[bytes]
    workers: dict[str, subprocess.Popen[bytes]] = field(default_factory=dict)
    token: str = ""

    def issue_key(self, *roles: str, label: str = "test") -> str:
        """A fresh API key with these roles (every role if none are named)."""
        ledger = Ledger(self.database_url, create_schema=False)
        try:
            return AccessService(ledger).issue(roles or ROLES, label, LOCAL_OPERATOR)[1]
        finally:
            ledger.dispose()

    def client(self, token: str | None = None) -> httpx.Client:
        """An HTTP client on the API, with a key of every role unless given another token."""
        key = self.token if token is None else token
        headers = {"authorization": f"Bearer {key}"} if key else {}
        return httpx.Client(base_url=self.base, timeout=30, headers=headers)

    def restart_worker(self, role: str) -> None:
        """Start a fresh worker process for a role (after the old one died)."""
        self.workers[role] = start_worker(role, self.env,
                                          self.data_dir / "logs" / f"{role}-{time.time()}.log")

    def place(self, serial: str, specimen: str = "conforming",
              configuration: str = "A-up.E-left", seed: int = 5,
              faults: SimFaults | None = None) -> None:
        """Put a part into the simulated cell the workers share."""
        SimWorld(self.data_dir / "sim-world.sqlite").place(new_part(
            serial, spec_document(), specimen_document(specimen), configuration, seed, faults))

    def register(self, http: httpx.Client, name: str) -> str:
        """Upload a shipped spec as YAML; returns its revision."""
        r = http.post("/v1/specifications", content=(SPECS / f"{name}.yaml").read_bytes(),
                      headers={"content-type": "application/yaml"})
        assert r.status_code in (200, 201), r.text
        return str(r.json()["revision"])

    def wait_closed(self, http: httpx.Client, episode: str, timeout: float = 240) -> dict:
        """Poll an episode until it closes."""
        deadline = time.monotonic() + timeout
        state: dict = {}
        while time.monotonic() < deadline:
            r = http.get(f"/v1/episodes/{episode}")
            if r.status_code == 503:        # the ledger is briefly unreachable: ask again
                time.sleep(0.5)
                continue
            state = r.json()
            if state["closed"]:
                return dict(state)
            time.sleep(0.25)
        raise AssertionError(f"episode {episode} still open after {timeout} s: {state}")


def _start(tmp_path: Path, url: str, time_scale: float) -> Iterator[RunningService]:
    port = free_port()    # known before the API starts: report links in callbacks name it
    env = service_env(tmp_path, url, {"FRAME_LEASE_SECONDS": "3", "FRAME_POLL_SECONDS": "0.2",
                                      "FRAME_SIM_TIME_SCALE": str(time_scale),
                                      "FRAME_PUBLIC_BASE_URL": f"http://127.0.0.1:{port}",
                                      "FRAME_CALLBACK_BACKOFF_BASE_S": "0.2",
                                      "FRAME_CALLBACK_BACKOFF_MAX_S": "5"})
    api, base = start_api(env, tmp_path / "logs" / "api.log", port)
    svc = RunningService(base, env, tmp_path, url, api)
    svc.token = svc.issue_key()
    for role in ("robot", "profiler", "model", "notifier"):
        svc.restart_worker(role)
    try:
        yield svc
    finally:
        for proc in svc.workers.values():
            stop(proc)
        stop(api)


@pytest.fixture
def service(tmp_path: Path, ledger_url: str) -> Iterator[RunningService]:
    """A running service on each ledger back-end, actions instantaneous."""
    yield from _start(tmp_path, ledger_url, 0.0)


@pytest.fixture
def slow_service(tmp_path: Path, ledger_url: str) -> Iterator[RunningService]:
    """A running service whose sim actions take 30 % of their modelled time."""
    yield from _start(tmp_path, ledger_url, 0.3)
