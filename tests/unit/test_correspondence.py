"""Correspondence: LOOK-set compiler (eq. 11), scoring (eq. 12) and gate (eq. 13)."""

from __future__ import annotations

from app.domain.correspondence import (
    _separates,
    compile_look_set,
    distinguishes,
    gate,
    indistinguishable,
    predicted_signature,
    score_configurations,
)
from app.domain.spec import SpecIndex, parse_specification
from tests.factories import cube_index, spec_document


def with_looks(looks: list[dict]) -> SpecIndex:
    doc = spec_document()
    doc["presentation"] = {**doc["presentation"], "looks": looks}
    return SpecIndex(parse_specification(doc))


def sharp(region: str, others: float = 0.1, hit: float = 0.93) -> dict[str, float]:
    ix = cube_index()
    return {f: (hit if f == region else others) for f in ix.regions}


def test_top_look_alone_is_ambiguous_and_top_plus_left_separates() -> None:
    ix = cube_index()
    configs = tuple(ix.configurations)
    assert not _separates(ix, ("look_top",))
    assert compile_look_set(ix) == ("look_top", "look_left")
    assert len({predicted_signature(ix, x, ("look_top", "look_left")) for x in configs}) == 24


def test_scores_follow_eq_12() -> None:
    ix = cube_index()
    observed = {"look_top": sharp("face_A"), "look_left": sharp("face_E", hit=0.8)}
    ranked = dict(score_configurations(ix, observed))
    assert abs(ranked["A-up.E-left"] - (1.0 * 0.93 + 0.8 * 0.8) / 1.8) < 1e-12
    assert abs(ranked["A-up.C-left"] - (1.0 * 0.93 + 0.8 * 0.1) / 1.8) < 1e-12


def test_gate_releases_a_clear_configuration() -> None:
    ix = cube_index()
    d = gate(ix, {"look_top": sharp("face_A"), "look_left": sharp("face_E")})
    assert d.released and d.configuration == "A-up.E-left"
    assert d.margin > 0.3 and d.anchor_ok


def test_gate_abstains_on_a_blurred_side_view() -> None:
    ix = cube_index()
    blurred = {f: 0.5 for f in ix.regions}
    d = gate(ix, {"look_top": sharp("face_A"), "look_left": blurred})
    assert not d.released and d.configuration is None
    assert "margin" in d.reason


def test_gate_abstains_on_a_low_score() -> None:
    ix = cube_index()
    d = gate(ix, {"look_top": sharp("face_A", hit=0.5), "look_left": sharp("face_E", hit=0.5)})
    assert not d.released and "score" in d.reason


def test_anchor_rejects_a_configuration_against_a_strong_top_observation() -> None:
    ix = cube_index()
    top = {f: 0.05 for f in ix.regions} | {"face_B": 0.86, "face_A": 0.80}
    left = {f: 0.0 for f in ix.regions} | {"face_B": 1.0}
    d = gate(ix, {"look_top": top, "look_left": left})
    assert d.best == "A-up.B-left"          # the side view outvotes the top view ...
    assert d.score >= 0.7 and d.margin >= 0.1
    assert not d.anchor_ok and not d.released   # ... but contradicts a strong upper anchor
    assert "anchor" in d.reason


def test_a_two_slot_view_separates_only_configurations_with_disjoint_appearances() -> None:
    ix = with_looks([{"id": "look_top", "target_slots": ["up"]},
                     {"id": "look_oblique", "target_slots": ["up", "west"]}])
    # same two faces in swapped slots: eq. 12 scores both alike, so the view cannot separate
    assert not distinguishes(ix, "A-up.E-left", "E-up.A-left", ("look_oblique",))
    # one face shared (face_A up in both): still no separation through the max of eq. 12
    assert not distinguishes(ix, "A-up.E-left", "A-up.C-left", ("look_oblique",))
    assert distinguishes(ix, "A-up.E-left", "B-up.C-left", ("look_oblique",))
    # an ordered-tuple reading would call the oblique view alone sufficient; it is not
    assert len({predicted_signature(ix, x, ("look_oblique",)) for x in ix.configurations}) == 24
    assert indistinguishable(ix, ("look_oblique",)) is not None
    # with face_A up in both, the oblique view's sets overlap: even the whole library cannot
    # separate them, and the compiler returns it whole (the gate then abstains, not guesses)
    assert indistinguishable(ix, ("look_top", "look_oblique")) == ("A-up.E-left", "A-up.C-left")
    assert compile_look_set(ix) == ("look_top", "look_oblique")


def test_among_minimal_sets_the_compiler_prefers_the_anchor_then_the_weight() -> None:
    # look_right and look_left each separate with look_top; the heavier one wins, and a pair
    # without the anchor slot loses to one with it even when it weighs more
    ix = with_looks([{"id": "look_front", "target_slots": ["south"], "weight": 2.0},
                     {"id": "look_left", "target_slots": ["west"], "weight": 0.8},
                     {"id": "look_top", "target_slots": ["up"], "weight": 1.0},
                     {"id": "look_right", "target_slots": ["east"], "weight": 0.9}])
    chosen = compile_look_set(ix)
    assert "look_top" in chosen and len(chosen) == 2
    assert chosen == ("look_front", "look_top")
    assert indistinguishable(ix, ("look_front", "look_left")) is None   # separates, no anchor


def test_anchor_accepts_a_strong_neighbour_in_a_two_slot_view() -> None:
    ix = with_looks([{"id": "look_top", "target_slots": ["up"]},
                     {"id": "look_oblique", "target_slots": ["up", "west"]},
                     {"id": "look_left", "target_slots": ["west"]}])
    both = {f: 0.05 for f in ix.regions} | {"face_A": 0.90, "face_E": 0.95}
    observed = {"look_oblique": both, "look_left": sharp("face_E"), "look_top": sharp("face_A")}
    d = gate(ix, observed)
    assert d.released and d.configuration == "A-up.E-left" and d.anchor_ok
    # the same strong face_E with face_E in neither slot of the best configuration conflicts
    other = {f: 0.05 for f in ix.regions} | {"face_A": 0.80, "face_B": 0.95}
    d = gate(ix, {"look_oblique": other, "look_top": sharp("face_A"),
                  "look_left": sharp("face_C")})
    assert not d.anchor_ok and not d.released


def test_declared_equivalence_is_not_separated_and_not_a_runner_up() -> None:
    # A spec that only inspects the up face may declare the four yaws of each up face
    # inspection-equivalent: one top LOOK then suffices, and the gate's margin is taken
    # against the best configuration of another class.
    doc = spec_document()
    configs = doc["presentation"]["configurations"]
    by_up: dict[str, list[str]] = {}
    for c in configs:
        by_up.setdefault(c["assignment"]["up"], []).append(c["id"])
    doc["presentation"] = {**doc["presentation"], "equivalent": [ids for ids in by_up.values()]}
    ix = SpecIndex(parse_specification(doc))
    assert compile_look_set(ix) == ("look_top",)
    assert indistinguishable(ix, ("look_top",)) is None
    assert indistinguishable(cube_index(), ("look_top",)) is not None   # without the declaration
    d = gate(ix, {"look_top": sharp("face_A")})
    assert d.released and d.configuration in by_up["face_A"]
    assert d.runner_up not in by_up["face_A"] and d.margin > 0.5
