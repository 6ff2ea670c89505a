"""Acceptance: a worker killed with SIGKILL while holding a command loses nothing."""

from __future__ import annotations

import signal
import time
from collections import Counter

import pytest

from app.ledger import Ledger
from tests.e2e.conftest import RunningService

pytestmark = pytest.mark.slow
INSTRUCTION = "Verify the bolt pattern is ready for assembly"


def wait_for_claimed(ledger: Ledger, command_type: str, timeout: float = 120) -> str:
    """The id of a command of this type as soon as a worker holds it."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for cmd in ledger.pending_commands():
            if cmd.type == command_type and ledger.command_status(cmd.command_id) == "claimed":
                return cmd.command_id
        time.sleep(0.05)
    raise AssertionError(f"no {command_type} command was claimed within {timeout} s")


def test_sigkilled_profiler_and_robot_do_not_change_the_verdict(slow_service: RunningService
                                                               ) -> None:
    svc = slow_service
    svc.place("S001-k", "conforming")
    ledger = Ledger(svc.database_url, create_schema=False)
    try:
        with svc.client() as http:
            rev = svc.register(http, "cube-l1")
            r = http.post("/v1/work-orders", json={
                "order_id": "WO-KILL", "specification": rev, "instruction": INSTRUCTION,
                "part_serial": "S001-k"})
            episode = r.json()["episode_id"]

            scan_id = wait_for_claimed(ledger, "Scan")
            svc.workers["profiler"].send_signal(signal.SIGKILL)
            svc.workers["profiler"].wait()
            svc.restart_worker("profiler")

            reorient_id = wait_for_claimed(ledger, "Reorient")
            svc.workers["robot"].send_signal(signal.SIGKILL)
            svc.workers["robot"].wait()
            svc.restart_worker("robot")

            state = svc.wait_closed(http, episode)
            events = http.get(f"/v1/episodes/{episode}/events").json()
    finally:
        ledger.dispose()
    assert state["outcome"] == "PASS"
    by_type = Counter(e["type"] for e in events)
    scans = Counter(e["payload"]["command_id"] for e in events if e["type"] == "ScanAcquired")
    assert scans[scan_id] == 1 and max(scans.values()) == 1
    admitted = Counter(e["payload"]["requirement"] for e in events
                       if e["type"] == "EvidenceAdmitted")
    assert max(admitted.values()) == 1 and len(admitted) == len(state["scope"])
    interrupted = [e for e in events if e["type"] == "ReorientInterrupted"]
    assert [e["payload"]["command_id"] for e in interrupted] == [reorient_id]
    after = [e["type"] for e in events[events.index(interrupted[0]):]]
    assert after.index("CorrespondenceReleased") < after.index("ScanAcquired")
    assert by_type["EpisodeClosed"] == 1
