"""Every admissibility failure code is raised by a scan constructed to show that failure.

Base truth: the 20 × 20 mm small face (Ø6.010 × 3.002 blind hole P1 at (7.015, 7.990), Ø2.995
through hole P2 at (15.0, 15.02)), placed with ~0.3 mm offsets, 0.3° yaw and 0.2° tilt, scanned
at 25 µm with 1 µm noise. Each test changes one thing and names the code it expects.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np
import pytest
from metrology_builders import (
    DIAMETER_ENVELOPE_MM,
    TYPICAL_PLACEMENT,
    all_tasks,
    by_requirement,
    plan_for,
    polar_grid,
    scan_frame_center,
    scan_of,
    small_face_as_built,
    small_face_region,
    with_dropouts,
    with_raised,
)

from app.domain.acquisition import AcquisitionPlan
from app.domain.metrology import failures as F
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    AdmissibilityParams,
    Measurement,
    MeasurementTask,
    RegionMeasurement,
)
from app.domain.metrology.scan import HeightMap
from app.sim.profiler import ProfilerModel

REGION = small_face_region()
FACE = small_face_as_built()
P1 = FACE.holes[0]


@cache
def nominal_scan() -> HeightMap:
    """The base scan every constructed failure starts from."""
    return scan_of(FACE, plan_for(REGION))


def _measure(scan: HeightMap) -> tuple[dict[str, Measurement], RegionMeasurement]:
    result = measure_region(scan, REGION, all_tasks(REGION))
    return by_requirement(result.measurements), result


def _p1_polar() -> tuple[np.ndarray, np.ndarray]:
    return polar_grid(nominal_scan(), scan_frame_center(P1, TYPICAL_PLACEMENT, FACE))


def test_nominal_scan_admits_everything_except_the_depth_of_a_through_hole() -> None:
    # Bounds: diameters within 10 µm, depth within 5 µm of the as-built values.
    records, result = _measure(nominal_scan())
    assert result.common_failures == ()
    rejected = {rid: m.failures for rid, m in records.items() if not m.admissible}
    assert rejected == {"P2-DEPTH": (F.NO_FLOOR,)}
    assert records["P2-DEPTH"].value_mm is None
    assert abs(records["P1-DIA"].value_mm - 6.010) < 0.010
    assert abs(records["P2-DIA"].value_mm - 2.995) < 0.010
    assert abs(records["P1-DEPTH"].value_mm - 3.002) < 0.005


def test_floor_below_a_window_planned_for_diameters_is_clipped() -> None:
    records, result = _measure(scan_of(FACE, plan_for(REGION, DIAMETER_ENVELOPE_MM)))
    assert records["P1-DEPTH"].failures == (F.Z_CLIPPED_BELOW,)
    assert records["P1-DEPTH"].value_mm is None
    assert records["P1-DIA"].admissible and result.common_failures == ()


def test_part_sitting_high_is_clipped_above_for_everything() -> None:
    placement = replace(TYPICAL_PLACEMENT, z_offset_mm=2.5)
    records, result = _measure(
        scan_of(FACE, plan_for(REGION, DIAMETER_ENVELOPE_MM), placement=placement)
    )
    assert F.Z_CLIPPED_ABOVE in result.common_failures
    assert all(F.Z_CLIPPED_ABOVE in m.failures for m in records.values())
    assert "host_level_mm" not in result.plane


def test_part_sitting_low_is_clipped_below_and_its_level_is_reported() -> None:
    # Tilted 0.5° so that only part of the host drops under the window's lower edge (-2.125).
    placement = replace(TYPICAL_PLACEMENT, z_offset_mm=-2.05, tilt_u_rad=np.radians(0.5))
    records, result = _measure(
        scan_of(FACE, plan_for(REGION, DIAMETER_ENVELOPE_MM), placement=placement)
    )
    assert F.Z_CLIPPED_BELOW in result.common_failures
    assert not any(m.admissible for m in records.values())
    assert result.plane["host_level_mm"] == pytest.approx(-2.05, abs=0.05)


def test_patch_cut_short_makes_boundary_contact() -> None:
    records, _ = _measure(scan_of(FACE, plan_for(REGION), patch_shrink_mm=7.0))
    assert F.BOUNDARY_CONTACT in records["P2-DIA"].failures
    assert F.BOUNDARY_CONTACT in records["FLAT"].failures
    assert records["P1-DIA"].admissible


def test_many_missing_returns_is_low_density() -> None:
    _, result = _measure(scan_of(FACE, plan_for(REGION), model=ProfilerModel(missing_rate=0.15)))
    assert F.LOW_DENSITY in result.common_failures


def test_a_plane_rms_above_its_limit_fails_the_tilt_residual() -> None:
    # A 60 µm saddle leaves a host-plane rms of ~12 µm, above a 5 µm limit set in A ...
    scan = scan_of(replace(FACE, flatness_bow_mm=0.06), plan_for(REGION))
    result = measure_region(
        scan, REGION, all_tasks(REGION), AdmissibilityParams(max_plane_rms_mm=0.005)
    )
    assert result.common_failures == (F.TILT_RESIDUAL,)
    assert result.plane["rms_mm"] > 0.005


def test_a_bowed_but_planar_host_is_admitted_so_its_flatness_can_fail() -> None:
    # ... but under the default limit it is form error to measure, not an invalid plane.
    _, result = _measure(scan_of(replace(FACE, flatness_bow_mm=0.06), plan_for(REGION)))
    assert F.TILT_RESIDUAL not in result.common_failures
    assert 0.005 < result.plane["rms_mm"] < 0.05


def test_unscanned_datum_edge_invalidates_only_what_depends_on_it() -> None:
    plan = plan_for(REGION)
    plan = AcquisitionPlan(**{**plan.__dict__, "patch_v_mm": (1.0, plan.patch_v_mm[1])})
    records, result = _measure(scan_of(FACE, plan))
    assert {F.DRF_INVALID, F.BOUNDARY_CONTACT} <= set(result.common_failures)
    assert {F.DRF_INVALID, F.BOUNDARY_CONTACT} <= set(records["P1-POS"].failures)
    assert result.drf["valid"] == 0.0
    # A diameter referenced to datum A only is still located within N_r and admitted.
    assert records["P1-DIA"].admissible and abs(records["P1-DIA"].value_mm - 6.010) < 0.010


def test_missing_feature_has_no_candidate() -> None:
    undrilled = replace(FACE, holes=(FACE.holes[1],))
    records, _ = _measure(scan_of(undrilled, plan_for(REGION)))
    assert records["P1-DIA"].failures == (F.NO_CANDIDATE,)
    foreign = MeasurementTask("X-DIA", "diameter", "X9", ("A",))
    (record,) = measure_region(nominal_scan(), REGION, [foreign]).measurements
    assert record.failures == (F.NO_CANDIDATE,) and record.value_mm is None


def test_out_of_round_opening_fails_the_fit_residual() -> None:
    # The host lost support over a ring that makes the opening elliptical (+40 µm along u).
    du = nominal_scan().u_coords()[None, :] - scan_frame_center(P1, TYPICAL_PLACEMENT, FACE)[0]
    dv = nominal_scan().v_coords()[:, None] - scan_frame_center(P1, TYPICAL_PLACEMENT, FACE)[1]
    ellipse = (du / 3.045) ** 2 + (dv / 3.005) ** 2 < 1.0
    records, _ = _measure(with_dropouts(nominal_scan(), ellipse & (np.hypot(du, dv) > 2.9)))
    assert records["P1-DIA"].failures == (F.FIT_RESIDUAL,)
    assert records["P1-DEPTH"].admissible


def test_rim_seen_in_stripes_fails_arc_coverage() -> None:
    radius, angle = _p1_polar()
    stripes = (radius > 2.9) & (radius < 3.3) & (np.degrees(angle) % 20.0 < 10.0)
    records, _ = _measure(with_dropouts(nominal_scan(), stripes))
    assert F.ARC_COVERAGE in records["P1-DIA"].failures
    assert records["P1-DIA"].details["arc_coverage"] < 0.85


def test_rim_lost_over_one_wedge_is_an_open_contour() -> None:
    # 40° of the rim lost: coverage stays ~0.89 (>= 0.85) but the contour has a 40° gap; the
    # fit itself is unharmed (diameter still within 10 µm of 6.010).
    radius, angle = _p1_polar()
    wedge = (radius > 2.9) & (radius < 3.4) & (np.abs(np.degrees(angle) - 45.0) < 20.0)
    records, _ = _measure(with_dropouts(nominal_scan(), wedge))
    assert records["P1-DIA"].failures == (F.CONTOUR_OPEN,)
    assert abs(records["P1-DIA"].value_mm - 6.010) < 0.010


def test_blind_hole_without_floor_returns_has_no_floor() -> None:
    radius, _ = _p1_polar()
    records, _ = _measure(with_dropouts(nominal_scan(), radius < 2.8))
    assert records["P1-DEPTH"].failures == (F.NO_FLOOR,)
    assert records["P1-DIA"].admissible


def test_unstable_floor_population_fails_the_depth_fit() -> None:
    radius, _ = _p1_polar()
    rough = nominal_scan().height.copy()
    rng = np.random.default_rng(9)
    floor = (radius < 2.6) & np.isfinite(rough)
    rough[floor] += 0.05 * rng.standard_normal(int(floor.sum()))
    records, _ = _measure(replace(nominal_scan(), height=rough))
    assert records["P1-DEPTH"].failures == (F.FIT_RESIDUAL,)


def test_debris_on_the_face_leaves_low_interior_coverage_for_flatness() -> None:
    # A 6 × 6 mm label 0.5 mm proud of the host: valid returns (density fine) but not host.
    scan = nominal_scan()
    u, v = scan.u_coords()[None, :], scan.v_coords()[:, None]
    label = (u > 11.0) & (u < 17.0) & (v > 2.0) & (v < 8.0) & np.isfinite(scan.height)
    records, result = _measure(with_raised(scan, label, 0.5))
    assert records["FLAT"].failures == (F.LOW_INTERIOR_COVERAGE,)
    assert result.common_failures == ()
