"""Diagnostic mapping: failures → targeted fix, change of access, or unresolved."""

from __future__ import annotations

from dataclasses import replace

import pytest
from metrology_builders import (
    DIAMETER_ENVELOPE_MM,
    TYPICAL_PLACEMENT,
    all_tasks,
    plan_for,
    scan_of,
    small_face_as_built,
    small_face_region,
)

from app.domain.acquisition import apply_fix
from app.domain.metrology import failures as F
from app.domain.metrology.diagnosis import diagnose
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import Measurement, RegionMeasurement


def _record(*failures: str, value: float | None = 6.0) -> Measurement:
    return Measurement("R1", "diameter", "H1", value, not failures, tuple(failures), {})


def _result(*records: Measurement, **plane: float) -> RegionMeasurement:
    return RegionMeasurement("face_A", tuple(records), {"support_ok": 1.0, **plane}, {}, ())


def test_admitted_records_are_admitted_whatever_their_value() -> None:
    # 6.300 is far outside any Ø6 tolerance: steering never looks at values or tolerances.
    for value in (6.0, 6.3, 0.0):
        diagnosis = diagnose(_result(_record(value=value)), reacquire_budget_left=0)
        assert diagnosis.kind == "ADMITTED" and diagnosis.fix is None


@pytest.mark.parametrize(
    ("failures", "plane", "kind", "shift"),
    [
        ((F.Z_CLIPPED_BELOW,), {"host_level_mm": -1.5}, "shift_z_center", -1.5),
        ((F.Z_CLIPPED_ABOVE,), {"host_level_mm": 2.0}, "shift_z_center", 2.0),
        ((F.Z_CLIPPED_BELOW,), {"host_level_mm": 0.03}, "larger_z_range", 0.0),
        ((F.Z_CLIPPED_BELOW,), {"host_level_mm": 1.0}, "larger_z_range", 0.0),
        ((F.Z_CLIPPED_BELOW, F.Z_CLIPPED_ABOVE), {"host_level_mm": 1.0}, "larger_z_range", 0.0),
        ((F.Z_CLIPPED_ABOVE,), {}, "larger_z_range", 0.0),
        ((F.BOUNDARY_CONTACT, F.ARC_COVERAGE), {}, "widen_patch", 0.0),
        ((F.BOUNDARY_CONTACT, F.DRF_INVALID), {}, "widen_patch", 0.0),
        ((F.BOUNDARY_CONTACT, F.NO_CANDIDATE), {}, "widen_patch", 0.0),
        ((F.LOW_DENSITY, F.FIT_RESIDUAL), {}, "exposure", 0.0),
        ((F.LOW_INTERIOR_COVERAGE,), {}, "exposure", 0.0),
        ((F.ARC_COVERAGE,), {}, "exposure", 0.0),
        ((F.CONTOUR_OPEN,), {}, "exposure", 0.0),
        ((F.TILT_RESIDUAL,), {"support_ok": 0.0}, "widen_patch", 0.0),
        ((F.TILT_RESIDUAL,), {}, "repeat", 0.0),
        ((F.FIT_RESIDUAL, F.ARC_COVERAGE), {}, "repeat", 0.0),
        ((F.Z_CLIPPED_BELOW, F.BOUNDARY_CONTACT, F.LOW_DENSITY), {}, "larger_z_range", 0.0),
        ((F.HOST_SUPPORT,), {}, "exposure", 0.0),
        ((F.STEP_SUPPORT,), {}, "exposure", 0.0),
        ((F.COUNTERBORE_LEVELS,), {}, "exposure", 0.0),
        ((F.FLOOR_EXTENT,), {}, "exposure", 0.0),
        ((F.FLOOR_FIT,), {}, "repeat", 0.0),
        ((F.NESTED_FIT,), {}, "repeat", 0.0),
        ((F.CONTOUR_OPEN, F.NESTED_FIT), {}, "exposure", 0.0),
        ((F.COUNTERBORE_LEVELS, F.NESTED_FIT, F.ARC_COVERAGE), {}, "exposure", 0.0),
        ((F.GROOVE_TRUNCATED, F.BOUNDARY_CONTACT), {}, "widen_patch", 0.0),
        ((F.STEP_SUPPORT, F.Z_CLIPPED_BELOW), {"host_level_mm": 0.0}, "larger_z_range", 0.0),
    ],
)
def test_targeted_fix_for_each_failure(
    failures: tuple[str, ...], plane: dict[str, float], kind: str, shift: float
) -> None:
    diagnosis = diagnose(_result(_record(*failures), **plane), reacquire_budget_left=2)
    assert diagnosis.kind == "REACQUIRE"
    assert diagnosis.fix is not None and diagnosis.fix.kind == kind
    assert diagnosis.fix.z_center_shift_mm == shift
    assert set(diagnosis.failures) == set(failures)


