"""Region geometry, measurement tasks, admissibility parameters and measurement records.

All lengths are mm in the region frame: the inspected face is the rectangle
``[0, size_u] x [0, size_v]`` with its nominal corner at the origin, u along datum edge B,
v along datum edge C, w along the outward normal (w = 0 on the nominal host surface).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

Characteristic = Literal["diameter", "depth", "true_position", "flatness"]
CHARACTERISTICS: tuple[Characteristic, ...] = ("diameter", "depth", "true_position", "flatness")


@dataclass(frozen=True)
class HoleGeometry:
    """Basic (nominal) geometry of a circular opening; ``depth_mm=None`` is a through hole."""

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    diameter_mm: float
    depth_mm: float | None

    @property
    def radius_mm(self) -> float:
        """Nominal radius, mm."""
        return 0.5 * self.diameter_mm


@dataclass(frozen=True)
class RegionGeometry:
    """Nominal geometry of one inspected face (a planar host with circular openings)."""

    region_id: str
    size_u_mm: float
    size_v_mm: float
    holes: tuple[HoleGeometry, ...]

    def hole(self, feature_id: str) -> HoleGeometry | None:
        """The hole with this identifier, or None when the region has no such feature."""
        for hole in self.holes:
            if hole.feature_id == feature_id:
                return hole
        return None


@dataclass(frozen=True)
class MeasurementTask:
    """One requirement to evaluate on the region (``feature_id`` None for face-level ones).

    ``datums`` is the ordered datum reference of the requirement by specification label; the
    roles are positional: primary = host plane, secondary = v_min edge, tertiary = u_min edge.
    """

    requirement_id: str
    characteristic: Characteristic
    feature_id: str | None
    datums: tuple[str, ...] = ("A", "B", "C")


@dataclass(frozen=True)
class AdmissibilityParams:
    """Thresholds of the admissibility predicates ``A_r`` (eq. 21); lengths in mm.

    Scan-level: ``min_valid_density`` (fraction of the nominal host footprint that returned,
    i.e. was not NO_RETURN; the footprint is the face shrunk by ``placement_margin_mm`` minus the
    hole discs grown by it); ``max_clipped_fraction`` (largest fraction of that footprint
    allowed out of the Z window).
    Host plane: RANSAC inlier band ``plane_inlier_mm``; ``max_plane_rms_mm``;
    ``min_plane_support`` (inlier pixels); ``min_plane_spread_fraction`` (inlier extent over the
    face size, both axes); ``max_tilt_rad``; ``host_band_mm`` (|residual| separating the host
    population from recessed/raised samples).
    Datums: edges searched within ``datum_search_mm`` of their nominal line, ``datum_inset_mm``
    away from the corners; ``min_datum_points``, ``min_datum_spread_fraction``,
    ``max_datum_line_rms_mm``, ``max_datum_perpendicularity_rad``.
    Openings: ``min_opening_area_mm2`` (noise filter for components); ``association_radius_mm``
    (N_r, eq. 17); circle loss knee ``circle_loss_scale_mm`` and radial inlier band
    ``circle_inlier_mm`` (eq. 18); ``max_circle_rms_mm`` and ``min_circle_inlier_fraction``;
    ``min_arc_coverage``; ``max_contour_gap_deg``; ``boundary_margin_mm`` (to the map edge);
    ``min_feature_samples`` (contour points).
    Depth: ``wall_band_mm`` excluded inside the wall; ``min_floor_samples``;
    ``max_floor_mad_mm``; ``max_floor_clipped_fraction`` of BELOW_RANGE codes in the floor core.
    Flatness: ``edge_band_mm`` and ``feature_margin_mm`` exclusions; ``min_interior_coverage``;
    ``flatness_quantile`` (lower tail of the robust peak-to-valley band).
    """

    min_valid_density: float = 0.90
    max_clipped_fraction: float = 0.002
    placement_margin_mm: float = 1.0
    plane_inlier_mm: float = 0.03
    max_plane_rms_mm: float = 0.05
    min_plane_support: int = 10_000
    min_plane_spread_fraction: float = 0.5
    max_tilt_rad: float = 0.035
    host_band_mm: float = 0.1
    datum_search_mm: float = 1.5
    datum_inset_mm: float = 2.0
    min_datum_points: int = 100
    min_datum_spread_fraction: float = 0.5
    max_datum_line_rms_mm: float = 0.010
    max_datum_perpendicularity_rad: float = 0.005
    min_opening_area_mm2: float = 0.05
    association_radius_mm: float = 1.0
    circle_loss_scale_mm: float = 0.02
    circle_inlier_mm: float = 0.05
    max_circle_rms_mm: float = 0.010
    min_circle_inlier_fraction: float = 0.8
    min_arc_coverage: float = 0.85
    max_contour_gap_deg: float = 20.0
    boundary_margin_mm: float = 0.2
    min_feature_samples: int = 100
    wall_band_mm: float = 0.3
    min_floor_samples: int = 200
    max_floor_mad_mm: float = 0.010
    max_floor_clipped_fraction: float = 0.05
    edge_band_mm: float = 1.0
    feature_margin_mm: float = 0.5
    min_interior_coverage: float = 0.90
    flatness_quantile: float = 0.005


@dataclass(frozen=True)
class Measurement:
    """Evidence record of one requirement: value, admissibility ``b_r`` (eq. 21) and failures."""

    requirement_id: str
    characteristic: Characteristic
    feature_id: str | None
    value_mm: float | None
    admissible: bool
    failures: tuple[str, ...]
    details: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.admissible == bool(self.failures):
            raise ValueError("a measurement is admissible iff it has no failures")
        if self.admissible and self.value_mm is None:
            raise ValueError("an admissible measurement must carry a value")


@dataclass(frozen=True)
class RegionMeasurement:
    """All measurements of one scan of a region, with the reconstruction diagnostics.

    ``common_failures`` lists every scan-level failure found; each record repeats those it
    depends on (a diameter referenced to datum A alone does not depend on edges B and C).
    """

    region_id: str
    measurements: tuple[Measurement, ...]
    plane: Mapping[str, float]
    drf: Mapping[str, float]
    common_failures: tuple[str, ...]

    @property
    def admissible(self) -> bool:
        """True when every measurement of the scan is admissible."""
        return all(m.admissible for m in self.measurements)
