"""Builders of regions, as-built faces, plans and simulated scans for the metrology tests.

Ground truth is always an explicit as-built object; noise comes from a seeded generator.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from app.domain.acquisition import AcquisitionPlan, plan_scan
from app.domain.metrology.model import HoleGeometry, MeasurementTask, RegionGeometry
from app.domain.metrology.scan import HeightMap, ReturnCode
from app.sim.profiler import (
    FaceAsBuilt,
    HoleAsBuilt,
    Placement,
    ProfilerModel,
    simulate_scan,
)

BOLT_CIRCLE_RADIUS_MM = 12.0
DIAMETER_ENVELOPE_MM = (-0.1, 0.1)
DEPTH_ENVELOPE_MM = (-6.1, 0.1)

# A placement within the cell's capture range: ~0.3 mm offsets, 0.3° yaw, 0.2° tilt.
TYPICAL_PLACEMENT = Placement(
    du_mm=0.3,
    dv_mm=-0.25,
    yaw_rad=math.radians(0.3),
    z_offset_mm=0.04,
    tilt_u_rad=math.radians(0.2),
    tilt_v_rad=math.radians(-0.12),
)


def bolt_face_region() -> RegionGeometry:
    """40 × 40 mm face: four Ø6 through holes on a Ø24 bolt circle, a Ø8 × 6 blind bore."""
    offset = BOLT_CIRCLE_RADIUS_MM / math.sqrt(2.0)
    corners = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
    holes = [
        HoleGeometry(f"H{i + 1}", 20.0 + sx * offset, 20.0 + sy * offset, 6.0, None)
        for i, (sx, sy) in enumerate(corners)
    ]
    holes.append(HoleGeometry("BORE", 20.0, 20.0, 8.0, 6.0))
    return RegionGeometry("face_A", 40.0, 40.0, tuple(holes))


BOLT_AS_BUILT_DIAMETERS = (6.012, 5.991, 6.004, 5.996)
BOLT_AS_BUILT_OFFSETS = ((0.012, -0.020), (0.030, 0.004), (-0.018, 0.015), (0.0, 0.026))


def bolt_face_as_built(
    *, bore_depth_mm: float = 6.004, bow_mm: float = 0.008, bore_diameter_mm: float = 8.004
) -> FaceAsBuilt:
    """As-built version of :func:`bolt_face_region` with stated deviations from nominal."""
    region = bolt_face_region()
    holes = [
        HoleAsBuilt(h.feature_id, h.center_u_mm + du, h.center_v_mm + dv, d, None)
        for h, d, (du, dv) in zip(
            region.holes[:4], BOLT_AS_BUILT_DIAMETERS, BOLT_AS_BUILT_OFFSETS, strict=True
        )
    ]
    holes.append(HoleAsBuilt("BORE", 20.021, 19.988, bore_diameter_mm, bore_depth_mm))
    return FaceAsBuilt("face_A", 40.0, 40.0, tuple(holes), flatness_bow_mm=bow_mm)


def small_face_region() -> RegionGeometry:
    """20 × 20 mm face with a Ø6 × 3 blind hole and a Ø3 through hole (fast failure tests)."""
    return RegionGeometry(
        "face_S",
        20.0,
        20.0,
        (
            HoleGeometry("P1", 7.0, 8.0, 6.0, 3.0),
            HoleGeometry("P2", 15.0, 15.0, 3.0, None),
        ),
    )


def small_face_as_built() -> FaceAsBuilt:
    """As-built small face: Ø6.010 × 3.002 blind hole, Ø2.995 through hole."""
    return FaceAsBuilt(
        "face_S",
        20.0,
        20.0,
        (
            HoleAsBuilt("P1", 7.015, 7.990, 6.010, 3.002),
            HoleAsBuilt("P2", 15.0, 15.02, 2.995, None),
        ),
    )


def all_tasks(region: RegionGeometry) -> tuple[MeasurementTask, ...]:
    """Diameter, position and depth of every hole, and the face flatness (datum A only)."""
    tasks = []
    for hole in region.holes:
        fid = hole.feature_id
        tasks.append(MeasurementTask(f"{fid}-DIA", "diameter", fid, ("A",)))
        tasks.append(MeasurementTask(f"{fid}-POS", "true_position", fid))
        tasks.append(MeasurementTask(f"{fid}-DEPTH", "depth", fid, ("A",)))
    tasks.append(MeasurementTask("FLAT", "flatness", None, ("A",)))
    return tuple(tasks)


def plan_for(
    region: RegionGeometry, envelope: tuple[float, float] = DEPTH_ENVELOPE_MM
) -> AcquisitionPlan:
    """Default plan of the region for a Z envelope (region-frame w, mm)."""
    return plan_scan(region, *envelope)


def scan_of(
    face: FaceAsBuilt,
    plan: AcquisitionPlan,
    *,
    seed: int = 7,
    placement: Placement = TYPICAL_PLACEMENT,
    model: ProfilerModel | None = None,
    patch_shrink_mm: float = 0.0,
) -> HeightMap:
    """Simulated scan of ``face`` with seeded noise."""
    return simulate_scan(
        face,
        placement,
        plan,
        model or ProfilerModel(),
        np.random.default_rng(seed),
        patch_shrink_mm=patch_shrink_mm,
    )


def with_dropouts(scan: HeightMap, mask: np.ndarray) -> HeightMap:
    """Copy of ``scan`` with NO_RETURN wherever the ``(Nv, Nu)`` bool ``mask`` is set."""
    height, code = scan.height.copy(), scan.code.copy()
    height[mask] = np.nan
    code[mask] = ReturnCode.NO_RETURN
    return replace(scan, height=height, code=code)


def with_raised(scan: HeightMap, mask: np.ndarray, by_mm: float) -> HeightMap:
    """Copy of ``scan`` with valid samples under ``mask`` raised by ``by_mm`` (debris)."""
    height = scan.height.copy()
    height[mask] += by_mm
    return replace(scan, height=height)


def polar_grid(scan: HeightMap, center: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """Radius and angle ``(Nv, Nu)`` of every sample about a scan-frame centre (mm, rad)."""
    du = scan.u_coords()[None, :] - center[0]
    dv = scan.v_coords()[:, None] - center[1]
    return np.hypot(du, dv), np.arctan2(dv, du)


def scan_frame_center(
    hole: HoleAsBuilt, placement: Placement, face: FaceAsBuilt
) -> tuple[float, float]:
    """Where the as-built centre of ``hole`` lies in the scan frame (ignoring tilt)."""
    c, s = math.cos(placement.yaw_rad), math.sin(placement.yaw_rad)
    a, b = hole.center_u_mm - 0.5 * face.size_u_mm, hole.center_v_mm - 0.5 * face.size_v_mm
    return (
        0.5 * face.size_u_mm + c * a - s * b + placement.du_mm,
        0.5 * face.size_v_mm + s * a + c * b + placement.dv_mm,
    )


def by_requirement(measurements: tuple) -> dict:
    """Measurements keyed by requirement id."""
    return {m.requirement_id: m for m in measurements}
