"""A cylinder's end face end to end: simulated disc scan, plane | axis | feature DRF, records.

Truth: a Ø50 end face (the disc inscribed in the 50 × 50 region square) with six Ø5.5 through
holes on a Ø34 bolt circle, 12–30 µm off basic and 0–15 µm off in diameter, a Ø3 × 2 clocking
hole K at 21 mm and 30° (as nominal, so the as-built part frame is the datum frame), a Ø10.004
× 5.003 blind centre bore and an 8 µm saddle bow. The part is placed 0.4 / -0.3 mm off, yawed
2.5°, tilted 0.2° / -0.12°, scanned over the 54 × 54 mm square at 25 µm with 1 µm Z noise,
0.2 % dropouts and triangulation shadows.

Accuracy reached (seeds 1–2, yaws -4° to 7°): the fitted axis maps the as-placed disc centre
within 0.05 µm, the yaw within 4e-5 rad (the clocking hole's ~1 µm centre error at 21 mm),
every as-placed hole centre within 1 µm; true positions within 5 µm of twice the as-built
offset. The bounds below leave a factor of 2–3.
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache

import numpy as np
import pytest
from metrology_builders import by_requirement

from app.domain.acquisition import AcquisitionPlan, plan_scan
from app.domain.metrology import failures as F
from app.domain.metrology.diagnosis import diagnose
from app.domain.metrology.measure import measure_region, reconstruct_scene
from app.domain.metrology.model import (
    AdmissibilityParams,
    HoleGeometry,
    MeasurementTask,
    RegionGeometry,
    RegionMeasurement,
)
from app.domain.metrology.scan import HeightMap, ReturnCode
from app.sim.profiler import FaceAsBuilt, HoleAsBuilt, Placement, ProfilerModel, simulate_scan

DIAMETER_MM, CENTRE_MM, BOLT_RADIUS_MM = 50.0, 25.0, 17.0
CENTRE_BOUND_MM = 0.001
YAW_BOUND_RAD = 1e-4
MAPPED_POINT_BOUND_MM = 0.002
POSITION_BOUND_MM = 0.010
DIAMETER_BOUND_MM = 0.010
DEPTH_BOUND_MM = 0.005
FLATNESS_BOUND_MM = (-0.002, 0.006)       # as in test_measure_accuracy: noise widens the band
PLACED = Placement(du_mm=0.4, dv_mm=-0.3, yaw_rad=math.radians(2.5), z_offset_mm=0.04,
                   tilt_u_rad=math.radians(0.2), tilt_v_rad=math.radians(-0.12))


def _polar(radius: float, degrees: float) -> tuple[float, float]:
    a = math.radians(degrees)
    return CENTRE_MM + radius * math.cos(a), CENTRE_MM + radius * math.sin(a)


BOLTS = tuple(HoleGeometry(f"H{i + 1}", *_polar(BOLT_RADIUS_MM, 60.0 * i), 5.5, None)
              for i in range(6))
CLOCK = HoleGeometry("K", *_polar(21.0, 30.0), 3.0, 2.0)
BORE = HoleGeometry("BORE", CENTRE_MM, CENTRE_MM, 10.0, 5.0)
REGION = RegionGeometry("end_A", DIAMETER_MM, DIAMETER_MM, (*BOLTS, CLOCK, BORE),
                        shape="circle", clocking_feature="K")
BOLT_OFFSETS = ((0.012, -0.020), (0.030, 0.004), (-0.018, 0.015), (0.0, 0.026),
                (-0.010, -0.010), (0.020, 0.0))
BOLT_DIAMETERS = (5.500, 5.503, 5.506, 5.509, 5.512, 5.515)


def _built(*, clock: bool = True, extra: tuple[HoleAsBuilt, ...] = ()) -> FaceAsBuilt:
    holes = [HoleAsBuilt(h.feature_id, h.center_u_mm + du, h.center_v_mm + dv, d, None)
             for h, (du, dv), d in zip(BOLTS, BOLT_OFFSETS, BOLT_DIAMETERS, strict=True)]
    if clock:
        holes.append(HoleAsBuilt("K", CLOCK.center_u_mm, CLOCK.center_v_mm, 3.0, 2.0))
    holes.append(HoleAsBuilt("BORE", CENTRE_MM + 0.010, CENTRE_MM - 0.008, 10.004, 5.003))
    return FaceAsBuilt("end_A", DIAMETER_MM, DIAMETER_MM, (*holes, *extra),
                       flatness_bow_mm=0.008, shape="circle")


def _tasks() -> tuple[MeasurementTask, ...]:
    out = []
    for h in BOLTS:
        out += [MeasurementTask(f"{h.feature_id}-DIA", "diameter", h.feature_id, ("A",)),
                MeasurementTask(f"{h.feature_id}-POS", "true_position", h.feature_id)]
    out += [MeasurementTask("BORE-DIA", "diameter", "BORE", ("A",)),
            MeasurementTask("BORE-DEPTH", "depth", "BORE", ("A",)),
            MeasurementTask("FLAT", "flatness", None, ("A",))]
    return tuple(out)


def _plan() -> AcquisitionPlan:
    return plan_scan(REGION, -5.2, 0.1)


@cache
def _scan(seed: int = 1, placement: Placement = PLACED, clock: bool = True,
          shrink_mm: float = 0.0, extra: tuple[HoleAsBuilt, ...] = ()) -> HeightMap:
    return simulate_scan(_built(clock=clock, extra=extra), placement, _plan(), ProfilerModel(),
                         np.random.default_rng(seed), patch_shrink_mm=shrink_mm)


@cache
def _measured(seed: int = 1, clock: bool = True, shrink_mm: float = 0.0,
              region: RegionGeometry = REGION) -> RegionMeasurement:
    return measure_region(_scan(seed, clock=clock, shrink_mm=shrink_mm), region, _tasks())


def _as_placed(placement: Placement, a: float, b: float) -> tuple[float, float]:
    """Scan-frame (u, v) of part-frame point (a, b, 0) under the simulator's pose."""
    q = placement.rotation() @ np.array([a - CENTRE_MM, b - CENTRE_MM, 0.0])
    return CENTRE_MM + q[0] + placement.du_mm, CENTRE_MM + q[1] + placement.dv_mm


