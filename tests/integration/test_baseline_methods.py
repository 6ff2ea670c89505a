"""The paper's two autonomous baselines run through the same service, workers and cell as FRAME.

Full-part exhaustive inspection acquires every registered requirement and reports the requested
scope; VLM-without-FRAME is driven action by action by the (simulated) controlling VLM and
releases its own verdict with none of FRAME's gates. A benchmark unit's PASS-spec and FAIL-spec
episodes see the same cell: the same draws for the same command ordinals.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from app.domain.episode import events as ev
from app.harness import InProcessCell
from app.service import stream_of
from app.world import Workpiece, load_world

WORLD = {w.name: w for w in load_world()}


@pytest.fixture
def cell(tmp_path: Path) -> Iterator[InProcessCell]:
    c = InProcessCell(tmp_path)
    yield c
    c.close()


def run(cell: InProcessCell, order: str, w: Workpiece, task_id: str, spec: dict[str, Any],
        configuration: str, method: ev.Method, **faults: Any) -> tuple[Any, list[Any]]:
    task = w.entry.task(task_id)
    eid = cell.start(order, spec=spec, specimen=dict(w.specimen_document),
                     configuration=configuration, seed=21, instruction=task.instruction,
                     method=method, faults=faults or None)
    ep = cell.run(eid, max_steps=1500)
    return ep.state, list(ep.events)


def of(events: list[Any], kind: type) -> list[Any]:
    return [e for e in events if isinstance(e, kind)]


def test_exhaustive_acquires_every_requirement_and_reports_the_requested_scope(
        cell: InProcessCell) -> None:
    w = WORLD["block-l1"]
    passing, failing = w.pair("T1a")
    state, events = run(cell, "ex-pass", w, "T1a", passing, "A-up.E-left", "exhaustive")
    expanded = of(events, ev.ScopeExpanded)[0]
    assert expanded.requirements == [r.id for r in w.spec.requirements]
    assert expanded.report == list(w.entry.task("T1a").scope)
    admitted = {e.requirement for e in of(events, ev.EvidenceAdmitted)}
    assert admitted >= {r.id for r in w.spec.requirements if not r.relates}
    assert {e.region for e in of(events, ev.EvidenceAdmitted)} == {"face_A", "face_B", "face_C"}
    assert state.outcome == "PASS"
    assert [s["requirement"] for s in state.statuses] == list(w.entry.task("T1a").scope)
    state, _ = run(cell, "ex-fail", w, "T1a", failing, "A-up.E-left", "exhaustive")
    assert state.outcome == "NO-PASS"
    assert [s["requirement"] for s in state.statuses if not s["conforming"]] == ["H2-DIA"]


def test_frame_acquires_only_its_scope_and_costs_fewer_commands(cell: InProcessCell) -> None:
    w = WORLD["block-l1"]
    passing, _ = w.pair("T1a")
    frame, fe = run(cell, "fr", w, "T1a", passing, "A-up.E-left", "frame")
    exhaustive, _ = run(cell, "ex", w, "T1a", passing, "A-up.E-left", "exhaustive")
    assert frame.outcome == exhaustive.outcome == "PASS"
    assert {e.region for e in of(fe, ev.EvidenceAdmitted)} == {"face_A"}
    assert frame.commands_issued < exhaustive.commands_issued


def test_vlm_direct_runs_without_any_gate_and_releases_its_own_verdict(
        cell: InProcessCell) -> None:
    w = WORLD["block-l1"]
    passing, failing = w.pair("T2b")
    state, events = run(cell, "vd-pass", w, "T2b", passing, "D-up.E-left", "vlm_direct")
    for gated in (ev.CorrespondenceReleased, ev.EvidenceAdmitted, ev.ConformanceEvaluated,
                  ev.VerdictAuthorized, ev.ScopeExpanded):
        assert not of(events, gated), gated.__name__
    chosen = of(events, ev.ActionChosen)
    assert chosen[0].action == "LOOK" and chosen[-1].action == "FINISH"
    assert of(events, ev.ReadingsTaken)
    released = of(events, ev.DirectVerdictReleased)
    assert len(released) == 1 and released[0].verdict == state.outcome == "PASS"
    assert state.sorted_to == "pass" and state.closed
    from app.domain.report import build_report
    report = build_report(cell.container.service.context(state.order.specification).index,
                          events)
    assert report["method"] == "vlm_direct"
    assert report["verdict"]["authorized_by"] == released[0].model
    assert [r["status"] for r in report["requirements"]] == ["CONFORMING"] * len(state.scope)
    state, _ = run(cell, "vd-fail", w, "T2b", failing, "D-up.E-left", "vlm_direct")
    assert state.outcome == "NO-PASS"


def test_an_ungated_reorientation_that_did_nothing_is_believed_and_the_wrong_face_scanned(
        cell: InProcessCell) -> None:
    """The VLA reports success but the part did not move: FRAME's LOOK gate catches it; a
    direct controller that believes the VLA scans whatever is up and still releases a verdict."""
    w = WORLD["block-l1"]
    passing, _ = w.pair("T2b")              # A-FLAT on face_A; D-up does not expose it
    faults = {"reorient_outcomes": ("noop",)}
    state, events = run(cell, "vd-noop", w, "T2b", passing, "D-up.E-left", "vlm_direct",
                        agent_skip_look_rate=1.0, **faults)
    scans = of(events, ev.ScanAcquired)
    assert scans[0].region == "face_A"
    assert scans[0].provenance["sim_physical_region"] != "face_A"
    assert state.outcome in ("PASS", "NO-PASS")
    frame, fe = run(cell, "fr-noop", w, "T2b", passing, "D-up.E-left", "frame", **faults)
    assert of(fe, ev.ReorientUnverified)
    assert all(e.provenance["sim_physical_region"] == e.region
               for e in of(fe, ev.ScanAcquired))
    assert frame.outcome == "PASS"


@pytest.mark.parametrize("method", ["frame", "exhaustive", "vlm_direct"])
def test_the_pass_and_fail_episodes_of_a_unit_see_the_same_cell(
        cell: InProcessCell, method: ev.Method) -> None:
    w = WORLD["block-l2a"]
    passing, failing = w.pair("T4a")
    faults = {"vla_noop_rate": 0.3, "vlm_noise": 0.08}
    _, a = run(cell, f"{method}-p", w, "T4a", passing, "C-up.B-left", method, **faults)
    _, b = run(cell, f"{method}-f", w, "T4a", failing, "C-up.B-left", method, **faults)
    sims = [[(e.region, e.scan_sha256, e.provenance["sim_physical_region"])
             for e in of(x, ev.ScanAcquired)] for x in (a, b)]
    assert sims[0] and sims[0] == sims[1]
    outcomes = [[e.provenance.get("sim_outcome") for e in of(x, ev.ReorientCompleted)]
                for x in (a, b)]
    assert outcomes[0] == outcomes[1]


def test_invalid_controller_output_is_rejected_and_retried(cell: InProcessCell) -> None:
    """An action naming a region S does not declare is not executed."""
    from app.domain.episode.decide import decide
    from app.domain.episode.state import fold

    w = WORLD["block-l1"]
    eid = cell.start("vd-bad", spec=dict(w.spec_document), specimen=dict(w.specimen_document),
                     configuration="A-up.E-left", seed=3, method="vlm_direct",
                     instruction=w.entry.task("T2b").instruction)
    ep = cell.container.service.read(eid)
    ctx = cell.container.service.context(ep.state.order.specification)
    cid = next(iter(ep.state.pending))
    bad = ev.ActionChosen(command_id=cid, model="m", action="SCAN",
                          args={"region": "face_Z", "requirements": []})
    d = decide(ctx, ep.state, bad)
    rejected = [e for e in d.events if isinstance(e, ev.ModelOutputRejected)]
    assert rejected and "face_Z" in rejected[0].reason
    assert [c.type for c in d.commands] == ["ChooseAction"]
    assert d.commands[0].payload["observation"]["kind"] == "rejected"
    state = fold([*ep.events, bad, *d.events])
    assert state.model_retries_used["controller"] == 1
    assert stream_of(eid)
    for args, names in (({"verdict": "PASS", "statuses": ["A-FLAT"]}, "args.statuses"),
                        ({"verdict": "PASS", "statuses": {"A-FLAT": "yes"}}, "true or false"),
                        ({"verdict": "PASS", "based_on": {"Z-9": None}}, "Z-9")):
        finish = ev.ActionChosen(command_id=cid, model="m", action="FINISH", args=args)
        d = decide(ctx, ep.state, finish)
        (rejected,) = [e for e in d.events if isinstance(e, ev.ModelOutputRejected)]
        assert names in rejected.reason
        assert not [e for e in d.events if isinstance(e, ev.DirectVerdictReleased)]


@pytest.mark.parametrize("method", ["exhaustive", "vlm_direct"])
def test_a_baseline_episode_replays_without_divergence(cell: InProcessCell,
                                                       method: ev.Method) -> None:
    """The auditor's replay re-derives a baseline's decisions as it does FRAME's."""
    from app.domain.episode.replay import replay

    w = WORLD["block-l2a"]
    passing, _ = w.pair("T4a")
    state, events = run(cell, f"{method}-replay", w, "T4a", passing, "C-up.B-left", method,
                        vla_noop_rate=0.3)
    assert state.closed
    svc = cell.container.service
    report = replay(svc.context(state.order.specification), events, svc.load_scans)
    assert report.divergences == ()
    assert report.decisions_checked > 10 and report.state.outcome == state.outcome
