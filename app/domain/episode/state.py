"""Inspection state z_t (eq. 9) as a frozen fold over the episode's events."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

from app.domain.conformance import EvidenceRecord
from app.domain.episode import events as ev


def _frozen(d: Mapping[str, Any]) -> Mapping[str, Any]:
    return MappingProxyType(dict(d))


EMPTY: Mapping[str, Any] = MappingProxyType({})


def _empty() -> Mapping[str, Any]:
    return EMPTY


@dataclass(frozen=True)
class Pending:
    """A dispatched command still waiting for its outcome."""

    action: str
    payload: Mapping[str, Any]


@dataclass(frozen=True)
class EpisodeState:
    """z_t = (R, x, mu, M, U, d, B) plus the bookkeeping the router needs."""

    episode_id: str = ""
    order: ev.WorkOrderAccepted | None = None
    phase: str = "new"  # new|grounding|looking|scanning|reorienting|sorting|closed
    concepts: tuple[str, ...] = ()
    scope: tuple[str, ...] = ()  # R-hat
    scope_via: Mapping[str, str] = field(default_factory=_empty)
    report_scope: tuple[str, ...] = ()  # requested scope when acquisition is wider (exhaustive)
    configuration: str | None = None  # x-hat (None = bottom: no scan authorized)
    gate_snapshot: Mapping[str, float] = field(default_factory=_empty)
    candidate: str | None = None  # post-REORIENT candidate awaiting LOOK verification
    reorient_pending: Mapping[str, Any] = field(
        default_factory=_empty
    )  # the unverified REORIENT (command id, target)
    look_round: int = 0
    round_views: tuple[str, ...] = ()
    round_scores: Mapping[str, Mapping[str, float]] = field(default_factory=_empty)
    evidence: Mapping[str, EvidenceRecord] = field(
        default_factory=_empty
    )  # M_t (admitted records only)
    rejected_attempts: int = 0
    last_diagnosis: Mapping[str, Any] = field(default_factory=_empty)  # d_t
    access_blocked: frozenset[tuple[str, str]] = frozenset()
    relations_failed: frozenset[str] = frozenset()
    grounding_attempts: int = 0
    reorients_used: int = 0
    reacquires_used: Mapping[str, int] = field(default_factory=_empty)
    scans_dispatched: Mapping[str, int] = field(default_factory=_empty)
    model_retries_used: Mapping[str, int] = field(default_factory=_empty)
    sort_attempts: int = 0
    pending: Mapping[str, Pending] = field(default_factory=_empty)
    commands_issued: int = 0
    statuses: tuple[Mapping[str, Any], ...] = ()
    outcome: str | None = None  # PASS | NO-PASS | UNRESOLVED
    unresolved_reason: str | None = None
    sorted_to: str | None = None
    closed: bool = False
    # vlm_direct only: the controller's running notes, decisions asked for, the current LOOK
    # batch's images and the latest operator reading of each requirement
    direct_notes: Mapping[str, Any] = field(default_factory=_empty)
    direct_steps: int = 0
    direct_images: Mapping[str, str] = field(default_factory=_empty)
    direct_readings: Mapping[str, Mapping[str, Any]] = field(default_factory=_empty)

    @property
    def budgets(self) -> ev.Budgets:
        """The budgets fixed by the work order."""
        return self.order.budgets if self.order else ev.Budgets()

    @property
    def method(self) -> str:
        """frame | exhaustive | vlm_direct."""
        return self.order.method if self.order else "frame"

    @property
    def reported(self) -> tuple[str, ...]:
        """The requirements the report and verdict cover (R-hat)."""
        return self.report_scope or self.scope


def evolve(state: EpisodeState, event: ev.Event) -> EpisodeState:
    """Apply one event: the single mutator of the inspection state."""
    handler = _HANDLERS.get(type(event))
    state = handler(state, event) if handler else state
    command_id = getattr(event, "command_id", None)
    if event.is_input and command_id in state.pending:
        rest = {k: v for k, v in state.pending.items() if k != command_id}
        state = replace(state, pending=_frozen(rest))
    return state


def fold(events: Iterable[ev.Event], state: EpisodeState | None = None) -> EpisodeState:
    """The current state is the fold of the episode's events."""
    s = state or EpisodeState()
    for e in events:
        s = evolve(s, e)
    return s


def _accepted(s: EpisodeState, e: ev.WorkOrderAccepted) -> EpisodeState:
    return replace(s, episode_id=e.episode_id, order=e, phase="grounding")


