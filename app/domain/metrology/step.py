"""Step height: the absolute median offset between two support regions in one DRF.

With a step along u (v), the host support region is ``u <= boundary - step_band`` and the lower
tread ``u >= boundary + step_band`` (v likewise), each inside the face (a circular face: its
disc) less the edge band and every designed feature grown by its margin. Both use all valid
samples (not only the host population: the tread is, by design, far from it); heights are normal
distances to the host plane, so the value is ``|Q_0.50(host) - Q_0.50(tread)|`` in the common
frame (paper §Operator Library).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.fit import PlaneCoefficients, fit_plane
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry, StepGeometry
from app.domain.metrology.openings import domain_truncated
from app.domain.metrology.operators import step_height
from app.domain.metrology.reconstruction import HeightPopulations
from app.domain.metrology.scan import ReturnCode
from app.domain.metrology.support import (
    Box,
    designed_keepouts,
    domain_area,
    domain_mask,
    host_disc,
    sample_area,
)
from app.domain.metrology.window import Grid

_TREAD_FIT_SAMPLES = 50_000


@dataclass(frozen=True)
class StepEvaluation:
    """Step height (mm; None without samples on both sides), failures and details."""

    value_mm: float | None
    failures: frozenset[str]
    details: dict[str, float]


def _boxes(region: RegionGeometry, step: StepGeometry, band: float, gap: float) -> tuple[Box, Box]:
    """Host-side and tread support boxes (DRF) of ``step``."""
    if step.axis == "u":
        other = (band, region.host_size_v_mm - band)
        host = (band, step.boundary_mm - gap, *other)
        tread = (step.boundary_mm + gap, region.size_u_mm - band, *other)
    else:
        other = (band, region.host_size_u_mm - band)
        host = (other[0], other[1], band, step.boundary_mm - gap)
        tread = (other[0], other[1], step.boundary_mm + gap, region.size_v_mm - band)
    return host, tread


def _plane_mad(grid: Grid, mask: np.ndarray, w: np.ndarray) -> float:
    """MAD (mm) of the masked heights ``w`` about their least-squares plane (scan frame)."""
    rows, cols = np.nonzero(mask)
    stride = max(1, len(rows) // _TREAD_FIT_SAMPLES)
    u, v = grid.u_coords()[cols], grid.v_coords()[rows]
    tread = fit_plane(u[::stride], v[::stride], w[::stride])
    deviation = w - tread.evaluate(u, v)
    return float(np.median(np.abs(deviation - np.median(deviation))))


def evaluate_step(
    grid: Grid,
    region: RegionGeometry,
    step: StepGeometry,
    frame: DatumFrame,
    populations: HeightPopulations,
    plane: PlaneCoefficients,
    params: AdmissibilityParams,
) -> StepEvaluation:
    """Step height over the two support regions, with support, clipping and contact gates."""
    band = params.edge_band_mm + (0.0 if frame.valid else params.placement_margin_mm)
    keepouts = designed_keepouts(region, params.feature_margin_mm)
    failures: set[str] = set()
    details: dict[str, float] = {}
    heights = []
    disc = host_disc(region, band)
    for name, box in zip(
        ("host", "tread"), _boxes(region, step, band, params.step_band_mm), strict=True
    ):
        mask = domain_mask(grid, frame, box, keepouts, disc)
        samples = mask & populations.valid
        area = domain_area(box, keepouts, disc)
        coverage = sample_area(samples, grid, frame) / area if area > 0.0 else 0.0
        n_box = int(np.count_nonzero(mask))
        below = float(np.count_nonzero(grid.code[mask] == ReturnCode.BELOW_RANGE)) / max(n_box, 1)
        w = populations.residual[samples] * plane.normal_w
        details.update({f"{name}_coverage": coverage, f"{name}_below_fraction": below})
        if domain_truncated(grid, frame, box, disc):
            failures.add(F.BOUNDARY_CONTACT)
        if below > params.max_floor_clipped_fraction:
            failures.add(F.Z_CLIPPED_BELOW)
        elif coverage < params.min_step_coverage:
            failures.add(F.STEP_SUPPORT)
        if len(w) >= 3:
            mad = _plane_mad(grid, samples, w)
            details[f"{name}_mad_mm"] = mad
            if mad > params.max_floor_mad_mm:
                failures.add(F.FIT_RESIDUAL)
            heights.append(w)
    value = step_height(heights[0], heights[1]) if len(heights) == 2 else None
    return StepEvaluation(value_mm=value, failures=frozenset(failures), details=details)
