"""Whole episodes through the ledger, service and real worker code, on SQLite and PostgreSQL."""

from __future__ import annotations

import copy
from collections.abc import Iterator
from itertools import groupby
from pathlib import Path

import pytest

from app import lexicons
from app.domain.episode import events as ev
from app.domain.episode.replay import replay
from tests.cell import InProcessCell, actions, of_type
from tests.factories import specimen_document

pytestmark = pytest.mark.slow


@pytest.fixture
def cell(tmp_path: Path, ledger_url: str) -> Iterator[InProcessCell]:
    c = InProcessCell(tmp_path, ledger_url)
    yield c
    c.close()


@pytest.fixture
def sqlite_cell(tmp_path: Path) -> Iterator[InProcessCell]:
    c = InProcessCell(tmp_path)
    yield c
    c.close()


def collapse(seq: list[str]) -> list[str]:
    return [k for k, _ in groupby(seq)]


def test_two_face_scope_looks_scans_reorients_looks_scans_and_passes(cell: InProcessCell
                                                                      ) -> None:
    ep = cell.run(cell.start("WO-1"))
    path = [a for a in collapse(actions(ep)) if a in ("LOOK", "SCAN", "REORIENT", "SORT")]
    assert path == ["LOOK", "SCAN", "REORIENT", "LOOK", "SCAN", "SORT"]
    assert ep.state.outcome == "PASS" and ep.state.sorted_to == "pass"
    verified = of_type(ep, ev.ReorientVerified)
    assert [v.target_region for v in verified] == ["face_B"]
    assert set(ep.state.evidence) == set(ep.state.scope)
    # every admitted record's snapshot maps its slot to the requirement's region
    regions = {e.requirement: e.region for e in of_type(ep, ev.EvidenceAdmitted)}
    assert regions["H5-DEPTH"] == "face_B" and regions["H1-DIA"] == "face_A"
    report = replay(cell.container.service.context(ep.state.order.specification), ep.events,
                    cell.container.service.load_scans)
    assert report.divergences == () and report.decisions_checked > 30


def test_no_scan_between_a_reorientation_and_its_verifying_look(sqlite_cell: InProcessCell
                                                               ) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-2", faults={
        "reorient_outcomes": ["wrong_flip", "success", "success", "success"]}))
    kinds = [(type(e).__name__, getattr(e, "action", None)) for e in ep.events]
    waiting = False
    for name, action in kinds:
        if name in ("ReorientCompleted", "ReorientInterrupted"):
            waiting = True
        elif name in ("ReorientVerified", "ReorientUnverified"):
            waiting = False
        elif name == "ActionDispatched" and action == "Scan":
            assert not waiting, "a scan was dispatched before the post-reorient LOOK gate"
    assert len(of_type(ep, ev.ReorientUnverified)) >= 1
    assert ep.state.outcome == "PASS"


def test_z_clipped_scan_is_reacquired_with_a_shifted_window_then_admitted(
        sqlite_cell: InProcessCell) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-3", faults={"z_offset_mm": -3.0}))
    first = of_type(ep, ev.ScanDiagnosed)[0]
    assert first.diagnosis == "REACQUIRE"
    assert any(f.startswith("Z_CLIPPED") for f in first.failures)
    scans = [e for e in ep.events if isinstance(e, ev.ActionDispatched) and e.action == "Scan"]
    before, after = scans[0].payload["plan"]["window"], scans[1].payload["plan"]["window"]
    assert scans[1].request["action"] == "REACQUIRE"
    assert (after["center_mm"], after["range_mm"]) != (before["center_mm"], before["range_mm"])
    admitted_by = {e.requirement: e.scan_command_id for e in of_type(ep, ev.EvidenceAdmitted)}
    assert admitted_by["H1-DIA"] == scans[1].command_id
    assert ep.state.outcome == "PASS"


def test_ambiguous_looks_abstain_and_end_unresolved_never_pass(sqlite_cell: InProcessCell
                                                              ) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-4", faults={"ambiguous_look_rounds": 99}))
    abstained = of_type(ep, ev.CorrespondenceAbstained)
    assert len(abstained) == ev.Budgets().look_rounds
    assert all("margin" in a.reason for a in abstained)
    assert "Scan" not in [e.action for e in of_type(ep, ev.ActionDispatched)]
    assert not of_type(ep, ev.VerdictAuthorized)
    assert ep.state.outcome == "UNRESOLVED" and ep.state.sorted_to == "review"


def test_model_output_naming_unknown_regions_is_rejected_and_retried(
        sqlite_cell: InProcessCell) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-5", faults={"invalid_match_outputs": 1}))
    rejected = of_type(ep, ev.ModelOutputRejected)
    assert len(rejected) == 1 and "face_Z9" in rejected[0].unknown
    assert ep.state.outcome == "PASS"


