"""The inspection report E-hat: a deterministic projection of an episode's events and S.

Every key is read by someone (the API's JSON, the audit report in HTML and PDF, the QIF
export, the demo), so keys are only ever added, never renamed or removed. The report is a pure
function of the events, the specification and the ledger range it was read from: the same
ledger gives the same report, byte for byte once serialized.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from app.domain.episode import events as ev
from app.domain.episode.state import fold
from app.domain.spec import Requirement, SpecIndex

# Who stands behind a verdict, by the `authorized_by` its event records.
_AUTHORITIES = {
    "deterministic-evaluator": "deterministic, specification-driven evaluator: runtime coverage "
                               "(eq. 19), admissibility and the tolerance tests (eqs. 20-21)",
}


def _result(e: ev.Event) -> str:
    """A one-word outcome of an action, from the input event that completed it."""
    if isinstance(e, ev.ReorientCompleted):
        return e.reported
    if isinstance(e, ev.ReorientInterrupted):
        return "interrupted"
    if isinstance(e, ev.ActionFailed):
        return "failed"
    if isinstance(e, ev.PartSorted):
        return f"sorted to {e.bin}"
    return "completed"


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
                "result": "pending",
                "backend": None,
                "failures": [],
            }
        elif e.is_input and getattr(e, "command_id", None) in rows:
            row = rows[e.command_id]  # type: ignore[attr-defined]
            row["outcome"] = e.type_name()
            row["duration_s"] = getattr(e, "duration_s", None)
            row["result"] = _result(e)
            row["backend"] = getattr(e, "backend", None)
            if isinstance(e, ev.ActionFailed):
                row["error"] = e.error
        elif isinstance(e, ev.ScanDiagnosed) and e.scan_command_id in rows:
            rows[e.scan_command_id]["result"] = e.diagnosis
            rows[e.scan_command_id]["failures"] = list(e.failures)
        elif isinstance(e, ev.ReorientVerified) and e.reorient_command_id in rows:
            rows[e.reorient_command_id]["result"] = f"verified {e.configuration}"
        elif isinstance(e, ev.ReorientUnverified) and e.reorient_command_id in rows:
            rows[e.reorient_command_id]["result"] = f"unverified: observed {e.observed}"
    return list(rows.values())


def _correspondence(e: ev.Event) -> dict[str, Any]:
    """One gate decision in a stable shape (same keys for every kind), plus its raw payload."""
    row: dict[str, Any] = {"decision": e.type_name(), **ev.to_payload(e)}
    if isinstance(e, ev.CorrespondenceReleased):
        row.update(kind="gate", released=True, reason=None)
    elif isinstance(e, ev.CorrespondenceAbstained):
        runner = e.top[1][0] if len(e.top) > 1 else None
        row.update(kind="gate", released=False, configuration=e.best, runner_up=runner)
    elif isinstance(e, ev.ReorientVerified):
        row.update(kind="reorient_check", released=True, round=None, score=None, margin=None,
                   runner_up=None, reason=None)
    elif isinstance(e, ev.ReorientUnverified):
        row.update(kind="reorient_check", released=False, round=None, score=None, margin=None,
                   runner_up=None, configuration=e.observed)
    return row


def _provenance(rec: ev.EvidenceAdmitted | None,
                rel: ev.RelationEvaluated | None) -> dict[str, Any] | None:
    if rec is not None:
        return {"scan_command_id": rec.scan_command_id, "scan_sha256": rec.scan_sha256,
                "physical_slot": rec.slot, "spec_region": rec.region,
                "configuration": rec.configuration, "gate": rec.gate, "details": rec.details}
    if rel is not None:
        return {"relation_of": rel.constituents, "failures": rel.failures}
    return None


def limits(r: Requirement) -> tuple[float | None, float | None]:
    """The acceptance interval [lower, upper] in mm (lower None for an upper limit, eq. 21)."""
    if r.upper_limit_mm is not None:
        return None, r.upper_limit_mm
    if r.nominal_mm is None or r.tolerance_mm is None:
        return None, None
    return r.nominal_mm - r.tolerance_mm, r.nominal_mm + r.tolerance_mm


def normalized_deviation(r: Requirement, value_mm: float | None) -> float | None:
    """Deviation in units of the tolerance: the band is [-1, 1] (eq. 20) or [0, 1] (eq. 21)."""
    if value_mm is None:
        return None
    if r.upper_limit_mm is not None:
        return value_mm / r.upper_limit_mm
    if r.nominal_mm is None or not r.tolerance_mm:
        return None
    return (value_mm - r.nominal_mm) / r.tolerance_mm


def _grounding(events: Sequence[ev.Event]) -> dict[str, Any] | None:
    """How the instruction was read: the grounder, its lexicon revision, and every span that
    selects something (neutral words are left out; the event keeps them all)."""
    grounded = [e for e in events if isinstance(e, ev.InstructionGrounded)]
    if not grounded:
        return None
    g = grounded[-1]
    spans = [{"span": s.get("span"), "as": s.get("as"), "targets": list(s.get("targets", ())),
              "note": s.get("note", "")}
             for s in g.explanation if s.get("as") not in ("neutral", "value")]
    return {"grounder": g.grounder, "lexicon": g.lexicon, "abstained": g.abstained,
            "unexplained": list(g.unexplained), "requirements": list(g.requirements),
            "spans": spans}


def _work_order(order: ev.WorkOrderAccepted | None) -> dict[str, Any] | None:
    if order is None:
        return None
    return {"order_id": order.order_id, "instruction": order.instruction,
            "part_serial": order.part_serial, "specification": order.specification,
            "specification_id": order.specification_id, "cell": order.cell,
            "method": order.method, "accepted_by": order.accepted_by,
            "budgets": order.budgets.model_dump(mode="json")}


def _verdict(verdict: ev.VerdictAuthorized | None) -> dict[str, Any] | None:
    if verdict is None:
        return None
    by = verdict.authorized_by
    return {
        "verdict": verdict.verdict,
        "rule": verdict.rule,
        "nonconforming": verdict.nonconforming,
        "authorized_by": by,
        "authority": _AUTHORITIES.get(by, f"{by}: a learned model's own verdict, not gated by "
                                          "the deterministic evaluator"),
        "deterministic": by in _AUTHORITIES,
    }


def _authority(verdict: dict[str, Any] | None, outcome: str | None,
               reason: str | None) -> dict[str, Any]:
    """Who or what decided the outcome: the verdict's authority, or why none was given."""
    if verdict is not None:
        return {"outcome": verdict["verdict"], "authorized_by": verdict["authorized_by"],
                "description": verdict["authority"], "deterministic": verdict["deterministic"]}
    if outcome == "UNRESOLVED":
        return {"outcome": outcome, "authorized_by": None, "deterministic": True,
                "description": "no verdict authorized: the part goes to manual review "
                               f"({reason})"}
    return {"outcome": outcome, "authorized_by": None, "deterministic": True,
            "description": "the episode is still open: no verdict yet"}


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
    diagnoses: dict[str, str] = {}
    for e in events:
        if isinstance(e, ev.EvidenceAdmitted):
            admitted.setdefault(e.requirement, e)
            attempts.setdefault(e.requirement, []).append(
                {
                    "scan_command_id": e.scan_command_id,
                    "admissible": True,
                    "value_mm": e.value_mm,
                    "failures": [],
                    "scan_sha256": e.scan_sha256,
                    "region": e.region,
                    "configuration": e.configuration,
                }
            )
        elif isinstance(e, ev.EvidenceRejected):
            attempts.setdefault(e.requirement, []).append(
                {
                    "scan_command_id": e.scan_command_id,
                    "admissible": False,
                    "value_mm": e.value_mm,
                    "failures": e.failures,
                    "scan_sha256": e.scan_sha256,
                    "region": e.region,
                    "configuration": e.configuration,
                }
            )
        elif isinstance(e, ev.CorrespondenceReleased | ev.CorrespondenceAbstained
                        | ev.ReorientVerified | ev.ReorientUnverified):
            correspondence.append(_correspondence(e))
        elif isinstance(e, ev.RelationEvaluated):
            relations[e.requirement] = e
        elif isinstance(e, ev.ScanDiagnosed):
            diagnoses[e.scan_command_id] = e.diagnosis
        elif isinstance(e, ev.VerdictAuthorized):
            verdict = e
        elif isinstance(e, ev.DirectVerdictReleased):       # vlm_direct: the VLM's own verdict
            verdict = ev.VerdictAuthorized(
                verdict=e.verdict, rule="released by the controlling VLM (no evaluator)",
                nonconforming=[r for r, ok in e.statuses.items() if not ok],
                authorized_by=e.model or "vlm")
    for rows in attempts.values():
        for a in rows:
            a["diagnosis"] = diagnoses.get(a["scan_command_id"])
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
        lower, upper = limits(r)
        tried = attempts.get(rid, [])
        requirements.append({
            "id": rid, "characteristic": r.characteristic, "region": r.region,
            "feature": r.feature, "relates": list(r.relates), "nominal_mm": r.nominal_mm,
            "tolerance_mm": r.tolerance_mm, "upper_limit_mm": r.upper_limit_mm,
            "datums": list(r.datums), "brought_in_by": state.scope_via.get(rid),
            "measured_mm": value, "admissible": value is not None, "status": status,
            "attempts": tried,
            "evidence": _provenance(rec, rel),
            "description": r.description,
            "acceptance_mm": {"lower": lower, "upper": upper},
            "deviation_mm": None if value is None or r.nominal_mm is None
            or r.upper_limit_mm is not None else value - r.nominal_mm,
            "normalized_deviation": normalized_deviation(r, value),
            "rejected_failures": sorted({f for a in tried if not a["admissible"]
                                         for f in a["failures"]}),
        })
    verdict_row = _verdict(verdict)
    timeline = _timeline(events)
    ledger_row = dict(ledger or {})
    if "last_hash" in ledger_row:
        ledger_row.setdefault("chain_head_hash", ledger_row["last_hash"])
    ledger_row.setdefault("events", len(events))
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
        "verdict": verdict_row,
        "unresolved_reason": state.unresolved_reason,
        "scope": {
            "concepts": list(state.concepts),
            "requirements": [{"id": r, "via": state.scope_via.get(r)} for r in state.reported],
            "acquired": list(state.scope),
            "concept_names": {c: index.concepts[c].name for c in state.concepts
                              if c in index.concepts},
            "grounding": _grounding(events),
        },
        "method": state.method,
        "requirements": requirements,
        "correspondence": correspondence,
        "timeline": timeline,
        "ledger": ledger_row,
        "work_order": _work_order(order),
        "authority": _authority(verdict_row, state.outcome, state.unresolved_reason),
        "uncovered": [r["id"] for r in requirements if r["status"] == "NO_EVIDENCE"],
        "total_duration_s": sum(float(t["duration_s"] or 0.0) for t in timeline),
    }
