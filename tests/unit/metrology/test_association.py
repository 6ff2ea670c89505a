"""Association by basic location only (eq. 17): nearest basic centre within N_r, type-checked."""

from __future__ import annotations

import math

import pytest
from metrology_builders import (
    TYPICAL_PLACEMENT,
    by_requirement,
    plan_for,
    scan_of,
)

from app.domain.metrology import failures as F
from app.domain.metrology.association import (
    CIRCULAR_OPENING,
    PROTRUSION,
    Candidate,
    associate,
)
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import HoleGeometry, MeasurementTask, RegionGeometry
from app.sim.profiler import FaceAsBuilt, HoleAsBuilt


def _opening(u: float, v: float) -> Candidate:
    return Candidate(CIRCULAR_OPENING, u, v)


def test_selects_the_nearest_candidate_inside_the_neighbourhood() -> None:
    candidates = [_opening(30.0, 8.0), _opening(8.3, 7.9), _opening(8.0, 32.0)]
    result = associate(8.0, 8.0, CIRCULAR_OPENING, candidates, radius_mm=1.0)
    assert result.index == 1 and result.failures == ()
    assert result.distance_mm == pytest.approx(math.hypot(0.3, 0.1))


def test_no_candidate_outside_the_neighbourhood_or_of_another_type() -> None:
    far = associate(8.0, 8.0, CIRCULAR_OPENING, [_opening(9.2, 8.0)], radius_mm=1.0)
    assert far.index is None and far.failures == (F.NO_CANDIDATE,)
    wrong_type = associate(
        8.0, 8.0, CIRCULAR_OPENING, [Candidate(PROTRUSION, 8.0, 8.0)], radius_mm=1.0
    )
    assert wrong_type.index is None and wrong_type.failures == (F.NO_CANDIDATE,)


def test_two_candidates_inside_the_neighbourhood_are_ambiguous() -> None:
    result = associate(8.0, 8.0, CIRCULAR_OPENING, [_opening(8.4, 8), _opening(7.3, 8)], 1.0)
    assert result.failures == (F.AMBIGUOUS_ASSOCIATION,) and result.n_in_neighbourhood == 2


def test_out_of_tolerance_feature_is_not_swapped_for_one_closer_to_nominal() -> None:
    # Truth: H1 was drilled oversize (Ø6.30) and 0.45 mm off its basic centre; H2 next to it is a
    # perfect Ø6.00 at its own basic centre. Association is by basic location only, so H1's
    # record reports H1's as-built diameter and position (within 10 µm), admitted, and H2 keeps H2.
    region = RegionGeometry(
        "face_S",
        20.0,
        20.0,
        (HoleGeometry("H1", 6.0, 8.0, 6.0, 3.0), HoleGeometry("H2", 14.0, 12.0, 6.0, 3.0)),
    )
    face = FaceAsBuilt(
        "face_S",
        20.0,
        20.0,
        (HoleAsBuilt("H1", 6.45, 8.0, 6.30, 3.0), HoleAsBuilt("H2", 14.0, 12.0, 6.00, 3.0)),
    )
    tasks = [
        MeasurementTask("H1-DIA", "diameter", "H1", ("A",)),
        MeasurementTask("H1-POS", "true_position", "H1"),
        MeasurementTask("H2-DIA", "diameter", "H2", ("A",)),
    ]
    result = measure_region(
        scan_of(face, plan_for(region), placement=TYPICAL_PLACEMENT), region, tasks
    )
    records = by_requirement(result.measurements)
    assert records["H1-DIA"].admissible and abs(records["H1-DIA"].value_mm - 6.30) < 0.010
    assert records["H1-POS"].admissible and abs(records["H1-POS"].value_mm - 0.90) < 0.010
    assert records["H2-DIA"].admissible and abs(records["H2-DIA"].value_mm - 6.00) < 0.010


def test_two_openings_near_one_basic_centre_make_the_record_ambiguous() -> None:
    # Truth: where one Ø0.8 hole was specified, two Ø0.8 holes were drilled 0.6 mm either side.
    region = RegionGeometry("face_S", 20.0, 20.0, (HoleGeometry("M", 10.0, 10.0, 0.8, 1.0),))
    face = FaceAsBuilt(
        "face_S",
        20.0,
        20.0,
        (HoleAsBuilt("M1", 9.4, 10.0, 0.8, 1.0), HoleAsBuilt("M2", 10.6, 10.0, 0.8, 1.0)),
    )
    task = MeasurementTask("M-DIA", "diameter", "M", ("A",))
    (record,) = measure_region(scan_of(face, plan_for(region)), region, [task]).measurements
    assert record.failures == (F.AMBIGUOUS_ASSOCIATION,)
    assert record.value_mm is None
