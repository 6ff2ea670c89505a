"""Scope: grounding contract and Expand_S (eq. 2, 8)."""

from __future__ import annotations

import pytest

from app.domain.scope import GroundingRejected, expand, ground_by_vocabulary, validate_grounding
from tests.factories import cube_index


def test_bolt_pattern_readiness_grounds_to_the_group_and_the_function() -> None:
    ix = cube_index()
    g = ground_by_vocabulary("Verify the bolt pattern is ready for assembly", ix.spec)
    assert set(g.concepts) == {"bolt_pattern", "assembly_ready"}
    assert g.matched["bolt_pattern"] == "bolt pattern"


def test_aliases_match_as_whole_phrases_with_plurals() -> None:
    ix = cube_index()
    assert ground_by_vocabulary("check the mounting holes", ix.spec).concepts == ("bolt_pattern",)
    assert ground_by_vocabulary("measure the pin bores", ix.spec).concepts == ("bore",)
    assert ground_by_vocabulary("check the borehole", ix.spec).concepts == ()


def test_expansion_follows_declared_dependencies_and_records_the_concept() -> None:
    ix = cube_index()
    via = expand(ix, ["assembly_ready"])
    assert list(via) == ["H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA", "H1-POS", "H2-POS", "H3-POS",
                         "H4-POS", "A-FLAT", "H5-DIA", "H5-DEPTH"]
    assert set(via.values()) == {"assembly_ready"}
    assert "B-FLAT" not in via


def test_expansion_is_independent_of_concept_order() -> None:
    ix = cube_index()
    assert list(expand(ix, ["bore", "hole_2"])) == list(expand(ix, ["hole_2", "bore"]))
    assert expand(ix, ["hole_2", "bore"])["H5-DEPTH"] == "bore"


def test_full_conformance_is_every_requirement() -> None:
    ix = cube_index()
    assert set(expand(ix, ["full_conformance"])) == set(ix.requirements)


def test_identifiers_outside_s_are_rejected() -> None:
    ix = cube_index()
    with pytest.raises(GroundingRejected) as info:
        validate_grounding(["bolt_pattern", "thread_gauge", 7], ix)
    assert info.value.unknown == ("thread_gauge", "7")
    with pytest.raises(GroundingRejected, match="no concept"):
        validate_grounding([], ix)
    assert validate_grounding(["bore", "bore"], ix) == ("bore",)
