"""The embedded grounder (embedded-v2): compositional, explained, abstaining; its lexicon."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from app import lexicons
from app.domain.grounding.embedded import CITED_ROLES, Grounder, locate, uncited
from app.domain.grounding.lexicon import build, digest_of
from app.domain.grounding.text import tokens
from app.domain.scope import expand
from app.domain.spec import SpecIndex, parse_specification

SPECS = Path(__file__).resolve().parents[2] / "specs"


def grounder(workpiece: str = "cube-l1") -> Grounder:
    doc = yaml.safe_load((SPECS / f"{workpiece}.yaml").read_text(encoding="utf-8"))
    return Grounder(SpecIndex(parse_specification(doc)), lexicons.load())


def scope(text: str, workpiece: str = "cube-l1") -> set[str]:
    g = grounder(workpiece)
    out = g.ground(text)
    assert out.abstained is None, out.abstained
    return set(expand(g.ix, out.concepts, out.requirements))


def test_warping_of_the_face_that_carries_the_bolt_holes_is_the_flatness_of_that_face() -> None:
    # the case the vocabulary grounder released as PASS: it matched "bolt holes" only
    g = grounder()
    out = g.ground("Look for warping of the face that carries the bolt holes.")
    assert set(expand(g.ix, out.concepts, out.requirements)) == {"A-FLAT"}
    relation = [s for s in out.explanation if s.role == "region"]
    assert relation and relation[0].targets == ("face_A",)
    assert out.lexicon == lexicons.load().label


@pytest.mark.parametrize("text", ["bolt hole number 3 diameter", "diameter of hole 3",
                                  "What diameter is the third hole?", "hole #3 diameter"])
def test_a_numbered_hole_narrows_to_that_hole(text: str) -> None:
    assert scope(text) == {"H3-DIA"}


def test_a_list_and_a_range_of_numbers_name_every_hole_in_them() -> None:
    assert {"H3-DIA", "H4-DIA"} <= scope("Holes 3 and 4: size only.")
    assert {"H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA"} <= scope(
        "the diameters of holes 1 through 4")


@pytest.mark.parametrize("text, word", [
    ("Please paint face A", "paint"),
    ("weigh the part", "weigh"),
    ("surface roughness of face A", "surface roughness"),
    ("Check the thread in hole 3", "thread"),
])
def test_what_no_specification_inspects_is_refused_naming_it(text: str, word: str) -> None:
    out = grounder().ground(text)
    assert out.abstained is not None and word in out.abstained
    assert word in out.unexplained
    assert out.concepts == () and out.requirements == ()


def test_an_unknown_word_makes_it_abstain_naming_the_word_instead_of_a_partial_scope() -> None:
    out = grounder().ground("check the flurbishness of face A")
    assert out.abstained is not None and out.unexplained == ("flurbishness",)
    assert out.requirements == () and out.concepts == ()


@pytest.mark.parametrize("text", ["", "   ", "\n\t", "?!"])
def test_an_empty_instruction_abstains(text: str) -> None:
    assert grounder().ground(text).abstained == "the instruction is empty"


def test_a_typo_of_a_known_word_is_read_and_said_so_but_a_real_word_is_never_corrected() -> None:
    out = grounder().ground("flatnes of face A")
    assert set(expand(grounder().ix, out.concepts, out.requirements)) == {"A-FLAT"}
    assert any("'flatnes' read as 'flatness'" in s.note for s in out.explanation)
    # "roughness" is an English word one edit from nothing the lexicon knows as a target:
    # it is not read as "roundness" (nor anything else)
    assert grounder().ground("roughness of face A").abstained is not None


def test_an_exclusion_never_narrows_the_scope() -> None:
    got = scope("Everything except the flatness of face B.")
    every = {r.id for r in grounder().ix.spec.requirements}
    assert got == every


def test_every_word_of_a_grounded_instruction_lies_in_an_explained_span() -> None:
    text = "Hi team, please verify the depth of the bore and the flatness of face A. Thanks!"
    out = grounder().ground(text)
    assert out.abstained is None
    for t in tokens(text):
        if t.text.isalnum():
            assert any(s.start <= t.start and t.end <= s.end for s in out.explanation), t.text
    roles = {s.text.lower(): s.role for s in out.explanation}
    assert roles["depth"] == "characteristic" and roles["flatness"] == "characteristic"
    assert roles["please"] == "neutral"


def test_grounding_is_deterministic() -> None:
    text = "Is the bolt pattern face planar and are the bolt holes the right size?"
    a, b = grounder().ground(text), grounder().ground(text)
    assert a == b


def test_the_shipped_lexicon_revisions_are_the_frozen_ones() -> None:
    # a shipped revision is never edited: replay relies on its content hash
    assert lexicons.shipped_revisions() == sorted(lexicons.SHIPPED)
    for revision, digest in lexicons.SHIPPED.items():
        assert lexicons.load(revision).digest == digest, f"r{revision} was edited"


def test_a_lexicon_label_that_is_not_shipped_or_was_altered_is_refused() -> None:
    newest = lexicons.load()
    assert lexicons.load_label(newest.label) is newest
    with pytest.raises(lexicons.LexiconUnavailable, match="not shipped"):
        lexicons.load_label("r999:abcdef012345")
    with pytest.raises(lexicons.LexiconUnavailable, match="not the 000000000000 recorded"):
        lexicons.load_label(f"r{newest.revision}:000000000000")
    with pytest.raises(lexicons.LexiconUnavailable, match="not a lexicon revision label"):
        lexicons.load_label("embedded")


def test_a_lexicon_document_hash_changes_with_any_word() -> None:
    path = lexicons.FOLDER / "r1.yaml"
    document = yaml.safe_load(path.read_text(encoding="utf-8"))
    edited = copy.deepcopy(document)
    edited["neutral"].append("zebra")
    assert digest_of(edited) != digest_of(document)
    assert build(edited).digest == digest_of(edited)
    with pytest.raises(ValueError, match="frame-lexicon/1"):
        build({**document, "schema": "frame-lexicon/0"})


def test_every_task_of_the_benchmark_world_grounds_to_at_least_its_required_scope() -> None:
    # the world's own instructions (what the demo, the benchmarks and the full-system
    # manifests send): none abstains and none loses a requirement of its ground truth
    from app.world import load_world

    # and as the reference-PASS and reference-FAIL specifications of each task word them (a
    # FAIL specification titled after the requirement it fails once made "dents" neutral)
    lexicon = lexicons.load()
    for w in load_world():
        for task in w.entry.tasks:
            for doc in w.pair(task.id):
                index = SpecIndex(parse_specification(doc))
                out = Grounder(index, lexicon).ground(task.instruction)
                assert out.abstained is None, (w.name, task.id, out.abstained)
                got = set(expand(index, out.concepts, out.requirements))
                assert set(task.scope) <= got, (w.name, task.id, sorted(set(task.scope) - got))


def test_a_bolt_circle_diameter_is_where_the_holes_are_not_how_big_each_is() -> None:
    got = scope("Check the bolt circle diameter.")
    assert {"H1-POS", "H2-POS", "H3-POS", "H4-POS"} <= got
    assert not {"H1-DIA", "H2-DIA", "H3-DIA", "H4-DIA"} & got


def test_a_cited_span_is_found_whatever_its_case_and_spacing_but_only_if_written() -> None:
    text = "Check the  Bolt holes\nfor position, please"
    assert locate(text, "bolt holes for") == (11, 25)
    assert text[11:25] == "Bolt holes\nfor"
    assert locate(text, "bolt hole positions") is None
    assert locate(text, "   ") is None


def test_a_vlm_citation_must_be_the_users_words_covering_each_characteristic_and_feature(
) -> None:
    g = grounder()
    text = "Check the flatness of face B and the diameter of hole 3."
    reading = g.ground(text)
    assert reading.abstained is None
    held = {s.text for s in reading.explanation if s.role in CITED_ROLES}
    assert held == {"flatness", "face B", "diameter", "hole 3"}
    # every characteristic and feature span overlapped by some citation: accepted
    assert uncited(reading, text, ["flatness of face B", "diameter of hole 3"]) == ([], [])
    # one characteristic never cited, one citation the user never wrote, one concept uncited
    fabricated, unexplained = uncited(reading, text, ["face B", "the bore size", None, ""])
    assert fabricated == ["the bore size"]
    assert unexplained == ["flatness", "diameter", "hole 3"]
    assert uncited(reading, text, ["flatness of", "B", "hole"]) == ([], ["diameter"])


def grounder_at(revision: int, workpiece: str = "cube-l1") -> Grounder:
    doc = yaml.safe_load((SPECS / f"{workpiece}.yaml").read_text(encoding="utf-8"))
    return Grounder(SpecIndex(parse_specification(doc)), lexicons.load(revision))


def test_revision_1_reads_as_it_did_and_revision_2_turns_on_its_rules() -> None:
    # the rules are the revision's: a ledger grounded with r1 re-reads exactly as recorded
    text = "Flatness of datum face A-P."
    assert lexicons.load(1).rules == frozenset()
    r1 = grounder_at(1, "block-l2a").ground(text)
    assert r1.abstained is not None and "'P'" in r1.abstained
    g = grounder_at(2, "block-l2a")
    r2 = g.ground(text)
    assert r2.abstained is None and r2.lexicon.startswith("r2:")
    assert set(expand(g.ix, r2.concepts, r2.requirements)) == {"A-FLAT"}
    said = [s for s in r2.explanation if s.text == "P"]
    assert said and said[0].note == "with the letter before it, a datum of S"


def test_a_question_keeps_its_unknown_words_and_abstains_on_them() -> None:
    out = grounder_at(2).ground("The night crew mentioned it. Is it wobbly?")
    assert out.abstained is not None and "wobbly" in out.unexplained


def test_a_revision_naming_an_unknown_reading_rule_is_refused() -> None:
    document = yaml.safe_load((lexicons.FOLDER / "r2.yaml").read_text(encoding="utf-8"))
    with pytest.raises(ValueError, match="unknown reading rules guessing"):
        build({**document, "rules": [*document["rules"], "guessing"]})


@pytest.mark.parametrize(("workpiece", "text", "expected"), [
    # landmarks: a feature S describes on a face but does not inspect finds the face
    ("stepped-l2a", "Is the face with the drain hole flat?", {"C-FLAT"}),
    ("stepped-l2a", "Any dings on the drain-hole end?", {"C-DENT"}),
    # anaphora: the face named before; the first of the features named before
    ("block-l2a", "Dents on the sealing face, please. And the flatness of that same face.",
     {"B-DENT", "B-FLAT"}),
    ("block-l1", "seat depth of the second counterbore and the diameter of the first one",
     {"CB2-SEAT", "CB1-OD", "CB1-ID"}),
    # datums: a datum reference frame is neutral; after a face word it is the face
    ("block-l2a", "Flatness of datum face A-P, and H4 position to A-P|A-B|A-C.",
     {"A-FLAT", "H4-POS"}),
    # a range of feature ids
    ("cube-l1", "position of H1 thru H3", {"H1-POS", "H2-POS", "H3-POS"}),
    # geometry, from S's basic locations (H1 8,8; H2 32,8; H3 32,32; H4 8,32 on face A)
    ("cube-l1", "diameter of the hole next to H1", {"H2-DIA", "H4-DIA"}),
    ("cube-l1", "the hole diagonally opposite H1: where is it?", {"H3-POS"}),
    ("cube-l1", "diameter of the holes in line with H2", {"H1-DIA", "H3-DIA"}),
    # apposition: the same face said again is not a request for everything on it
    ("cube-l1", "Check face A for warping, the face with the four bolt holes.", {"A-FLAT"}),
    # relations: a place word and a relation both say which face
    ("bracket-l2b", "Is the inner face with the two counterbores flat?", {"U-FLAT"}),
    # symbols: flatness by its GD&T symbol, which r1 dropped
    ("block-l2a", "⏥ on face A", {"A-FLAT"}),
    # a place word before a modifier still names the face ("the upright dead flat")
    ("bracket-l2b", "Is the front of the upright dead flat?", {"U-FLAT"}),
    # a band S inspects nothing on, with a face word, is the end it is next to
    ("cylinder-l2b", "hole 4 on the collar end: diameter", {"H4-DIA"}),
    # the seat of a counterbore is its seat, not its inner bore
    ("bracket-l2a", "Is the seat of counterbore two deep enough?", {"CB2-SEAT"}),
    # a plain hole is not a counterbore
    ("stepped-l1", "Measure the diameter of both plain holes on the top face.",
     {"H1-DIA", "H2-DIA"}),
    # "counterbore diameters" is both of them, never the outer one alone
    ("cylinder-l2b", "counterbore diameters, CB1", {"CB1-OD", "CB1-ID"}),
])
def test_revision_2_reads_landmarks_anaphora_datums_and_ranges(workpiece: str, text: str,
                                                              expected: set[str]) -> None:
    g = grounder_at(2, workpiece)
    out = g.ground(text)
    assert out.abstained is None, out.abstained
    assert set(expand(g.ix, out.concepts, out.requirements)) == expected | {
        c for r in expected for c in g.ix.requirements[r].relates}


def test_characteristics_after_and_continue_the_list_of_the_request_before() -> None:
    # "the four holes for size | and position": position is the holes', not only the spaced
    # ones' that the next item names
    g = grounder_at(2, "block-l2a")
    out = g.ground("Check the four holes for size and position, and the hole spacings.")
    got = set(expand(g.ix, out.concepts, out.requirements))
    assert {"H1-POS", "H2-POS", "H3-POS", "H4-POS", "S-H12", "S-H23"} <= got
    assert grounder_at(1, "block-l2a").ground(
        "Check the four holes for size and position, and the hole spacings.").requirements != \
        out.requirements


def test_a_function_word_waiting_for_a_feature_ends_with_its_sentence() -> None:
    text = "It will not bolt onto the mounting face. Check the holes for position."
    out = grounder_at(2, "block-l2a").ground(text)
    assert "assembly_ready" in out.concepts
    # in r1 'bolt onto' waited past the full stop and only narrowed the next sentence's holes
    assert "assembly_ready" not in grounder_at(1, "block-l2a").ground(text).concepts


def test_a_list_after_a_request_is_never_read_as_saying_its_face_again() -> None:
    # "H2, and H4": H4 is another feature on the same face, not H2's face said again
    g = grounder_at(2, "block-l2a")
    out = g.ground("Position of H2, and H4.")
    assert {"H2-POS", "H4-POS"} <= set(expand(g.ix, out.concepts, out.requirements))
    out = g.ground("Position of H2, H4 as well.")
    assert {"H2-POS", "H4-POS"} <= set(expand(g.ix, out.concepts, out.requirements))


@pytest.mark.parametrize(("workpiece", "text", "words"), [
    # a count larger than the features meant: not the features S names so
    ("cube-l1", "diameter of the six bolt holes", "'six bolt holes': S declares 4"),
    # the four screw seats S declares but does not inspect, not its two inspected counterbores
    ("cylinder-l2b", "Check the counterbore sizes on the four screw seats.",
     "S inspects no such characteristic there"),
    # the bore of a counterbore is its inner bore: its depth is not the seat's
    ("stepped-l1", "depth of the bore under counterbore 2", "'depth' of 'counterbore 2'"),
    # a GD&T symbol of what no specification inspects is refused, not dropped
    ("block-l2a", "⟂ of face A to face B", "'⟂'"),
])
def test_revision_2_abstains_on_counts_parts_and_symbols_it_cannot_attach(
        workpiece: str, text: str, words: str) -> None:
    out = grounder_at(2, workpiece).ground(text)
    assert out.abstained is not None and words in out.abstained


def test_a_size_before_a_feature_is_not_a_count() -> None:
    g = grounder_at(2, "stepped-l2a")
    out = g.ground("Counterbore 2: check the ⌀6 clearance hole and the ⌀10 counterbore.")
    assert out.abstained is None, out.abstained
    assert "CB2-OD" in set(expand(g.ix, out.concepts, out.requirements))


def test_r1_still_drops_the_symbols_it_never_knew() -> None:
    # what r1 grounded stays as recorded: the symbol is no token to it
    out = grounder_at(1, "block-l2a").ground("⏥ on face A")
    assert "⏥" not in {s.text for s in out.explanation}
