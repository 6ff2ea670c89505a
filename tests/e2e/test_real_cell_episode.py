"""Acceptance (issue 7): an episode on a cell whose every device is a protocol fake on loopback
reaches the verdict the simulated cell gives for the same specimen.

The service runs as OS processes (the API, and one worker per role) on a cell configuration
that names only real backends: xArm controllers over the SDK's wire protocol, the LJ-X8000
through its vendor library (the fake, compiled here), RealSense cameras through librealsense,
the VLA over the openpi websocket protocol and the VLM over chat completions. The fakes sense
one simulated part (`tests/fakes/sim_cell.py`); the reference verdict comes from the same
specimen, configuration and seed run on the simulated cell's own handlers.
"""

from __future__ import annotations

import subprocess
import time
from collections import Counter
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from app.access import LOCAL_OPERATOR, ROLES, AccessService
from app.bootstrap import Settings, bootstrap
from app.domain.metrology.scan import scan_from_bytes
from app.domain.metrology.sweep import synchronize_sweep
from app.harness import InProcessCell, spec_document, specimen_document
from app.ledger import Ledger
from app.processes import service_env, start_api, start_worker, stop
from app.sim.world import SimWorld, new_part
from tests.factories import SPECS
from tests.fakes.ljx import build_fake_ljx
from tests.fakes.sim_cell import ROOT, SimBackedCell

pytestmark = pytest.mark.slow
INSTRUCTION = "Verify the bolt pattern is ready for assembly"
CONFIGURATION, SEED = "A-up.E-left", 5
REAL_BACKENDS = {"LookObserved": "xarm+realsense", "ReorientCompleted": "xarm+openpi",
                 "ScanAcquired": "xarm+ljx8000", "PartSorted": "xarm"}


@pytest.fixture(scope="module")
def ljx_library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_fake_ljx(tmp_path_factory.mktemp("ljx-real-cell"))


def conformance(rows: list[dict[str, Any]]) -> dict[str, bool]:
    """Requirement id -> conforming, from a ConformanceEvaluated event's statuses."""
    return {str(r["requirement"]): bool(r["conforming"]) for r in rows}


def timeline(events: list[dict[str, Any]]) -> str:
    """One line per event, for a failure message."""
    def brief(p: dict[str, Any]) -> str:
        keep = {k: v for k, v in p.items() if k in (
            "view", "region", "skill", "reported", "scores", "error", "reason", "verdict",
            "backend", "failures", "requirement", "value_mm", "action", "concepts")}
        return str(keep)[:300]
    return "\n".join(f"{e['position']:>4} {e['type']}: {brief(e['payload'])}" for e in events)


def row_placement_errors_um(cell: SimBackedCell, data_dir: Path, url: str,
                            events: list[dict[str, Any]]) -> np.ndarray:
    """For every row of every stored sweep: its v as the measurement reconstructs it (the
    row's trigger time on the sweep's pose log) less the v the scene rendered it at (µm)."""
    truth = np.array(sorted(cell.scene.rendered))
    container = bootstrap(Settings(data_dir=data_dir, database_url=url))
    try:
        errors = []
        for e in events:
            if e["type"] != "ScanAcquired":
                continue
            for sha in (e["payload"]["scan_sha256"], e["payload"]["reverse_scan_sha256"]):
                if sha is None:
                    continue
                hm, _ = scan_from_bytes(container.blobs.get(sha))
                assert hm.row_time_s is not None
                placed = synchronize_sweep(hm).v_axis_mm
                errors.append((placed - np.interp(hm.row_time_s, truth[:, 0], truth[:, 1]))
                              * 1000.0)
        return np.concatenate(errors)
    finally:
        container.close()


def simulated_reference(data_dir: Path, specimen: str) -> tuple[str, dict[str, bool]]:
    """The simulated cell's verdict and per-requirement conformance for the specimen."""
    cell = InProcessCell(data_dir)
    try:
        episode = cell.run(cell.start("WO-REF", specimen=specimen, configuration=CONFIGURATION,
                                      seed=SEED))
        assert episode.state.outcome is not None
        return episode.state.outcome, conformance([dict(r) for r in episode.state.statuses])
    finally:
        cell.close()


def start_cell_workers(cell: SimBackedCell, cell_path: Path, env: dict[str, str],
                       logs: Path) -> dict[str, subprocess.Popen[bytes]]:
    """One worker process per role on the cell (the notifier needs no device)."""
    workers = {}
    for role in ("robot", "profiler", "model"):
        log = logs / f"{role}.log"
        log.parent.mkdir(parents=True, exist_ok=True)
        with open(log, "ab") as out:
            workers[role] = subprocess.Popen(cell.worker_args(role, cell_path),
                                             env=cell.worker_env(env), stdout=out,
                                             stderr=subprocess.STDOUT, cwd=ROOT)
    workers["notifier"] = start_worker("notifier", env, logs / "notifier.log")
    return workers


def wait_closed(http: httpx.Client, episode: str, workers: dict[str, subprocess.Popen[bytes]],
                logs: Path, timeout: float = 300) -> dict[str, Any]:
    deadline = time.monotonic() + timeout
    state: dict[str, Any] = {}
    while time.monotonic() < deadline:
        for role, proc in workers.items():
            if proc.poll() is not None:
                log = (logs / f"{role}.log").read_text(errors="replace")[-4000:]
                raise AssertionError(f"the {role} worker exited with {proc.returncode}:\n{log}")
        state = http.get(f"/v1/episodes/{episode}").json()
        if state["closed"]:
            return state
        time.sleep(0.5)
    raise AssertionError(f"episode {episode} still open after {timeout} s: {state}")


