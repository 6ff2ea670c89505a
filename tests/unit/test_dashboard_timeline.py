"""The dashboard timeline's one-line summary of a grounding shows how it was read."""

from __future__ import annotations

from app.api.dashboard_views import describe


def test_an_embedded_grounding_shows_each_selecting_span_and_the_lexicon() -> None:
    payload = {"grounder": "embedded-v2", "concepts": [], "requirements": ["A-FLAT"],
               "lexicon": "r1:0123456789ab", "abstained": None,
               "explanation": [
                   {"span": "Look", "start": 0, "end": 4, "as": "neutral"},
                   {"span": "warping", "start": 12, "end": 19, "as": "characteristic",
                    "targets": ["flatness"]},
                   {"span": "face that carries the bolt holes", "start": 27, "end": 59,
                    "as": "region", "targets": ["face_A"]}]}
    line = describe("InstructionGrounded", payload)
    assert "“warping” → flatness" in line
    assert "“face that carries the bolt holes” → face_A" in line
    assert "Look" not in line and "r1:0123456789ab" in line


def test_an_abstained_grounding_says_why_and_an_old_one_shows_its_concepts() -> None:
    line = describe("InstructionGrounded", {
        "explanation": [{"span": "paint", "start": 0, "end": 5, "as": "outside"}],
        "abstained": "asks for what no specification of this system inspects: 'paint'",
        "lexicon": "r1:0123456789ab"})
    assert line.startswith("abstained: asks for what no specification")
    assert describe("InstructionGrounded", {"concepts": ["bolt_pattern"]}) == \
        "concepts bolt_pattern"