def _dispatched(s: EpisodeState, e: ev.ActionDispatched) -> EpisodeState:
    pending = {**s.pending, e.command_id: Pending(e.action, _frozen(e.payload))}
    s = replace(s, pending=_frozen(pending), commands_issued=s.commands_issued + 1)
    if e.action == "GroundInstruction":
        return replace(s, grounding_attempts=s.grounding_attempts + 1)
    if e.action == "Look" and e.payload["round"] != s.look_round:
        return replace(
            s,
            look_round=e.payload["round"],
            round_views=tuple(e.request["views"]),
            round_scores=EMPTY,
            direct_images=EMPTY,
            phase="looking",
        )
    if e.action == "Scan":
        region = e.payload["region"]
        used = dict(s.reacquires_used)
        if e.payload["attempt"] > 1:
            used[region] = used.get(region, 0) + 1
        sent = {**s.scans_dispatched, region: s.scans_dispatched.get(region, 0) + 1}
        return replace(s, reacquires_used=_frozen(used), scans_dispatched=_frozen(sent),
                       phase="scanning")
    if e.action == "Reorient":
        return replace(
            s,
            reorients_used=s.reorients_used + 1,
            phase="reorienting",
            reorient_pending=_frozen(
                {
                    "command_id": e.command_id,
                    "target_region": e.payload["target_region"],
                    "expected": e.payload["expected_configuration"],
                    "skill": e.payload["skill"],
                    "verify_region": e.payload["verify_region"],
                }
            ),
        )
    if e.action == "Sort":
        return replace(s, phase="sorting", sort_attempts=s.sort_attempts + 1)
    if e.action == "ChooseAction":
        return replace(s, direct_steps=s.direct_steps + 1)
    if e.action == "MatchRegions" and e.payload.get("retry", 0):
        used = dict(s.model_retries_used)
        used[e.payload["view"]] = used.get(e.payload["view"], 0) + 1
        return replace(s, model_retries_used=_frozen(used))
    return s


def _matched(s: EpisodeState, e: ev.RegionsMatched) -> EpisodeState:
    if e.round != s.look_round or e.command_id not in s.pending:
        return s
    return replace(s, round_scores=_frozen({**s.round_scores, e.view: _frozen(e.scores)}))


def _model_rejected(s: EpisodeState, e: ev.ModelOutputRejected) -> EpisodeState:
    if e.view == "controller":          # vlm_direct: the controller's retries
        used = {**s.model_retries_used, "controller": s.model_retries_used.get("controller", 0) + 1}
        return replace(s, model_retries_used=_frozen(used))
    rest = {k: v for k, v in s.round_scores.items() if k != e.view}
    return replace(s, round_scores=_frozen(rest))


def _failed(s: EpisodeState, e: ev.ActionFailed) -> EpisodeState:
    if e.action == "Reorient" and e.command_id in s.pending:
        return replace(s, configuration=None, gate_snapshot=EMPTY, candidate=None)
    return s


def _released(s: EpisodeState, e: ev.CorrespondenceReleased) -> EpisodeState:
    snap = {"score": e.score, "margin": e.margin, "round": float(e.round)}
    return replace(s, configuration=e.configuration, gate_snapshot=_frozen(snap))


def _abstained(s: EpisodeState, e: ev.CorrespondenceAbstained) -> EpisodeState:
    return replace(s, configuration=None, gate_snapshot=EMPTY)


def _reoriented(s: EpisodeState, e: ev.ReorientCompleted | ev.ReorientInterrupted) -> EpisodeState:
    if e.command_id not in s.pending:
        return s
    expected = s.reorient_pending.get("expected") if isinstance(e, ev.ReorientCompleted) else None
    return replace(s, configuration=None, gate_snapshot=EMPTY, candidate=expected)


def _verified(s: EpisodeState, e: ev.ReorientVerified | ev.ReorientUnverified) -> EpisodeState:
    return replace(s, candidate=None, reorient_pending=EMPTY)


def _admitted(s: EpisodeState, e: ev.EvidenceAdmitted) -> EpisodeState:
    if e.requirement in s.evidence:
        return s
    cu, cv = e.details.get("center_u_mm"), e.details.get("center_v_mm")
    rec = EvidenceRecord(e.requirement, e.value_mm, e.region, e.slot, e.configuration,
                         e.scan_command_id, None if cu is None or cv is None else (cu, cv))
    return replace(s, evidence=_frozen({**s.evidence, e.requirement: rec}))


def _related(s: EpisodeState, e: ev.RelationEvaluated) -> EpisodeState:
    if e.value_mm is None or e.failures or e.requirement in s.evidence:
        return replace(s, relations_failed=s.relations_failed | {e.requirement})
    rec = EvidenceRecord(e.requirement, e.value_mm, "", "", "", "relation")
    return replace(s, evidence=_frozen({**s.evidence, e.requirement: rec}))


