"""The cell configuration: the shipped sim cell validates; every misconfiguration names its path."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from app.cell.config import (
    CellConfigInvalid,
    Pose,
    Workspace,
    load_cell_config,
    parse_cell_config,
)

SIM = Path(__file__).resolve().parents[2] / "specs" / "cells" / "sim.yaml"


@pytest.fixture
def doc() -> dict[str, Any]:
    return dict(yaml.safe_load(SIM.read_text(encoding="utf-8")))


def errors_of(document: dict[str, Any]) -> list[tuple[str, str]]:
    with pytest.raises(CellConfigInvalid) as info:
        parse_cell_config(document, "cell.yaml")
    return info.value.errors


def test_the_shipped_sim_cell_is_valid_and_all_sim() -> None:
    cell = load_cell_config(SIM)
    assert cell.cell_id == "sim"
    assert set(cell.backends().values()) <= {"sim", "none"}
    assert cell.poses.look["cube"]["look_top"].as_list() == [400, 0, 450, 180, 0, 0]
    h = cell.calibration.table_homography
    assert h is not None and h.as_array().shape == (3, 3)


def test_switching_a_device_to_its_real_backend_is_configuration_only(
        doc: dict[str, Any]) -> None:
    doc["devices"]["manipulator"].update(backend="xarm", host="10.0.0.5")
    doc["devices"]["vla"] = {"backend": "openpi", "url": "ws://10.0.0.9:8000"}
    doc["devices"]["profiler"] = {"backend": "ljx8000", "library_path": "/opt/keyence/libljx8.so",
                                  "host": "10.0.0.7"}
    cell = parse_cell_config(doc)
    assert cell.backends()["manipulator"] == "xarm" and cell.backends()["vla"] == "openpi"
    assert cell.devices.profiler.library_path == Path("/opt/keyence/libljx8.so")


@pytest.mark.parametrize("mutate, path, words", [
    (lambda d: d["poses"]["bins"]["pass"].update(z=5), "(root)", "poses.bins.pass: z = 5.0"),
    (lambda d: d["poses"]["look"]["cube"]["look_top"].update(x=900), "(root)",
     "poses.look.cube.look_top: x = 900.0"),
    (lambda d: d["devices"].update(profiler={"backend": "ljx8000"}), "devices.profiler",
     "library_path"),
    (lambda d: d["devices"].update(vla={"backend": "openpi", "url": "http://x:8000"}),
     "devices.vla.url", "not a websocket URL"),
    (lambda d: d["devices"].update(vlm={"backend": "openai"}), "devices.vlm", "base_url"),
    (lambda d: d["devices"]["manipulator"].update(workspace={"x": [5, 1], "y": [0, 1],
                                                             "z": [0, 1]}),
     "devices.manipulator.workspace", "lower limit 5.0 must be below"),
    (lambda d: d["poses"]["bins"].pop("no_pass"), "poses.bins", "no_pass bin pose is missing"),
    (lambda d: d["poses"]["bins"].pop("review"), "poses.bins", "review bin pose is missing"),
    (lambda d: d["poses"]["scan"]["end"].update(x=600, y=-120), "poses.scan", "does not run "
     "along y"),
    (lambda d: d["calibration"]["wrist_hand_eye"].update(
        matrix=[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]),
     "calibration.wrist_hand_eye.matrix", "not orthonormal"),
    (lambda d: d["calibration"]["table_homography"].update(
        matrix=[[1, 2, 3], [2, 4, 6], [0, 0, 1]]), "calibration.table_homography.matrix",
     "singular"),
    (lambda d: d["devices"].update(profiler={"backend": "ljx8000", "library_path": "/l.so",
                                             "head": "LJ-X8080"}),
     "devices.profiler", "give the LJ-X8080's selectable Z ranges"),
    (lambda d: d["devices"].update(profiler={"backend": "sim",
                                             "z_ranges": [[20, 1000], [40, 500]]}),
     "devices.profiler", "listed full range first"),
    (lambda d: d["devices"]["wrist_camera"].update(flush_frames=-1),
     "devices.wrist_camera.flush_frames", "greater than or equal to 0"),
    (lambda d: d["poses"]["scan"].update(sync_output=16), "poses.scan.sync_output",
     "less than or equal to 15"),
    (lambda d: d["poses"]["scan"].update(pose_log_hz=100), "poses.scan.pose_log_hz",
     "Extra inputs"),
    (lambda d: d.update(cell_id="bad id!"), "cell_id", "pattern"),
    (lambda d: d["devices"]["manipulator"].update(speed=5), "devices.manipulator.speed",
     "Extra inputs"),
])
def test_misconfiguration_is_named_by_its_path(doc: dict[str, Any], mutate: Any, path: str,
                                               words: str) -> None:
    broken = copy.deepcopy(doc)
    mutate(broken)
    errors = errors_of(broken)
    assert any(p == path and words in msg for p, msg in errors), errors


def test_a_file_that_is_not_yaml_is_named(tmp_path: Path) -> None:
    bad = tmp_path / "cell.yaml"
    bad.write_text("devices: [unclosed", encoding="utf-8")
    with pytest.raises(CellConfigInvalid, match=str(bad)):
        load_cell_config(bad)


def test_workspace_violation_names_the_axis_and_limits() -> None:
    box = Workspace(x=(0, 100), y=(-50, 50), z=(10, 200))
    assert box.violation(Pose(x=50, y=0, z=100)) is None
    assert box.violation(Pose(x=50, y=60, z=100)) == "y = 60.0 mm is outside [-50.0, 50.0]"


def test_a_rotated_hand_eye_transform_is_accepted(doc: dict[str, Any]) -> None:
    c, s = np.cos(0.3), np.sin(0.3)
    doc["calibration"]["wrist_hand_eye"]["matrix"] = [[c, -s, 0, 1], [s, c, 0, 2], [0, 0, 1, 3],
                                                      [0, 0, 0, 1]]
    cell = parse_cell_config(doc)
    assert cell.calibration.wrist_hand_eye is not None
    np.testing.assert_allclose(cell.calibration.wrist_hand_eye.as_array()[:3, 3], [1, 2, 3])


def test_the_model_and_segmenter_budgets_come_from_the_cell_config(tmp_path: Path) -> None:
    from app.catalog import Catalog
    from app.cell.config import SegmenterDevice, VlmDevice
    from app.cell.segmentation import SegmentationClient
    from app.ledger import FileBlobStore, Ledger
    from app.workers.vlm import VlmModels

    ledger = Ledger(f"sqlite:///{tmp_path / 'l.sqlite'}")
    try:
        models = VlmModels.from_device(
            VlmDevice(backend="openai", base_url="http://127.0.0.1:1/v1", max_retries=5,
                      max_reasks=4), FileBlobStore(tmp_path / "b"), Catalog(ledger))
        assert (models.grounder.max_retries, models.grounder.max_reasks) == (5, 4)
        models.close()
    finally:
        ledger.dispose()
    seg = SegmentationClient(SegmenterDevice(backend="http", url="http://127.0.0.1:1",
                                             max_retries=3, min_score=0.8))
    assert (seg.max_retries, seg.min_score) == (3, 0.8)
    seg.close()
