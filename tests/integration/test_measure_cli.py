"""`frame measure`: a stored scan file measured offline gives the recorded evidence values."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import open3d as o3d
from typer.testing import CliRunner

from app.cli import cli
from app.domain.episode import events as ev
from app.domain.metrology.scan import scan_from_bytes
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
    spec = str(SPECS / "cube-l1.yaml")
    out = CliRunner().invoke(cli, ["measure", "--spec", spec, "--scan", str(scan)])
    assert out.exit_code == 0, out.output
    lines = {ln.split()[0]: ln for ln in out.output.splitlines() if ln.strip()}
    for e in admitted:
        assert f"{e.value_mm:.4f}" in lines[e.requirement] and "ADMITTED" in lines[e.requirement]
    js = CliRunner().invoke(cli, ["measure", "--spec", spec, "--scan", str(scan), "--json",
                                  "--requirement", "H5-DEPTH"])
    assert js.exit_code == 0, js.output
    doc = json.loads(js.output)
    [depth] = doc["measurements"]
    recorded = next(e for e in admitted if e.requirement == "H5-DEPTH")
    assert depth["value_mm"] == recorded.value_mm and depth["admissible"] is True
    assert doc["region"] == "face_B" and depth["failures"] == []
    bad = CliRunner().invoke(cli, ["measure", "--spec", spec, "--scan", str(scan),
                                   "--region", "face_Q"])
    assert bad.exit_code != 0 and "unknown region" in bad.output
    wrong = CliRunner().invoke(cli, ["measure", "--spec", spec, "--scan", str(scan),
                                     "--requirement", "H1-DIA"])
    assert wrong.exit_code != 0 and "not requirements on face_B: H1-DIA" in wrong.output

    ply = tmp_path / "scan.ply"
    out = CliRunner().invoke(cli, ["export-scan", str(scan), str(ply)])
    assert out.exit_code == 0, out.output
    hm, _ = scan_from_bytes(scan.read_bytes())
    cloud = o3d.io.read_point_cloud(str(ply))
    points = np.asarray(cloud.points)
    assert len(points) == int(np.isfinite(hm.height).sum()) > 100_000
    assert abs(float(np.median(points[:, 2]))) < 0.05     # mostly host surface, w ≈ 0 mm
