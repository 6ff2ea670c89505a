"""Builders for specifications, specimens and episode inputs shared by the tests."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from app.domain.spec import Specification, SpecIndex, parse_specification

SPECS = Path(__file__).resolve().parent.parent / "specs"


def spec_document(name: str = "cube-l1") -> dict[str, Any]:
    """A fresh, mutable copy of a shipped specification document."""
    return copy.deepcopy(yaml.safe_load((SPECS / f"{name}.yaml").read_text()))


def specimen_document(kind: str = "conforming") -> dict[str, Any]:
    """A shipped cube-l1 specimen document."""
    return yaml.safe_load((SPECS / f"cube-l1.specimen-{kind}.yaml").read_text())


def cube_spec(name: str = "cube-l1") -> Specification:
    """The parsed cube specification."""
    return parse_specification(spec_document(name))


def cube_index(name: str = "cube-l1") -> SpecIndex:
    """A SpecIndex over the cube specification."""
    return SpecIndex(cube_spec(name))
