"""Stable failure codes of the admissibility predicates ``A_r`` (paper eq. 21).

Each code names an observable physical or numerical failure that can be reproduced from the
stored scan. Codes are part of the evidence record: never rename one.

Scan-level (reported in ``RegionMeasurement.common_failures`` and in every dependent record):

- ``Z_CLIPPED_BELOW`` / ``Z_CLIPPED_ABOVE``: more than ``max_clipped_fraction`` of the nominal
  host footprint returned BELOW_RANGE / ABOVE_RANGE: the host lies outside the Z window.
  Per feature, ``Z_CLIPPED_BELOW`` also marks a depth whose blind-hole floor core returned
  BELOW_RANGE (floor under the window).
- ``LOW_DENSITY``: valid returns over the nominal host footprint below ``min_valid_density``.
- ``TILT_RESIDUAL``: the host plane could not be validated: too few inliers, too small a spread,
  residual rms above ``max_plane_rms_mm`` or a tilt above ``max_tilt_rad``.
- ``DRF_INVALID``: a datum of eq. 16 could not be constructed or validated (edge not found,
  too few or too clustered edge points, line residual, B/C not perpendicular).
- ``BOUNDARY_CONTACT``: the data needed lies at or beyond the map edge: a datum edge outside the
  patch, a feature footprint truncated by the map edge, or the flatness domain cut by it.

Feature-level:

- ``NO_CANDIDATE``: no candidate of the required type within N_r of the basic location
  (eq. 17), or the feature is not declared on this region.
- ``AMBIGUOUS_ASSOCIATION``: more than one candidate of the required type inside N_r.
- ``FIT_RESIDUAL``: circle inlier rms above ``max_circle_rms_mm`` or inlier fraction below
  ``min_circle_inlier_fraction`` (eq. 18); for depth, a floor population spread (MAD) above
  ``max_floor_mad_mm``.
- ``ARC_COVERAGE``: radial inliers cover less than ``min_arc_coverage`` of the circle, or fewer
  than ``min_feature_samples`` contour points were observed.
- ``CONTOUR_OPEN``: the inlier opening contour has an angular gap above ``max_contour_gap_deg``
  (the host does not close around the opening there).
- ``NO_FLOOR``: depth asked of a through hole, or of a blind hole with fewer than
  ``min_floor_samples`` valid floor samples (occluded or missing) and no clipping to blame.
- ``LOW_INTERIOR_COVERAGE``: flatness domain (face minus edge band, features and margin) has
  fewer valid host samples than ``min_interior_coverage`` of its area; for recessed-defect
  depth, the same domain (the host region less edge band and designed features).
- ``HOST_SUPPORT``: a depth-type record (hole depth, seat/inner depth, groove depth) whose ring
  of host surface around the feature (``host_ring_mm`` wide, beyond the wall band) holds valid
  host samples over less than ``min_host_ring_fraction`` of its area: the host level next to
  the feature is not observed, so the two height populations of eq. 19 are not both stable.
- ``COUNTERBORE_LEVELS``: a counterbore lacks its two ordered contours (no seat population
  between the host and the inner bore, or no inner region enclosed by the seat), or the
  requested level (the seat for seat depth, the blind inner floor for inner depth) has fewer
  than ``min_floor_samples`` valid samples.
- ``NESTED_FIT``: coaxiality asked of a counterbore whose outer and inner circle fits are not
  both valid (their own fit, coverage and closedness gates, reported beside it) or whose inner
  circle is not nested inside the outer one.
- ``GROOVE_TRUNCATED``: the groove footprint is not one connected, non-truncated component: it
  touches the scan edge, or several opening pieces lie inside the groove's neighbourhood (the
  basic footprint grown by ``association_radius_mm``), or the piece there is not elongated.
- ``FLOOR_FIT``: a groove floor without a valid fit: fewer than ``min_floor_samples`` valid
  floor-core samples, or their spread about the fitted floor plane (MAD) above
  ``max_floor_mad_mm``. Every groove characteristic depends on it.
- ``FLOOR_EXTENT``: groove-floor parallelism with floor samples spanning less than
  ``min_floor_extent_fraction`` of the floor core along the major or minor axis.
- ``STEP_SUPPORT``: a step-height support region (host side or lower tread) with valid returns
  over less than ``min_step_coverage`` of its area. A tread under the Z window is
  ``Z_CLIPPED_BELOW`` instead; an unstable tread population (MAD) is ``FIT_RESIDUAL``.
- ``CALIBRATION``: the scan was acquired under a calibration id the cell does not accept
  (empty, ``uncalibrated``, or not in ``accepted_calibrations`` when that list is given): its
  coordinates cannot be trusted, whatever they show.
"""

from __future__ import annotations

Z_CLIPPED_BELOW = "Z_CLIPPED_BELOW"
Z_CLIPPED_ABOVE = "Z_CLIPPED_ABOVE"
LOW_DENSITY = "LOW_DENSITY"
BOUNDARY_CONTACT = "BOUNDARY_CONTACT"
TILT_RESIDUAL = "TILT_RESIDUAL"
DRF_INVALID = "DRF_INVALID"
NO_CANDIDATE = "NO_CANDIDATE"
AMBIGUOUS_ASSOCIATION = "AMBIGUOUS_ASSOCIATION"
FIT_RESIDUAL = "FIT_RESIDUAL"
ARC_COVERAGE = "ARC_COVERAGE"
CONTOUR_OPEN = "CONTOUR_OPEN"
NO_FLOOR = "NO_FLOOR"
LOW_INTERIOR_COVERAGE = "LOW_INTERIOR_COVERAGE"
HOST_SUPPORT = "HOST_SUPPORT"
COUNTERBORE_LEVELS = "COUNTERBORE_LEVELS"
NESTED_FIT = "NESTED_FIT"
GROOVE_TRUNCATED = "GROOVE_TRUNCATED"
FLOOR_FIT = "FLOOR_FIT"
FLOOR_EXTENT = "FLOOR_EXTENT"
STEP_SUPPORT = "STEP_SUPPORT"
CALIBRATION = "CALIBRATION"

ALL_FAILURES: tuple[str, ...] = (
    Z_CLIPPED_BELOW,
    Z_CLIPPED_ABOVE,
    LOW_DENSITY,
    BOUNDARY_CONTACT,
    TILT_RESIDUAL,
    DRF_INVALID,
    NO_CANDIDATE,
    AMBIGUOUS_ASSOCIATION,
    FIT_RESIDUAL,
    ARC_COVERAGE,
    CONTOUR_OPEN,
    NO_FLOOR,
    LOW_INTERIOR_COVERAGE,
    HOST_SUPPORT,
    COUNTERBORE_LEVELS,
    NESTED_FIT,
    GROOVE_TRUNCATED,
    FLOOR_FIT,
    FLOOR_EXTENT,
    STEP_SUPPORT,
    CALIBRATION,
)


def ordered(codes: set[str] | list[str] | tuple[str, ...]) -> tuple[str, ...]:
    """Deduplicate failure codes into their canonical (declaration) order."""
    present = set(codes)
    unknown = present.difference(ALL_FAILURES)
    if unknown:
        raise ValueError(f"unknown failure codes {sorted(unknown)}")
    return tuple(code for code in ALL_FAILURES if code in present)