@pytest.mark.parametrize("failures", [(F.DRF_INVALID,), (F.NO_CANDIDATE,)])
def test_what_this_configuration_cannot_show_needs_a_change_of_access(
    failures: tuple[str, ...],
) -> None:
    for budget in (2, 0):
        diagnosis = diagnose(_result(_record(*failures)), reacquire_budget_left=budget)
        assert diagnosis.kind == "CHANGE_ACCESS" and diagnosis.fix is None


def test_an_unobserved_recess_floor_asks_for_the_reverse_sweep() -> None:
    diagnosis = diagnose(_result(_record(F.NO_FLOOR)), reacquire_budget_left=2)
    assert diagnosis.kind == "REACQUIRE" and diagnosis.fix is not None
    assert diagnosis.fix.kind == "second_direction"


@pytest.mark.parametrize("failures", [(F.AMBIGUOUS_ASSOCIATION,), (F.GROOVE_TRUNCATED,)])
def test_what_no_acquisition_can_recover_is_unresolved(failures: tuple[str, ...]) -> None:
    diagnosis = diagnose(_result(_record(*failures)), reacquire_budget_left=5)
    assert diagnosis.kind == "UNRESOLVED" and diagnosis.fix is None


def test_a_needed_fix_with_no_budget_left_is_unresolved() -> None:
    diagnosis = diagnose(_result(_record(F.BOUNDARY_CONTACT)), reacquire_budget_left=0)
    assert diagnosis.kind == "UNRESOLVED" and diagnosis.fix is None
    assert "budget" in diagnosis.reason and diagnosis.failures == (F.BOUNDARY_CONTACT,)


def test_fixable_failures_are_reacquired_before_access_is_changed() -> None:
    records = (_record(F.NO_CANDIDATE), _record(F.FIT_RESIDUAL), _record())
    diagnosis = diagnose(_result(*records), reacquire_budget_left=1)
    assert diagnosis.kind == "REACQUIRE" and diagnosis.fix is not None
    assert diagnosis.fix.kind == "repeat"


def test_truncated_scan_recovers_by_widening_the_patch_within_budget() -> None:
    # The sweep stops 5 mm short of the far ends; each widen_patch adds 2 mm on every side.
    region, face = small_face_region(), small_face_as_built()
    plan, budget = plan_for(region), 3
    kinds = []
    while True:
        scan = scan_of(face, plan, patch_shrink_mm=5.0)
        tasks = [t for t in all_tasks(region) if t.requirement_id != "P2-DEPTH"]
        diagnosis = diagnose(measure_region(scan, region, tasks), budget)
        kinds.append(diagnosis.kind)
        if diagnosis.kind != "REACQUIRE":
            break
        assert diagnosis.fix is not None and diagnosis.fix.kind == "widen_patch"
        plan, budget = apply_fix(plan, diagnosis.fix), budget - 1
    assert kinds[-1] == "ADMITTED" and 2 <= len(kinds) <= 4


def test_low_part_recovers_by_shifting_the_window_to_the_observed_host() -> None:
    # Truth: the part sits 1.5 mm low, so the Ø6 × 3 floor (-4.5) is under the planned window.
    region, face = small_face_region(), small_face_as_built()
    placement = replace(TYPICAL_PLACEMENT, z_offset_mm=-1.5)
    tasks = [t for t in all_tasks(region) if t.requirement_id == "P1-DEPTH"]
    plan = plan_for(region, (-3.1, DIAMETER_ENVELOPE_MM[1]))
    first = diagnose(measure_region(scan_of(face, plan, placement=placement), region, tasks), 1)
    assert first.kind == "REACQUIRE" and first.fix is not None
    assert first.fix.kind == "shift_z_center"
    assert first.fix.z_center_shift_mm == pytest.approx(-1.5, abs=0.01)
    revised = apply_fix(plan, first.fix)
    result = measure_region(scan_of(face, revised, placement=placement), region, tasks)
    assert diagnose(result, 0).kind == "ADMITTED"
    assert abs(result.measurements[0].value_mm - 3.002) < 0.005
