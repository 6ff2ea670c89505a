"""Circular regions (cylinder end faces): their outline, datums and located requirements.

A circular region is the disc inscribed in ``[0, size_u] x [0, size_v]`` (size_u == size_v);
it is framed plane | axis | feature, and every rejection names its path and identifier.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from app.domain.episode.measurement import region_geometry, tasks
from app.domain.spec import SpecificationInvalid, SpecIndex, parse_specification
from app.sim.specimen import face_as_built, parse_specimen


def cylinder_document() -> dict[str, Any]:
    """A Ø50 end face with a four-hole bolt circle and a clocking hole, and a plain other end."""
    holes = [
        {"id": f"H{i + 1}", "type": "hole", "region": "end_A",
         "center_u_mm": 25 + 17 * math.cos(math.radians(90 * i)),
         "center_v_mm": 25 + 17 * math.sin(math.radians(90 * i)), "diameter_mm": 5.5}
        for i in range(4)
    ]
    return {
        "schema": "frame-spec/1",
        "id": "cylinder-test",
        "title": "Cylinder with a clocked bolt circle",
        "family": "cylinder",
        "concepts": [{"id": "bolt_circle", "kind": "group", "name": "bolt circle",
                      "requirements": ["H1-POS", "H1-DIA", "A-FLAT"]}],
        "regions": [
            {"id": "end_A", "description": "bolted end", "shape": "circle",
             "size_u_mm": 50, "size_v_mm": 50, "height_mm": 30},
            {"id": "end_B", "description": "plain end", "shape": "circle",
             "size_u_mm": 50, "size_v_mm": 50, "height_mm": 30},
        ],
        "features": [
            *holes,
            {"id": "K", "type": "hole", "region": "end_A", "center_u_mm": 43.0,
             "center_v_mm": 35.0, "diameter_mm": 3, "depth_mm": 2},
            {"id": "BORE", "type": "hole", "region": "end_A", "center_u_mm": 25,
             "center_v_mm": 25, "diameter_mm": 10, "depth_mm": 5},
            {"id": "G1", "type": "groove", "region": "end_B", "center_u_mm": 25,
             "center_v_mm": 25, "length_mm": 20, "width_mm": 3, "depth_mm": 1},
        ],
        "datums": [
            {"id": "A", "primitive": "plane", "region": "end_A"},
            {"id": "B", "primitive": "axis", "region": "end_A"},
            {"id": "C", "primitive": "feature", "region": "end_A", "feature": "K"},
            {"id": "D", "primitive": "plane", "region": "end_B"},
        ],
        "requirements": [
            {"id": "H1-POS", "characteristic": "true_position", "region": "end_A",
             "feature": "H1", "upper_limit_mm": 0.1, "datums": ["A", "B", "C"]},
            {"id": "H1-DIA", "characteristic": "diameter", "region": "end_A", "feature": "H1",
             "nominal_mm": 5.5, "tolerance_mm": 0.05, "datums": ["A"]},
            {"id": "A-FLAT", "characteristic": "flatness", "region": "end_A",
             "upper_limit_mm": 0.04, "datums": ["A"]},
        ],
        "presentation": {
            "slots": ["up", "down"],
            "scan_slots": ["up"],
            "configurations": [
                {"id": "A-up", "assignment": {"up": "end_A", "down": "end_B"}},
                {"id": "B-up", "assignment": {"up": "end_B", "down": "end_A"}},
            ],
            "looks": [{"id": "look_top", "target_slots": ["up"]}],
        },
    }


def errors_of(doc: dict[str, Any]) -> list[tuple[str, str | None, str]]:
    with pytest.raises(SpecificationInvalid) as info:
        parse_specification(doc)
    return [(e.path, e.identifier, e.message) for e in info.value.errors]


def _index(items: list[dict[str, Any]], ident: str) -> int:
    return next(i for i, x in enumerate(items) if x["id"] == ident)


def test_a_clocked_circular_end_face_validates_and_maps_onto_the_metrology() -> None:
    index = SpecIndex(parse_specification(cylinder_document()))
    geometry = region_geometry(index, "end_A")
    assert (geometry.shape, geometry.clocking_feature) == ("circle", "K")
    assert geometry.center_mm == (25.0, 25.0) and geometry.radius_mm == 25.0
    assert region_geometry(index, "end_B").clocking_feature is None
    by_id = {t.requirement_id: t for t in tasks(index, ["H1-POS", "H1-DIA"])}
    assert by_id["H1-POS"].datums == ("A", "B", "C")       # plane | axis | feature roles
    assert by_id["H1-DIA"].datums == ("A",)


def test_a_circle_whose_sizes_differ_is_rejected() -> None:
    doc = cylinder_document()
    doc["regions"][1]["size_v_mm"] = 48
    errs = errors_of(doc)
    assert any(p == "regions[1].size_v_mm" and ident == "end_B" and "diameter" in m
               for p, ident, m in errs), errs


def test_edge_datums_on_a_circle_are_rejected() -> None:
    doc = cylinder_document()
    doc["datums"].append({"id": "E", "primitive": "edge", "region": "end_B", "edge": "v_min"})
    errs = errors_of(doc)
    assert any(p == "datums[4].primitive" and ident == "E" and "no straight edges" in m
               for p, ident, m in errs), errs


def test_axis_and_feature_datums_on_a_rectangle_are_rejected() -> None:
    doc = cylinder_document()
    doc["regions"][0].pop("shape")                          # end_A becomes a 50 x 50 square
    errs = errors_of(doc)
    assert any(p == "datums[1].primitive" and ident == "B" and "rectangle" in m
               for p, ident, m in errs), errs
    assert any(p == "datums[2].primitive" and ident == "C" and "rectangle" in m
               for p, ident, m in errs), errs
    # The located requirement now needs the rectangle's frame.
    assert any(p == "requirements[0].datums" and ident == "H1-POS"
               and "plane | edge v_min | edge u_min" in m for p, ident, m in errs), errs


def test_a_located_requirement_on_a_circle_needs_plane_axis_feature() -> None:
    doc = cylinder_document()
    doc["requirements"][0]["datums"] = ["A", "B"]
    errs = errors_of(doc)
    assert any(p == "requirements[0].datums" and ident == "H1-POS"
               and "plane | axis | feature" in m for p, ident, m in errs), errs


def test_a_clocking_feature_on_the_axis_fixes_no_angle() -> None:
    doc = cylinder_document()
    doc["datums"][2]["feature"] = "BORE"                    # centred at (25, 25)
    errs = errors_of(doc)
    assert any(p == "datums[2].feature" and ident == "BORE" and "fixes no angle" in m
               for p, ident, m in errs), errs


def test_a_clocking_feature_must_be_a_hole_or_counterbore_of_the_region() -> None:
    doc = cylinder_document()
    doc["datums"].append({"id": "F", "primitive": "feature", "region": "end_B",
                          "feature": "G1"})
    doc["datums"].append({"id": "G", "primitive": "axis", "region": "end_B", "feature": "K"})
    errs = errors_of(doc)
    assert any(p == "datums[4].feature" and ident == "G1" and "hole or counterbore" in m
               for p, ident, m in errs), errs
    assert any(p == "datums[5].feature" and ident == "G" and "(only) names" in m
               for p, ident, m in errs), errs


def test_a_region_is_clocked_by_one_feature_only() -> None:
    doc = cylinder_document()
    doc["datums"].append({"id": "C2", "primitive": "feature", "region": "end_A",
                          "feature": "H2"})
    errs = errors_of(doc)
    assert any(p == "datums[4].feature" and ident == "C2" and "already clocked by feature 'K'"
               in m for p, ident, m in errs), errs


@pytest.mark.parametrize(
    ("feature", "changes"),
    [
        ("H1", {"center_u_mm": 48.0, "center_v_mm": 25.0}),       # reaches u = 50.75
        ("K", {"center_u_mm": 47.0, "center_v_mm": 47.0}),        # a corner of the square
        # A centred 48 x 16 groove: its half length (24 mm) is inside the 25 mm radius, its
        # corners (25.3 mm from the axis) are not.
        ("G1", {"length_mm": 48.0, "width_mm": 16.0}),
    ],
    ids=["hole-past-the-rim", "hole-in-the-square-corner", "groove-corner-past-the-rim"],
)
def test_features_outside_the_disc_are_rejected(feature: str, changes: dict[str, float]) -> None:
    doc = cylinder_document()
    i = _index(doc["features"], feature)
    doc["features"][i].update(changes)
    errs = errors_of(doc)
    assert any(p == f"features[{i}]" and ident == feature and "circular region" in m
               for p, ident, m in errs), errs


def test_a_groove_whose_corners_stay_inside_the_disc_fits() -> None:
    doc = cylinder_document()
    # 46 x 8 at 45° about the axis: its corners are 23.3 mm from it.
    doc["features"][_index(doc["features"], "G1")].update(length_mm=46.0, width_mm=8.0,
                                                          angle_deg=45.0)
    parse_specification(doc)


def test_the_simulator_builds_a_circular_region_as_a_disc() -> None:
    index = SpecIndex(parse_specification(cylinder_document()))
    specimen = parse_specimen({"schema": "frame-specimen/1", "id": "c1",
                               "specification": "cylinder-test"}, index)
    face = face_as_built(index, specimen, "end_A")
    assert face.shape == "circle" and (face.size_u_mm, face.size_v_mm) == (50.0, 50.0)
    on = face.on_face(np.array([25.0, 49.9, 1.0]), np.array([25.0, 25.0, 1.0]))
    assert on.tolist() == [True, True, False]           # centre, rim, square corner
