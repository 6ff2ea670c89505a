"""Counterbore operators on exact synthetic geometry: nested circles, seat and inner levels.

Truth (part frame, 30 × 30 mm face placed 0.21 / -0.17 mm off, yawed 0.4°, tilted 0.1° / -0.07°,
1 µm noise, 25 µm pitch): CB — seat Ø10.006 × 2.003 deep, blind inner bore Ø6.004 × 5.004 deep
cut (+12, -8) µm off the seat centre (coaxiality 2 × 14.42 µm = 28.84 µm); CT — seat Ø8.000 ×
1.500 deep over a through Ø4.500 bore, cut off-centre the same way. Bounds: diameters 5 µm,
depths 2 µm, coaxiality and true position 10 µm.
"""

from __future__ import annotations

import math
from functools import cache

import pytest
from synthetic import Face, Pose, region_of, render

from app.domain.metrology import failures as F
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    CounterboreGeometry,
    Measurement,
    MeasurementTask,
)

CB = CounterboreGeometry("CB", 10.0, 18.0, 10.006, 2.003, 6.004, 5.004)
CT = CounterboreGeometry("CT", 21.0, 9.0, 8.0, 1.5, 4.5, None)
OFFSET = (0.012, -0.008)
FACE = Face(30.0, 30.0, counterbores=(CB, CT), inner_offset_mm=OFFSET)
NOMINAL_CB = CounterboreGeometry("CB", 10.0, 18.0, 10.0, 2.0, 6.0, 5.0)
NOMINAL_CT = CounterboreGeometry("CT", 21.02, 8.99, 8.0, 1.5, 4.5, None)
REGION = region_of(Face(30.0, 30.0, counterbores=(NOMINAL_CB, NOMINAL_CT)))
KINDS = ("outer_diameter", "inner_diameter", "seat_depth", "inner_depth", "coaxiality")
DIAMETER_BOUND_MM = 0.005
DEPTH_BOUND_MM = 0.002
RELATION_BOUND_MM = 0.010


@cache
def records() -> dict[str, Measurement]:
    tasks = [MeasurementTask(f"{c}-{k}", k, c, ("A",)) for c in ("CB", "CT") for k in KINDS]
    tasks += [MeasurementTask(f"{c}-POS", "true_position", c) for c in ("CB", "CT")]
    result = measure_region(render(FACE), REGION, tasks)
    assert result.common_failures == ()
    return {m.requirement_id: m for m in result.measurements}


@pytest.mark.parametrize(
    ("rid", "truth", "bound"),
    [
        ("CB-outer_diameter", 10.006, DIAMETER_BOUND_MM),
        ("CB-inner_diameter", 6.004, DIAMETER_BOUND_MM),
        ("CB-seat_depth", 2.003, DEPTH_BOUND_MM),
        ("CB-inner_depth", 5.004, DEPTH_BOUND_MM),
        ("CB-coaxiality", 2.0 * math.hypot(*OFFSET), RELATION_BOUND_MM),
        ("CT-outer_diameter", 8.0, DIAMETER_BOUND_MM),
        ("CT-inner_diameter", 4.5, DIAMETER_BOUND_MM),
        ("CT-seat_depth", 1.5, DEPTH_BOUND_MM),
        ("CT-coaxiality", 2.0 * math.hypot(*OFFSET), RELATION_BOUND_MM),
        ("CB-POS", 0.0, RELATION_BOUND_MM),
        ("CT-POS", 2.0 * math.hypot(0.02, 0.01), RELATION_BOUND_MM),
    ],
)
def test_counterbore_characteristics_match_the_as_built_geometry(
    rid: str, truth: float, bound: float
) -> None:
    record = records()[rid]
    assert record.admissible, record.failures
    assert abs(record.value_mm - truth) < bound


def test_a_through_inner_bore_reports_no_inner_depth() -> None:
    record = records()["CT-inner_depth"]
    assert record.failures == (F.NO_FLOOR,) and record.value_mm is None


def test_every_counterbore_record_carries_the_outer_centre_in_the_drf() -> None:
    # The DRF is the part frame: the seat centre is recovered within 3 µm, the inner centre
    # sits at the cut offset from it.
    for rid, record in records().items():
        built = CB if rid.startswith("CB") else CT
        d = record.details
        assert (
            math.hypot(d["center_u_mm"] - built.center_u_mm, d["center_v_mm"] - built.center_v_mm)
            < 3e-3
        )
    inner = records()["CB-coaxiality"].details
    iu, iv = CB.center_u_mm + OFFSET[0], CB.center_v_mm + OFFSET[1]
    assert math.hypot(inner["inner_center_u_mm"] - iu, inner["inner_center_v_mm"] - iv) < 3e-3


def test_counterbore_is_found_by_location_not_by_its_diameters() -> None:
    # Truth: the seat was cut Ø10.4 (far off its Ø10 nominal); it is still the CB record.
    oversize = CounterboreGeometry("CB", 10.0, 18.0, 10.4, 2.003, 6.004, 5.004)
    face = Face(30.0, 30.0, counterbores=(oversize, CT))
    task = MeasurementTask("CB-OD", "outer_diameter", "CB", ("A",))
    (record,) = measure_region(render(face, Pose(du_mm=0.1)), REGION, [task]).measurements
    assert record.admissible and abs(record.value_mm - 10.4) < DIAMETER_BOUND_MM


def test_a_coaxial_counterbore_on_a_tilted_part_reads_coaxial() -> None:
    # Truth: inner bore exactly on the seat axis, part tilted 0.3°: the seat contour (2 mm
    # below the host) is seen 10.5 µm aside in the scan. Projected onto the host plane along its
    # normal it is coaxial again; read as vertical shadows it would report ~21 µm.
    coaxial = Face(30.0, 30.0, counterbores=(CB,))
    pose = Pose(tilt_u_rad=math.radians(0.3), tilt_v_rad=0.0)
    task = MeasurementTask("CB-coax", "coaxiality", "CB", ("A", "B", "C"))
    result = measure_region(render(coaxial, pose), region_of(Face(30.0, 30.0, counterbores=(
        NOMINAL_CB,))), [task])
    [record] = result.measurements
    assert record.admissible, record.failures
    assert record.value_mm is not None and record.value_mm < 0.004
