"""Recessed-defect depth: the deepest robust dent below the host plane (paper §Operator Library).

Samples are the valid returns of the host domain (``flatness.py``: host region less the edge
band and every designed feature grown by its margin); missing returns are not samples. Unlike
flatness, a sample need not lie in the host population: a dent deeper than the host band is
exactly what is sought. The depth is the normal distance below the host plane (datum A); the
robust maximum is the largest depth held by a whole 3 × 3 patch of samples
(:func:`~app.domain.metrology.operators.robust_max_depth`), never negative. On an undented face
it reads the noise floor (about one noise sigma) plus the host's own form below its plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology.admissibility import flatness_failures
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.fit import PlaneCoefficients
from app.domain.metrology.flatness import HostDomain
from app.domain.metrology.model import AdmissibilityParams
from app.domain.metrology.operators import robust_max_depth
from app.domain.metrology.reconstruction import HeightPopulations
from app.domain.metrology.support import sample_area
from app.domain.metrology.window import Grid


@dataclass(frozen=True)
class DefectEvaluation:
    """Defect depth (mm, >= 0; None without samples), failures and JSON-safe details."""

    value_mm: float | None
    failures: frozenset[str]
    details: dict[str, float]


def evaluate_defect(
    grid: Grid,
    frame: DatumFrame,
    populations: HeightPopulations,
    plane: PlaneCoefficients,
    domain: HostDomain,
    params: AdmissibilityParams,
) -> DefectEvaluation:
    """Largest robust depth below the host plane over the host domain, with its coverage gate."""
    samples = domain.mask & populations.valid
    covered = sample_area(samples, grid, frame)
    coverage = covered / domain.area_mm2 if domain.area_mm2 > 0.0 else 0.0
    details = {"interior_coverage": coverage, "n_samples": float(np.count_nonzero(samples))}
    rows = np.flatnonzero(samples.any(axis=1))
    cols = np.flatnonzero(samples.any(axis=0))
    value = None
    if len(rows) and len(cols):
        window = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
        depth = np.where(samples[window], -populations.residual[window] * plane.normal_w, -np.inf)
        value = robust_max_depth(depth)
    return DefectEvaluation(
        value_mm=value,
        failures=frozenset(flatness_failures(coverage, domain.truncated, params)),
        details=details,
    )
