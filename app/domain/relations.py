"""Relation operators: cross-feature consistency and spacing, from admitted records only.

Consistency is |q_a - q_b| of two like admitted values; spacing is the Euclidean distance
between two admitted DRF centres on one region (paper, Deterministic Association and Operator
Library). Neither runs until both constituents are admitted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from app.domain.conformance import EvidenceRecord
from app.domain.spec import Requirement

CENTRE_MISSING = "CONSTITUENT_CENTRE_MISSING"


@dataclass(frozen=True)
class RelationValue:
    """A relation's value, or the reason it could not be formed from its constituents."""

    requirement: str
    value_mm: float | None
    constituents: tuple[str, ...]
    failures: tuple[str, ...]


def evaluate_relation(requirement: Requirement,
                      evidence: Mapping[str, EvidenceRecord]) -> RelationValue | None:
    """The relation's value once both constituents are admitted; None while one is missing."""
    parts = [evidence.get(r) for r in requirement.relates]
    if any(p is None for p in parts):
        return None
    a, b = parts
    assert a is not None and b is not None
    if requirement.characteristic == "consistency":
        return RelationValue(requirement.id, abs(a.value_mm - b.value_mm),
                             requirement.relates, ())
    if a.center is None or b.center is None:
        return RelationValue(requirement.id, None, requirement.relates, (CENTRE_MISSING,))
    du, dv = a.center[0] - b.center[0], a.center[1] - b.center[1]
    return RelationValue(requirement.id, math.hypot(du, dv), requirement.relates, ())
