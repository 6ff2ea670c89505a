"""Correspondence: LOOK-set compiler (eq. 11), scoring (eq. 12) and gate (eq. 13)."""

from __future__ import annotations

from app.domain.correspondence import (
    _separates,
    compile_look_set,
    gate,
    predicted_signature,
    score_configurations,
)
from tests.factories import cube_index


def sharp(region: str, others: float = 0.1, hit: float = 0.93) -> dict[str, float]:
    ix = cube_index()
    return {f: (hit if f == region else others) for f in ix.regions}


def test_top_look_alone_is_ambiguous_and_top_plus_left_separates() -> None:
    ix = cube_index()
    configs = tuple(ix.configurations)
    assert not _separates(ix, configs, ("look_top",))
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
