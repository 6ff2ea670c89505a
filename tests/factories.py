"""Builders for specifications, specimens and episode inputs shared by the tests."""

from __future__ import annotations

import copy
from typing import Any

from app.domain.spec import Specification, SpecIndex, parse_specification
from app.harness import SPECS, specimen_document
from app.harness import spec_document as _spec_document

__all__ = ["SPECS", "cube_index", "cube_spec", "spec_document", "specimen_document"]


def spec_document(name: str = "cube-l1") -> dict[str, Any]:
    """A fresh, mutable copy of a shipped specification document."""
    return copy.deepcopy(_spec_document(name))


def cube_spec(name: str = "cube-l1") -> Specification:
    """The parsed cube specification."""
    return parse_specification(spec_document(name))


def cube_index(name: str = "cube-l1") -> SpecIndex:
    """A SpecIndex over the cube specification."""
    return SpecIndex(cube_spec(name))