@pytest.mark.parametrize(("specimen", "backend", "fault"), [
    ("conforming", "sqlite", None),
    ("nonconforming", "postgresql", None),
    # the policy server fails the first skill's second request with its error frame
    ("conforming", "sqlite", "policy_error"),
])
def test_an_episode_on_protocol_fakes_reaches_the_simulated_cells_verdict(
        tmp_path: Path, ljx_library: Path, request: pytest.FixtureRequest, specimen: str,
        backend: str, fault: str | None) -> None:
    outcome, conforming = simulated_reference(tmp_path / "reference", specimen)
    assert outcome == ("PASS" if specimen == "conforming" else "NO-PASS")

    url = str(request.getfixturevalue("pg_database_url" if backend == "postgresql"
                                      else "sqlite_database_url"))
    serial = f"RC-{specimen}"
    world_path = tmp_path / "bench" / "world.sqlite"
    SimWorld(world_path).place(new_part(serial, spec_document(), specimen_document(specimen),
                                        CONFIGURATION, SEED))
    logs = tmp_path / "logs"
    with SimBackedCell(world_path, serial, ljx_library) as cell:
        if fault == "policy_error":
            cell.policy.policy.fail_on = {2}
        cell_path = cell.write_config(tmp_path / "cell.yaml")
        env = service_env(tmp_path / "service", url, {
            "FRAME_LEASE_SECONDS": "30", "FRAME_POLL_SECONDS": "0.2",
            "FRAME_CELL_CONFIG": str(cell_path)})
        api, base = start_api(env, logs / "api.log")
        workers: dict[str, subprocess.Popen[bytes]] = {}
        try:
            workers = start_cell_workers(cell, cell_path, env, logs)
            ledger = Ledger(url, create_schema=False)
            try:
                token = AccessService(ledger).issue(ROLES, "real-cell", LOCAL_OPERATOR)[1]
            finally:
                ledger.dispose()
            with httpx.Client(base_url=base, timeout=30,
                              headers={"authorization": f"Bearer {token}"}) as http:
                r = http.post("/v1/specifications",
                              content=(SPECS / "cube-l1.yaml").read_bytes(),
                              headers={"content-type": "application/yaml"})
                assert r.status_code in (200, 201), r.text
                r = http.post("/v1/work-orders", json={
                    "order_id": f"WO-RC-{specimen}", "specification": r.json()["revision"],
                    "instruction": INSTRUCTION, "part_serial": serial})
                assert r.status_code == 201, r.text
                episode = r.json()["episode_id"]
                state = wait_closed(http, episode, workers, logs)
                events = http.get(f"/v1/episodes/{episode}/events").json()
        finally:
            for proc in workers.values():
                stop(proc)
            stop(api)

    assert state["outcome"] == outcome, timeline(events)
    evaluated = [e for e in events if e["type"] == "ConformanceEvaluated"]
    assert len(evaluated) == 1
    assert conformance(evaluated[0]["payload"]["statuses"]) == conforming
    # every action ran on the real adapters, and the fakes saw them
    kinds = Counter(e["type"] for e in events)
    assert kinds["LookObserved"] >= 3 and kinds["ScanAcquired"] >= 1
    assert kinds["ReorientCompleted"] >= 1 and kinds["ActionFailed"] == 0
    for e in events:
        want = REAL_BACKENDS.get(e["type"])
        if want is not None:
            assert e["payload"]["backend"] == want, e
        if e["type"] == "RegionsMatched":
            assert e["payload"]["model"] == "sim-vlm"
        if e["type"] == "InstructionGrounded":
            assert e["payload"]["backend"] != "embedded"
    reorients = [e["payload"] for e in events if e["type"] == "ReorientCompleted"]
    failed = [r for r in reorients if r["reported"] == "failed"]
    if fault == "policy_error":
        # the skill failed on the error frame; LOOK found the part where it was, and the
        # episode ran the skill again (on a new connection) before going on
        assert len(failed) == 1 and "code 1011" in failed[0]["provenance"]["detail"]
        after = events[next(i for i, e in enumerate(events)
                            if e["type"] == "ReorientCompleted") + 1:]
        kinds_after = [e["type"] for e in after]
        assert kinds_after.index("LookObserved") < kinds_after.index("ReorientCompleted")
        assert reorients[1]["skill"] == failed[0]["skill"]
        assert reorients[1]["reported"] == "succeeded"
    else:
        assert not failed
    assert [run.skill for run in cell.policy.runs] == \
        [r["skill"] for r in reorients if r["reported"] == "succeeded"]
    assert cell.scene.profiles_rendered > 1000
    # the profiler worker placed every row it kept where the scene rendered it
    errors = row_placement_errors_um(cell, tmp_path / "service", url, events)
    # one sync edge dates every row on the arm's clock: off by at most its phase, half a row
    # pitch (12.5 µm at the 25 µm pitch), whatever the host's load
    spread = np.percentile(errors, [0, 1, 50, 99, 100])
    print(f"row placement error µm (min, p1, p50, p99, max): {np.round(spread, 1)}")
    assert float(np.percentile(np.abs(errors), 99)) < 30.0, spread
    assert {"look_top", "look_left", "look_front"} & set(cell.wrist.seen)
