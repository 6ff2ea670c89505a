"""The inspection report E-hat: a deterministic projection of an episode's events and S."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from app.domain.episode import events as ev
from app.domain.episode.state import fold
from app.domain.spec import SpecIndex


def _timeline(events: Sequence[ev.Event]) -> list[dict[str, Any]]:
    rows: dict[str, dict[str, Any]] = {}
    for e in events:
        if isinstance(e, ev.ActionDispatched):
            rows[e.command_id] = {
                "command_id": e.command_id,
                "action": e.action,
                "kind": e.request.get("action", e.action),
                "role": e.role,
                "target": e.payload.get("region")
                or e.payload.get("skill")
                or e.payload.get("view")
                or e.payload.get("bin"),
                "outcome": "pending",
                "duration_s": None,
            }
        elif e.is_input and getattr(e, "command_id", None) in rows:
            row = rows[e.command_id]  # type: ignore[attr-defined]
            row["outcome"] = e.type_name()
            row["duration_s"] = getattr(e, "duration_s", None)
            if isinstance(e, ev.ActionFailed):
                row["error"] = e.error
    return list(rows.values())


def _provenance(rec: ev.EvidenceAdmitted | None,
                rel: ev.RelationEvaluated | None) -> dict[str, Any] | None:
    if rec is not None:
        return {"scan_command_id": rec.scan_command_id, "scan_sha256": rec.scan_sha256,
                "physical_slot": rec.slot, "spec_region": rec.region,
                "configuration": rec.configuration, "gate": rec.gate, "details": rec.details}
    if rel is not None:
        return {"relation_of": rel.constituents, "failures": rel.failures}
    return None


def build_report(
    index: SpecIndex, events: Sequence[ev.Event], ledger: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """Scope, every requirement with its evidence and status, correspondence and the verdict."""
    state = fold(events)
    order = state.order
    attempts: dict[str, list[dict[str, Any]]] = {}
    admitted: dict[str, ev.EvidenceAdmitted] = {}
    correspondence: list[dict[str, Any]] = []
    verdict: ev.VerdictAuthorized | None = None
    relations: dict[str, ev.RelationEvaluated] = {}
    for e in events:
        if isinstance(e, ev.EvidenceAdmitted):
            admitted.setdefault(e.requirement, e)
            attempts.setdefault(e.requirement, []).append(
                {
                    "scan_command_id": e.scan_command_id,
                    "admissible": True,
                    "value_mm": e.value_mm,
                    "failures": [],
                }
            )
        elif isinstance(e, ev.EvidenceRejected):
            attempts.setdefault(e.requirement, []).append(
                {
                    "scan_command_id": e.scan_command_id,
                    "admissible": False,
                    "value_mm": e.value_mm,
                    "failures": e.failures,
                }
            )
        elif isinstance(e, ev.CorrespondenceReleased | ev.CorrespondenceAbstained):
            correspondence.append({"decision": e.type_name(), **ev.to_payload(e)})
        elif isinstance(e, ev.ReorientVerified | ev.ReorientUnverified):
            correspondence.append({"decision": e.type_name(), **ev.to_payload(e)})
        elif isinstance(e, ev.RelationEvaluated):
            relations[e.requirement] = e
        elif isinstance(e, ev.VerdictAuthorized):
            verdict = e
        elif isinstance(e, ev.DirectVerdictReleased):       # vlm_direct: the VLM's own verdict
            verdict = ev.VerdictAuthorized(
                verdict=e.verdict, rule="released by the controlling VLM (no evaluator)",
                nonconforming=[r for r, ok in e.statuses.items() if not ok],
                authorized_by=e.model or "vlm")
    statuses = {s["requirement"]: s for s in state.statuses}
    requirements = []
    for rid in state.reported:
        r = index.requirements[rid]
        rec = admitted.get(rid)
        rel = relations.get(rid)
        value = rec.value_mm if rec else (rel.value_mm if rel and not rel.failures else None)
        st = statuses.get(rid)
        if st:
            status = "CONFORMING" if st["conforming"] else "NONCONFORMING"
        else:
            status = "MEASURED" if value is not None else "NO_EVIDENCE"
        requirements.append({
            "id": rid, "characteristic": r.characteristic, "region": r.region,
            "feature": r.feature, "relates": list(r.relates), "nominal_mm": r.nominal_mm,
            "tolerance_mm": r.tolerance_mm, "upper_limit_mm": r.upper_limit_mm,
            "datums": list(r.datums), "brought_in_by": state.scope_via.get(rid),
            "measured_mm": value, "admissible": value is not None, "status": status,
            "attempts": attempts.get(rid, []),
            "evidence": _provenance(rec, rel),
        })
    return {
        "episode_id": state.episode_id,
        "order_id": order.order_id if order else None,
        "instruction": order.instruction if order else None,
        "part_serial": order.part_serial if order else None,
        "specification": {
            "id": index.spec.id,
            "revision": index.revision,
            "title": index.spec.title,
        },
        "outcome": state.outcome,
        "closed": state.closed,
        "sorted_to": state.sorted_to,
        "verdict": None
        if verdict is None
        else {
            "verdict": verdict.verdict,
            "rule": verdict.rule,
            "nonconforming": verdict.nonconforming,
            "authorized_by": verdict.authorized_by,
        },
        "unresolved_reason": state.unresolved_reason,
        "scope": {
            "concepts": list(state.concepts),
            "requirements": [{"id": r, "via": state.scope_via.get(r)} for r in state.reported],
            "acquired": list(state.scope),
        },
        "method": state.method,
        "requirements": requirements,
        "correspondence": correspondence,
        "timeline": _timeline(events),
        "ledger": dict(ledger or {}),
    }
