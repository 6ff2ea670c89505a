"""`frame measure`: a stored scan file measured offline gives the recorded evidence values."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from app.cli import cli
from app.domain.episode import events as ev
from tests.cell import InProcessCell, of_type
from tests.factories import SPECS


def test_measuring_a_stored_scan_offline_reproduces_the_admitted_values(tmp_path: Path) -> None:
    cell = InProcessCell(tmp_path)
    try:
        ep = cell.run(cell.start("WO-M"))
        admitted = [e for e in of_type(ep, ev.EvidenceAdmitted) if e.region == "face_B"]
        scan = tmp_path / "scan.npz"
        scan.write_bytes(cell.container.blobs.get(admitted[0].scan_sha256))
    finally:
        cell.close()
    out = CliRunner().invoke(cli, ["measure", str(scan), str(SPECS / "cube-l1.yaml"), "face_B"])
    assert out.exit_code == 0, out.output
    lines = {ln.split()[0]: ln for ln in out.output.splitlines() if ln.strip()}
    for e in admitted:
        assert f"{e.value_mm:.4f}" in lines[e.requirement] and "ADMITTED" in lines[e.requirement]
    bad = CliRunner().invoke(cli, ["measure", str(scan), str(SPECS / "cube-l1.yaml"), "face_Q"])
    assert bad.exit_code != 0 and "unknown region" in bad.output
