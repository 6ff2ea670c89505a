"""The benchmark-world loader and the PASS/FAIL pair derivation (app/world.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from pydantic import ValidationError

from app.domain.conformance import evaluate
from app.domain.spec import SpecIndex, parse_specification
from app.world import WorldObject, fail_boundary, load_object, scope_levels

ENTRY = """
schema: frame-world/1
object: cube-l1
family: cube
level: L1
specification: cube-l1
specimen: cube-l1.specimen-conforming
configurations: [A-up.E-left, B-up.E-left]
tasks:
  - {id: T1a, family: T1, instruction: "Check bolt hole 2", concepts: [hole_2],
     scope: [H2-DIA, H2-POS], fail: H2-DIA}
  - {id: T2a, family: T2, instruction: "Check the mounting face", concepts: [mounting_face],
     scope: [A-FLAT], fail: A-FLAT}
"""


def entry(tmp_path: Path, text: str = ENTRY) -> Path:
    path = tmp_path / "cube-l1.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_bilateral_zone_is_shifted_one_tolerance_past_the_value() -> None:
    moved = fail_boundary({"characteristic": "diameter", "nominal_mm": 6.0,
                           "tolerance_mm": 0.05}, 5.991)
    assert moved == {"nominal_mm": pytest.approx(5.891)}
    # upper limit 5.941 lies 0.05 below the as-built 5.991; the zone keeps its width
    assert moved["nominal_mm"] + 0.05 == pytest.approx(5.991 - 0.05)


def test_upper_limit_is_halved_below_the_value() -> None:
    assert fail_boundary({"characteristic": "flatness", "upper_limit_mm": 0.03}, 0.008) == {
        "upper_limit_mm": 0.004}


def test_fail_specification_moves_only_the_named_requirement(tmp_path: Path) -> None:
    w = load_object(entry(tmp_path))
    passing, failing = w.pair("T1a")
    assert passing == dict(w.spec_document)
    assert failing["id"] == "cube-l1.T1a.fail" and "H2-DIA" in failing["title"]
    base, moved = w.index, SpecIndex(parse_specification(failing))
    changed = [r.id for r in moved.spec.requirements if r != base.requirements[r.id]]
    assert changed == ["H2-DIA"]
    assert not evaluate(moved.requirements["H2-DIA"], w.reference["H2-DIA"]).conforming
    assert w.reference_verdict(passing, ("H2-DIA", "H2-POS"))
    assert not w.reference_verdict(failing, ("H2-DIA", "H2-POS"))
    assert w.reference_verdict(failing, ("H1-DIA",))     # other requirements untouched
    _, flat = w.pair("T2a")
    limit = next(r for r in flat["requirements"] if r["id"] == "A-FLAT")["upper_limit_mm"]
    assert limit == pytest.approx(0.5 * w.reference["A-FLAT"])


def test_pairs_are_deterministic(tmp_path: Path) -> None:
    a = load_object(entry(tmp_path)).pair("T1a")
    b = load_object(entry(tmp_path)).pair("T1a")
    assert a == b


def test_scope_levels_follow_relations_to_their_constituents() -> None:
    doc = yaml.safe_load((Path(__file__).resolve().parents[2] / "specs" /
                          "validation-cube.yaml").read_text(encoding="utf-8"))
    ix = SpecIndex(parse_specification(doc))
    relation = next(r for r in ix.spec.requirements if r.relates)
    faces, features, leaves = scope_levels(ix, [relation.id])
    parts = [ix.requirements[q] for q in relation.relates]
    assert faces == {p.region for p in parts}
    assert features == {p.feature for p in parts if p.feature}
    assert leaves == {relation.id}


def test_world_entries_reject_unknown_fields_and_duplicate_tasks(tmp_path: Path) -> None:
    doc = yaml.safe_load(ENTRY)
    with pytest.raises(ValidationError, match="extra"):
        WorldObject.model_validate({**doc, "colour": "red"})
    twice = {**doc, "tasks": [doc["tasks"][0], doc["tasks"][0]]}
    with pytest.raises(ValidationError, match="unique"):
        WorldObject.model_validate(twice)
    with pytest.raises(ValidationError, match="family"):
        WorldObject.model_validate({**doc, "tasks": [{**doc["tasks"][0], "family": "T9"}]})
