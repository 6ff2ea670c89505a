"""Counterbore geometry: nested contours and observed levels (eqs. 18–19 applied twice).

The associated circular opening is the whole counterbore (host → seat → inner bore). Its opening
contour is the *outer* contour. Inside it, samples shallower than the level split are the seat
population; the largest 4-connected region of the remaining samples (deeper, missing or out of
range) is the inner bore, and the boundary between it and the seat is the *inner* contour. The
two contours are *ordered* when the inner region is enclosed by the seat (it touches the host
along at most ``_MAX_HOST_CONTACT`` of its contour) and the inner circle is nested inside the
outer one.

Level split: midway between the nominal seat and inner-floor depths (a through bore is split at
1.5 × the nominal seat depth). The split only separates the two populations; every value is the
median of the samples it separates (eq. 19), so a seat or floor off nominal by less than half
their separation is measured without bias.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from app.domain.metrology import failures as F
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.fit import PlaneCoefficients
from app.domain.metrology.model import AdmissibilityParams, CounterboreGeometry
from app.domain.metrology.openings import Opening, fit_contour
from app.domain.metrology.operators import DepthResult, OpeningFit, recess_depth
from app.domain.metrology.reconstruction import HeightPopulations
from app.domain.metrology.scan import ReturnCode
from app.domain.metrology.segmentation import Segmentation, boundary_points, component_mask
from app.domain.metrology.support import Keepout, ring_fraction
from app.domain.metrology.window import Grid

_FOUR_CONNECTED = ndimage.generate_binary_structure(2, 1)
_MAX_HOST_CONTACT = 0.05


@dataclass(frozen=True)
class LevelResult:
    """One observed level: eq. 19 result (None if no samples), clipped fraction, its failures."""

    depth: DepthResult | None
    below_fraction: float
    n_core: int
    failures: frozenset[str]


@dataclass(frozen=True)
class CounterboreEvaluation:
    """Outer and inner circle fits, seat and inner-floor levels, ordering and host support."""

    outer: OpeningFit | None
    inner: OpeningFit | None
    ordered: bool
    nested: bool
    seat: LevelResult
    inner_floor: LevelResult | None
    host_ring_fraction: float
    details: Mapping[str, float] = field(default_factory=dict)


def level_split_mm(geometry: CounterboreGeometry) -> float:
    """Depth (mm below the host) separating the seat from the inner-bore population."""
    inner = geometry.inner_depth_mm
    deeper = 2.0 * geometry.seat_depth_mm if inner is None else inner
    return 0.5 * (geometry.seat_depth_mm + deeper)


def _level(
    depth: np.ndarray,
    code: np.ndarray,
    core: np.ndarray,
    population: np.ndarray,
    params: AdmissibilityParams,
) -> LevelResult:
    """Eq. 19 over the core samples of one population, with its clipping and support gates."""
    n_core = int(np.count_nonzero(core))
    if n_core == 0:
        return LevelResult(None, 0.0, 0, frozenset({F.COUNTERBORE_LEVELS}))
    below = float(np.count_nonzero(code[core] == ReturnCode.BELOW_RANGE)) / n_core
    samples = depth[core & population]
    result = recess_depth(samples) if len(samples) else None
    if below > params.max_floor_clipped_fraction:
        failures = {F.Z_CLIPPED_BELOW}
    elif result is None or result.n_samples < params.min_floor_samples:
        failures = {F.COUNTERBORE_LEVELS}
    elif result.mad_mm > params.max_floor_mad_mm:
        failures = {F.FIT_RESIDUAL}
    else:
        failures = set()
    return LevelResult(result, below, n_core, frozenset(failures))


def _inner_region(inside: np.ndarray, seat: np.ndarray) -> np.ndarray | None:
    """Largest 4-connected region of non-seat samples of the component (crop mask)."""
    rest = inside & ~seat
    labels, count = ndimage.label(rest, structure=_FOUR_CONNECTED)
    if count == 0:
        return None
    areas = np.bincount(labels.ravel(), minlength=count + 1)
    areas[0] = 0
    return np.asarray(labels == int(np.argmax(areas)))


def evaluate_counterbore(
    grid: Grid,
    seg: Segmentation,
    opening: Opening,
    geometry: CounterboreGeometry,
    frame: DatumFrame,
    populations: HeightPopulations,
    plane: PlaneCoefficients,
    params: AdmissibilityParams,
) -> CounterboreEvaluation:
    """Fit both contours of the associated opening and measure the seat and inner floor."""
    u, v = grid.u_coords(), grid.v_coords()
    pitch = min(grid.meta.pitch_u_mm, grid.meta.pitch_v_mm)
    inside, r0, c0 = component_mask(seg, opening.component)
    rows = slice(r0, r0 + inside.shape[0])
    cols = slice(c0, c0 + inside.shape[1])
    depth = -populations.residual[rows, cols] * plane.normal_w
    split = level_split_mm(geometry)
    seat = inside & (depth < split)
    region = _inner_region(inside, seat)
    outer = opening.fit
    inner: OpeningFit | None = None
    ordered = False
    details: dict[str, float] = {"level_split_mm": split}
    if region is not None:
        points = boundary_points(region, seat, (r0, c0), u, v)
        contact = len(boundary_points(region, ~inside, (r0, c0), u, v))
        details.update(n_inner_contour=float(len(points)), inner_host_contact=float(contact))
        ordered = len(points) >= max(
            params.min_feature_samples, 3
        ) and contact <= _MAX_HOST_CONTACT * len(points)
        if ordered:
            # The inner contour lies on the seat, below the host: on a tilted part its scan
            # position is displaced along the tilt. Project it onto the host plane along the
            # plane normal (eq. 16 maps points, not their vertical shadows) so that the two
            # centres compared by coaxiality share one frame.
            r = -float(np.median(depth[seat])) / plane.normal_w
            n2 = 1.0 + plane.a * plane.a + plane.b * plane.b
            pu, pv = points[:, 0] + r * plane.a / n2, points[:, 1] + r * plane.b / n2
            du, dv = frame.to_drf(pu, pv)
            inner = fit_contour(du, dv, pitch, params)
    nested = False
    if outer is not None and inner is not None:
        gap = float(
            np.hypot(
                inner.circle.center_u_mm - outer.circle.center_u_mm,
                inner.circle.center_v_mm - outer.circle.center_v_mm,
            )
        )
        nested = gap + inner.circle.radius_mm < outer.circle.radius_mm
    # Level cores, in DRF, about the fitted centres (nominal radii where a fit is missing).
    cu, cv = (
        (outer.circle.center_u_mm, outer.circle.center_v_mm)
        if outer is not None
        else (geometry.center_u_mm, geometry.center_v_mm)
    )
    r_out = outer.circle.radius_mm if outer is not None else geometry.outer_radius_mm
    iu, iv, r_in = (
        (inner.circle.center_u_mm, inner.circle.center_v_mm, inner.circle.radius_mm)
        if inner is not None
        else (cu, cv, geometry.inner_radius_mm)
    )
    du, dv = frame.to_drf(u[cols][None, :], v[rows][:, None])
    rho_out = np.hypot(du - cu, dv - cv)
    wall = params.wall_band_mm
    code = grid.code[rows, cols]
    seat_core = inside & (rho_out > r_in + wall) & (rho_out < r_out - wall)
    seat_level = _level(depth, code, seat_core, seat, params)
    inner_floor = None
    if geometry.inner_depth_mm is not None:
        floor_core = inside & (np.hypot(du - iu, dv - iv) < r_in - wall)
        inner_floor = _level(depth, code, floor_core, inside & (depth >= split), params)
    ring = ring_fraction(
        grid,
        frame,
        populations.host,
        Keepout(cu, cv, r_out + wall + params.host_ring_mm, 0.0),
        Keepout(cu, cv, r_out + wall, 0.0),
    )
    return CounterboreEvaluation(
        outer=outer,
        inner=inner,
        ordered=ordered,
        nested=nested,
        seat=seat_level,
        inner_floor=inner_floor,
        host_ring_fraction=ring,
        details=details,
    )
