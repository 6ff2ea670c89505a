"""Flatness of the host face: evaluation domain, interior coverage and the robust band.

The domain is the host support region in the DRF (the face — a circular face's disc — less any
lower tread) minus an edge band and every designed feature grown by a margin (its basic
footprint and, when associated, its fitted one). Only host-population samples inside it are used
(missing returns are excluded by construction). The same domain bounds the recessed-defect
search (``defect.py``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.domain.metrology.admissibility import flatness_failures
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.fit import fit_plane
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry
from app.domain.metrology.openings import domain_truncated
from app.domain.metrology.operators import tail_quantiles
from app.domain.metrology.reconstruction import HeightPopulations
from app.domain.metrology.support import (
    Keepout,
    designed_keepouts,
    domain_area,
    domain_mask,
    host_box,
    host_disc,
    sample_area,
)
from app.domain.metrology.window import Grid

_PLANE_FIT_STRIDE = 4


@dataclass(frozen=True, eq=False)
class HostDomain:
    """``(Nv, Nu)`` bool domain mask, its DRF area (mm²) and whether the map edge cuts it."""

    mask: np.ndarray
    area_mm2: float
    truncated: bool


@dataclass(frozen=True)
class FlatnessEvaluation:
    """Flatness value (None if fewer than 3 samples), failures and JSON-safe details."""

    value_mm: float | None
    failures: frozenset[str]
    details: dict[str, float]


def host_domain(
    grid: Grid,
    region: RegionGeometry,
    frame: DatumFrame,
    fitted: Sequence[Keepout],
    params: AdmissibilityParams,
) -> HostDomain:
    """The flatness / defect domain; ``fitted`` are measured feature footprints (+ margin)."""
    band = params.edge_band_mm + (0.0 if frame.valid else params.placement_margin_mm)
    box, disc = host_box(region, band), host_disc(region, band)
    keepouts = [*designed_keepouts(region, params.feature_margin_mm), *fitted]
    return HostDomain(
        mask=domain_mask(grid, frame, box, keepouts, disc),
        area_mm2=domain_area(box, keepouts, disc),
        truncated=domain_truncated(grid, frame, box, disc),
    )


def _detrended(residual: np.ndarray, samples: np.ndarray, grid: Grid) -> np.ndarray:
    """Host residuals of ``samples`` about their own least-squares plane, mm (normal distance).

    A plane in scan coordinates is a plane in DRF coordinates (the DRF is affine), so the plane
    is fitted on an even sub-grid of the samples and removed row by row.
    """
    u, v = grid.u_coords(), grid.v_coords()
    step = _PLANE_FIT_STRIDE
    sub = samples[::step, ::step]
    rows, cols = np.nonzero(sub)
    if len(rows) < 3:
        rows, cols = np.nonzero(samples)
        step = 1
    plane = fit_plane(u[::step][cols], v[::step][rows], residual[::step, ::step][rows, cols])
    detrended = np.subtract(residual, (plane.a * u + plane.c)[None, :])
    detrended -= (plane.b * v)[:, None]
    return detrended[samples] * plane.normal_w


def evaluate_flatness(
    grid: Grid,
    frame: DatumFrame,
    populations: HeightPopulations,
    domain: HostDomain,
    params: AdmissibilityParams,
) -> FlatnessEvaluation:
    """Robust peak-to-valley of host residuals over the flatness domain, with its gates."""
    samples = domain.mask & populations.host
    covered = sample_area(samples, grid, frame)
    coverage = covered / domain.area_mm2 if domain.area_mm2 > 0.0 else 0.0
    n_samples = int(np.count_nonzero(samples))
    details = {"interior_coverage": coverage, "n_samples": float(n_samples)}
    value = None
    if n_samples >= 3:
        residual = _detrended(populations.residual, samples, grid)
        low, high = tail_quantiles(residual, params.flatness_quantile)
        value = high - low
        details["residual_rms_mm"] = float(np.sqrt(residual @ residual / len(residual)))
    return FlatnessEvaluation(
        value_mm=value,
        failures=frozenset(flatness_failures(coverage, domain.truncated, params)),
        details=details,
    )