def _rejected(s: EpisodeState, e: ev.EvidenceRejected) -> EpisodeState:
    return replace(s, rejected_attempts=s.rejected_attempts + 1)


def _diagnosed(s: EpisodeState, e: ev.ScanDiagnosed) -> EpisodeState:
    s = replace(s, last_diagnosis=_frozen(e.model_dump(mode="json")))
    if e.diagnosis == "CHANGE_ACCESS" and s.configuration:
        return replace(s, access_blocked=s.access_blocked | {(s.configuration, e.region)})
    return s


def _scoped(s: EpisodeState, e: ev.ScopeGrounded) -> EpisodeState:
    return replace(s, concepts=tuple(e.concepts))


def _expanded(s: EpisodeState, e: ev.ScopeExpanded) -> EpisodeState:
    return replace(s, scope=tuple(e.requirements), scope_via=_frozen(e.via),
                   report_scope=tuple(e.report))


def _looked(s: EpisodeState, e: ev.LookObserved) -> EpisodeState:
    if s.method != "vlm_direct" or e.command_id not in s.pending:
        return s
    if s.pending[e.command_id].payload.get("round") != s.look_round:
        return s
    return replace(s, direct_images=_frozen({**s.direct_images, e.view: e.image_sha256}))


def _chosen(s: EpisodeState, e: ev.ActionChosen) -> EpisodeState:
    if e.command_id not in s.pending:
        return s
    scope = tuple(e.scope) if e.scope else s.scope
    return replace(s, direct_notes=_frozen(e.notes), scope=scope,
                   configuration=e.believed_configuration)


def _read(s: EpisodeState, e: ev.ReadingsTaken) -> EpisodeState:
    latest = {str(r["requirement"]): _frozen({**r, "scan_command_id": e.scan_command_id})
              for r in e.readings}
    return replace(s, direct_readings=_frozen({**s.direct_readings, **latest}))


def _released_directly(s: EpisodeState, e: ev.DirectVerdictReleased) -> EpisodeState:
    rows = tuple(_frozen({"requirement": r, "conforming": ok, "claimed_by": e.model})
                 for r, ok in e.statuses.items())
    return replace(s, outcome=e.verdict, statuses=rows)


def _evaluated(s: EpisodeState, e: ev.ConformanceEvaluated) -> EpisodeState:
    return replace(s, statuses=tuple(_frozen(x) for x in e.statuses))


def _verdict(s: EpisodeState, e: ev.VerdictAuthorized) -> EpisodeState:
    return replace(s, outcome=e.verdict)


def _unresolved(s: EpisodeState, e: ev.EpisodeUnresolved) -> EpisodeState:
    return replace(s, outcome="UNRESOLVED", unresolved_reason=e.reason, configuration=None)


def _sorted(s: EpisodeState, e: ev.PartSorted) -> EpisodeState:
    return replace(s, sorted_to=e.bin) if e.command_id in s.pending else s


def _closed(s: EpisodeState, e: ev.EpisodeClosed) -> EpisodeState:
    return replace(s, closed=True, phase="closed", outcome=e.outcome)


_HANDLERS: dict[type, Any] = {
    ev.WorkOrderAccepted: _accepted,
    ev.ActionDispatched: _dispatched,
    ev.RegionsMatched: _matched,
    ev.ModelOutputRejected: _model_rejected,
    ev.ActionFailed: _failed,
    ev.CorrespondenceReleased: _released,
    ev.CorrespondenceAbstained: _abstained,
    ev.ReorientCompleted: _reoriented,
    ev.ReorientInterrupted: _reoriented,
    ev.ReorientVerified: _verified,
    ev.ReorientUnverified: _verified,
    ev.EvidenceAdmitted: _admitted,
    ev.RelationEvaluated: _related,
    ev.EvidenceRejected: _rejected,
    ev.ScanDiagnosed: _diagnosed,
    ev.ScopeGrounded: _scoped,
    ev.ScopeExpanded: _expanded,
    ev.ConformanceEvaluated: _evaluated,
    ev.VerdictAuthorized: _verdict,
    ev.EpisodeUnresolved: _unresolved,
    ev.PartSorted: _sorted,
    ev.EpisodeClosed: _closed,
    ev.LookObserved: _looked,
    ev.ActionChosen: _chosen,
    ev.ReadingsTaken: _read,
    ev.DirectVerdictReleased: _released_directly,
}
