"""Admissibility predicates ``A_r`` (paper eq. 21): scan-level gates and per-operator checks.

Every check is a deterministic function of the stored scan and the fitted geometry, and returns
the failure codes of :mod:`app.domain.metrology.failures` it finds; ``b_r = 1`` iff none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.fit import PlaneCoefficients
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry
from app.domain.metrology.operators import DepthResult, OpeningFit
from app.domain.metrology.reconstruction import HostPlane
from app.domain.metrology.scan import HeightMap, ReturnCode

_MIN_LEVEL_SAMPLES = 100


@dataclass(frozen=True)
class ScanGates:
    """Return-code statistics over the nominal host footprint and the failures they imply."""

    n_footprint: int
    return_fraction: float
    below_fraction: float
    above_fraction: float
    host_level_mm: float | None
    failures: tuple[str, ...]


def host_footprint(scan: HeightMap, region: RegionGeometry, margin_mm: float) -> np.ndarray:
    """``(Nv, Nu)`` bool: where the host surface is expected whatever the placement error.

    The nominal face shrunk by ``margin_mm`` minus every nominal hole disc grown by it, in the
    commanded scan frame (no fitted geometry is needed, so it also works when fits fail).
    """
    u, v = scan.u_coords(), scan.v_coords()
    in_u = (u >= margin_mm) & (u <= region.size_u_mm - margin_mm)
    in_v = (v >= margin_mm) & (v <= region.size_v_mm - margin_mm)
    mask = in_v[:, None] & in_u[None, :]
    for hole in region.holes:
        reach = hole.radius_mm + margin_mm
        cols = np.flatnonzero(np.abs(u - hole.center_u_mm) <= reach)
        rows = np.flatnonzero(np.abs(v - hole.center_v_mm) <= reach)
        if len(cols) == 0 or len(rows) == 0:
            continue
        du = u[cols][None, :] - hole.center_u_mm
        dv = v[rows][:, None] - hole.center_v_mm
        window = mask[rows[0] : rows[-1] + 1, cols[0] : cols[-1] + 1]
        window &= np.hypot(du, dv) > reach
    return mask


def _host_may_be_below(
    scan: HeightMap, region: RegionGeometry, plane: PlaneCoefficients | None, band_mm: float
) -> bool:
    """Whether any of the host can lie under the window: unseen, or its plane dips that low.

    BELOW_RANGE inside the nominal footprint is also what the table looks like when the part is
    misplaced; only a host plane reaching the window's lower edge makes it host clipping.
    """
    if plane is None:
        return True
    corners_u = np.array([0.0, region.size_u_mm, region.size_u_mm, 0.0])
    corners_v = np.array([0.0, 0.0, region.size_v_mm, region.size_v_mm])
    lowest = float(plane.evaluate(corners_u, corners_v).min())
    return lowest - band_mm <= scan.meta.z_low_mm


def scan_gates(
    scan: HeightMap,
    region: RegionGeometry,
    plane: PlaneCoefficients | None,
    params: AdmissibilityParams,
) -> ScanGates:
    """Density and Z-clipping gates over the host footprint, and the observed host level.

    Density counts missing returns only (NO_RETURN); out-of-range codes are clipping evidence.
    """
    footprint = host_footprint(scan, region, params.placement_margin_mm)
    codes = scan.code[footprint]
    n = int(codes.size)
    if n == 0:
        return ScanGates(0, 0.0, 0.0, 0.0, None, (F.LOW_DENSITY,))
    valid = codes == ReturnCode.VALID
    below = float(np.mean(codes == ReturnCode.BELOW_RANGE))
    above = float(np.mean(codes == ReturnCode.ABOVE_RANGE))
    returned = 1.0 - float(np.mean(codes == ReturnCode.NO_RETURN))
    heights = scan.height[footprint][valid]
    level = float(np.median(heights)) if len(heights) >= _MIN_LEVEL_SAMPLES else None
    failures = set()
    if below > params.max_clipped_fraction and _host_may_be_below(
        scan, region, plane, params.host_band_mm
    ):
        failures.add(F.Z_CLIPPED_BELOW)
    if above > params.max_clipped_fraction:
        failures.add(F.Z_CLIPPED_ABOVE)
    if returned < params.min_valid_density:
        failures.add(F.LOW_DENSITY)
    return ScanGates(n, returned, below, above, level, F.ordered(failures))


def plane_support_ok(plane: HostPlane, params: AdmissibilityParams) -> bool:
    """Enough well-spread inliers to trust the tilt removal."""
    return (
        plane.coefficients is not None
        and plane.n_inliers >= params.min_plane_support
        and min(plane.spread_u_fraction, plane.spread_v_fraction)
        >= params.min_plane_spread_fraction
    )


def plane_failures(plane: HostPlane, params: AdmissibilityParams) -> tuple[str, ...]:
    """``TILT_RESIDUAL`` unless the host plane has support, a small rms and a plausible tilt."""
    if not plane_support_ok(plane, params) or plane.coefficients is None:
        return (F.TILT_RESIDUAL,)
    if plane.rms_mm > params.max_plane_rms_mm or plane.coefficients.tilt_rad > params.max_tilt_rad:
        return (F.TILT_RESIDUAL,)
    return ()


def opening_failures(fit: OpeningFit | None, params: AdmissibilityParams) -> set[str]:
    """Fit-residual, arc-coverage and closedness checks of an opening contour (eq. 18)."""
    if fit is None or fit.n_points < params.min_feature_samples:
        return {F.ARC_COVERAGE}
    failures = set()
    if (
        fit.circle.rms_mm > params.max_circle_rms_mm
        or fit.circle.inlier_fraction < params.min_circle_inlier_fraction
    ):
        failures.add(F.FIT_RESIDUAL)
    if fit.arc_coverage < params.min_arc_coverage:
        failures.add(F.ARC_COVERAGE)
    if fit.max_gap_deg > params.max_contour_gap_deg:
        failures.add(F.CONTOUR_OPEN)
    return failures


def depth_failures(
    result: DepthResult | None, below_fraction: float, params: AdmissibilityParams
) -> set[str]:
    """Floor checks of eq. 19: floor not clipped, enough floor samples, a stable population."""
    if below_fraction > params.max_floor_clipped_fraction:
        return {F.Z_CLIPPED_BELOW}
    if result is None or result.n_samples < params.min_floor_samples:
        return {F.NO_FLOOR}
    if result.mad_mm > params.max_floor_mad_mm:
        return {F.FIT_RESIDUAL}
    return set()


def flatness_failures(coverage: float, truncated: bool, params: AdmissibilityParams) -> set[str]:
    """Interior-coverage check of the flatness domain; truncation by the map edge is contact."""
    failures = set()
    if coverage < params.min_interior_coverage:
        failures.add(F.LOW_INTERIOR_COVERAGE)
    if truncated:
        failures.add(F.BOUNDARY_CONTACT)
    return failures