def _pixel(scan: HeightMap, u: float, v: float) -> tuple[int, int]:
    return (int(round((v - scan.meta.origin_v_mm) / scan.meta.pitch_v_mm)),
            int(round((u - scan.meta.origin_u_mm) / scan.meta.pitch_u_mm)))


def test_the_simulator_renders_a_circular_face_as_the_inscribed_disc() -> None:
    # Exact placement, no noise: host inside the rim at u = 50, table (under the window) 1 µm
    # past it and in the corners of the bounding square, where a square face has host.
    plan = plan_scan(REGION, -5.2, 0.1, patch_margin_mm=1.0)
    ideal = ProfilerModel(z_noise_mm=0.0, missing_rate=0.0)
    disc, square = (
        simulate_scan(replace(_built(), shape=shape), Placement(), plan, ideal,
                      np.random.default_rng(0))
        for shape in ("circle", "rectangle")
    )
    u = disc.u_coords()
    row, _ = _pixel(disc, 0.0, CENTRE_MM)
    last = int(np.flatnonzero(disc.code[row] == ReturnCode.VALID).max())
    assert u[last] <= DIAMETER_MM < u[last + 1]
    assert disc.code[row, last + 1] == ReturnCode.BELOW_RANGE
    corner = _pixel(disc, 1.0, 1.0)
    assert disc.code[corner] == ReturnCode.BELOW_RANGE
    assert square.code[corner] == ReturnCode.VALID and square.height[corner] == 0.0


@pytest.mark.parametrize(
    ("seed", "placement"),
    [(1, PLACED),
     (2, replace(PLACED, du_mm=-0.6, dv_mm=0.5, yaw_rad=math.radians(-4.0)))],
    ids=["typical", "offset-and-negative-yaw"],
)
def test_the_axis_and_clocking_datums_recover_the_placement(
    seed: int, placement: Placement
) -> None:
    scene = reconstruct_scene(_scan(seed, placement), REGION, AdmissibilityParams())
    frame = scene.drf
    assert frame.valid and frame.clocked and frame.failures == ()
    assert frame.yaw_rad == pytest.approx(placement.yaw_rad, abs=YAW_BOUND_RAD)
    centre = frame.to_drf(*(np.asarray(x) for x in _as_placed(placement, 25.0, 25.0)))
    assert math.hypot(float(centre[0]) - 25.0, float(centre[1]) - 25.0) < CENTRE_BOUND_MM
    # The frame's origin is the bounding-square corner: the as-placed corner maps to (0, 0).
    origin = frame.summary()
    corner = _as_placed(placement, 0.0, 0.0)
    assert math.hypot(origin["origin_u_mm"] - corner[0],
                      origin["origin_v_mm"] - corner[1]) < MAPPED_POINT_BOUND_MM
    for hole in _built().holes:
        su, sv = _as_placed(placement, hole.center_u_mm, hole.center_v_mm)
        du, dv = frame.to_drf(np.asarray(su), np.asarray(sv))
        error = math.hypot(float(du) - hole.center_u_mm, float(dv) - hole.center_v_mm)
        assert error < MAPPED_POINT_BOUND_MM, hole.feature_id
    assert frame.diagnostics["axis_arc_coverage"] == 1.0
    assert frame.diagnostics["clock_candidates"] == 1.0


