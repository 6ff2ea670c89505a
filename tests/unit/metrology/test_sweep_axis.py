"""Row positions come from ``HeightMap.v_coords()``: a jittered sweep is measured in its geometry.

The map carries the reconstructed per-row sweep coordinate ``v_axis_mm``; every metrology step
that turns a row index into a position goes through ``v_coords()``.

Truth: the counterbore face of ``test_counterbore`` rendered at the rows a sweep with 8 % speed
jitter actually sampled. A map that reports those rows is measured as accurately as a uniform
one (diameters 5 µm, seat depth 2 µm, true position 10 µm); the same samples read on the
commanded uniform grid are not.
"""

from __future__ import annotations

import numpy as np
from synthetic import PITCH_MM, Acquisition, Face, region_of, render

from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import CounterboreGeometry, MeasurementTask
from app.domain.metrology.scan import HeightMap

CB = CounterboreGeometry("CB", 9.0, 10.0, 8.006, 1.503, 5.004, None)
FACE = Face(18.0, 20.0, counterbores=(CB,))
TASKS = [
    MeasurementTask("OD", "outer_diameter", "CB", ("A",)),
    MeasurementTask("ID", "inner_diameter", "CB", ("A",)),
    MeasurementTask("SEAT", "seat_depth", "CB", ("A",)),
    MeasurementTask("POS", "true_position", "CB"),
]


def _rows() -> np.ndarray:
    rng = np.random.default_rng(12)
    n = int(round(24.0 / PITCH_MM)) + 1
    spacing = PITCH_MM * (1.0 + 0.08 * rng.standard_normal(n - 1))
    return -2.0 + np.concatenate([[0.0], np.cumsum(spacing)])


def _values(scan: HeightMap) -> dict[str, float | None]:
    result = measure_region(scan, region_of(FACE), TASKS)
    assert all(m.admissible for m in result.measurements)
    return {m.requirement_id: m.value_mm for m in result.measurements}


def test_jittered_sweep_is_measured_at_the_rows_it_sampled() -> None:
    rows = _rows()
    scan = render(FACE, acq=Acquisition(v_axis=rows))
    swept = HeightMap(scan.height, scan.code, scan.meta, v_axis_mm=rows)
    values = _values(swept)
    assert abs(values["OD"] - 8.006) < 0.005 and abs(values["ID"] - 5.004) < 0.005
    assert abs(values["SEAT"] - 1.503) < 0.002 and values["POS"] < 0.010
    # Read on the commanded grid, the accumulated sweep error distorts the seat circle.
    uniform = _values(HeightMap(scan.height, scan.code, scan.meta))
    assert abs(uniform["OD"] - 8.006) > 0.005 or uniform["POS"] > 0.010
