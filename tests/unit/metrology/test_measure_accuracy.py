"""End-to-end accuracy of measure_region against the simulated profiler (bolt-pattern face).

Truth: :func:`bolt_face_as_built` — bolt holes Ø6.012 / 5.991 / 6.004 / 5.996 with 12–30 µm
position errors, a Ø8.004 × 6.004 blind bore, an 8 µm saddle bow — placed 0.3 / -0.25 mm off,
yawed 0.3°, tilted 0.2° / -0.12°, scanned over 44 × 44 mm at 25 µm with 1 µm Z noise, 0.2 %
dropouts and triangulation shadows.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from metrology_builders import (
    bolt_face_as_built,
    bolt_face_region,
    by_requirement,
    plan_for,
    scan_of,
)

from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import AdmissibilityParams, MeasurementTask, RegionMeasurement
from app.sim.profiler import FaceAsBuilt

DIAMETER_BOUND_MM = 0.010
DEPTH_BOUND_MM = 0.005
# Twice the centre error; with 0.3° yaw each datum edge crosses ~8 pixel rows, so edge
# quantisation averages out and the DRF adds only ~1 µm (see drf.py for grid-aligned edges).
POSITION_BOUND_MM = 0.010
# Noise widens the 0.5–99.5 % band by up to ~2.6 sigma each side (+5 µm); trimming shaves the bow.
FLATNESS_BOUND_MM = (-0.002, 0.006)


def _tasks() -> tuple[MeasurementTask, ...]:
    tasks = []
    for hole in bolt_face_region().holes:
        fid = hole.feature_id
        tasks += [
            MeasurementTask(f"{fid}-DIA", "diameter", fid, ("A",)),
            MeasurementTask(f"{fid}-POS", "true_position", fid),
        ]
    tasks.append(MeasurementTask("BORE-DEPTH", "depth", "BORE", ("A",)))
    tasks.append(MeasurementTask("FLAT", "flatness", None, ("A",)))
    return tuple(tasks)


@cache
def _measured(seed: int, bore_depth_mm: float = 6.004) -> RegionMeasurement:
    face = bolt_face_as_built(bore_depth_mm=bore_depth_mm)
    return measure_region(
        scan_of(face, plan_for(bolt_face_region()), seed=seed), bolt_face_region(), _tasks()
    )


def _domain_bow_pv(face: FaceAsBuilt) -> float:
    p = AdmissibilityParams()
    grid = np.arange(p.edge_band_mm, 40.0 - p.edge_band_mm + 1e-9, 0.05)
    a, b = np.meshgrid(grid, grid)
    keep = np.ones(a.shape, dtype=bool)
    for hole in bolt_face_region().holes:
        keep &= np.hypot(a - hole.center_u_mm, b - hole.center_v_mm) > hole.radius_mm + 0.5
    bow = face.bow_mm(a[keep], b[keep])
    return float(bow.max() - bow.min())


@pytest.mark.parametrize("seed", [1, 2])
def test_every_record_is_admitted_and_within_its_bound(seed: int) -> None:
    result = _measured(seed)
    assert result.common_failures == ()
    records = by_requirement(result.measurements)
    assert all(m.admissible for m in records.values())
    face, region = bolt_face_as_built(), bolt_face_region()
    for built in face.holes:
        basic = region.hole(built.feature_id)
        assert basic is not None
        diameter = records[f"{built.feature_id}-DIA"].value_mm
        assert abs(diameter - built.diameter_mm) < DIAMETER_BOUND_MM
        offset = math.hypot(
            built.center_u_mm - basic.center_u_mm, built.center_v_mm - basic.center_v_mm
        )
        position = records[f"{built.feature_id}-POS"].value_mm
        assert abs(position - 2.0 * offset) < POSITION_BOUND_MM
    assert abs(records["BORE-DEPTH"].value_mm - 6.004) < DEPTH_BOUND_MM
    error = records["FLAT"].value_mm - _domain_bow_pv(face)
    assert FLATNESS_BOUND_MM[0] < error < FLATNESS_BOUND_MM[1]


def test_fitted_centres_are_reported_in_the_datum_frame() -> None:
    # The DRF is the part frame: fitted centres land on the as-built centres within 3 µm.
    records = by_requirement(_measured(1).measurements)
    for built in bolt_face_as_built().holes:
        details = records[f"{built.feature_id}-DIA"].details
        error = math.hypot(
            details["center_u_mm"] - built.center_u_mm, details["center_v_mm"] - built.center_v_mm
        )
        assert error < 0.003


def test_an_out_of_tolerance_depth_is_measured_and_admitted_like_any_other() -> None:
    # Truth: the bore was drilled 80 µm too deep (6.080); metrology never sees a tolerance.
    record = by_requirement(_measured(3, bore_depth_mm=6.080).measurements)["BORE-DEPTH"]
    assert record.admissible and abs(record.value_mm - 6.080) < DEPTH_BOUND_MM


def test_reconstruction_diagnostics_are_json_safe_numbers() -> None:
    result = _measured(1)
    for mapping in [result.plane, result.drf, *(m.details for m in result.measurements)]:
        assert all(isinstance(v, float) and math.isfinite(v) for v in mapping.values())
    assert result.plane["tilt_rad"] == pytest.approx(
        math.hypot(math.radians(0.2), math.radians(0.12)), rel=0.02
    )