def _bow_over_domain(face: FaceAsBuilt) -> float:
    """Peak-to-valley of the bow over the disc less the edge band and the holes (+ margin)."""
    p = AdmissibilityParams()
    grid = np.arange(0.0, DIAMETER_MM, 0.05)
    a, b = np.meshgrid(grid, grid)
    keep = np.hypot(a - CENTRE_MM, b - CENTRE_MM) <= CENTRE_MM - p.edge_band_mm
    for h in REGION.holes:
        keep &= np.hypot(a - h.center_u_mm, b - h.center_v_mm) > h.radius_mm + p.feature_margin_mm
    bow = face.bow_mm(a[keep], b[keep])
    return float(bow.max() - bow.min())


@pytest.mark.parametrize("seed", [1, 2])
def test_bolt_circle_positions_diameters_depth_and_flatness_are_admitted_and_accurate(
    seed: int,
) -> None:
    result = _measured(seed)
    assert result.common_failures == ()
    records = by_requirement(result.measurements)
    assert all(m.admissible for m in records.values()), [
        (m.requirement_id, m.failures) for m in records.values() if not m.admissible]
    built = {h.feature_id: h for h in _built().holes}
    for basic in BOLTS:
        hole = built[basic.feature_id]
        offset = math.hypot(hole.center_u_mm - basic.center_u_mm,
                            hole.center_v_mm - basic.center_v_mm)
        position = records[f"{basic.feature_id}-POS"].value_mm
        assert abs(position - 2.0 * offset) < POSITION_BOUND_MM, basic.feature_id
        diameter = records[f"{basic.feature_id}-DIA"].value_mm
        assert abs(diameter - hole.diameter_mm) < DIAMETER_BOUND_MM, basic.feature_id
    assert abs(records["BORE-DIA"].value_mm - 10.004) < DIAMETER_BOUND_MM
    assert abs(records["BORE-DEPTH"].value_mm - 5.003) < DEPTH_BOUND_MM
    error = records["FLAT"].value_mm - _bow_over_domain(_built())
    assert FLATNESS_BOUND_MM[0] < error < FLATNESS_BOUND_MM[1]


def _split(result: RegionMeasurement) -> tuple[dict, dict]:
    records = by_requirement(result.measurements)
    located = {k: m for k, m in records.items() if k.endswith("-POS")}
    sized = {k: m for k, m in records.items() if k.endswith("-DIA") or k == "BORE-DEPTH"}
    return located, sized


def test_a_missing_clocking_hole_invalidates_the_frame_but_not_the_sizes() -> None:
    # Truth: K was never drilled. The axis is still found (the sizes are located by it with the
    # commanded clocking: 0.74 mm off at the bolt circle, inside the association radius).
    result = _measured(clock=False)
    assert F.DRF_INVALID in result.common_failures
    assert result.drf["valid"] == 0.0 and result.drf["clock_candidates"] == 0.0
    located, sized = _split(result)
    assert all(F.DRF_INVALID in m.failures and not m.admissible for m in located.values())
    assert all(m.admissible for m in sized.values()), sized
    assert diagnose(result, 1).kind == "CHANGE_ACCESS"


def test_a_truncated_boundary_is_boundary_contact_and_asks_for_a_wider_patch() -> None:
    # The patch stops 3 mm short at its far u and v ends: the rim (to u = 50.4) leaves the map.
    result = _measured(shrink_mm=3.0)
    assert {F.DRF_INVALID, F.BOUNDARY_CONTACT} <= set(result.common_failures)
    assert result.drf["axis_arc_coverage"] < AdmissibilityParams().min_datum_arc_coverage
    located, sized = _split(result)
    assert all(not m.admissible and F.DRF_INVALID in m.failures for m in located.values())
    assert all(m.admissible for m in sized.values()), sized
    diagnosis = diagnose(result, 1)
    assert diagnosis.kind == "REACQUIRE" and diagnosis.fix is not None
    assert diagnosis.fix.kind == "widen_patch"


def test_two_openings_in_the_clocking_window_are_not_guessed_between() -> None:
    # A second Ø3 hole 9° from K at K's radius (0.3 mm of host between them), seen 6.5° from
    # K's nominal direction under the commanded clocking: either could be C.
    decoy = HoleAsBuilt("X", *_polar(21.0, 21.0), 3.0, 2.0)
    scene = reconstruct_scene(_scan(extra=(decoy,)), REGION, AdmissibilityParams())
    assert not scene.drf.valid and scene.drf.failures == (F.DRF_INVALID,)
    assert scene.drf.diagnostics["clock_candidates"] == 2.0


def test_without_a_clocking_datum_the_frame_keeps_the_commanded_rotation_and_refuses_c() -> None:
    result = _measured(region=replace(REGION, clocking_feature=None))
    assert result.common_failures == () and result.drf["valid"] == 1.0
    assert result.drf["clocked"] == 0.0 and result.drf["yaw_rad"] == 0.0
    located, sized = _split(result)
    assert all(m.failures == (F.DRF_INVALID,) for m in located.values())
    assert all(m.admissible for m in sized.values())
    assert by_requirement(result.measurements)["FLAT"].admissible
