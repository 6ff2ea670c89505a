"""Acceptance: an inspection of every part family runs through the API and worker processes.

For the L1 workpiece of each family (cube/block, stepped block, cylinder, bracket), one task
whose scope spans two faces is started where not all of them are scannable (for the block and
stepped block: none), so the episode must LOOK, reorient, verify by LOOK and scan each face.
Its reference-PASS specification must end PASS and its reference-FAIL specification NO-PASS
on exactly the moved requirement; all eight episodes run concurrently on one service.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from app.sim.world import SimWorld, new_part
from app.world import Task, Workpiece, load_world, scope_levels
from bench.world.run import start_configuration
from tests.e2e.conftest import RunningService, _start

pytestmark = pytest.mark.slow


@pytest.fixture
def pg_service(tmp_path: Path, pg_database_url: str) -> Iterator[RunningService]:
    """The service on the production ledger (both back-ends are covered by the verdict tests)."""
    yield from _start(tmp_path, pg_database_url, 0.0)


def two_face_task(w: Workpiece) -> Task:
    """The first task of an object whose scope needs two faces."""
    return next(t for t in w.entry.tasks if len(scope_levels(w.index, t.scope)[0]) >= 2)


def upload(http: httpx.Client, document: dict) -> str:
    r = http.post("/v1/specifications", json=document)
    assert r.status_code in (200, 201), r.text
    return str(r.json()["revision"])


def test_every_family_inspects_two_faces_with_reorientation(pg_service: RunningService) -> None:
    service = pg_service
    pieces = [w for w in load_world() if w.entry.level == "L1"]
    assert sorted(w.entry.family for w in pieces) == ["bracket", "cube", "cylinder",
                                                      "stepped_block"]
    world = SimWorld(service.data_dir / "sim-world.sqlite")
    expected: dict[str, tuple[Workpiece, Task, str]] = {}
    with service.client() as http:
        for w in pieces:
            task = two_face_task(w)
            start = start_configuration(w, task)
            faces, _, _ = scope_levels(w.index, task.scope)
            assert faces - set(w.index.scannable(start)), "some face must need a reorientation"
            for kind, document in zip(("pass", "fail"), w.pair(task.id), strict=True):
                serial = f"{w.name}-{task.id}-{kind}"
                world.place(new_part(serial, document, dict(w.specimen_document), start, 17))
                r = http.post("/v1/work-orders", json={
                    "order_id": f"WO-{serial}", "specification": upload(http, document),
                    "instruction": task.instruction, "part_serial": serial})
                assert r.status_code == 201, r.text
                expected[r.json()["episode_id"]] = (w, task, kind)
        for episode, (w, task, kind) in expected.items():
            state = service.wait_closed(http, episode, timeout=400)
            report = http.get(f"/v1/episodes/{episode}/report").json()
            failed = {r["id"] for r in report["requirements"] if r["status"] == "NONCONFORMING"}
            assert {r["id"] for r in report["requirements"]} == set(task.scope)
            if kind == "pass":
                assert state["outcome"] == "PASS", (w.name, task.id, state)
                assert not failed
            else:
                assert state["outcome"] == "NO-PASS", (w.name, task.id, state)
                assert failed == {task.fail}
            events = http.get(f"/v1/episodes/{episode}/events").json()
            types = [e["type"] for e in events]
            scanned = {e["payload"]["region"] for e in events if e["type"] == "ScanAcquired"}
            assert scope_levels(w.index, task.scope)[0] <= scanned, (w.name, scanned)
            assert "ReorientVerified" in types, (w.name, types)
