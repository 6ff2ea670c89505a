"""The structured specification S (eq. 1): model, validation, canonical form and hash."""

from app.domain.spec.index import SpecIndex
from app.domain.spec.model import (
    Concept,
    Configuration,
    Datum,
    Feature,
    LookView,
    Region,
    Requirement,
    Skill,
    Specification,
)
from app.domain.spec.validate import (
    SpecError,
    SpecificationInvalid,
    canonical_json,
    check_references,
    parse_specification,
    revision,
)

__all__ = [
    "Concept",
    "Configuration",
    "Datum",
    "Feature",
    "LookView",
    "Region",
    "Requirement",
    "Skill",
    "SpecError",
    "SpecIndex",
    "Specification",
    "SpecificationInvalid",
    "canonical_json",
    "check_references",
    "parse_specification",
    "revision",
]
