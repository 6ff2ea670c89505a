"""Flatness of the host face: evaluation domain, interior coverage and the robust band.

The domain is the face in the DRF minus an edge band and every designed feature grown by a
margin (both its basic disc and, when associated, its fitted disc). Only host-population samples
inside it are used (missing returns are excluded by construction).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.domain.metrology.admissibility import flatness_failures
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry
from app.domain.metrology.openings import LocatedHole, footprint_truncated
from app.domain.metrology.operators import flatness_band
from app.domain.metrology.reconstruction import HeightPopulations
from app.domain.metrology.scan import HeightMap

_AREA_RASTER_PX = 4
Disc = tuple[float, float, float]


@dataclass(frozen=True)
class FlatnessEvaluation:
    """Flatness value (None if fewer than 3 samples), failures and JSON-safe details."""

    value_mm: float | None
    failures: frozenset[str]
    details: dict[str, float]


def _excluded_discs(
    region: RegionGeometry, located: Sequence[LocatedHole], margin_mm: float
) -> list[Disc]:
    discs = [(h.center_u_mm, h.center_v_mm, h.radius_mm + margin_mm) for h in region.holes]
    for item in located:
        if item.opening is not None and item.opening.fit is not None:
            c = item.opening.fit.circle
            discs.append((c.center_u_mm, c.center_v_mm, c.radius_mm + margin_mm))
    return discs


def _window(values: np.ndarray, centre: float, reach: float) -> slice:
    index = np.flatnonzero(np.abs(values - centre) <= reach)
    return slice(0, 0) if len(index) == 0 else slice(int(index[0]), int(index[-1]) + 1)


def _domain_mask(
    du: np.ndarray,
    dv: np.ndarray,
    region: RegionGeometry,
    band_mm: float,
    discs: Sequence[Disc],
    windows: Sequence[tuple[slice, slice]],
) -> np.ndarray:
    """``du``/``dv`` are DRF coordinates of a grid; ``windows`` bound each disc on that grid."""
    keep = (du >= band_mm) & (du <= region.size_u_mm - band_mm)
    keep = keep & (dv >= band_mm) & (dv <= region.size_v_mm - band_mm)
    for (eu, ev, er), (rows, cols) in zip(discs, windows, strict=True):
        part = keep[rows, cols]
        part &= np.hypot(du[rows, cols] - eu, dv[rows, cols] - ev) > er
    return keep


def evaluate_flatness(
    scan: HeightMap,
    region: RegionGeometry,
    frame: DatumFrame,
    populations: HeightPopulations,
    located: Sequence[LocatedHole],
    params: AdmissibilityParams,
) -> FlatnessEvaluation:
    """Robust peak-to-valley of host residuals over the flatness domain, with its gates."""
    band = params.edge_band_mm + (0.0 if frame.valid else params.placement_margin_mm)
    discs = _excluded_discs(region, located, params.feature_margin_mm)
    u, v = scan.u_coords(), scan.v_coords()
    slack = 2.0 * max(scan.meta.pitch_u_mm, scan.meta.pitch_v_mm)
    scan_windows = []
    for eu, ev, er in discs:
        su, sv = frame.from_drf(np.asarray(eu), np.asarray(ev))
        scan_windows.append((_window(v, float(sv), er + slack), _window(u, float(su), er + slack)))
    du, dv = frame.to_drf(u[None, :], v[:, None])
    samples = _domain_mask(du, dv, region, band, discs, scan_windows) & populations.host

    step = _AREA_RASTER_PX * min(scan.meta.pitch_u_mm, scan.meta.pitch_v_mm)
    gu = np.arange(0.5 * step, region.size_u_mm, step)
    gv = np.arange(0.5 * step, region.size_v_mm, step)
    grid_u, grid_v = np.broadcast_arrays(gu[None, :], gv[:, None])
    grid_windows = [
        (_window(gv, ev, er + step), _window(gu, eu, er + step)) for eu, ev, er in discs
    ]
    area = float(_domain_mask(grid_u, grid_v, region, band, discs, grid_windows).sum()) * step**2
    pixel_area = scan.meta.pitch_u_mm * scan.meta.pitch_v_mm * frame.chart.m00 * frame.chart.m11
    n_samples = int(samples.sum())
    coverage = n_samples * pixel_area / area if area > 0.0 else 0.0
    half_u, half_v = 0.5 * region.size_u_mm - band, 0.5 * region.size_v_mm - band
    truncated = footprint_truncated(
        scan, frame, 0.5 * region.size_u_mm, 0.5 * region.size_v_mm, half_u, half_v, 0.0
    )
    details = {"interior_coverage": coverage, "n_samples": float(n_samples)}
    value = None
    if n_samples >= 3:
        result = flatness_band(
            du[samples], dv[samples], populations.residual[samples], params.flatness_quantile
        )
        value = result.flatness_mm
        details["residual_rms_mm"] = result.rms_mm
    return FlatnessEvaluation(
        value_mm=value,
        failures=frozenset(flatness_failures(coverage, truncated, params)),
        details=details,
    )
