"""Every operator of the library runs in the episode pipeline: the validation cube, end to end."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from app.domain.episode import events as ev
from app.domain.episode.replay import replay
from app.domain.spec import SpecIndex, parse_specification
from app.harness import SPECS, InProcessCell, spec_document
from app.sim.specimen import parse_specimen, reference_values
from tests.cell import of_type

pytestmark = pytest.mark.slow

# The error each operator must stay within in the simulated cell (mm), per characteristic.
BOUND = {"diameter": 0.008, "outer_diameter": 0.008, "inner_diameter": 0.008, "depth": 0.003,
         "seat_depth": 0.003, "inner_depth": 0.003, "groove_depth": 0.003,
         "step_height": 0.003, "groove_length": 0.010, "groove_width": 0.010,
         "true_position": 0.015, "coaxiality": 0.015, "spacing": 0.010, "flatness": 0.006,
         "parallelism": 0.006, "defect_depth": 0.004, "consistency": 0.004}


def test_full_inspection_of_the_validation_cube_uses_every_operator(tmp_path: Path) -> None:
    index = SpecIndex(parse_specification(spec_document("validation-cube")))
    specimen = yaml.safe_load((SPECS / "validation-cube.specimen.yaml").read_text())
    ref = reference_values(index, parse_specimen(specimen, index))
    cell = InProcessCell(tmp_path)
    try:
        ep = cell.run(cell.start("WO-VC", spec="validation-cube", specimen=specimen,
                                 instruction="full inspection"), max_steps=800)
        service = cell.container.service
        assert ep.state.order is not None
        audit = replay(service.context(ep.state.order.specification), ep.events,
                       service.load_scans)
    finally:
        cell.close()
    assert ep.state.outcome == "PASS"
    assert audit.divergences == ()      # fused two-sweep acquisitions re-derive exactly too
    values = {e.requirement: e.value_mm for e in of_type(ep, ev.EvidenceAdmitted)}
    values |= {e.requirement: e.value_mm for e in of_type(ep, ev.RelationEvaluated)}
    assert set(values) == set(index.requirements)
    seen = {index.requirements[r].characteristic for r in values}
    assert seen == set(BOUND)
    for rid, value in values.items():
        c = index.requirements[rid].characteristic
        assert abs(value - ref[rid]) <= BOUND[c], (rid, value, ref[rid])
    # deep recesses were planned with two sweep directions, fused into one measurement
    two = {e.payload["region"] for e in of_type(ep, ev.ActionDispatched)
           if e.action == "Scan" and e.payload["plan"]["directions"] == 2}
    assert two == {"face_A", "face_D", "face_F"}
    assert all(e.reverse_scan_sha256 for e in of_type(ep, ev.ScanAcquired)
               if e.region in two)
