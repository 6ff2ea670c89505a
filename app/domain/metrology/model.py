"""Region geometry, measurement tasks, admissibility parameters and measurement records.

All lengths are mm in the region frame: the inspected face is the rectangle
``[0, size_u] x [0, size_v]`` with its nominal corner at the origin, u along datum edge B,
v along datum edge C, w along the outward normal (w = 0 on the nominal host surface). A circular
face (a cylinder's end) is the disc inscribed in that square, centred at ``(size_u / 2,
size_v / 2)``: its boundary's axis fixes the origin and a clocking feature the u direction.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, get_args

Characteristic = Literal[
    "diameter",
    "depth",
    "true_position",
    "flatness",
    "outer_diameter",
    "inner_diameter",
    "seat_depth",
    "inner_depth",
    "coaxiality",
    "groove_length",
    "groove_width",
    "groove_depth",
    "parallelism",
    "step_height",
    "defect_depth",
]
CHARACTERISTICS: tuple[Characteristic, ...] = get_args(Characteristic)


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
class CounterboreGeometry:
    """Basic geometry of a counterbore: a seat of the outer diameter over a coaxial inner bore.

    Both depths are measured from the host surface; ``inner_depth_mm=None`` is a through bore.
    """

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    outer_diameter_mm: float
    seat_depth_mm: float
    inner_diameter_mm: float
    inner_depth_mm: float | None

    def __post_init__(self) -> None:
        if not 0.0 < self.inner_diameter_mm < self.outer_diameter_mm:
            raise ValueError(f"{self.feature_id}: needs 0 < inner diameter < outer diameter")
        if self.seat_depth_mm <= 0.0:
            raise ValueError(f"{self.feature_id}: seat depth must be positive")
        if self.inner_depth_mm is not None and self.inner_depth_mm <= self.seat_depth_mm:
            raise ValueError(f"{self.feature_id}: inner depth must exceed the seat depth")

    @property
    def outer_radius_mm(self) -> float:
        """Nominal seat radius, mm."""
        return 0.5 * self.outer_diameter_mm

    @property
    def inner_radius_mm(self) -> float:
        """Nominal inner-bore radius, mm."""
        return 0.5 * self.inner_diameter_mm


@dataclass(frozen=True)
class GrooveGeometry:
    """Basic geometry of a groove: a rectangular footprint ``length × width`` with a flat floor.

    ``angle_deg`` is the major (length) axis from +u, counter-clockwise; the ends are square
    (a rectangular footprint: the extent operators are exact for it, see ``groove.py``).
    """

    feature_id: str
    center_u_mm: float
    center_v_mm: float
    length_mm: float
    width_mm: float
    depth_mm: float
    angle_deg: float

    def __post_init__(self) -> None:
        if not 0.0 < self.width_mm < self.length_mm:
            raise ValueError(f"{self.feature_id}: needs 0 < width < length")
        if self.depth_mm <= 0.0:
            raise ValueError(f"{self.feature_id}: depth must be positive")


@dataclass(frozen=True)
class StepGeometry:
    """A step: points with (u or v) > ``boundary_mm`` lie ``height_mm`` below the host."""

    feature_id: str
    axis: Literal["u", "v"]
    boundary_mm: float
    height_mm: float

    def __post_init__(self) -> None:
        if self.axis not in ("u", "v") or self.boundary_mm <= 0.0 or self.height_mm <= 0.0:
            raise ValueError(f"{self.feature_id}: needs axis u|v, boundary > 0 and height > 0")


Shape = Literal["rectangle", "circle"]


@dataclass(frozen=True)
class RegionGeometry:
    """Nominal geometry of one inspected face: a planar host, its openings, grooves and steps.

    With a step the host is the higher support region (``u`` or ``v`` at most the boundary);
    datum edges B (v_min) and C (u_min) stay where they are, and every designed opening or
    groove lies on the host region. A ``circle`` face is framed plane | axis | feature: B is the
    axis of its circular boundary, C the hole or counterbore ``clocking_feature`` (None: the
    commanded clocking is kept and no requirement can reference C).
    """

    region_id: str
    size_u_mm: float
    size_v_mm: float
    holes: tuple[HoleGeometry, ...]
    counterbores: tuple[CounterboreGeometry, ...] = ()
    grooves: tuple[GrooveGeometry, ...] = ()
    steps: tuple[StepGeometry, ...] = ()
    shape: Shape = "rectangle"
    clocking_feature: str | None = None

    def __post_init__(self) -> None:
        if self.shape not in ("rectangle", "circle"):
            raise ValueError(f"{self.region_id}: shape must be rectangle or circle")
        if self.shape == "circle" and abs(self.size_u_mm - self.size_v_mm) > 1e-9:
            raise ValueError(f"{self.region_id}: a circular face has size_u == size_v")
        if self.clocking_feature is not None and (
            self.shape != "circle"
            or (self.hole(self.clocking_feature) is None
                and self.counterbore(self.clocking_feature) is None)
        ):
            raise ValueError(f"{self.region_id}: the clocking feature must be a hole or "
                             "counterbore of a circular face")

    @property
    def circular(self) -> bool:
        """Whether the face is a disc (framed by its boundary's axis)."""
        return self.shape == "circle"

    @property
    def radius_mm(self) -> float:
        """Nominal radius of a circular face (half its size), mm."""
        return 0.5 * min(self.size_u_mm, self.size_v_mm)

    @property
    def center_mm(self) -> tuple[float, float]:
        """Region-frame centre of the face's bounding square ``(size_u / 2, size_v / 2)``, mm."""
        return 0.5 * self.size_u_mm, 0.5 * self.size_v_mm

    def hole(self, feature_id: str) -> HoleGeometry | None:
        """The hole with this identifier, or None when the region has no such feature."""
        for hole in self.holes:
            if hole.feature_id == feature_id:
                return hole
        return None

    def counterbore(self, feature_id: str) -> CounterboreGeometry | None:
        """The counterbore with this identifier, or None."""
        return next((c for c in self.counterbores if c.feature_id == feature_id), None)

    def groove(self, feature_id: str) -> GrooveGeometry | None:
        """The groove with this identifier, or None."""
        return next((g for g in self.grooves if g.feature_id == feature_id), None)

    def step(self, feature_id: str) -> StepGeometry | None:
        """The step with this identifier, or None."""
        return next((s for s in self.steps if s.feature_id == feature_id), None)

    @property
    def host_size_u_mm(self) -> float:
        """u extent of the host support region ``[0, host_size_u]`` (the face less lower treads)."""
        return min([self.size_u_mm, *(s.boundary_mm for s in self.steps if s.axis == "u")])

    @property
    def host_size_v_mm(self) -> float:
        """v extent of the host support region ``[0, host_size_v]``."""
        return min([self.size_v_mm, *(s.boundary_mm for s in self.steps if s.axis == "v")])


@dataclass(frozen=True)
class MeasurementTask:
    """One requirement to evaluate on the region (``feature_id`` None for face-level ones).

    ``datums`` is the ordered datum reference of the requirement by specification label; the
    roles are positional: primary = host plane, secondary = v_min edge, tertiary = u_min edge
    (on a circular face: the boundary's axis and the clocking feature).
    """

    requirement_id: str
    characteristic: Characteristic
    feature_id: str | None
    datums: tuple[str, ...] = ("A", "B", "C")


@dataclass(frozen=True)
class AdmissibilityParams:
    """Thresholds of the admissibility predicates ``A_r`` (eq. 21); lengths in mm.

    Scan-level: ``min_valid_density`` (fraction of the nominal host footprint that returned,
    i.e. was not a missing return; the footprint is the host region shrunk by
    ``placement_margin_mm`` minus every designed feature grown by it);
    ``max_clipped_fraction`` (largest fraction of that footprint allowed out of the Z window);
    ``accepted_calibrations`` (calibration ids the cell accepts; empty: any named one).
    Host plane: RANSAC inlier band ``plane_inlier_mm``; ``max_plane_rms_mm``;
    ``min_plane_support`` (inlier pixels); ``min_plane_spread_fraction`` (inlier extent over the
    face size, both axes); ``max_tilt_rad``; ``host_band_mm`` (|residual| separating the host
    population from recessed/raised samples).
    Datums: edges searched within ``datum_search_mm`` of their nominal line, ``datum_inset_mm``
    away from the corners; ``min_datum_points``, ``min_datum_spread_fraction``,
    ``max_datum_line_rms_mm``, ``max_datum_perpendicularity_rad``. A circular face's axis (B)
    is fitted to boundary samples within ``datum_search_mm`` of the nominal circle: at least
    ``min_datum_points`` inliers (band ``circle_inlier_mm``, fraction
    ``min_circle_inlier_fraction``), rms at most ``max_datum_circle_rms_mm``, angular coverage at
    least ``min_datum_arc_coverage`` with no gap above ``max_contour_gap_deg``; its clocking
    feature (C) is the one circular opening within ``association_radius_mm`` of its nominal
    distance from the axis and ``clocking_search_deg`` of its nominal direction.
    Openings: ``min_opening_area_mm2`` (noise filter for components); ``association_radius_mm``
    (N_r, eq. 17); circle loss knee ``circle_loss_scale_mm`` and radial inlier band
    ``circle_inlier_mm`` (eq. 18); ``max_circle_rms_mm`` and ``min_circle_inlier_fraction``;
    ``min_arc_coverage``; ``max_contour_gap_deg``; ``boundary_margin_mm`` (to the map edge);
    ``min_feature_samples`` (contour points).
    Depth: ``wall_band_mm`` excluded inside the wall; ``min_floor_samples``;
    ``max_floor_mad_mm``; ``max_floor_clipped_fraction`` of BELOW_RANGE codes in the floor core.
    Flatness: ``edge_band_mm`` and ``feature_margin_mm`` exclusions; ``min_interior_coverage``;
    ``flatness_quantile`` (lower tail of the robust peak-to-valley band; also the tails of the
    groove-floor parallelism band).
    Evidence window: the scan is cropped to the face grown by ``evidence_margin_mm`` (commanded
    frame) before anything is computed; nothing outside it can be evidence of this region.
    Depth host support: the ring ``host_ring_mm`` wide outside a recessed feature (beyond its
    wall band) must hold valid host samples over ``min_host_ring_fraction`` of its area.
    Grooves: components whose principal standard deviations differ by ``min_groove_aspect``
    are typed grooves; extents are the ``extent_quantile`` / ``1 - extent_quantile`` quantiles
    of the footprint along its axes; the floor must span ``min_floor_extent_fraction`` of the
    floor core along both axes for parallelism.
    Steps: the support regions end ``step_band_mm`` either side of the step boundary and need
    valid returns over ``min_step_coverage`` of their area.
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
    max_datum_circle_rms_mm: float = 0.010
    min_datum_arc_coverage: float = 0.9
    clocking_search_deg: float = 10.0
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
    evidence_margin_mm: float = 2.5
    host_ring_mm: float = 1.0
    min_host_ring_fraction: float = 0.5
    min_groove_aspect: float = 1.5
    extent_quantile: float = 0.01
    min_floor_extent_fraction: float = 0.8
    step_band_mm: float = 1.0
    min_step_coverage: float = 0.5
    accepted_calibrations: tuple[str, ...] = ()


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
