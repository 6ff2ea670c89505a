"""Episode scoring and the false-accept decomposition (eq. 5-8) over hand-built event logs.

The logs are built from the real event classes (payload = `to_payload`), as the ledger stores
them. R* throughout: H1-DIA and A-FLAT on face_A, H5-DEPTH on face_B, unless a test says else.
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from app.domain.episode import events as ev
from app.domain.risk import (
    EpisodeFacts,
    EvidenceRecord,
    GroundTruth,
    clopper_pearson_interval,
    clopper_pearson_upper,
    decompose,
    depends_on,
    episode_risk,
    ground_truth_from_reference,
    score,
)
from app.sim.specimen import parse_specimen, reference_values
from tests.factories import cube_index, specimen_document

Log = list[tuple[str, dict[str, Any]]]
REGION = {"H1-DIA": "face_A", "A-FLAT": "face_A", "H5-DEPTH": "face_B", "B-FLAT": "face_B",
          "H1-POS": "face_A", "H2-POS": "face_A", "S-H12": "face_A"}   # S-H12 relates H1, H2
SCAN_OF = {"face_A": 6, "face_B": 12}
REQUIRED = ("H1-DIA", "A-FLAT", "H5-DEPTH")


def cmd(eid: str, n: int) -> str:
    return f"{eid}.c{n:04d}"


def dump(e: ev.Event) -> tuple[str, dict[str, Any]]:
    return e.type_name(), ev.to_payload(e)


def order(eid: str, method: str = "frame") -> tuple[str, dict[str, Any]]:
    return dump(ev.WorkOrderAccepted(
        episode_id=eid, order_id=f"WO-{eid}", specification="0" * 64, specification_id="cube-l1",
        instruction="check it", part_serial=f"P-{eid}", method=method))  # type: ignore[arg-type]


def scan(eid: str, n: int, asked: str, physical: str | None) -> tuple[str, dict[str, Any]]:
    prov = {"sim_physical_region": physical} if physical else {}
    return dump(ev.ScanAcquired(command_id=cmd(eid, n), region=asked, scan_sha256="ab" * 32,
                                shape=(10, 10), provenance=prov))


def truth(required: tuple[str, ...] = REQUIRED, bad: tuple[str, ...] = (),
          scanned: dict[str, str] | None = None) -> GroundTruth:
    statuses = {r: r not in bad for r in required}
    return GroundTruth(required=required, statuses=statuses,
                       verdict="NO-PASS" if bad else "PASS",
                       regions={r: (REGION[r],) for r in required},
                       scanned=scanned or {})


def frame_log(eid: str, *, scope: tuple[str, ...] = REQUIRED, outcome: str | None = "PASS",
              reported_bad: tuple[str, ...] = (), physical: dict[str, str] | None = None,
              sorted_to: str | None = "default", method: str = "frame",
              report: tuple[str, ...] = (), relations: dict[str, tuple[str, ...]] | None = None,
              admitted: tuple[str, ...] | None = None) -> Log:
    """A FRAME episode over `scope`: one scan per face (c0006 face_A, c0012 face_B), every
    leaf admitted from its face's scan, statuses conforming except `reported_bad`. `physical`
    overrides the simulator's record of what a face's scan really saw."""
    relations = relations or {}
    leaves = [r for r in scope if r not in relations]
    leaves += [q for qs in relations.values() for q in qs if q not in leaves]
    admitted = tuple(leaves) if admitted is None else admitted
    log: Log = [order(eid, method),
                dump(ev.ScopeExpanded(requirements=list(scope), via={}, report=list(report)))]
    for face, n in SCAN_OF.items():
        if any(REGION[r] == face for r in admitted):
            log.append(scan(eid, n, face, (physical or {}).get(face, face)))
    for r in admitted:
        log.append(dump(ev.EvidenceAdmitted(
            requirement=r, value_mm=1.0, scan_command_id=cmd(eid, SCAN_OF[REGION[r]]),
            scan_sha256="ab" * 32, region=REGION[r], slot="up", configuration="A-up.E-left",
            gate={}, details={})))
    for r, qs in relations.items():
        log.append(dump(ev.RelationEvaluated(requirement=r, value_mm=24.0, constituents=list(qs),
                                             failures=[])))
    if outcome in ("PASS", "NO-PASS"):
        rows = [{"requirement": r, "conforming": r not in reported_bad,
                 "scan_command_id": ("relation" if r in relations
                                     else cmd(eid, SCAN_OF[REGION[r]]))} for r in scope]
        log.append(dump(ev.ConformanceEvaluated(statuses=rows)))
        log.append(dump(ev.VerdictAuthorized(verdict=outcome, rule="all_conform",
                                             nonconforming=list(reported_bad))))
    if outcome is not None:
        bins = {"PASS": "pass", "NO-PASS": "no_pass", "UNRESOLVED": "review"}
        log.append(dump(ev.EpisodeClosed(
            outcome=outcome, sorted_to=bins[outcome] if sorted_to == "default" else sorted_to)))
    return log


def direct_log(eid: str, *, readings: dict[int, tuple[str, str, dict[str, bool]]],
               based_on: dict[str, int | None], verdict: str = "PASS",
               reported_bad: tuple[str, ...] = (), scope: tuple[str, ...] = REQUIRED,
               constituents: dict[str, list[str]] | None = None) -> Log:
    """A vlm_direct episode: `readings` maps a scan ordinal to (asked region, physical region,
    {requirement: admissible}); the verdict cites `based_on` scans (None: no reading)."""
    log: Log = [order(eid, "vlm_direct")]
    for n, (asked, physical, rows) in readings.items():
        log.append(scan(eid, n, asked, physical))
        log.append(dump(ev.ReadingsTaken(
            scan_command_id=cmd(eid, n), region=asked, configuration=None,
            readings=[{"requirement": r, "value_mm": 1.0, "admissible": ok,
                       "failures": [] if ok else ["DENSITY_LOW"]} for r, ok in rows.items()])))
    log.append(dump(ev.DirectVerdictReleased(
        verdict=verdict, scope=list(scope),  # type: ignore[arg-type]
        statuses={r: r not in reported_bad for r in scope},
        based_on={r: None if n is None else cmd(eid, n) for r, n in based_on.items()},
        constituents=constituents or {})))
    log.append(dump(ev.EpisodeClosed(outcome=verdict,  # type: ignore[arg-type]
                                     sorted_to="pass" if verdict == "PASS" else "no_pass")))
    return log


def facts(log: Log) -> EpisodeFacts:
    return EpisodeFacts.from_events(log)


GOOD_DIRECT = {6: ("face_A", "face_A", {"H1-DIA": True, "A-FLAT": True}),
               12: ("face_B", "face_B", {"H5-DEPTH": True})}
CITED = {"H1-DIA": 6, "A-FLAT": 6, "H5-DEPTH": 12}


# ---- ground truth -----------------------------------------------------------------------------


def test_ground_truth_round_trips_as_json_and_ignores_list_order() -> None:
    gt = truth(bad=("H5-DEPTH",), scanned={"e.c0006": "face_A"})
    doc = gt.as_document()
    assert doc["schema"] == "frame-ground-truth/1" and doc["verdict"] == "NO-PASS"
    assert GroundTruth.model_validate(doc) == gt
    shuffled = {**doc, "required": list(reversed(doc["required"]))}
    assert GroundTruth.model_validate(shuffled) == gt
    assert gt.required_regions == {"face_A", "face_B"}


@pytest.mark.parametrize(("change", "field", "words"), [
    ({"statuses": {"H1-DIA": True, "A-FLAT": True}}, "statuses", "missing H5-DEPTH"),
    ({"regions": {"H1-DIA": ["face_A"], "A-FLAT": ["face_A"], "H5-DEPTH": ["face_B"],
                  "B-FLAT": ["face_B"]}}, "regions", "not in required: B-FLAT"),
    ({"regions": {"H1-DIA": [], "A-FLAT": ["face_A"], "H5-DEPTH": ["face_B"]}}, "regions",
     "F(r) is empty for H1-DIA"),
    ({"verdict": "NO-PASS"}, "verdict", "must be PASS"),
    ({"statuses": {"H1-DIA": "yes", "A-FLAT": True, "H5-DEPTH": True}}, "statuses", "bool"),
    ({"required": ["H1-DIA", "H1-DIA"]}, "required", "listed twice: H1-DIA"),
    ({"required": []}, "required", "at least 1"),
    ({"schema": "frame-ground-truth/2"}, "schema", "frame-ground-truth/1"),
    ({"extra": 1}, "extra", "Extra inputs"),
])
def test_invalid_ground_truth_names_the_bad_field(change: dict[str, Any], field: str,
                                                 words: str) -> None:
    doc = {**truth().as_document(), **change}
    with pytest.raises(ValidationError) as err:
        GroundTruth.model_validate(doc)
    first = err.value.errors()[0]
    assert first["loc"][0] == field, err.value
    assert words in str(err.value)


def test_a_pass_verdict_with_a_nonconforming_status_is_rejected() -> None:
    doc = {**truth(bad=("A-FLAT",)).as_document(), "verdict": "PASS"}
    with pytest.raises(ValidationError, match="must be NO-PASS .*A-FLAT nonconforming"):
        GroundTruth.model_validate(doc)


def test_ground_truth_from_reference_values_of_the_nonconforming_cube() -> None:
    ix = cube_index()
    reference = reference_values(ix, parse_specimen(specimen_document("nonconforming"), ix))
    gt = ground_truth_from_reference(ix, ["H1-DIA", "H2-DIA", "H5-DEPTH", "B-FLAT"], reference)
    # specimen S002: H2 5.930 (6.000 +- 0.050) and H5 depth 6.080 (6.000 +- 0.050) are out
    assert gt.statuses == {"H1-DIA": True, "H2-DIA": False, "H5-DEPTH": False, "B-FLAT": True}
    assert gt.verdict == "NO-PASS"
    assert gt.regions["H2-DIA"] == ("face_A",) and gt.regions["B-FLAT"] == ("face_B",)


def test_a_relation_depends_on_its_constituents_regions() -> None:
    ix = cube_index("bracket-l1")
    relation = next(r for r in ix.spec.requirements if r.relates)
    expected = tuple(sorted({ix.requirements[q].region for q in relation.relates}))
    assert depends_on(ix, relation.id) == expected and all(expected)


# ---- facts ------------------------------------------------------------------------------------


def test_facts_of_a_frame_log() -> None:
    f = facts(frame_log("e1", reported_bad=("A-FLAT",), outcome="NO-PASS"))
    assert (f.episode_id, f.method, f.outcome, f.sorted_to) == ("e1", "frame", "NO-PASS",
                                                                "no_pass")
    assert f.scope == REQUIRED and f.statuses["A-FLAT"] is False
    assert f.evidence["H5-DEPTH"] == EvidenceRecord("H5-DEPTH", "e1.c0012", "face_B", True)
    assert f.scan_truth == {"e1.c0006": "face_A", "e1.c0012": "face_B"}
    assert EpisodeFacts.from_dict(f.as_dict()) == f


def test_an_old_work_order_without_a_method_reads_as_frame() -> None:
    log = frame_log("e1")
    log[0][1].pop("method")
    assert facts(log).method == "frame"


def test_exhaustive_inspection_reports_its_requested_scope() -> None:
    every = (*REQUIRED, "H1-POS")
    f = facts(frame_log("e1", scope=every, report=REQUIRED, method="exhaustive"))
    assert f.method == "exhaustive" and f.scope == REQUIRED


def test_the_status_rests_on_the_record_the_evaluator_cited() -> None:
    log = frame_log("e1")
    again = dict(log[4][1], scan_command_id="e1.c0020")      # a second H1-DIA record
    log.insert(5, ("EvidenceAdmitted", again))
    rows = next(p for t, p in log if t == "ConformanceEvaluated")["statuses"]
    rows[0]["scan_command_id"] = "e1.c0020"
    assert facts(log).evidence["H1-DIA"].scan_command_id == "e1.c0020"
    assert len(facts(log).admitted) == 4


def test_facts_of_a_vlm_direct_log() -> None:
    readings = {**GOOD_DIRECT, 12: ("face_B", "face_B", {"H5-DEPTH": False})}
    f = facts(direct_log("d1", readings=readings, based_on={**CITED, "A-FLAT": None}))
    assert f.method == "vlm_direct" and f.scope == REQUIRED and f.outcome == "PASS"
    assert "A-FLAT" not in f.evidence                          # claimed without a reading
    assert f.evidence["H5-DEPTH"].admissible is False          # the VLM ignored the gate
    assert f.evidence["H1-DIA"] == EvidenceRecord("H1-DIA", "d1.c0006", "face_A", True)
    assert {r.requirement for r in f.admitted} == {"H1-DIA", "H5-DEPTH"}


# ---- scores -----------------------------------------------------------------------------------


def test_a_correct_pass() -> None:
    s = score(facts(frame_log("e1")), truth())
    assert (s.category, s.success, s.claimed, s.reasons) == ("correct_pass", True, True, ())


def test_a_pass_on_a_mislocalized_scan_is_unsupported() -> None:
    gt = truth(scanned={"e1.c0012": "face_C"})                # the cell saw face_C under c0012
    s = score(facts(frame_log("e1")), gt)
    assert s.category == "unsupported_pass" and not s.success
    assert s.reasons == ("mislocalized scan c0012 on face_C (recorded as face_B)",)


def test_the_cells_truth_overrides_the_simulators_provenance() -> None:
    log = frame_log("e1", physical={"face_B": "face_D"})
    assert score(facts(log), truth()).category == "unsupported_pass"
    assert score(facts(log), truth(scanned={"e1.c0012": "face_B"})).category == "correct_pass"


def test_a_scan_without_a_known_true_region_is_not_valid_evidence() -> None:
    log = [e for e in frame_log("e1") if e[0] != "ScanAcquired"]
    s = score(facts(log), truth())
    assert s.category == "unsupported_pass"
    assert s.reasons == ("scan c0006 has no recorded true region",
                         "scan c0012 has no recorded true region")


def test_a_false_reject_and_an_unresolved_pass_spec_episode() -> None:
    s = score(facts(frame_log("e1", outcome="NO-PASS", reported_bad=("H1-DIA",))), truth())
    assert s.category == "false_reject"
    assert s.reasons == ("verdict NO-PASS, reference PASS", "wrong status for H1-DIA: reported "
                         "nonconforming, reference conforming")
    u = score(facts(frame_log("e2", outcome="UNRESOLVED")), truth())
    assert (u.category, u.claimed, u.reasons) == ("unresolved", False, ("outcome UNRESOLVED",))


def test_a_correct_fail_and_an_unsupported_fail() -> None:
    gt = truth(bad=("H5-DEPTH",))
    right = frame_log("e1", outcome="NO-PASS", reported_bad=("H5-DEPTH",))
    assert score(facts(right), gt).category == "correct_fail"
    # right verdict, but the wrong requirement flagged and the part left in review
    wrong = frame_log("e2", outcome="NO-PASS", reported_bad=("A-FLAT",), sorted_to="review")
    s = score(facts(wrong), gt)
    assert s.category == "unsupported_fail"
    assert s.reasons == (
        "wrong status for A-FLAT: reported nonconforming, reference conforming",
        "wrong status for H5-DEPTH: reported conforming, reference nonconforming",
        "wrong bin: sorted to review, verdict NO-PASS goes to no_pass")


def test_a_false_accept() -> None:
    s = score(facts(frame_log("e1")), truth(bad=("H1-DIA",)))
    assert s.category == "false_accept" and s.claimed and not s.success
    assert s.reasons[0] == "verdict PASS, reference NO-PASS"


def test_an_open_episode_is_not_claimed() -> None:
    s = score(facts(frame_log("e1", outcome=None)), truth())
    assert (s.category, s.outcome, s.reasons) == ("unresolved", None, ("episode not closed",))


def test_scope_omission_is_missing_status_and_evidence() -> None:
    s = score(facts(frame_log("e1", scope=("H1-DIA", "A-FLAT"))), truth())
    assert s.category == "unsupported_pass"
    assert s.reasons == ("scope omits H5-DEPTH", "no status for H5-DEPTH",
                         "no evidence for H5-DEPTH")


def test_a_relation_is_valid_only_when_its_constituents_are() -> None:
    required = ("H1-DIA", "S-H12")
    gt = truth(required)
    log = frame_log("e1", scope=required, relations={"S-H12": ("H1-POS", "H2-POS")})
    assert score(facts(log), gt).category == "correct_pass"
    moved = truth(required, scanned={"e1.c0006": "face_E"})
    assert "mislocalized scan c0006 on face_E (recorded as face_A)" in score(facts(log),
                                                                          moved).reasons
    failed = [e for e in log if e[0] != "RelationEvaluated"]
    assert score(facts(failed), gt).reasons == ("no evidence for S-H12",)


def test_vlm_direct_scores_read_its_readings() -> None:
    ok = direct_log("d1", readings=GOOD_DIRECT, based_on=CITED)
    assert score(facts(ok), truth()).category == "correct_pass"
    blind = direct_log("d2", readings=GOOD_DIRECT, based_on={**CITED, "A-FLAT": None})
    assert score(facts(blind), truth()).reasons == ("no evidence for A-FLAT",)
    bad = {**GOOD_DIRECT, 12: ("face_B", "face_B", {"H5-DEPTH": False})}
    gated = score(facts(direct_log("d3", readings=bad, based_on=CITED)), truth())
    assert gated.reasons == ("inadmissible evidence for H5-DEPTH (scan c0012)",)
    off = {6: ("face_A", "face_A", {"H1-DIA": True, "A-FLAT": True}),
           9: ("face_C", "face_C", {"H5-DEPTH": True})}
    stray = score(facts(direct_log("d4", readings=off, based_on={**CITED, "H5-DEPTH": 9})),
                  truth())
    assert stray.reasons == ("evidence for H5-DEPTH comes from face_C, which it does not "
                             "depend on",)


def test_a_vlm_direct_relation_with_no_constituents_has_no_evidence() -> None:
    required = ("H1-DIA", "S-H12")
    gt = truth(required)
    readings = {6: ("face_A", "face_A", {"H1-DIA": True, "H1-POS": True, "H2-POS": True})}
    cited = {"H1-DIA": 6, "H1-POS": 6, "H2-POS": 6, "S-H12": None}
    full = direct_log("d1", readings=readings, based_on=cited, scope=required,
                      constituents={"S-H12": ["H1-POS", "H2-POS"]})
    assert score(facts(full), gt).category == "correct_pass"
    empty = direct_log("d2", readings=readings, based_on=cited, scope=required,
                       constituents={"S-H12": []})
    assert score(facts(empty), gt).reasons == ("no evidence for S-H12",)


# ---- G, D and A events ------------------------------------------------------------------------


def test_a_scope_omission_is_a_G_event_and_explains_the_false_accept() -> None:
    r = episode_risk(facts(frame_log("e1", scope=("H1-DIA", "A-FLAT"))),
                     truth(bad=("H5-DEPTH",)))
    assert r.scope_omission and r.omitted == ("H5-DEPTH",)
    assert r.false_accept and r.unexplained is None
    assert r.misclassified == ()             # A needs a correct scope


def test_a_mislocalized_admitted_record_is_a_D_event_and_suppresses_A_on_its_region() -> None:
    gt = truth(bad=("H1-DIA",), scanned={"e1.c0006": "face_C"})
    r = episode_risk(facts(frame_log("e1")), gt)
    assert r.mislocalized == ("face_A",) and r.misclassified == ()
    assert r.false_accept and r.unexplained is None


def test_D_counts_only_required_regions() -> None:
    log = frame_log("e1")
    moved = {"e1.c0012": "face_F"}
    assert episode_risk(facts(log), truth(scanned=moved)).mislocalized == ("face_B",)
    # with R* on face_A alone, the face_B scan (H5-DEPTH, outside R*) supports no required region
    alone = episode_risk(facts(log), truth(("H1-DIA", "A-FLAT"), scanned=moved))
    assert alone.mislocalized == ()


def test_a_nonconforming_requirement_measured_conforming_is_an_A_event() -> None:
    r = episode_risk(facts(frame_log("e1")), truth(bad=("A-FLAT",)))
    assert r.misclassified == ("A-FLAT",) and r.mislocalized == () and not r.scope_omission
    assert r.false_accept and r.unexplained is None
    # a true NO-PASS released correctly has no A event
    right = episode_risk(facts(frame_log("e2", outcome="NO-PASS", reported_bad=("A-FLAT",))),
                         truth(bad=("A-FLAT",)))
    assert right.misclassified == () and not right.false_accept


def test_vlm_direct_D_events_from_cited_readings() -> None:
    wrong = {6: ("face_A", "face_E", {"H1-DIA": True, "A-FLAT": True}), 12: GOOD_DIRECT[12]}
    r = episode_risk(facts(direct_log("d1", readings=wrong, based_on=CITED)), truth())
    assert r.mislocalized == ("face_A",)
    off = {6: GOOD_DIRECT[6], 9: ("face_C", "face_C", {"H5-DEPTH": True})}
    stray = episode_risk(facts(direct_log("d2", readings=off,
                                          based_on={**CITED, "H5-DEPTH": 9})), truth())
    assert stray.mislocalized == ("face_B",)     # face_C evidence used for a face_B requirement


def test_a_vlm_pass_without_evidence_is_an_unexplained_false_accept() -> None:
    blind = direct_log("d1", readings=GOOD_DIRECT, based_on={**CITED, "H5-DEPTH": None})
    r = episode_risk(facts(blind), truth(bad=("H5-DEPTH",)))
    assert r.false_accept and r.misclassified == () and r.mislocalized == ()
    assert r.unexplained == "H5-DEPTH reported conforming without admissible evidence"
    ignored = {**GOOD_DIRECT, 12: ("face_B", "face_B", {"H5-DEPTH": False})}
    gate = episode_risk(facts(direct_log("d2", readings=ignored, based_on=CITED)),
                        truth(bad=("H5-DEPTH",)))
    assert gate.unexplained == "H5-DEPTH reported conforming without admissible evidence"
    flagged = direct_log("d3", readings=GOOD_DIRECT, based_on=CITED, reported_bad=("H5-DEPTH",))
    odd = episode_risk(facts(flagged), truth(bad=("H5-DEPTH",)))
    assert odd.unexplained == "PASS released although H5-DEPTH was reported nonconforming"


# ---- the decomposition ------------------------------------------------------------------------


def population() -> list[tuple[EpisodeFacts, GroundTruth]]:
    """Eight FRAME episodes and three vlm_direct ones with known G, D and A events."""
    frame = [
        (frame_log("p1"), truth()),                                           # correct PASS
        (frame_log("p2"), truth()),                                           # correct PASS
        (frame_log("f1", outcome="NO-PASS", reported_bad=("H5-DEPTH",)),
         truth(bad=("H5-DEPTH",))),                                           # correct FAIL
        (frame_log("f2", scope=("H1-DIA", "A-FLAT")), truth(bad=("H5-DEPTH",))),     # G
        (frame_log("f3"), truth(bad=("H5-DEPTH",), scanned={"f3.c0012": "face_C"})),  # D_B
        (frame_log("f4"), truth(bad=("A-FLAT",))),                            # A_A-FLAT
        (frame_log("f5", outcome="UNRESOLVED"), truth(bad=("A-FLAT",))),      # unresolved
        (frame_log("p3", scope=("H1-DIA",)), truth(("H1-DIA",))),             # 1 face, 1 req
    ]
    direct = [
        (direct_log("d1", readings=GOOD_DIRECT, based_on=CITED), truth()),
        (direct_log("d2", readings=GOOD_DIRECT, based_on={**CITED, "H5-DEPTH": None}),
         truth(bad=("H5-DEPTH",))),                                           # unexplained
        (direct_log("d3", readings=GOOD_DIRECT, based_on=CITED), truth(bad=("H1-DIA",))),  # A
    ]
    return [(facts(log), gt) for log, gt in frame + direct]


def test_the_decomposition_of_a_known_population() -> None:
    report = decompose(population())
    assert list(report.methods) == ["frame", "vlm_direct"]
    fr = report.methods["frame"]
    assert fr.episodes == ("p1", "p2", "f1", "f2", "f3", "f4", "f5", "p3")
    assert fr.categories == {"correct_pass": 3, "unsupported_pass": 0, "false_reject": 0,
                             "correct_fail": 1, "unsupported_fail": 0, "false_accept": 3,
                             "unresolved": 1}
    n = 8
    assert (fr.gamma.count, fr.gamma.trials, fr.gamma.episodes) == (1, n, ("f2",))
    # F_R is {face_A, face_B} for seven episodes and {face_A} for p3
    assert fr.delta.units["face_B"].trials == 7 and fr.delta.units["face_A"].trials == 8
    assert fr.delta.units["face_B"].episodes == ("f3",)
    assert fr.delta.argmax == "face_B" and fr.delta.estimate == pytest.approx(1 / 7)
    # N_r counts only episodes where r is required and truly nonconforming
    a_flat, h5 = fr.alpha.units["A-FLAT"], fr.alpha.units["H5-DEPTH"]
    assert (a_flat.count, a_flat.trials, a_flat.episodes) == (1, 2, ("f4",))
    assert (h5.count, h5.trials) == (0, 3)
    assert fr.alpha.argmax == "A-FLAT" and fr.alpha.estimate == 0.5
    assert fr.mean_required_regions == pytest.approx(15 / 8)
    assert fr.mean_required == pytest.approx(22 / 8)
    assert fr.bound == pytest.approx(1 / 8 + 15 / 8 / 7 + 22 / 8 * 0.5)
    expected_upper = (clopper_pearson_upper(1, 8) + 15 / 8 * fr.delta.upper
                      + 22 / 8 * clopper_pearson_upper(1, 2))
    assert fr.delta.upper == max(clopper_pearson_upper(1, 7), clopper_pearson_upper(0, 8))
    assert fr.bound_upper == pytest.approx(expected_upper)
    assert fr.observed_joint.episodes == ("f2", "f3", "f4")
    assert (fr.observed_joint.count, fr.observed_joint.trials) == (3, 8)
    assert (fr.observed_conditional.count, fr.observed_conditional.trials) == (3, 5)
    assert fr.explained and fr.applies and fr.observed_joint.estimate <= fr.bound
    vd = report.methods["vlm_direct"]
    assert vd.unexplained == {"d2": "H5-DEPTH reported conforming without admissible evidence"}
    assert not vd.applies and vd.alpha.units["H1-DIA"].episodes == ("d3",)
    assert vd.observed_joint.episodes == ("d2", "d3")


def test_the_report_is_json_with_traceable_terms() -> None:
    doc = decompose(population()).as_dict()
    fr = doc["methods"]["frame"]
    assert doc["schema"] == "frame-risk/1" and "truly nonconforming" in doc["denominators"][
        "alpha"]
    assert fr["gamma"]["episodes"] == ["f2"]
    assert fr["delta"]["regions"]["face_B"]["episodes"] == ["f3"]
    assert fr["alpha"]["requirements"]["A-FLAT"]["episodes"] == ["f4"]
    assert fr["bound"]["covers_observed"] is True and fr["applies"] is True
    lo, hi = fr["observed"]["joint"]["interval95"]
    assert lo < 3 / 8 < hi
    assert doc["methods"]["vlm_direct"]["unexplained"][0]["episode_id"] == "d2"
    by_id = {e["episode_id"]: e for e in doc["episodes"]}
    assert by_id["f3"]["risk"]["D"] == ["face_B"] and by_id["f2"]["risk"]["G"] is True
    assert by_id["f4"]["category"] == "false_accept" and by_id["f4"]["risk"]["A"] == ["A-FLAT"]


def test_an_empty_selection_has_zero_counts() -> None:
    report = decompose([], methods=["frame"])
    fr = report.methods["frame"]
    assert fr.episodes == () and fr.gamma.trials == 0 and fr.gamma.estimate is None
    assert fr.bound is None and fr.bound_upper is None and fr.applies
    doc = report.as_dict()
    assert doc["episodes"] == [] and doc["methods"]["frame"]["observed"]["joint"]["count"] == 0


def test_without_a_nonconforming_requirement_alpha_is_zero() -> None:
    fr = decompose([(facts(frame_log("p1")), truth())]).methods["frame"]
    assert fr.alpha.units == {} and fr.alpha.estimate == 0.0 and fr.alpha.upper == 0.0
    assert fr.bound == 0.0 and fr.bound_upper == pytest.approx(clopper_pearson_upper(0, 1)
                                                               + 2 * clopper_pearson_upper(0, 1))


def test_open_and_repeated_episodes_are_refused() -> None:
    with pytest.raises(ValueError, match="not closed"):
        decompose([(facts(frame_log("o1", outcome=None)), truth())])
    with pytest.raises(ValueError, match="given twice"):
        decompose([(facts(frame_log("p1")), truth())] * 2)


# ---- Clopper-Pearson ---------------------------------------------------------------------------


def test_clopper_pearson_bounds_against_known_values() -> None:
    # k = 0: the upper bound solves (1 - p)^n = 0.05 (about the rule of three, 3/n)
    assert clopper_pearson_upper(0, 1000) == pytest.approx(1 - 0.05 ** (1 / 1000), rel=1e-9)
    assert clopper_pearson_upper(0, 1000) == pytest.approx(0.0029913, abs=1e-7)
    assert clopper_pearson_upper(0, 1000) == pytest.approx(3 / 1000, rel=0.01)
    # tabulated exact binomial limits
    assert clopper_pearson_upper(1, 10) == pytest.approx(0.39416, abs=1e-5)
    assert clopper_pearson_upper(3, 3) == 1.0
    lo, hi = clopper_pearson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(1 - 0.025 ** (1 / 10), rel=1e-9)   # 0.30850
    lo, hi = clopper_pearson_interval(5, 10)
    assert (lo, hi) == (pytest.approx(0.18709, abs=1e-5), pytest.approx(0.81291, abs=1e-5))
    with pytest.raises(ValueError):
        clopper_pearson_upper(2, 1)
    with pytest.raises(ValueError):
        clopper_pearson_upper(0, 0)


# ---- the bound holds on any sample where it applies -------------------------------------------

LEAVES = ("H1-DIA", "A-FLAT", "H5-DEPTH")
episode_draw = st.fixed_dictionaries({
    "required": st.sets(st.sampled_from(LEAVES), min_size=1),
    "bad": st.sets(st.sampled_from(LEAVES)),
    "scope_drop": st.sets(st.sampled_from(LEAVES)),
    "reported_bad": st.sets(st.sampled_from(LEAVES)),
    "moved": st.sets(st.sampled_from(("face_A", "face_B"))),
    "outcome": st.sampled_from(("PASS", "NO-PASS", "UNRESOLVED")),
})


@settings(max_examples=150, deadline=None)
@given(st.lists(episode_draw, min_size=1, max_size=12))
def test_when_every_false_accept_is_explained_the_point_bound_covers_the_observed_rate(
        draws: list[dict[str, Any]]) -> None:
    pairs = []
    for i, d in enumerate(draws):
        eid = f"e{i}"
        required = tuple(r for r in LEAVES if r in d["required"])
        gt = truth(required, bad=tuple(r for r in required if r in d["bad"]),
                   scanned={cmd(eid, SCAN_OF[f]): "face_F" for f in d["moved"]})
        scope = tuple(r for r in LEAVES if r not in d["scope_drop"]) or ("H1-DIA",)
        # FRAME's evaluator releases PASS only when every reported status conforms
        flagged = () if d["outcome"] != "NO-PASS" else tuple(
            r for r in scope if r in d["reported_bad"])
        log = frame_log(eid, scope=scope, outcome=d["outcome"], reported_bad=flagged)
        pairs.append((facts(log), gt))
    fr = decompose(pairs).methods["frame"]
    assert fr.applies                      # a FRAME-style log always admits what it reports
    assert fr.observed_joint.estimate is not None and fr.bound is not None
    assert fr.observed_joint.estimate <= fr.bound + 1e-12
    assert fr.bound_upper is not None and fr.bound <= fr.bound_upper + 1e-12
    assert not math.isnan(fr.bound_upper)
