"""What every record of one scan shares, and how a record is assembled from it.

A :class:`Scene` is the reconstructed scan of a region (evidence window, gates, host plane,
populations, DRF, candidates); :func:`record` turns an operator's value and its own failures
into a :class:`~app.domain.metrology.model.Measurement` with the scan-level failures it depends
on (``b_r`` of eq. 21).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from app.domain.metrology import failures as F
from app.domain.metrology.admissibility import ScanGates
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.fit import PlaneCoefficients
from app.domain.metrology.model import (
    AdmissibilityParams,
    Measurement,
    MeasurementTask,
    RegionGeometry,
)
from app.domain.metrology.openings import Opening
from app.domain.metrology.reconstruction import HeightPopulations, HostPlane
from app.domain.metrology.segmentation import Segmentation
from app.domain.metrology.window import ScanWindow

# Characteristics whose evaluation region is defined in the full A|B|C frame.
LOCATED = frozenset({"true_position", "flatness", "defect_depth", "step_height"})
Details = Mapping[str, float | int | None]


@dataclass(frozen=True)
class Scene:
    """Everything the tasks of one scan share (``frame`` is ``drf`` or its fallback, eq. 16)."""

    grid: ScanWindow
    region: RegionGeometry
    params: AdmissibilityParams
    gates: ScanGates
    plane: HostPlane
    populations: HeightPopulations
    frame: DatumFrame
    drf: DatumFrame
    scan_failures: frozenset[str]
    segmentation: Segmentation
    openings: tuple[Opening, ...]

    @property
    def coefficients(self) -> PlaneCoefficients | None:
        """The host plane (datum A), None when it could not be fitted."""
        return self.plane.coefficients


def finite(values: Details) -> dict[str, float]:
    """The finite entries of ``values`` as floats (JSON-safe details)."""
    return {k: float(x) for k, x in values.items() if x is not None and math.isfinite(float(x))}


def depends_on_drf(task: MeasurementTask) -> bool:
    """Whether the edge datums matter: for a position, a DRF domain, a secondary datum.

    Datum labels are the specification's; their roles are positional (primary = host plane,
    secondary = the v_min edge, tertiary = the u_min edge), so only the count matters here.
    """
    return task.characteristic in LOCATED or len(task.datums) > 1


def needs_clocking(task: MeasurementTask) -> bool:
    """Whether the tertiary datum C matters: a position, or a task referencing three datums."""
    return task.characteristic == "true_position" or len(task.datums) > 2


def record(
    task: MeasurementTask,
    scene: Scene,
    value: float | None,
    own: set[str] | frozenset[str],
    details: Details,
) -> Measurement:
    """Assemble the record of ``task``: its own failures plus the scan-level ones it needs."""
    failures = set(own) | scene.scan_failures
    if depends_on_drf(task):
        failures |= set(scene.drf.failures)
    # A frame whose rotation no datum fixed (a circular face without a clocking feature) cannot
    # serve a requirement referencing C.
    if needs_clocking(task) and not scene.drf.clocked:
        failures.add(F.DRF_INVALID)
    codes = F.ordered(failures)
    return Measurement(
        requirement_id=task.requirement_id,
        characteristic=task.characteristic,
        feature_id=task.feature_id,
        value_mm=value,
        admissible=not codes,
        failures=codes,
        details=finite(details),
    )
