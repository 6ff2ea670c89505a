"""Coverage (eq. 19), tests (eq. 20-21), Psi, and the router/dispatcher (eq. 9-10)."""

from __future__ import annotations

from dataclasses import replace
from types import MappingProxyType

import pytest

from app.domain.conformance import (
    CoverageIncomplete,
    EvidenceRecord,
    evaluate,
    supports,
    uncovered,
    verdict,
)
from app.domain.episode import events as ev
from app.domain.episode.route import (
    DispatchRejected,
    NextAction,
    Proposal,
    dispatch,
    route,
    skill_path,
)
from app.domain.episode.state import EpisodeState
from tests.factories import cube_index


def record(req: str, value: float, config: str = "A-up.E-left", slot: str = "up") -> EvidenceRecord:
    ix = cube_index()
    return EvidenceRecord(req, value, ix.requirements[req].region, slot, config, "c1")


def test_bilateral_and_upper_limit_tests() -> None:
    ix = cube_index()
    assert evaluate(ix.requirements["H1-DIA"], 6.049).conforming
    assert not evaluate(ix.requirements["H1-DIA"], 5.9499).conforming
    assert evaluate(ix.requirements["H1-DIA"], 5.97).deviation_mm == pytest.approx(-0.03)
    assert evaluate(ix.requirements["A-FLAT"], 0.030).conforming
    assert not evaluate(ix.requirements["A-FLAT"], 0.0301).conforming


def test_evidence_supports_only_through_its_correspondence_snapshot() -> None:
    ix = cube_index()
    assert supports(ix, record("H1-DIA", 6.0), ix.requirements["H1-DIA"])
    # the snapshot says face_B was up: the record cannot support a face_A requirement
    assert not supports(ix, record("H1-DIA", 6.0, config="B-up.E-left"),
                        ix.requirements["H1-DIA"])
    assert not supports(ix, record("H1-DIA", 6.0), ix.requirements["H2-DIA"])


def test_verdict_needs_complete_coverage_and_fails_on_one_nonconformance() -> None:
    ix = cube_index()
    scope = ("H1-DIA", "A-FLAT")
    with pytest.raises(CoverageIncomplete):
        verdict(ix, scope, {"H1-DIA": record("H1-DIA", 6.0)})
    ok = {"H1-DIA": record("H1-DIA", 6.0), "A-FLAT": record("A-FLAT", 0.01)}
    assert verdict(ix, scope, ok)[0] == "PASS"
    bad = {**ok, "A-FLAT": record("A-FLAT", 0.05)}
    assert verdict(ix, scope, bad)[0] == "NO-PASS"
    assert uncovered(ix, scope, {"H1-DIA": record("H1-DIA", 6.0)}) == ("A-FLAT",)


def state(config: str | None, scope: tuple[str, ...], **kw: object) -> EpisodeState:
    return replace(EpisodeState(), configuration=config, scope=scope, **kw)


def test_router_scans_what_is_scannable_then_changes_access() -> None:
    ix = cube_index()
    s = state("A-up.E-left", ("H1-DIA", "H5-DIA"))
    r = route(ix, s)
    assert (r.action, r.targets) == ("SCAN", ("face_A",))
    s = replace(s, evidence=MappingProxyType({"H1-DIA": record("H1-DIA", 6.0)}))
    r = route(ix, s)
    assert r.action == "REORIENT" and r.targets == ("flip_backward",)
    assert r.constraints["final_configuration"].startswith("B-up")


def test_router_finishes_on_coverage_and_gives_up_without_budget() -> None:
    ix = cube_index()
    s = state("A-up.E-left", ("H1-DIA",),
              evidence=MappingProxyType({"H1-DIA": record("H1-DIA", 6.0)}))
    assert route(ix, s).action == "FINISH"
    s = state("A-up.E-left", ("H5-DIA",), reorients_used=ev.Budgets().reorients)
    assert route(ix, s).action == "UNRESOLVED"
    assert route(ix, state(None, ("H5-DIA",))).action == "UNRESOLVED"


def test_skill_path_reaches_the_opposite_face_in_two_flips() -> None:
    ix = cube_index()
    found = skill_path(ix, "A-up.E-left", ["face_F"], frozenset())
    assert found is not None
    skills, final, region = found
    assert len(skills) == 2 and region == "face_F" and ix.scannable(final) == ("face_F",)


def test_dispatcher_rejects_proposals_that_disagree_with_the_state() -> None:
    ix = cube_index()
    s = state("A-up.E-left", ("H1-DIA", "H5-DIA"))
    req = NextAction("SCAN", ("face_A",), {"requirements": ["H1-DIA"]})
    assert dispatch(ix, s, req, Proposal("SCAN", "face_A", ("H1-DIA",))).region == "face_A"
    with pytest.raises(DispatchRejected, match="not scannable"):
        dispatch(ix, s, req, Proposal("SCAN", "face_B", ("H5-DIA",)))
    with pytest.raises(DispatchRejected, match="unknown region"):
        dispatch(ix, s, req, Proposal("SCAN", "face_Q", ("H1-DIA",)))
    with pytest.raises(DispatchRejected, match="router requested"):
        dispatch(ix, s, req, Proposal("REORIENT", skill="flip_right"))
    with pytest.raises(DispatchRejected, match="not in scope"):
        dispatch(ix, s, req, Proposal("SCAN", "face_A", ("A-FLAT",)))
    with pytest.raises(DispatchRejected, match="scan is not authorized"):
        dispatch(ix, state(None, ("H1-DIA",)), req, Proposal("SCAN", "face_A", ("H1-DIA",)))
    reo = NextAction("REORIENT", ("flip_backward",))
    with pytest.raises(DispatchRejected, match="unknown skill"):
        dispatch(ix, s, reo, Proposal("REORIENT", skill="teleport"))
