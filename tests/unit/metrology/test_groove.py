"""Groove operators on exact synthetic geometry: footprint extents, floor depth, parallelism.

Truth (part frame, 30 × 20 mm face placed 0.21 / -0.17 mm off, yawed 0.4°, tilted 0.1° / -0.07°,
1 µm noise, 25 µm pitch): a rectangular groove 20.008 × 4.006 mm at 30° from +u, centred at
(15.0, 10.0), 1.503 mm deep. Bounds: footprint (length, width, centre) 10 µm, depth 2 µm,
parallelism -1 / +5.5 µm (the noise band, see below).
"""

from __future__ import annotations

import math
from dataclasses import replace
from functools import cache

import numpy as np
import pytest
from synthetic import Face, region_of, render

from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    AdmissibilityParams,
    GrooveGeometry,
    Measurement,
    MeasurementTask,
)

GROOVE = GrooveGeometry("G", 15.0, 10.0, 20.008, 4.006, 1.503, 30.0)
NOMINAL = GrooveGeometry("G", 15.0, 10.0, 20.0, 4.0, 1.5, 30.0)
REGION = region_of(Face(30.0, 20.0, grooves=(NOMINAL,)))
KINDS = ("groove_length", "groove_width", "groove_depth", "parallelism")
FOOTPRINT_BOUND_MM = 0.010
DEPTH_BOUND_MM = 0.002
# The 0.5–99.5 % band of 1 µm Gaussian noise alone is 5.15 µm (as for flatness): a perfectly
# parallel floor reads that much; a sloped floor's band absorbs part of it.
PARALLELISM_BOUND_MM = (-0.001, 0.0055)


@cache
def records(slope: float = 0.0) -> dict[str, Measurement]:
    face = Face(30.0, 20.0, grooves=(GROOVE,), groove_floor_slope=slope)
    tasks = [MeasurementTask(f"G-{k}", k, "G", ("A",)) for k in KINDS]
    result = measure_region(render(face), REGION, tasks)
    assert result.common_failures == ()
    return {m.requirement_id: m for m in result.measurements}


@pytest.mark.parametrize(
    ("rid", "truth", "bound"),
    [
        ("G-groove_length", 20.008, FOOTPRINT_BOUND_MM),
        ("G-groove_width", 4.006, FOOTPRINT_BOUND_MM),
        ("G-groove_depth", 1.503, DEPTH_BOUND_MM),
    ],
)
def test_groove_footprint_and_depth_match_the_as_built_geometry(
    rid: str, truth: float, bound: float
) -> None:
    record = records()[rid]
    assert record.admissible, record.failures
    assert abs(record.value_mm - truth) < bound


def test_groove_centre_and_axis_are_reported_in_the_drf() -> None:
    details = records()["G-groove_length"].details
    error = math.hypot(details["center_u_mm"] - 15.0, details["center_v_mm"] - 10.0)
    assert error < FOOTPRINT_BOUND_MM
    assert details["angle_deg"] == pytest.approx(30.0, abs=0.01)


def _floor_core_band(slope: float) -> float:
    # The floor core is the footprint shrunk by the wall band: its heights span slope × length.
    core = GROOVE.length_mm - 2.0 * AdmissibilityParams().wall_band_mm
    return abs(slope) * core


@pytest.mark.parametrize("slope", [0.0, 0.001, -0.0025])
def test_parallelism_is_the_floor_height_band_relative_to_the_host(slope: float) -> None:
    # Truth: the floor slopes by `slope` along the groove axis (0, 19.4 µm and 48.5 µm over
    # the core); the 0.5–99.5 % band adds up to the 5.15 µm noise band.
    record = records(slope)["G-parallelism"]
    assert record.admissible, record.failures
    error = record.value_mm - _floor_core_band(slope)
    assert PARALLELISM_BOUND_MM[0] < error < PARALLELISM_BOUND_MM[1]
    # The median floor depth sits at the floor centre whatever the slope.
    assert abs(records(slope)["G-groove_depth"].value_mm - 1.503) < DEPTH_BOUND_MM


def test_a_groove_along_an_axis_is_measured_as_well() -> None:
    # Truth: 12.004 × 3.002 × 0.8 at 90° (along v); pixel rows align with its ends.
    groove = GrooveGeometry("G", 15.0, 10.0, 12.004, 3.002, 0.8, 90.0)
    region = region_of(Face(30.0, 20.0, grooves=(replace(groove, length_mm=12.0),)))
    tasks = [MeasurementTask(f"G-{k}", k, "G", ("A",)) for k in KINDS[:3]]
    result = measure_region(render(Face(30.0, 20.0, grooves=(groove,))), region, tasks)
    values = np.array([m.value_mm for m in result.measurements])
    assert all(m.admissible for m in result.measurements)
    assert np.all(np.abs(values - [12.004, 3.002, 0.8]) < [0.01, 0.01, 0.002])
