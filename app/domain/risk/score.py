"""Episode scoring as the paper's experiments define it ("An episode succeeds only when ...").

An episode is claimed when it released PASS or NO-PASS. It succeeds when it is claimed, its
verdict is y*, and every r in R* is reported, with the reference status and valid evidence, and
the part lies in the verdict's bin. Valid evidence: an admissible record whose scan truly saw
the region the record claims, that region being one r depends on; a relation is valid when
every constituent is.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from app.domain.risk.facts import EpisodeFacts, EvidenceRecord
from app.domain.risk.truth import GroundTruth

Category = Literal["correct_pass", "unsupported_pass", "false_reject", "correct_fail",
                   "unsupported_fail", "false_accept", "unresolved"]
CATEGORIES: tuple[Category, ...] = ("correct_pass", "unsupported_pass", "false_reject",
                                    "correct_fail", "unsupported_fail", "false_accept",
                                    "unresolved")
SORT_BIN = {"PASS": "pass", "NO-PASS": "no_pass"}


@dataclass(frozen=True)
class EpisodeScore:
    """The terminal outcome of one episode against its ground truth, with what was wrong."""

    episode_id: str
    method: str
    outcome: str | None
    reference_verdict: str
    claimed: bool
    success: bool
    category: Category
    reasons: tuple[str, ...]

    def as_dict(self) -> dict[str, Any]:
        """JSON form."""
        return {"episode_id": self.episode_id, "method": self.method, "outcome": self.outcome,
                "reference_verdict": self.reference_verdict, "claimed": self.claimed,
                "success": self.success, "category": self.category,
                "reasons": list(self.reasons)}


def short(command_id: str) -> str:
    """A command's ordinal (`c0007`) for messages; ids of another form are shown whole."""
    head, _, tail = command_id.rpartition(".")
    return tail if head and tail else command_id


def true_region(facts: EpisodeFacts, gt: GroundTruth, command_id: str) -> str | None:
    """The region physically under the profiler for a scan: the cell's ground truth first, then
    the simulator's provenance; None when neither knows."""
    return gt.scanned.get(command_id) or facts.scan_truth.get(command_id)


def _record_problems(facts: EpisodeFacts, gt: GroundTruth, rid: str,
                     rec: EvidenceRecord | None, allowed: tuple[str, ...]) -> list[str]:
    if rec is None:
        return [f"no evidence for {rid}"]
    scan = short(rec.scan_command_id)
    if not rec.admissible:
        return [f"inadmissible evidence for {rid} (scan {scan})"]
    physical = true_region(facts, gt, rec.scan_command_id)
    if physical is None:
        return [f"scan {scan} has no recorded true region"]
    if physical != rec.region:
        return [f"mislocalized scan {scan} on {physical} (recorded as {rec.region})"]
    if allowed and rec.region not in allowed:
        return [f"evidence for {rid} comes from {rec.region}, which it does not depend on"]
    return []


def evidence_problems(facts: EpisodeFacts, gt: GroundTruth, rid: str) -> list[str]:
    """Why r lacks valid evidence; empty when its evidence is valid."""
    allowed = gt.regions.get(rid, ())
    if rid in facts.relations:
        return [p for q in facts.relations[rid]
                for p in _record_problems(facts, gt, q, facts.evidence.get(q), allowed)]
    return _record_problems(facts, gt, rid, facts.evidence.get(rid), allowed)


def has_admitted_evidence(facts: EpisodeFacts, rid: str) -> bool:
    """r was evaluated from admissible records (a relation: every constituent's), right or wrong
    in location: the premise of A_r."""
    parts = facts.relations.get(rid, (rid,))
    return all((rec := facts.evidence.get(q)) is not None and rec.admissible for q in parts)


def _word(conforming: bool) -> str:
    return "conforming" if conforming else "nonconforming"


def score(facts: EpisodeFacts, gt: GroundTruth) -> EpisodeScore:
    """Score one episode against its ground truth."""
    claimed = facts.outcome in SORT_BIN
    reasons: list[str] = []
    if facts.outcome is None:
        reasons.append("episode not closed")
    elif not claimed:
        reasons.append(f"outcome {facts.outcome}")
    else:
        if facts.outcome != gt.verdict:
            reasons.append(f"verdict {facts.outcome}, reference {gt.verdict}")
        for rid in gt.required:
            if rid not in facts.scope:
                reasons.append(f"scope omits {rid}")
            status = facts.statuses.get(rid)
            if status is None:
                reasons.append(f"no status for {rid}")
            elif status != gt.statuses[rid]:
                reasons.append(f"wrong status for {rid}: reported {_word(status)}, "
                               f"reference {_word(gt.statuses[rid])}")
            reasons += evidence_problems(facts, gt, rid)
        want = SORT_BIN[str(facts.outcome)]
        if facts.sorted_to != want:
            reasons.append(f"wrong bin: sorted to {facts.sorted_to or 'no bin'}, "
                           f"verdict {facts.outcome} goes to {want}")
    reasons = list(dict.fromkeys(reasons))
    success = claimed and not reasons
    return EpisodeScore(facts.episode_id, facts.method, facts.outcome, gt.verdict, claimed,
                        success, _category(facts.outcome, gt.verdict, claimed, success),
                        tuple(reasons))


def _category(outcome: str | None, reference: str, claimed: bool, success: bool) -> Category:
    if not claimed:
        return "unresolved"
    if reference == "PASS":
        if success:
            return "correct_pass"
        return "unsupported_pass" if outcome == "PASS" else "false_reject"
    if success:
        return "correct_fail"
    return "unsupported_fail" if outcome == "NO-PASS" else "false_accept"
