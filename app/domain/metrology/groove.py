"""Groove footprint, floor and floor parallelism (paper §Operator Library; eq. 19).

The footprint is the associated groove component: every sample where the host loses support.
Its principal axes give the major (length) and minor (width) directions. Length and width are
quantile extents along them: ``Q_q`` and ``Q_{1-q}`` of the footprint samples' projections
(``q = extent_quantile``), corrected to the support of a uniform density
(:func:`~app.domain.metrology.operators.quantile_extent`). For a rectangular footprint — the
groove model of this service — the projections are uniform, so the estimate is unbiased while
the trimmed tails make it robust to stray pixels; a rounded-end slot would read short by about
``0.1 W`` and needs its own operator.

The floor core is the footprint inside its extents shrunk by ``wall_band_mm``. Depth is eq. 19
over its valid recessed samples; the floor *fit* is a least-squares plane through them, whose
residual MAD must stay under ``max_floor_mad_mm``. Parallelism is the robust peak-to-valley band
of the floor's heights relative to the host plane (datum A).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.fit import PlaneCoefficients, fit_plane
from app.domain.metrology.model import AdmissibilityParams
from app.domain.metrology.openings import Opening
from app.domain.metrology.operators import (
    DepthResult,
    height_band,
    principal_axes,
    quantile_extent,
    recess_depth,
)
from app.domain.metrology.reconstruction import HeightPopulations
from app.domain.metrology.scan import ReturnCode
from app.domain.metrology.segmentation import Segmentation, component_pixels
from app.domain.metrology.support import Keepout, ring_fraction
from app.domain.metrology.window import Grid

_FLOOR_FIT_SAMPLES = 50_000


@dataclass(frozen=True)
class GrooveEvaluation:
    """Measured footprint (DRF mm, angle from +u in degrees), floor results and their gates.

    ``floor_failures`` gate every groove characteristic (a valid floor fit);
    ``extent_fraction`` is the smaller floor-sample extent over the floor-core extent.
    """

    center_u_mm: float
    center_v_mm: float
    angle_deg: float
    length_mm: float
    width_mm: float
    depth: DepthResult | None
    parallelism_mm: float | None
    floor_failures: frozenset[str]
    extent_fraction: float
    host_ring_fraction: float
    details: Mapping[str, float] = field(default_factory=dict)

    def footprint(self, margin_mm: float) -> Keepout:
        """The measured footprint grown by ``margin_mm`` (a flatness keep-out)."""
        return Keepout(
            self.center_u_mm,
            self.center_v_mm,
            0.5 * self.length_mm + margin_mm,
            0.5 * self.width_mm + margin_mm,
            math.radians(self.angle_deg),
            round=False,
        )


def _floor_spread(a: np.ndarray, b: np.ndarray, height: np.ndarray) -> float:
    """MAD (mm) of floor heights about their least-squares plane (an even subset fits it)."""
    stride = max(1, len(a) // _FLOOR_FIT_SAMPLES)
    floor = fit_plane(a[::stride], b[::stride], height[::stride])
    deviation = height - floor.evaluate(a, b)
    return float(np.median(np.abs(deviation - np.median(deviation))))


def evaluate_groove(
    grid: Grid,
    seg: Segmentation,
    opening: Opening,
    frame: DatumFrame,
    populations: HeightPopulations,
    plane: PlaneCoefficients,
    params: AdmissibilityParams,
) -> GrooveEvaluation:
    """Measure the footprint, floor depth (eq. 19) and floor parallelism of a groove."""
    u, v = grid.u_coords(), grid.v_coords()
    rows, cols = component_pixels(seg, opening.component)
    pu, pv = frame.to_drf(u[cols], v[rows])
    angle, _, _ = principal_axes(pu, pv)
    c, s = math.cos(angle), math.sin(angle)
    mu, mv = float(pu.mean()), float(pv.mean())
    a = c * (pu - mu) + s * (pv - mv)
    b = -s * (pu - mu) + c * (pv - mv)
    q = params.extent_quantile
    a0, a1 = quantile_extent(a, q)
    b0, b1 = quantile_extent(b, q)
    centre_a, centre_b = 0.5 * (a0 + a1), 0.5 * (b0 + b1)
    center_u = mu + c * centre_a - s * centre_b
    center_v = mv + s * centre_a + c * centre_b
    length, width = a1 - a0, b1 - b0

    wall = params.wall_band_mm
    core = (a > a0 + wall) & (a < a1 - wall) & (b > b0 + wall) & (b < b1 - wall)
    n_core = int(np.count_nonzero(core))
    floor = core & populations.recessed[rows, cols]
    height = populations.residual[rows[floor], cols[floor]] * plane.normal_w
    below = (
        float(np.count_nonzero(grid.code[rows[core], cols[core]] == ReturnCode.BELOW_RANGE))
        / n_core
        if n_core
        else 0.0
    )
    depth = recess_depth(-height) if len(height) else None
    failures: set[str] = set()
    spread = math.inf
    extent_fraction = 0.0
    parallelism = None
    if below > params.max_floor_clipped_fraction:
        failures.add(F.Z_CLIPPED_BELOW)
    elif depth is None or depth.n_samples < params.min_floor_samples:
        failures.add(F.FLOOR_FIT)
    else:
        spread = _floor_spread(a[floor], b[floor], height)
        if spread > params.max_floor_mad_mm:
            failures.add(F.FLOOR_FIT)
        fa0, fa1 = quantile_extent(a[floor], q)
        fb0, fb1 = quantile_extent(b[floor], q)
        core_a, core_b = length - 2.0 * wall, width - 2.0 * wall
        extent_fraction = min((fa1 - fa0) / core_a, (fb1 - fb0) / core_b)
        parallelism = height_band(height, params.flatness_quantile)
    ring = ring_fraction(
        grid,
        frame,
        populations.host,
        Keepout(
            center_u,
            center_v,
            0.5 * length + wall + params.host_ring_mm,
            0.5 * width + wall + params.host_ring_mm,
            angle,
            round=False,
        ),
        Keepout(center_u, center_v, 0.5 * length + wall, 0.5 * width + wall, angle, round=False),
    )
    details = {
        "n_footprint": float(len(a)),
        "n_floor_core": float(n_core),
        "floor_below_fraction": below,
        "floor_fit_mad_mm": spread,
        "floor_extent_fraction": extent_fraction,
        "host_ring_fraction": ring,
    }
    if depth is not None:
        details.update(n_floor=float(depth.n_samples), floor_mad_mm=depth.mad_mm)
    return GrooveEvaluation(
        center_u_mm=center_u,
        center_v_mm=center_v,
        angle_deg=math.degrees(angle),
        length_mm=length,
        width_mm=width,
        depth=depth,
        parallelism_mm=parallelism,
        floor_failures=frozenset(failures),
        extent_fraction=extent_fraction,
        host_ring_fraction=ring,
        details=details,
    )
