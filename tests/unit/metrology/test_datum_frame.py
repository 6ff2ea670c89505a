"""DRF construction (eq. 16) recovers the as-placed part frame, and fails loudly when it cannot."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from metrology_builders import (
    TYPICAL_PLACEMENT,
    plan_for,
    scan_of,
    small_face_as_built,
    small_face_region,
)

from app.domain.acquisition import AcquisitionPlan
from app.domain.metrology import failures as F
from app.domain.metrology.drf import DatumFrame, build_drf
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry
from app.domain.metrology.reconstruction import (
    PlaneChart,
    fit_host_plane,
    separate_populations,
)
from app.domain.metrology.scan import HeightMap
from app.sim.profiler import Placement

PARAMS = AdmissibilityParams()


def _frame(scan: HeightMap, region: RegionGeometry) -> DatumFrame:
    plane = fit_host_plane(
        scan,
        inlier_mm=PARAMS.plane_inlier_mm,
        size_u_mm=region.size_u_mm,
        size_v_mm=region.size_v_mm,
    )
    pops = separate_populations(scan, plane.coefficients, PARAMS.host_band_mm)
    return build_drf(scan, pops.host, region, PlaneChart.of(plane.coefficients), PARAMS)


def _as_placed(placement: Placement, size: float, a: float, b: float) -> tuple[float, float]:
    """Scan-frame (u, v) of part-frame point (a, b, 0) under the simulator's pose."""
    half = 0.5 * size
    q = placement.rotation() @ np.array([a - half, b - half, 0.0])
    return half + q[0] + placement.du_mm, half + q[1] + placement.dv_mm


@pytest.mark.parametrize(
    "placement",
    [
        TYPICAL_PLACEMENT,
        replace(TYPICAL_PLACEMENT, du_mm=-0.45, dv_mm=0.35, yaw_rad=math.radians(-0.5)),
        replace(TYPICAL_PLACEMENT, tilt_u_rad=math.radians(1.0), tilt_v_rad=math.radians(0.6)),
    ],
    ids=["typical", "offset-and-negative-yaw", "one-degree-tilt"],
)
def test_drf_recovers_the_as_placed_part_frame(placement: Placement) -> None:
    # Truth: the simulator's pose. Bounds: origin within 3 µm of the as-placed corner, yaw within
    # 2e-4 rad (a 16 mm edge crossing ~3 pixel rows: quantisation-limited), every as-built hole
    # centre mapped back to its part-frame position within 3 µm.
    region, face = small_face_region(), small_face_as_built()
    scan = scan_of(face, plan_for(region), placement=placement)
    frame = _frame(scan, region)
    assert frame.valid and frame.failures == ()
    corner = _as_placed(placement, 20.0, 0.0, 0.0)
    summary = frame.summary()
    assert math.hypot(summary["origin_u_mm"] - corner[0], summary["origin_v_mm"] - corner[1]) < 3e-3
    assert frame.yaw_rad == pytest.approx(placement.yaw_rad, abs=2e-4)
    for hole in face.holes:
        su, sv = _as_placed(placement, 20.0, hole.center_u_mm, hole.center_v_mm)
        du, dv = frame.to_drf(np.asarray(su), np.asarray(sv))
        assert math.hypot(float(du) - hole.center_u_mm, float(dv) - hole.center_v_mm) < 3e-3
    back = frame.from_drf(*frame.to_drf(np.array([1.0, 13.0]), np.array([7.0, -2.0])))
    np.testing.assert_allclose(np.column_stack(back), [[1.0, 7.0], [13.0, -2.0]], atol=1e-12)


def test_datum_edge_outside_the_patch_is_boundary_contact() -> None:
    # The patch starts 1 mm inside the face in v: datum B (v = 0) was never scanned.
    region = small_face_region()
    plan = plan_for(region)
    plan = AcquisitionPlan(**{**plan.__dict__, "patch_v_mm": (1.0, plan.patch_v_mm[1])})
    frame = _frame(scan_of(small_face_as_built(), plan), region)
    assert not frame.valid
    assert set(frame.failures) == {F.BOUNDARY_CONTACT, F.DRF_INVALID}


def test_datum_edge_far_from_nominal_is_drf_invalid_without_contact() -> None:
    # Misplaced by 2.5 mm in v: the B edge is outside the ±1.5 mm search band, yet in the map.
    region = small_face_region()
    placement = replace(TYPICAL_PLACEMENT, dv_mm=2.5)
    frame = _frame(scan_of(small_face_as_built(), plan_for(region), placement=placement), region)
    assert frame.failures == (F.DRF_INVALID,)
    assert frame.diagnostics["b_points"] == 0.0


def test_out_of_square_datum_edges_are_rejected() -> None:
    # A perpendicularity limit tighter than the ~0 squareness error of the simulated part.
    region = small_face_region()
    scan = scan_of(small_face_as_built(), plan_for(region))
    strict = replace(PARAMS, max_datum_perpendicularity_rad=0.0)
    plane = fit_host_plane(scan, inlier_mm=0.03, size_u_mm=20.0, size_v_mm=20.0)
    pops = separate_populations(scan, plane.coefficients, 0.1)
    frame = build_drf(scan, pops.host, region, PlaneChart.of(plane.coefficients), strict)
    assert F.DRF_INVALID in frame.failures
    assert frame.diagnostics["perpendicularity_rad"] > 0.0
