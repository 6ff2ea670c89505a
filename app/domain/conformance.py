"""Coverage audit (eq. 19), deterministic tests (eq. 20, 21) and the verdict rule Psi."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from app.domain.spec import Requirement, SpecIndex


@dataclass(frozen=True)
class EvidenceRecord:
    """An admitted record e = (r, q, b=1, l) with its acquisition-time correspondence snapshot."""

    requirement: str
    value_mm: float
    region: str
    slot: str
    configuration: str
    scan_command_id: str
    center: tuple[float, float] | None = None      # DRF centre of a located feature, mm


def supports(index: SpecIndex, record: EvidenceRecord, requirement: Requirement) -> bool:
    """e |=_{mu_e} r: the record is for r and its snapshot maps the scanned slot to r's region.

    A relation's record is formed from its constituents' records, which are audited themselves.
    """
    if record.requirement != requirement.id:
        return False
    if requirement.relates:
        return True
    cfg = index.configurations.get(record.configuration)
    return cfg is not None and cfg.assignment.get(record.slot) == requirement.region


def uncovered(
    index: SpecIndex, scope: Iterable[str], evidence: Mapping[str, EvidenceRecord]
) -> tuple[str, ...]:
    """U_t of eq. 6 under the runtime coverage test of eq. 19 (scope order kept)."""
    def covered(rid: str) -> bool:
        req = index.requirements[rid]
        rec = evidence.get(rid)
        return (rec is not None and supports(index, rec, req)
                and all(covered(c) for c in req.relates))

    return tuple(rid for rid in scope if not covered(rid))


@dataclass(frozen=True)
class RequirementStatus:
    """The deterministic status of one requirement from its admitted value."""

    requirement: str
    characteristic: str
    value_mm: float
    nominal_mm: float | None
    tolerance_mm: float | None
    upper_limit_mm: float | None
    conforming: bool
    deviation_mm: float | None


def evaluate(requirement: Requirement, value_mm: float) -> RequirementStatus:
    """Eq. 20 (bilateral |q - q0| <= tau) or eq. 21 (upper limit q <= tau)."""
    if requirement.upper_limit_mm is not None:
        ok = value_mm <= requirement.upper_limit_mm
        deviation = None
    else:
        assert requirement.nominal_mm is not None and requirement.tolerance_mm is not None
        deviation = value_mm - requirement.nominal_mm
        ok = abs(deviation) <= requirement.tolerance_mm
    return RequirementStatus(
        requirement=requirement.id,
        characteristic=requirement.characteristic,
        value_mm=value_mm,
        nominal_mm=requirement.nominal_mm,
        tolerance_mm=requirement.tolerance_mm,
        upper_limit_mm=requirement.upper_limit_mm,
        conforming=ok,
        deviation_mm=deviation,
    )


class CoverageIncomplete(ValueError):
    """A verdict was asked for while some requirement in scope lacks admitted evidence."""


def verdict(
    index: SpecIndex, scope: Iterable[str], evidence: Mapping[str, EvidenceRecord]
) -> tuple[str, list[RequirementStatus]]:
    """Psi over complete evidence: PASS iff every requirement in scope conforms."""
    scope = tuple(scope)
    missing = uncovered(index, scope, evidence)
    if missing:
        raise CoverageIncomplete(f"no admitted evidence for {', '.join(missing)}")
    statuses = [evaluate(index.requirements[r], evidence[r].value_mm) for r in scope]
    rule = index.spec.verdict_rule.type
    if rule != "all_conform":
        raise ValueError(f"unknown verdict rule {rule}")
    return ("PASS" if all(s.conforming for s in statuses) else "NO-PASS"), statuses
