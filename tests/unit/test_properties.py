"""Property tests of invariants that hold for any input (hypothesis)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from app.domain.correspondence import gate
from app.domain.scope import expand
from tests.factories import cube_index

IX = cube_index()
CONCEPTS = sorted(IX.concepts)
REGIONS = sorted(IX.regions)
scores = st.fixed_dictionaries({r: st.floats(0, 1, allow_nan=False) for r in REGIONS})


@given(st.sets(st.sampled_from(CONCEPTS)), st.sets(st.sampled_from(CONCEPTS)))
def test_expansion_of_a_union_is_the_union_of_expansions(a: set[str], b: set[str]) -> None:
    both = set(expand(IX, sorted(a | b)))
    assert both == set(expand(IX, sorted(a))) | set(expand(IX, sorted(b)))
    assert both <= set(IX.requirements)


@settings(max_examples=200)
@given(scores, scores)
def test_the_gate_never_releases_below_its_thresholds(top: dict, left: dict) -> None:
    d = gate(IX, {"look_top": top, "look_left": left})
    g = IX.spec.presentation.gate
    if d.released:
        assert d.score >= g.min_score and d.margin >= g.min_margin and d.anchor_ok
        assert d.configuration == d.best
    else:
        assert d.configuration is None
