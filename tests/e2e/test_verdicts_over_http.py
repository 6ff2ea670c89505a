"""Acceptance: verdicts through the HTTP API with separate worker processes."""

from __future__ import annotations

import pytest

from tests.e2e.conftest import RunningService

pytestmark = pytest.mark.slow
INSTRUCTION = "Verify the bolt pattern is ready for assembly"


def test_pass_and_fail_specs_and_the_nonconforming_part(service: RunningService) -> None:
    service.place("S001-a", "conforming")
    service.place("S001-b", "conforming")
    service.place("S002-a", "nonconforming")
    with service.client() as http:
        passing = service.register(http, "cube-l1")
        failing = service.register(http, "cube-l1-fail")
        orders = {"WO-PASS": (passing, "S001-a"), "WO-FAILSPEC": (failing, "S001-b"),
                  "WO-NONCONF": (passing, "S002-a")}
        episodes = {}
        for order_id, (rev, serial) in orders.items():
            r = http.post("/v1/work-orders", json={
                "order_id": order_id, "specification": rev, "instruction": INSTRUCTION,
                "part_serial": serial})
            assert r.status_code == 201, r.text
            episodes[order_id] = r.json()["episode_id"]
        again = http.post("/v1/work-orders", json={
            "order_id": "WO-PASS", "specification": passing, "instruction": INSTRUCTION,
            "part_serial": "S001-a"})
        assert again.status_code == 200 and again.json()["episode_id"] == episodes["WO-PASS"]
        outcomes = {o: service.wait_closed(http, e)["outcome"] for o, e in episodes.items()}
        assert outcomes == {"WO-PASS": "PASS", "WO-FAILSPEC": "NO-PASS", "WO-NONCONF": "NO-PASS"}
        assert len(http.get("/v1/episodes").json()) == 3
        report = http.get(f"/v1/episodes/{episodes['WO-FAILSPEC']}/report").json()
        failed = {r["id"] for r in report["requirements"] if r["status"] == "NONCONFORMING"}
        assert failed == {"H4-DIA"}
        for r in report["requirements"]:
            ev = r["evidence"]
            assert ev["scan_sha256"] and ev["spec_region"] == r["region"]
            assert ev["gate"]["score"] >= 0.7 and ev["configuration"]
        events = http.get(f"/v1/episodes/{episodes['WO-NONCONF']}/events").json()
        positions = [e["position"] for e in events]
        assert positions == sorted(positions) and events[0]["type"] == "WorkOrderAccepted"
