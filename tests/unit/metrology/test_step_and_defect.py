"""Step height, host-only flatness on a stepped face, and recessed-defect depth.

Truth (part frame, 30 × 20 mm face placed 0.21 / -0.17 mm off, yawed 0.4°, tilted 0.1° / -0.07°,
1 µm noise, 25 µm pitch, Z window -4 … +1 mm): the face beyond u = 16 is a lower tread
3.002 mm below the host; a Ø4 through hole at (8, 10). A paraboloid dent 40 µm deep and 0.6 mm
in radius sits at (10, 4) when stated. Bounds: step height 2 µm, defect depth 5 µm.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import pytest
from synthetic import Acquisition, Dent, Face, region_of, render

from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    HoleGeometry,
    Measurement,
    MeasurementTask,
    StepGeometry,
)

STEP = StepGeometry("S", "u", 16.0, 3.002)
FACE = Face(30.0, 20.0, holes=(HoleGeometry("H", 8.0, 10.0, 4.0, None),), steps=(STEP,))
REGION = region_of(replace(FACE, steps=(replace(STEP, height_mm=3.0),)))
DENT = Dent(10.0, 4.0, 0.6, 0.040)
ACQ = Acquisition(z_low_mm=-4.0)
TASKS = (
    MeasurementTask("S-H", "step_height", "S"),
    MeasurementTask("FLAT", "flatness", None, ("A",)),
    MeasurementTask("DENT", "defect_depth", None),
    MeasurementTask("H-POS", "true_position", "H"),
)
STEP_BOUND_MM = 0.002
DEFECT_BOUND_MM = 0.005


@cache
def records(dented: bool, axis: str = "u") -> dict[str, Measurement]:
    face, region = FACE, REGION
    if axis == "v":
        step = StepGeometry("S", "v", 12.0, 3.002)
        face = replace(face, steps=(step,))
        region = replace(region, steps=(replace(step, height_mm=3.0),))
    if dented:
        face = replace(face, dents=(DENT,))
    result = measure_region(render(face, acq=ACQ), region, TASKS)
    assert result.common_failures == ()
    return {m.requirement_id: m for m in result.measurements}


@pytest.mark.parametrize("axis", ["u", "v"])
def test_step_height_is_the_median_offset_between_host_and_tread(axis: str) -> None:
    record = records(False, axis)["S-H"]
    assert record.admissible, record.failures
    assert abs(record.value_mm - 3.002) < STEP_BOUND_MM


def test_a_stepped_face_keeps_its_datums_and_host_only_flatness() -> None:
    # Datums B and C are found along the host region only; the tread is not host form error:
    # an ideal host reads the 1 µm noise band (≈ 5 µm), nowhere near the 3 mm step.
    found = records(False)
    assert found["H-POS"].admissible and found["H-POS"].value_mm < 0.010
    assert found["FLAT"].admissible and found["FLAT"].value_mm < 0.006


def test_defect_depth_is_the_deepest_robust_dent() -> None:
    record = records(True)["DENT"]
    assert record.admissible
    assert abs(record.value_mm - DENT.depth_mm) < DEFECT_BOUND_MM


def test_an_undented_face_reads_about_zero_and_never_negative() -> None:
    # Noise over a whole 3 × 3 patch reaches ~1 sigma below the plane: 0 <= value < 3 µm.
    record = records(False)["DENT"]
    assert record.admissible and 0.0 <= record.value_mm < 0.003
