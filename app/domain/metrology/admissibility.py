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
from app.domain.metrology.scan import MISSING_RETURN_CODES, ReturnCode
from app.domain.metrology.support import host_footprint
from app.domain.metrology.window import Grid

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


def _host_may_be_below(
    scan: Grid, region: RegionGeometry, plane: PlaneCoefficients | None, band_mm: float
) -> bool:
    """Whether any of the host can lie under the window: unseen, or its plane dips that low.

    BELOW_RANGE inside the nominal footprint is also what the table looks like when the part is
    misplaced; only a host plane reaching the window's lower edge makes it host clipping.
    """
    if plane is None:
        return True
    if region.circular:
        # A plane's lowest point on a disc lies on its rim, down the gradient.
        cu, cv = region.center_mm
        slope = float(np.hypot(plane.a, plane.b))
        lowest = float(plane.evaluate(np.asarray(cu), np.asarray(cv))) - region.radius_mm * slope
    else:
        corners_u = np.array([0.0, region.host_size_u_mm, region.host_size_u_mm, 0.0])
        corners_v = np.array([0.0, 0.0, region.host_size_v_mm, region.host_size_v_mm])
        lowest = float(plane.evaluate(corners_u, corners_v).min())
    return lowest - band_mm <= scan.meta.z_low_mm


def scan_gates(
    scan: Grid,
    region: RegionGeometry,
    plane: PlaneCoefficients | None,
    params: AdmissibilityParams,
    footprint: np.ndarray | None = None,
) -> ScanGates:
    """Density and Z-clipping gates over the host footprint, and the observed host level.

    Density counts missing returns only (NO_RETURN and the profiler's other missing-height
    codes, ``MISSING_RETURN_CODES``); out-of-range codes are clipping evidence.
    ``footprint`` is :func:`~app.domain.metrology.support.host_footprint` when already known.
    """
    if footprint is None:
        footprint = host_footprint(scan, region, params.placement_margin_mm)
    codes = scan.code[footprint]
    n = int(codes.size)
    if n == 0:
        return ScanGates(0, 0.0, 0.0, 0.0, None, (F.LOW_DENSITY,))
    counts = np.bincount(codes, minlength=len(ReturnCode)) / n
    below = float(counts[ReturnCode.BELOW_RANGE])
    above = float(counts[ReturnCode.ABOVE_RANGE])
    returned = 1.0 - float(sum(counts[int(c)] for c in MISSING_RETURN_CODES))
    # The observed level is a diagnostic for the Z fix: every other row and column suffice.
    heights = scan.height[::2, ::2][footprint[::2, ::2]]
    heights = heights[np.isfinite(heights)]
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
    if not calibration_accepted(scan.meta.calibration_id, params):
        failures.add(F.CALIBRATION)
    return ScanGates(n, returned, below, above, level, F.ordered(failures))


def calibration_accepted(calibration_id: str, params: AdmissibilityParams) -> bool:
    """The common calibration gate: a named calibration, one of the accepted ones if listed."""
    if calibration_id.strip() in ("", "uncalibrated"):
        return False
    return not params.accepted_calibrations or calibration_id in params.accepted_calibrations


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


def host_ring_failures(fraction: float, params: AdmissibilityParams) -> set[str]:
    """``HOST_SUPPORT`` unless the host ring around a recessed feature is observed (eq. 19)."""
    return {F.HOST_SUPPORT} if fraction < params.min_host_ring_fraction else set()


def nested_failures(
    outer: OpeningFit | None,
    inner: OpeningFit | None,
    ordered: bool,
    nested: bool,
    params: AdmissibilityParams,
) -> set[str]:
    """Coaxiality needs two valid, nested circle fits: their own gates plus ``NESTED_FIT``."""
    failures = opening_failures(outer, params) | opening_failures(inner, params)
    if not ordered:
        failures.add(F.COUNTERBORE_LEVELS)
    if failures or not nested:
        failures.add(F.NESTED_FIT)
    return failures


def groove_failures(
    floor: frozenset[str], extent_fraction: float, parallelism: bool, params: AdmissibilityParams
) -> set[str]:
    """Floor-fit gate of every groove record; parallelism also needs the floor's extent."""
    failures = set(floor)
    if parallelism and not failures and extent_fraction < params.min_floor_extent_fraction:
        failures.add(F.FLOOR_EXTENT)
    return failures


def flatness_failures(coverage: float, truncated: bool, params: AdmissibilityParams) -> set[str]:
    """Interior-coverage check of the flatness domain; truncation by the map edge is contact."""
    failures = set()
    if coverage < params.min_interior_coverage:
        failures.add(F.LOW_INTERIOR_COVERAGE)
    if truncated:
        failures.add(F.BOUNDARY_CONTACT)
    return failures
