"""Every failure code of the new operators is raised by a synthetic scan built to show it.

Bases (exact geometry, 1 µm noise, 25 µm pitch, the default synthetic pose): a 20 × 20 mm face
with a counterbore CB (seat Ø10 × 2, blind inner Ø6 × 5) at its centre; a 24 × 16 mm face with
a 16 × 3 × 1 mm groove G at 20°; a 20 × 20 mm face with a Ø6 × 3 blind hole P; the 30 × 20 mm
face stepped 3 mm down beyond u = 16. Each test changes one thing and names the code it expects.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache

import numpy as np
from synthetic import (
    Acquisition,
    Face,
    Pose,
    part_mask,
    region_of,
    render,
    with_code,
    with_height,
)

from app.domain.metrology import failures as F
from app.domain.metrology.diagnosis import diagnose
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    AdmissibilityParams,
    CounterboreGeometry,
    GrooveGeometry,
    HoleGeometry,
    Measurement,
    MeasurementTask,
    RegionMeasurement,
    StepGeometry,
)
from app.domain.metrology.scan import HeightMap, ReturnCode

POSE = Pose()
CB = CounterboreGeometry("CB", 10.0, 10.0, 10.0, 2.0, 6.0, 5.0)
CB_FACE = Face(20.0, 20.0, counterbores=(CB,))
CB_KINDS = ("outer_diameter", "inner_diameter", "seat_depth", "inner_depth", "coaxiality")
GROOVE = GrooveGeometry("G", 12.0, 8.0, 16.0, 3.0, 1.0, 20.0)
G_FACE = Face(24.0, 16.0, grooves=(GROOVE,))
G_KINDS = ("groove_length", "groove_width", "groove_depth", "parallelism")
HOLE = HoleGeometry("P", 10.0, 10.0, 6.0, 3.0)
P_FACE = Face(20.0, 20.0, holes=(HOLE,))
STEP = StepGeometry("S", "u", 16.0, 3.0)
S_FACE = Face(30.0, 20.0, steps=(STEP,))


def _measure(
    face: Face, scan: HeightMap, kinds: tuple[str, ...], fid: str
) -> dict[str, Measurement]:
    tasks = [MeasurementTask(k, k, fid, ("A",)) for k in kinds]
    return {m.requirement_id: m for m in _result(face, scan, tasks).measurements}


def _result(face: Face, scan: HeightMap, tasks: list[MeasurementTask]) -> RegionMeasurement:
    result = measure_region(scan, region_of(face), tasks)
    assert result.common_failures == ()
    return result


@cache
def cb_scan() -> HeightMap:
    return render(CB_FACE)


@cache
def groove_scan() -> HeightMap:
    return render(G_FACE)


def _polar(scan: HeightMap, face: Face, cu: float, cv: float) -> tuple[np.ndarray, np.ndarray]:
    a, b = (part_mask(scan, face, POSE, lambda a, b, k=k: (a, b)[k]) for k in (0, 1))
    return np.hypot(a - cu, b - cv), np.degrees(np.arctan2(b - cv, a - cu))


def _groove_axes(scan: HeightMap) -> tuple[np.ndarray, np.ndarray]:
    a, b = (part_mask(scan, G_FACE, POSE, lambda a, b, k=k: (a, b)[k]) for k in (0, 1))
    t = math.radians(GROOVE.angle_deg)
    x = math.cos(t) * (a - GROOVE.center_u_mm) + math.sin(t) * (b - GROOVE.center_v_mm)
    y = -math.sin(t) * (a - GROOVE.center_u_mm) + math.cos(t) * (b - GROOVE.center_v_mm)
    return x, y


def test_base_scans_admit_every_new_characteristic() -> None:
    records = _measure(CB_FACE, cb_scan(), CB_KINDS, "CB")
    assert all(m.admissible for m in records.values()), records
    records = _measure(G_FACE, groove_scan(), G_KINDS, "G")
    assert all(m.admissible for m in records.values()), records


def test_seat_without_returns_lacks_the_counterbore_levels() -> None:
    rho, _ = _polar(cb_scan(), CB_FACE, 10.0, 10.0)
    records = _measure(
        CB_FACE,
        with_code(cb_scan(), (rho > 3.0) & (rho < 5.0), ReturnCode.NO_RETURN),
        CB_KINDS,
        "CB",
    )
    assert records["seat_depth"].failures == (F.COUNTERBORE_LEVELS,)
    assert F.COUNTERBORE_LEVELS in records["inner_diameter"].failures
    assert F.COUNTERBORE_LEVELS in records["inner_depth"].failures
    assert records["outer_diameter"].admissible


def test_inner_contour_lost_over_a_wedge_fails_the_nested_fit() -> None:
    # 40° of the seat within 0.25 mm of the inner rim lost: the inner contour opens there (a 40°
    # gap), so coaxiality names both the nested fit and why; the outer circle is untouched.
    rho, angle = _polar(cb_scan(), CB_FACE, 10.0, 10.0)
    wedge = (rho > 2.9) & (rho < 3.25) & (np.abs(angle - 60.0) < 20.0)
    records = _measure(CB_FACE, with_code(cb_scan(), wedge, ReturnCode.NO_RETURN), CB_KINDS, "CB")
    assert records["coaxiality"].failures == (F.CONTOUR_OPEN, F.NESTED_FIT)
    assert records["inner_diameter"].failures == (F.CONTOUR_OPEN,)
    assert records["outer_diameter"].admissible and records["seat_depth"].admissible


def test_inner_floor_under_the_window_is_clipped_while_the_seat_is_measured() -> None:
    scan = render(CB_FACE, acq=Acquisition(z_low_mm=-4.0))
    records = _measure(CB_FACE, scan, CB_KINDS, "CB")
    assert records["inner_depth"].failures == (F.Z_CLIPPED_BELOW,)
    assert records["seat_depth"].admissible and records["inner_diameter"].admissible


def test_host_material_across_the_groove_truncates_its_footprint() -> None:
    # A 0.6 mm bridge at host level splits the footprint in two: no piece may stand for it.
    x, y = _groove_axes(groove_scan())
    bridge = (np.abs(x) < 0.3) & (np.abs(y) < 2.0)
    host = render(Face(24.0, 16.0)).height
    scan = with_height(groove_scan(), bridge, host)
    records = _measure(G_FACE, scan, G_KINDS, "G")
    assert all(m.failures == (F.GROOVE_TRUNCATED,) for m in records.values())
    result = _result(G_FACE, scan, [MeasurementTask("L", "groove_length", "G", ("A",))])
    assert diagnose(result, reacquire_budget_left=3).kind == "UNRESOLVED"


def test_groove_cut_by_the_patch_edge_is_truncated_and_in_boundary_contact() -> None:
    scan = render(G_FACE, acq=Acquisition(shrink_mm=6.0))
    records = _measure(G_FACE, scan, G_KINDS[:1], "G")
    assert {F.GROOVE_TRUNCATED, F.BOUNDARY_CONTACT} <= set(records["groove_length"].failures)


def test_rough_groove_floor_fails_the_floor_fit_for_every_groove_record() -> None:
    x, y = _groove_axes(groove_scan())
    floor = (np.abs(x) < 7.5) & (np.abs(y) < 1.2) & np.isfinite(groove_scan().height)
    rough = groove_scan().height + np.where(
        floor, 0.05 * np.random.default_rng(4).standard_normal(floor.shape), 0.0
    )
    records = _measure(G_FACE, with_height(groove_scan(), floor, rough), G_KINDS, "G")
    assert all(m.failures == (F.FLOOR_FIT,) for m in records.values())


def test_floor_seen_over_part_of_its_length_fails_the_parallelism_extent() -> None:
    # The floor returns nothing beyond x = +3 of its ±8 mm: it spans ~70 % of the floor core.
    x, y = _groove_axes(groove_scan())
    records = _measure(
        G_FACE,
        with_code(groove_scan(), (x > 3.0) & (x < 8.0) & (np.abs(y) < 1.5), ReturnCode.NO_RETURN),
        G_KINDS,
        "G",
    )
    assert records["parallelism"].failures == (F.FLOOR_EXTENT,)
    assert records["groove_depth"].admissible and records["groove_length"].admissible


def test_host_unobserved_around_a_blind_hole_fails_its_host_support() -> None:
    # Returns lost over a 200° arc of the host ring 0.2–1.5 mm outside the rim (a dark stain);
    # a 0.2 mm host band keeps the rim itself, so the diameter is unharmed.
    scan = render(P_FACE)
    rho, angle = _polar(scan, P_FACE, 10.0, 10.0)
    stain = (rho > 3.2) & (rho < 4.5) & (np.abs(angle) < 100.0)
    records = _measure(
        P_FACE, with_code(scan, stain, ReturnCode.NO_RETURN), ("depth", "diameter"), "P"
    )
    assert records["depth"].failures == (F.HOST_SUPPORT,)
    assert records["diameter"].admissible


def test_tread_with_few_returns_lacks_step_support() -> None:
    scan = render(S_FACE, acq=Acquisition(z_low_mm=-4.0, seed=5))
    tread = part_mask(scan, S_FACE, POSE, lambda a, b: a > 16.0)
    dark = tread & (np.random.default_rng(6).random(tread.shape) < 0.7)
    task = [MeasurementTask("S", "step_height", "S")]
    (record,) = _result(S_FACE, with_code(scan, dark, ReturnCode.NO_RETURN), task).measurements
    assert record.failures == (F.STEP_SUPPORT,)


def test_tread_under_the_window_is_clipped() -> None:
    scan = render(S_FACE, acq=Acquisition(z_low_mm=-2.0))
    task = [MeasurementTask("S", "step_height", "S")]
    (record,) = _result(S_FACE, scan, task).measurements
    assert record.failures == (F.Z_CLIPPED_BELOW,)


def test_a_scan_under_no_accepted_calibration_is_inadmissible_and_unresolved() -> None:
    face = Face(30.0, 30.0, holes=(HoleGeometry("P", 15.0, 15.0, 6.0, 3.0),))
    scan = render(face)
    tasks = [MeasurementTask("P-DIA", "diameter", "P", ("A",))]
    assert measure_region(scan, region_of(face), tasks).measurements[0].admissible
    bare = replace(scan, meta=replace(scan.meta, calibration_id="uncalibrated"))
    result = measure_region(bare, region_of(face), tasks)
    assert "CALIBRATION" in result.common_failures
    assert "CALIBRATION" in result.measurements[0].failures
    assert diagnose(result, 2).kind == "UNRESOLVED"
    strict = AdmissibilityParams(accepted_calibrations=("cal-7",))
    other = measure_region(scan, region_of(face), tasks, strict)
    assert "CALIBRATION" in other.measurements[0].failures