def test_an_admitted_out_of_tolerance_value_is_not_reacquired(sqlite_cell: InProcessCell
                                                             ) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-6", specimen="nonconforming"))
    assert ep.state.outcome == "NO-PASS"
    verdict = of_type(ep, ev.VerdictAuthorized)[0]
    assert set(verdict.nonconforming) == {"H2-DIA", "H5-DEPTH"}
    assert [d.diagnosis for d in of_type(ep, ev.ScanDiagnosed)] == ["ADMITTED", "ADMITTED"]
    # coverage continued past the first nonconformance: the second face was still measured
    assert {e.region for e in of_type(ep, ev.EvidenceAdmitted)} == {"face_A", "face_B"}


def test_replay_reports_a_decision_that_was_altered(sqlite_cell: InProcessCell) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-7"))
    events = list(ep.events)
    i = next(k for k, e in enumerate(events) if isinstance(e, ev.EvidenceAdmitted))
    events[i] = events[i].model_copy(update={"value_mm": events[i].value_mm + 0.01})
    report = replay(sqlite_cell.container.service.context(ep.state.order.specification),
                    events, sqlite_cell.container.service.load_scans)
    first = report.divergences[0]
    assert first.input_type == "ScanAcquired" and "EvidenceAdmitted.value_mm" in first.message
    # the altered value also reached the recorded conformance decision, which is reported too
    assert all("value_mm" in d.message or "deviation_mm" in d.message
               for d in report.divergences)


def test_a_badly_bowed_face_is_measured_nonconforming_not_left_unresolved(
        sqlite_cell: InProcessCell) -> None:
    built = copy.deepcopy(specimen_document("conforming"))
    built["regions"]["face_A"]["flatness_bow_mm"] = 0.060        # limit: 0.030
    ep = sqlite_cell.run(sqlite_cell.start("WO-8", specimen=built,
                                           instruction="check the mounting face"))
    assert ep.state.scope == ("A-FLAT",)
    assert ep.state.outcome == "NO-PASS"
    flat = of_type(ep, ev.EvidenceAdmitted)[0]
    assert 0.040 < flat.value_mm < 0.065


def test_replay_reads_every_embedded_grounding_again_with_its_pinned_lexicon(
        sqlite_cell: InProcessCell) -> None:
    ep = sqlite_cell.run(sqlite_cell.start("WO-G1"))
    ctx = sqlite_cell.container.service.context(ep.state.order.specification)
    load_scans = sqlite_cell.container.service.load_scans
    grounded = of_type(ep, ev.InstructionGrounded)[0]
    assert grounded.grounder == "embedded-v2" and grounded.lexicon == lexicons.load().label
    assert replay(ctx, ep.events, load_scans, lexicons.load_label).divergences == ()
    events = list(ep.events)
    i = events.index(grounded)
    # a recorded grounding that the pinned lexicon does not reproduce is reported
    edited = grounded.model_copy(update={"explanation": grounded.explanation[1:]})
    events[i] = edited
    report = replay(ctx, events, load_scans, lexicons.load_label)
    assert [d.input_type for d in report.divergences] == ["InstructionGrounded"]
    assert "re-grounded differently: grounding.explanation" in report.divergences[0].message
    # a revision this installation does not ship is named, not silently skipped
    events[i] = grounded.model_copy(update={"lexicon": "r999:abcdef012345"})
    report = replay(ctx, events, load_scans, lexicons.load_label)
    assert "cannot re-ground" in report.divergences[0].message
    assert "r999 is not shipped" in report.divergences[0].message


def test_a_ledger_grounded_by_the_vocabulary_grounder_still_replays(
        sqlite_cell: InProcessCell) -> None:
    # an episode recorded before embedded-v2: the grounding is an input as recorded (concepts
    # only, no requirements, no lexicon) and every decision after it is re-derived
    ep = sqlite_cell.run(sqlite_cell.start("WO-G2"))
    events = list(ep.events)
    i = next(k for k, e in enumerate(events) if isinstance(e, ev.InstructionGrounded))
    concepts = list(events[i].concepts)
    assert concepts and not events[i].requirements
    old = ev.InstructionGrounded(command_id=events[i].command_id,
                                 grounder="embedded-vocabulary", concepts=concepts,
                                 matched=dict(events[i].matched), backend="embedded")
    stored = ev.to_payload(old)
    for key in ("requirements", "explanation", "lexicon", "abstained", "unexplained"):
        stored.pop(key)            # the fields an old event does not have
    events[i] = ev.from_payload("InstructionGrounded", old.schema_version, stored)
    scope_grounded = next(k for k, e in enumerate(events) if isinstance(e, ev.ScopeGrounded))
    events[scope_grounded] = ev.ScopeGrounded(concepts=concepts,
                                              grounder="embedded-vocabulary")
    ctx = sqlite_cell.container.service.context(ep.state.order.specification)
    report = replay(ctx, events, sqlite_cell.container.service.load_scans,
                    lexicons.load_label)
    assert report.divergences == () and report.state.outcome == "PASS"
