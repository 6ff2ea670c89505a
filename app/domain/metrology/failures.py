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
  fewer valid host samples than ``min_interior_coverage`` of its area.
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
)


def ordered(codes: set[str] | list[str] | tuple[str, ...]) -> tuple[str, ...]:
    """Deduplicate failure codes into their canonical (declaration) order."""
    present = set(codes)
    unknown = present.difference(ALL_FAILURES)
    if unknown:
        raise ValueError(f"unknown failure codes {sorted(unknown)}")
    return tuple(code for code in ALL_FAILURES if code in present)
