"""`frame measure`: a stored scan file measured offline gives the recorded evidence values."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import open3d as o3d
from typer.testing import CliRunner

from app.cli import cli
from app.domain.episode import events as ev
from app.domain.metrology.scan import scan_from_bytes, scan_to_bytes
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


def test_raw_ljx_batch_profiles_import_and_measure_like_the_scan_they_came_from(
        tmp_path: Path) -> None:
    from app.domain.episode.measurement import initial_plan
    from app.domain.metrology.ljx import LjxBatch, encode_ljx_batch
    from app.sim.cell import SimCell
    from app.sim.profiler import ProfilerModel
    from app.sim.world import SimWorld, new_part
    from tests.factories import cube_index, spec_document, specimen_document

    world = SimWorld(tmp_path / "w.sqlite")
    world.place(new_part("P", spec_document(), specimen_document(), "B-up.E-left", 3))
    plan = initial_plan(cube_index(), "face_B", ["H5-DIA"])
    hm = SimCell(world, ProfilerModel()).scan("P", plan, "c1")[0]   # no sweep jitter
    invalid = np.int32(np.uint32(0x80000001).view(np.int32))
    raw = np.where(np.isfinite(hm.height), np.round(hm.height * 1e5), invalid).astype(np.int32)
    n = hm.shape[0]
    batch = LjxBatch(x_start=round(hm.meta.origin_u_mm * 1e5), x_pitch=2500, height_raw=raw,
                     trigger_count=np.arange(n, dtype=np.uint32),
                     encoder_count=np.arange(n, dtype=np.int32))
    dump = tmp_path / "batch.bin"
    dump.write_bytes(encode_ljx_batch(batch))
    out = tmp_path / "imported.npz"
    w = hm.meta
    r = CliRunner().invoke(cli, ["import-ljx", str(dump), str(out), "--region", "face_B",
                                 "--pitch-v-mm", str(w.pitch_v_mm), "--origin-v-mm",
                                 str(w.origin_v_mm), "--z-center-mm", str(w.z_center_mm),
                                 "--z-range-mm", str(w.z_range_mm), "--calibration-id",
                                 "sim-cal-1"])
    assert r.exit_code == 0, r.output
    assert f"{n} profiles x {hm.shape[1]} points" in r.output
    spec = str(SPECS / "cube-l1.yaml")
    direct = tmp_path / "direct.npz"
    direct.write_bytes(scan_to_bytes(hm))
    values = []
    for path in (direct, out):
        js = CliRunner().invoke(cli, ["measure", "--spec", spec, "--scan", str(path), "--json",
                                      "--requirement", "H5-DIA", "--no-pose-sync"])
        assert js.exit_code == 0, js.output
        [m] = json.loads(js.output)["measurements"]
        assert m["admissible"], m
        values.append(m["value_mm"])
    assert abs(values[0] - values[1]) < 1e-4       # 0.01 µm quantization of the device units
    bad = tmp_path / "bad.bin"
    bad.write_bytes(dump.read_bytes()[:1000])
    r = CliRunner().invoke(cli, ["import-ljx", str(bad), str(out), "--region", "face_B",
                                 "--pitch-v-mm", "0.025", "--z-center-mm", "-3",
                                 "--z-range-mm", "8.5"])
    assert r.exit_code != 0
