"""Ground truth of an episode: R*, the true status of each r in R*, y*, F(r), and which region
each scan truly saw: what eq. 5-8 are estimated against and what the episode cannot know itself.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, StrictBool, ValidationInfo, field_validator

from app.domain.conformance import evaluate
from app.domain.spec import SpecIndex
from app.domain.spec.model import Identifier

GROUND_TRUTH_SCHEMA: Literal["frame-ground-truth/1"] = "frame-ground-truth/1"
Verdict = Literal["PASS", "NO-PASS"]


class GroundTruth(BaseModel):
    """An episode's ground truth (`frame-ground-truth/1`); lists are kept sorted, so two documents
    that mean the same thing compare (and are stored) equal."""

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)

    schema_: Literal["frame-ground-truth/1"] = Field(default=GROUND_TRUTH_SCHEMA, alias="schema")
    required: tuple[Identifier, ...] = Field(min_length=1)
    statuses: dict[Identifier, StrictBool]
    verdict: Verdict
    regions: dict[Identifier, tuple[Identifier, ...]]
    scanned: dict[str, Identifier] = Field(default_factory=dict)

    @field_validator("required")
    @classmethod
    def _unique(cls, required: tuple[str, ...]) -> tuple[str, ...]:
        repeated = sorted({r for r in required if required.count(r) > 1})
        if repeated:
            raise ValueError(f"requirements listed twice: {', '.join(repeated)}")
        return tuple(sorted(required))

    @field_validator("statuses", "regions")
    @classmethod
    def _keyed_by_required(cls, value: dict[str, Any], info: ValidationInfo) -> dict[str, Any]:
        required = info.data.get("required")
        if required is None:
            return value        # `required` itself is invalid and already reported
        missing = sorted(set(required) - set(value))
        extra = sorted(set(value) - set(required))
        if missing or extra:
            parts = ([f"missing {', '.join(missing)}"] if missing else []) + (
                [f"not in required: {', '.join(extra)}"] if extra else [])
            raise ValueError(f"must be keyed exactly by `required` ({'; '.join(parts)})")
        if info.field_name == "regions":
            empty = sorted(r for r, f in value.items() if not f)
            if empty:
                raise ValueError(f"F(r) is empty for {', '.join(empty)}")
            return {r: tuple(sorted(set(f))) for r, f in value.items()}
        return value

    @field_validator("verdict")
    @classmethod
    def _consistent(cls, verdict: str, info: ValidationInfo) -> str:
        statuses = info.data.get("statuses")
        if statuses is None:
            return verdict
        expected = "PASS" if all(statuses.values()) else "NO-PASS"
        if verdict != expected:
            bad = sorted(r for r, ok in statuses.items() if not ok)
            why = f"{', '.join(bad)} nonconforming" if bad else "every status conforming"
            raise ValueError(f"must be {expected} under the all-conform rule ({why})")
        return verdict

    @property
    def required_regions(self) -> frozenset[str]:
        """F_R of eq. 7: the union of F(r) over R*."""
        return frozenset(f for fs in self.regions.values() for f in fs)

    def as_document(self) -> dict[str, Any]:
        """The JSON document (schema name included)."""
        return self.model_dump(mode="json", by_alias=True)

    def as_dict(self) -> dict[str, Any]:
        """The JSON document (as `as_document`; named like the other results' `as_dict`)."""
        return self.as_document()


def depends_on(index: SpecIndex, requirement_id: str) -> tuple[str, ...]:
    """F(r): the specification regions r depends on (a relation: its constituents' regions)."""
    req = index.requirements[requirement_id]
    if req.relates:
        return tuple(sorted({f for q in req.relates for f in depends_on(index, q)}))
    return (req.region,) if req.region else ()


def ground_truth_from_reference(index: SpecIndex, required: Iterable[str],
                                reference: Mapping[str, float],
                                scanned: Mapping[str, str] | None = None) -> GroundTruth:
    """The ground truth of a task under S from reference values m_ref (mm): statuses by eq. 20-21,
    y* by the all-conform rule, F(r) from S."""
    rids = tuple(required)
    statuses = {r: evaluate(index.requirements[r], reference[r]).conforming for r in rids}
    return GroundTruth(
        required=rids, statuses=statuses,
        verdict="PASS" if all(statuses.values()) else "NO-PASS",
        regions={r: depends_on(index, r) for r in rids}, scanned=dict(scanned or {}))
