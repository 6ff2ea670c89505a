"""Grounding through the HTTP API with worker processes: the warped face is measured, an
instruction naming nothing the specification inspects is refused before anything is stored,
and replay reads every grounding again with the lexicon revision its event pinned."""

from __future__ import annotations

import subprocess
import sys

import pytest

from app import lexicons
from app.ledger import Ledger
from app.sim.world import SimWorld, new_part
from tests.e2e.conftest import RunningService
from tests.factories import spec_document, specimen_document

pytestmark = pytest.mark.slow
WARPING = "Look for warping of the face that carries the bolt holes."


def head(service: RunningService) -> int:
    ledger = Ledger(service.database_url, create_schema=False)
    try:
        rows = ledger.read_all(0, limit=1_000_000)
        return rows[-1].position if rows else 0
    finally:
        ledger.dispose()


def test_the_warped_bolt_face_is_measured_and_fails(service: RunningService) -> None:
    # a cube whose bolt-hole face bows 0.060 mm against a 0.030 mm flatness limit: the
    # vocabulary grounder matched "bolt holes" only and released it as PASS
    warped = specimen_document("conforming")
    warped["regions"]["face_A"]["flatness_bow_mm"] = 0.060
    SimWorld(service.data_dir / "sim-world.sqlite").place(
        new_part("S-WARP", spec_document(), warped, "A-up.E-left", 5, None))
    with service.client() as http:
        rev = service.register(http, "cube-l1")
        r = http.post("/v1/work-orders", json={
            "order_id": "WO-WARP", "specification": rev, "instruction": WARPING,
            "part_serial": "S-WARP"})
        assert r.status_code == 201, r.text
        episode = r.json()["episode_id"]
        assert service.wait_closed(http, episode)["outcome"] == "NO-PASS"
        events = http.get(f"/v1/episodes/{episode}/events").json()
        by_type = {e["type"]: e["payload"] for e in events}
        grounded = by_type["InstructionGrounded"]
        assert grounded["grounder"] == "embedded-v2"
        assert grounded["lexicon"] == lexicons.load().label
        relation = [s for s in grounded["explanation"] if s["as"] == "region"]
        assert relation and relation[0]["targets"] == ["face_A"]
        assert "A-FLAT" in by_type["ScopeExpanded"]["requirements"]
        report = http.get(f"/v1/episodes/{episode}/report").json()
        status = {q["id"]: q["status"] for q in report["requirements"]}
        assert status["A-FLAT"] == "NONCONFORMING"
    rep = subprocess.run([sys.executable, "-m", "app", "replay", episode, "--data-dir",
                          str(service.data_dir), "--database-url", service.database_url],
                         capture_output=True, text=True, timeout=120, env=service.env)
    assert rep.returncode == 0, rep.stderr
    assert " 0 divergence(s); outcome NO-PASS" in rep.stdout


def test_an_instruction_naming_nothing_inspected_is_refused_and_nothing_is_stored(
        service: RunningService) -> None:
    with service.client() as http:
        rev = service.register(http, "cube-l1")
        before = head(service)
        for text, word in (("Please paint face A blue.", "paint"),
                           ("Check the colour of the part", "colour")):
            r = http.post("/v1/work-orders", json={
                "order_id": f"WO-{word}", "specification": rev, "instruction": text,
                "part_serial": "S001"})
            assert r.status_code == 422, r.text
            assert r.headers["content-type"].startswith("application/problem+json")
            body = r.json()
            assert body["type"].endswith("instruction-not-groundable")
            assert word in body["detail"] and body["unexplained"] == [word]
            assert "A-FLAT" in body["inspectable"]
            assert body["errors"][0]["field"] == "instruction"
            assert http.get(f"/v1/work-orders/WO-{word}").status_code == 404
        blank = http.post("/v1/work-orders", json={
            "order_id": "WO-blank", "specification": rev, "instruction": "   ",
            "part_serial": "S001"})
        assert blank.status_code == 422, blank.text
        assert head(service) == before
