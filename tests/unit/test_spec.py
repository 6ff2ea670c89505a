"""Specification S: shipped documents validate; every kind of error names its path and id."""

from __future__ import annotations

import pytest

from app.domain.spec import SpecificationInvalid, canonical_json, parse_specification, revision
from tests.factories import spec_document


def errors_of(doc: dict) -> list[tuple[str, str | None, str]]:
    with pytest.raises(SpecificationInvalid) as info:
        parse_specification(doc)
    return [(e.path, e.identifier, e.message) for e in info.value.errors]


def test_shipped_specifications_validate_and_differ_in_revision() -> None:
    passing = parse_specification(spec_document("cube-l1"))
    failing = parse_specification(spec_document("cube-l1-fail"))
    assert len(revision(passing)) == 64
    assert revision(passing) != revision(failing)
    assert len(passing.presentation.configurations) == 24


def test_revision_ignores_key_order_and_omitted_defaults() -> None:
    doc = spec_document()
    reordered = dict(reversed(list(doc.items())))
    explicit = spec_document()
    explicit["verdict_rule"] = {"type": "all_conform"}
    explicit["units"] = "mm"
    assert revision(parse_specification(reordered)) == revision(parse_specification(doc))
    assert revision(parse_specification(explicit)) == revision(parse_specification(doc))
    assert canonical_json(parse_specification(doc)).startswith("{")


def test_changing_a_tolerance_changes_the_revision() -> None:
    doc = spec_document()
    doc["requirements"][0]["tolerance_mm"] = 0.04
    assert revision(parse_specification(doc)) != revision(parse_specification(spec_document()))


def test_unknown_requirement_in_concept_names_path_and_identifier() -> None:
    doc = spec_document()
    doc["concepts"][0]["requirements"].append("H9-DIA")
    assert ("concepts[0].requirements[2]", "H9-DIA",
            "unknown requirement 'H9-DIA'") in errors_of(doc)


def test_expansion_cycle_is_rejected() -> None:
    doc = spec_document()
    by_id = {c["id"]: c for c in doc["concepts"]}
    by_id["hole_1"]["includes"] = ["assembly_ready"]
    errs = errors_of(doc)
    assert any("expansion cycle" in m and "assembly_ready" in m for _, _, m in errs), errs


def test_requirement_on_a_region_no_configuration_can_scan_is_rejected() -> None:
    doc = spec_document()
    for cfg in doc["presentation"]["configurations"]:
        if cfg["assignment"]["up"] == "face_B":
            cfg["assignment"]["up"], cfg["assignment"]["down"] = (
                cfg["assignment"]["down"], cfg["assignment"]["up"])
    errs = errors_of(doc)
    assert any(ident == "H5-DIA" and "no configuration can scan" in m for _, ident, m in errs)


def test_field_type_errors_name_the_field() -> None:
    doc = spec_document()
    doc["requirements"][2]["tolerance_mm"] = "wide"
    paths = [p for p, _, _ in errors_of(doc)]
    assert "requirements[2].tolerance_mm" in paths


def test_bilateral_requirement_needs_a_tolerance() -> None:
    doc = spec_document()
    del doc["requirements"][0]["tolerance_mm"]
    assert any(ident == "H1-DIA" and "bilateral" in m for _, ident, m in errors_of(doc))


def test_depth_of_a_feature_on_another_region_is_rejected() -> None:
    doc = spec_document()
    doc["requirements"][10]["region"] = "face_A"
    errs = errors_of(doc)
    assert any(p == "requirements[10].feature" and "lies on region 'face_B'" in m
               for p, _, m in errs)


def test_duplicate_identifiers_and_unknown_slots_are_rejected() -> None:
    doc = spec_document()
    doc["regions"].append(dict(doc["regions"][0]))
    doc["presentation"]["looks"][0]["target_slots"] = ["ceiling"]
    errs = errors_of(doc)
    assert ("regions[6].id", "face_A", "duplicate identifier 'face_A'") in errs
    assert any(p == "presentation.looks[0].target_slots[0]" for p, _, _ in errs)


def test_a_document_that_is_not_a_mapping_is_rejected() -> None:
    with pytest.raises(SpecificationInvalid, match="mapping"):
        parse_specification(["not", "a", "spec"])  # type: ignore[arg-type]


def test_the_validation_cube_with_every_feature_type_validates() -> None:
    spec = parse_specification(spec_document("validation-cube"))
    types = {f.type for f in spec.features}
    assert types == {"hole", "counterbore", "groove", "step"}
    chars = {r.characteristic for r in spec.requirements}
    assert {"consistency", "spacing", "coaxiality", "parallelism", "step_height",
            "defect_depth"} <= chars


def _feature(doc: dict, fid: str) -> dict:
    return next(f for f in doc["features"] if f["id"] == fid)


def _requirement(doc: dict, rid: str) -> tuple[int, dict]:
    return next((i, r) for i, r in enumerate(doc["requirements"]) if r["id"] == rid)


def test_feature_type_fields_and_nesting_are_checked() -> None:
    doc = spec_document("validation-cube")
    _feature(doc, "CB1")["diameter_mm"] = 12           # inner wider than the seat
    del _feature(doc, "G1")["width_mm"]
    _feature(doc, "G2")["center_v_mm"] = 38           # an inclined groove that sticks out
    errs = errors_of(doc)
    assert ("features[0].diameter_mm", "CB1") in [(p, i) for p, i, _ in errs]
    assert ("features[2].width_mm", "G1", "a groove needs width_mm") in errs
    assert any(p == "features[3]" and "does not fit" in m for p, _, m in errs)


def test_characteristics_must_fit_their_feature_type() -> None:
    doc = spec_document("validation-cube")
    i, r = _requirement(doc, "H6-DIA")
    r["characteristic"] = "groove_length"
    j, q = _requirement(doc, "CB2-SEAT")
    q["characteristic"] = "inner_depth"                 # CB2's inner bore is through
    errs = errors_of(doc)
    assert any(p == f"requirements[{i}].characteristic" and "does not apply to hole" in m
               for p, _, m in errs)
    assert any(p == f"requirements[{j}].characteristic" and "through counterbore" in m
               for p, _, m in errs)


def test_relations_name_two_like_measured_requirements() -> None:
    doc = spec_document("validation-cube")
    i, cons = _requirement(doc, "CB-CONS")
    cons["relates"] = ["CB1-SEAT", "CB1-OD"]
    j, sp = _requirement(doc, "D-SPACING")
    sp["relates"] = ["D1-POS", "H6-DIA"]
    k, _ = _requirement(doc, "E-DENT")
    doc["requirements"].append({"id": "X-REL", "characteristic": "consistency",
                                "relates": ["NOPE", "D1-DIA"], "upper_limit_mm": 0.1})
    errs = errors_of(doc)
    assert any(p == f"requirements[{i}].relates" and "like characteristics" in m
               for p, _, m in errs)
    assert any(p == f"requirements[{j}].relates" and "one region" in m for p, _, m in errs)
    n = len(doc["requirements"]) - 1
    assert (f"requirements[{n}].relates[0]", "NOPE", "unknown requirement 'NOPE'") in errs


def test_a_relation_brings_its_constituents_into_scope() -> None:
    from app.domain.scope import expand
    from app.domain.spec import SpecIndex

    doc = spec_document("validation-cube")
    doc["concepts"].append({"id": "spacing_only", "kind": "group", "name": "hole spacing",
                            "requirements": ["D-SPACING"]})
    via = expand(SpecIndex(parse_specification(doc)), ["spacing_only"])
    assert list(via) == ["D1-POS", "D2-POS", "D-SPACING"]
