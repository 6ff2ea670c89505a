"""Identifier lookups over a validated specification, built once per revision."""

from __future__ import annotations

from functools import cached_property
from typing import Any

from app.domain.spec.model import (
    Concept,
    Configuration,
    Feature,
    LookView,
    Region,
    Requirement,
    Skill,
    Specification,
)
from app.domain.spec.validate import revision


class SpecIndex:
    """Read-only dictionaries over one specification; cheap to share, never mutated."""

    def __init__(self, spec: Specification) -> None:
        self.spec = spec
        self.concepts: dict[str, Concept] = {c.id: c for c in spec.concepts}
        self.regions: dict[str, Region] = {r.id: r for r in spec.regions}
        self.features: dict[str, Feature] = {f.id: f for f in spec.features}
        self.requirements: dict[str, Requirement] = {r.id: r for r in spec.requirements}
        self.configurations: dict[str, Configuration] = {
            c.id: c for c in spec.presentation.configurations
        }
        self.skills: dict[str, Skill] = {s.id: s for s in spec.presentation.skills}
        self.looks: dict[str, LookView] = {v.id: v for v in spec.presentation.looks}

    @cached_property
    def revision(self) -> str:
        """Content hash of the specification."""
        return revision(self.spec)

    def region_descriptions(self) -> list[dict[str, Any]]:
        """d_S(f) of eq. 12 for every region: what a region matcher is shown, nothing more."""
        return [{"id": r.id, "description": r.description,
                 "signature": r.signature.model_dump(mode="json")} for r in self.spec.regions]

    def scannable(self, configuration_id: str) -> tuple[str, ...]:
        """Specification regions in the scan slots of a configuration: M_x(F_scan(x))."""
        cfg = self.configurations[configuration_id]
        return tuple(cfg.assignment[s] for s in self.spec.presentation.scan_slots)

    def slot_of(self, configuration_id: str, region_id: str) -> str | None:
        """The physical slot holding a region under a configuration."""
        for slot, reg in self.configurations[configuration_id].assignment.items():
            if reg == region_id:
                return slot
        return None

    def apply_skill(self, configuration_id: str, skill_id: str) -> str | None:
        """The configuration a skill leads to from another, or None if it leaves X_c."""
        moves = self.skills[skill_id].moves
        before = self.configurations[configuration_id].assignment
        after = {moves.get(slot, slot): reg for slot, reg in before.items()}
        for cfg in self.spec.presentation.configurations:
            if cfg.assignment == after:
                return cfg.id
        return None

    def equivalence_class(self, configuration_id: str) -> frozenset[str]:
        """Configurations declared inspection-equivalent to this one (itself included)."""
        for group in self.spec.presentation.equivalent:
            if configuration_id in group:
                return frozenset(group)
        return frozenset({configuration_id})
