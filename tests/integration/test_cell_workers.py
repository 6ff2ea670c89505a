"""The real-cell robot and profiler handlers against the protocol fakes, and their wiring.

Each handler is called with a hand-made ClaimedCommand, as the worker loop would: the xArm fakes
speak the SDK's Modbus-TCP (each on its own 127/8 address), the cameras are librealsense software
devices fed from a thread, the policy is the scripted openpi server, and the profiler is the
LJX8_IF fake compiled from C. One test runs the production Worker on a real ledger (SQLite and
PostgreSQL) to show an arm fault becoming a recorded ActionFailed.
"""

from __future__ import annotations

import math
import struct
import threading
import time
from collections.abc import Iterator
from dataclasses import replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from app.bootstrap import Settings, bootstrap
from app.cell.config import CameraDevice, CellConfig, Pose, load_cell_config, parse_cell_config
from app.cell.devices import DeviceFault
from app.cell.ljx import LjxProfiler
from app.cell.openpi import OpenPiClient
from app.cell.profiler import CellProfiler
from app.cell.realsense import RealSenseCamera
from app.cell.robot import CellRobot
from app.cell.workers import OnDemandArm, OnDemandCamera, cell_handlers
from app.cli import cli
from app.domain.acquisition import AcquisitionPlan, ZWindow
from app.domain.episode import events as ev
from app.domain.episode.measurement import plan_to_dict
from app.domain.metrology.scan import ReturnCode, scan_from_bytes
from app.domain.metrology.sweep import synchronize_sweep
from app.harness import InProcessCell
from app.ledger import ClaimedCommand, MemoryBlobStore
from app.processes import free_port
from app.workers.main import handlers_for
from app.workers.runner import DeviceError
from tests.cell import of_type
from tests.fakes.ljx import build_fake_ljx, serve_fake_ljx
from tests.fakes.ljx_scene import LjxSceneServer
from tests.fakes.openpi_server import OpenPiServer, ScriptedPolicy
from tests.fakes.realsense import SoftwareD435i, StreamModel
from tests.fakes.xarm_controller import FakeXArm

REPO = Path(__file__).resolve().parents[2]
SIM_CELL = REPO / "specs" / "cells" / "sim.yaml"
W, H, FPS = 96, 72, 30
STREAM = StreamModel(W, H, fx=80.5, fy=81.0, ppx=47.25, ppy=35.75)
HORIZON = 3
POINTS, X_START, X_PITCH = 400, -500_000, 5_000       # 0.01 µm: X from -5 mm, 50 µm pitch
SPECIALS = (ReturnCode.ALARM, ReturnCode.INVALID, ReturnCode.DEAD_ZONE,
            ReturnCode.NOT_PROCESSED)

CAPTURE_S = 10.0        # a capture that is expected to succeed waits at most this long


def colour_pattern(n: int) -> np.ndarray:
    """A different RGB image per frame number."""
    v, u = np.mgrid[0:H, 0:W]
    return np.stack([(u * 2 + n) % 256, (v * 3 + 7 * n) % 256,
                     (u + v + 11 * n) % 256], axis=-1).astype(np.uint8)


def policy_pose(n: int, i: int) -> list[float]:
    """The action the test policy answers as row i of its n-th chunk: TCP pose + gripper
    (open through the first chunk, closed from the second: each toggle waits for the G2)."""
    return [350.0 + 10 * n + 5 * i, -20.0 + 20 * i, 300.0, 180.0, 0.0, 10.0 * i,
            0.9 if n >= 2 else 0.1]


class PosePolicyServer(OpenPiServer):
    """The scripted server answering workspace poses in our action convention."""

    def _infer(self, frame: bytes | str, connection: int) -> dict[str, Any]:
        result = super()._infer(frame, connection)
        n = int(result["actions"][0, 0] // 1000)
        result["actions"] = np.array([policy_pose(n, i) for i in range(HORIZON)],
                                     dtype=np.float32)
        return result


def claimed(type_: str, payload: dict[str, Any], attempt: int = 1,
            command_id: str = "ep-1.c0001") -> ClaimedCommand:
    """A command as the ledger hands it to a worker."""
    return ClaimedCommand(command_id=command_id, stream_id="episode-ep-1", role="robot",
                          type=type_, payload={"episode_id": "ep-1", **payload},
                          lease_token="t", lease_expires_at=datetime.now(UTC), attempt=attempt)


def move_targets(fake: FakeXArm) -> list[tuple[list[float], float]]:
    """Every MOVE_LINE the fake received: ([x, y, z mm, roll, pitch, yaw deg], speed mm/s)."""
    out = []
    for r in fake.requests:
        if r.name == "MOVE_LINE":
            v = struct.unpack("<10f", r.params[:40])
            out.append(([*v[:3], *(math.degrees(a) for a in v[3:6])], v[6]))
    return out


def close_to(a: list[float], b: list[float], tol: float = 1e-3) -> bool:
    """Poses equal up to float32 and angle wrap-around."""
    return all(abs(math.remainder(x - y, 360.0) if k >= 3 else x - y) <= tol
               for k, (x, y) in enumerate(zip(a, b, strict=True)))


def cell_document(**devices: dict[str, Any]) -> dict[str, Any]:
    """specs/cells/sim.yaml with device sections replaced."""
    doc = yaml.safe_load(SIM_CELL.read_text(encoding="utf-8"))
    for name, section in devices.items():
        doc["devices"][name] = {**doc["devices"][name], **section}
    return dict(doc)


def arm_section(fake: FakeXArm, **extra: Any) -> dict[str, Any]:
    return {"backend": "xarm", "host": fake.host, "connect_timeout_s": 2.0,
            "motion_timeout_s": 10.0, "speed_mm_s": 200.0, **extra}


# ---- the robot role -----------------------------------------------------------------------


class Feeder:
    """Feeds both software cameras a new frame pair every 1/60 s from a thread."""

    def __init__(self, cameras: list[SoftwareD435i]) -> None:
        self.cameras, self.n = cameras, 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="sw-feeder")
        self._thread.start()

    def _run(self) -> None:
        depth = np.full((H, W), 3000, dtype=np.uint16)
        while not self._stop.wait(1 / 60):
            self.n += 1
            for cam in self.cameras:
                cam.feed(self.n, colour_pattern(self.n), depth)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()


@pytest.fixture(scope="module")
def manipulator() -> Iterator[FakeXArm]:
    with FakeXArm(time_factor=0.01) as fake:
        fake.gripper_travel_s = 0.01
        yield fake


@pytest.fixture(scope="module")
def policy() -> Iterator[PosePolicyServer]:
    server = PosePolicyServer(ScriptedPolicy(done_after={"flip the cube backward": 2},
                                             horizon=HORIZON, state_dim=7))
    server.start()
    yield server
    server.stop()


@pytest.fixture(scope="module")
def robot_cell(manipulator: FakeXArm, policy: PosePolicyServer) -> CellConfig:
    return parse_cell_config(cell_document(
        manipulator=arm_section(manipulator, gripper="g2"),
        wrist_camera={"backend": "realsense", "width": W, "height": H, "fps": FPS,
                      "serial": "SW-WRIST"},
        top_camera={"backend": "realsense", "width": W, "height": H, "fps": FPS,
                    "serial": "SW-TOP"},
        vla={"backend": "openpi", "url": policy.url, "control_hz": 200.0,
             "connect_timeout_s": 2.0, "skill_time_limits_s": {"spin": 0.4}}))


@pytest.fixture(scope="module")
def cameras() -> Iterator[tuple[RealSenseCamera, RealSenseCamera]]:
    wrist_dev = SoftwareD435i(color=STREAM, depth=STREAM, fps=FPS, serial="SW-WRIST")
    top_dev = SoftwareD435i(color=STREAM, depth=STREAM, fps=FPS, serial="SW-TOP")
    feeder = Feeder([wrist_dev, top_dev])
    wrist = top = None
    try:
        section = CameraDevice(backend="realsense", width=W, height=H, fps=FPS)
        # frames come from a feeder thread: a generous deadline, so a busy host's scheduling
        # never reads as a camera that sent nothing
        wrist = RealSenseCamera("wrist_camera", section, device=wrist_dev.device,
                                capture_timeout_s=CAPTURE_S)
        top = RealSenseCamera("top_camera", section, device=top_dev.device,
                              capture_timeout_s=CAPTURE_S)
        yield wrist, top
    finally:
        for cam in (wrist, top):
            if cam is not None:
                cam.close()
        feeder.stop()


@pytest.fixture(scope="module")
def robot(robot_cell: CellConfig, cameras: tuple[RealSenseCamera, RealSenseCamera]
          ) -> Iterator[tuple[CellRobot, MemoryBlobStore]]:
    blobs = MemoryBlobStore()
    arm = OnDemandArm("manipulator", robot_cell.devices.manipulator)
    client = OpenPiClient(robot_cell.devices.vla)
    robot = CellRobot(robot_cell, arm, cameras[0], cameras[1], client, blobs,
                      family_of=lambda rev: {"rev-cube": "cube"}[rev], settle_s=0.0)
    yield robot, blobs
    robot.close()       # what a stopping worker does: policy, cameras, arm (each idempotent)


def test_look_moves_to_the_calibrated_pose_and_stores_the_wrist_frame_as_png(
        robot: tuple[CellRobot, MemoryBlobStore], manipulator: FakeXArm,
        robot_cell: CellConfig) -> None:
    handler, blobs = robot
    event = handler.look(claimed("Look", {"specification": "rev-cube", "view": "look_left",
                                          "round": 1, "part_serial": "P-1",
                                          "target_slots": ["west"]}))
    assert isinstance(event, ev.LookObserved)
    want = robot_cell.poses.look["cube"]["look_left"].as_list()
    assert close_to(move_targets(manipulator)[-1][0], want)
    assert close_to(manipulator.pose, want, tol=0.01)
    image = cv2.cvtColor(cv2.imdecode(np.frombuffer(blobs.get(event.image_sha256), np.uint8),
                                      cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)
    np.testing.assert_array_equal(image, colour_pattern(event.provenance["frame_number"]))
    assert event.backend == "xarm+realsense" and event.view == "look_left"
    assert event.provenance["intrinsics"]["fx"] == pytest.approx(80.5)
    assert event.provenance["pose"]["pitch"] == -35


def test_look_names_a_family_or_view_without_calibrated_poses(
        robot: tuple[CellRobot, MemoryBlobStore]) -> None:
    handler, _ = robot
    handler.family_of = lambda rev: "bracket"
    try:
        with pytest.raises(DeviceError, match="no LOOK poses for part family 'bracket'"):
            handler.look(claimed("Look", {"specification": "x", "view": "look_top", "round": 1}))
    finally:
        handler.family_of = lambda rev: "cube"
    with pytest.raises(DeviceError, match="poses.look.cube has no pose for view 'look_back'"):
        handler.look(claimed("Look", {"specification": "x", "view": "look_back", "round": 1}))


def test_reorient_runs_the_policy_to_done_sending_its_poses_in_order(
        robot: tuple[CellRobot, MemoryBlobStore], manipulator: FakeXArm,
        policy: PosePolicyServer) -> None:
    handler, _ = robot
    before, served = len(move_targets(manipulator)), len(policy.requests)
    event = handler.reorient(claimed("Reorient", {"skill": "flip_backward",
                                                  "prompt": "flip the cube backward"}))
    assert isinstance(event, ev.ReorientCompleted)
    assert (event.reported, event.provenance["status"]) == ("succeeded", "done")
    assert (event.provenance["requests"], event.provenance["actions"]) == (2, 2 * HORIZON)
    sent = [pose for pose, _ in move_targets(manipulator)[before:]]
    want = [policy_pose(n, i)[:6] for n in (1, 2) for i in range(HORIZON)]
    assert len(sent) == len(want) and all(close_to(a, b) for a, b in zip(sent, want,
                                                                         strict=True))
    assert [r.prompt for r in policy.requests[served:]] == ["flip the cube backward"] * 2
    assert manipulator.gripper_mm == pytest.approx(0.0, abs=0.5)   # the second chunk closed


def test_reorient_that_the_policy_never_ends_fails_after_the_time_limit(
        robot: tuple[CellRobot, MemoryBlobStore]) -> None:
    handler, _ = robot
    started = time.monotonic()
    event = handler.reorient(claimed("Reorient", {"skill": "spin", "prompt": "spin forever"}))
    took = time.monotonic() - started
    assert isinstance(event, ev.ReorientCompleted)
    assert (event.reported, event.provenance["status"]) == ("failed", "time_limit")
    assert "0.4 s" in event.provenance["detail"]
    # the limit is checked before each action; the action in progress (a move and a gripper
    # wait, ~0.7 s on the fake) finishes first: never early, and never a hang
    assert 0.4 <= took < 30.0


def test_reorient_fails_on_a_policy_error_frame(robot: tuple[CellRobot, MemoryBlobStore],
                                                policy: PosePolicyServer) -> None:
    handler, _ = robot
    policy.policy.fail_on = {len(policy.requests) + 1}
    event = handler.reorient(claimed("Reorient", {"skill": "flip_backward",
                                                  "prompt": "flip the cube backward"}))
    assert isinstance(event, ev.ReorientCompleted)
    assert (event.reported, event.provenance["status"]) == ("failed", "failed")
    assert "injected policy failure" in event.provenance["detail"]


def test_a_redelivered_reorient_sends_no_motion(robot: tuple[CellRobot, MemoryBlobStore],
                                                manipulator: FakeXArm) -> None:
    handler, _ = robot
    before = manipulator.motion_count()
    event = handler.reorient(claimed("Reorient", {"skill": "flip_backward"}, attempt=2))
    assert isinstance(event, ev.ReorientInterrupted) and "attempt 2" in event.reason
    assert manipulator.motion_count() == before


def test_sort_moves_to_the_bin_and_opens_the_gripper(
        robot: tuple[CellRobot, MemoryBlobStore], manipulator: FakeXArm,
        robot_cell: CellConfig) -> None:
    handler, _ = robot
    event = handler.sort(claimed("Sort", {"bin": "no_pass", "outcome": "FAIL"}))
    assert isinstance(event, ev.PartSorted) and event.bin == "no_pass"
    assert close_to(manipulator.pose, robot_cell.poses.bins["no_pass"].as_list(), tol=0.01)
    assert manipulator.gripper_mm == pytest.approx(84.0, abs=0.5)


def test_an_arm_error_mid_sort_propagates_as_a_device_fault(
        robot_cell: CellConfig, cameras: tuple[RealSenseCamera, RealSenseCamera]) -> None:
    with FakeXArm(time_factor=0.01) as fake:
        cfg = robot_cell.model_copy(update={"devices": robot_cell.devices.model_copy(update={
            "manipulator": robot_cell.devices.manipulator.model_copy(update={
                "host": fake.host})})})
        arm = OnDemandArm("manipulator", cfg.devices.manipulator)
        handler = CellRobot(cfg, arm, cameras[0], cameras[1], OpenPiClient(cfg.devices.vla),
                            MemoryBlobStore(), family_of=lambda rev: "cube")
        try:
            fake.fail_next_motion(31, at_fraction=0.5)
            with pytest.raises(DeviceFault) as caught:
                handler.sort(claimed("Sort", {"bin": "pass", "outcome": "PASS"}))
            assert caught.value.code == 31 and "Collision" in str(caught.value)
            assert "RS485_RTU" not in fake.names()     # the gripper was never commanded
        finally:
            arm.close()


def test_an_arm_fault_in_the_worker_loop_is_recorded_as_action_failed(
        ledger_url: str, tmp_path: Path, robot_cell: CellConfig,
        cameras: tuple[RealSenseCamera, RealSenseCamera]) -> None:
    cell = InProcessCell(tmp_path, database_url=ledger_url)
    with FakeXArm(time_factor=0.01) as fake:
        cfg = robot_cell.model_copy(update={"devices": robot_cell.devices.model_copy(update={
            "manipulator": robot_cell.devices.manipulator.model_copy(update={
                "host": fake.host})})})
        arm = OnDemandArm("manipulator", cfg.devices.manipulator)
        catalog = cell.container.catalog
        robot_worker = cell.workers["robot"]
        robot_worker.handlers = CellRobot(  # type: ignore[union-attr]
            cfg, arm, cameras[0], cameras[1], OpenPiClient(cfg.devices.vla),
            cell.container.blobs, family_of=lambda rev: catalog.get(rev).spec.family,
            settle_s=0.0).handlers()
        try:
            fake.fail_next_motion(31, at_fraction=0.3)
            episode_id = cell.start("WO-CELL-1")
            failed: list[ev.ActionFailed] = []
            for _ in range(50):
                for worker in cell.workers.values():
                    worker.run_once()
                failed = of_type(cell.container.service.read(episode_id), ev.ActionFailed)
                if failed:
                    break
            assert failed, "the faulted LOOK was never recorded"
            assert failed[0].action == "Look"
            assert failed[0].error.startswith("DeviceFault: manipulator: move to")
            assert "controller error 31" in failed[0].error
        finally:
            arm.close()
            cell.close()


# ---- the profiler role --------------------------------------------------------------------


@pytest.fixture(scope="module")
def ljx_library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_fake_ljx(tmp_path_factory.mktemp("ljx-workers"))


def scan_plan(directions: int) -> AcquisitionPlan:
    """A 40 mm patch at 2 kHz, 0.025 mm commanded pitch (50 mm/s), 2.5 mm lead."""
    return AcquisitionPlan(region_id="top", window=ZWindow(range_mm=8.5, center_mm=0.5,
                                                           f_max_hz=4000.0),
                           pitch_u_mm=0.05, pitch_v_mm=0.025, f_s_hz=2000.0, v_s_mm_s=50.0,
                           patch_u_mm=(-5.0, 5.0), patch_v_mm=(-20.0, 20.0), lead_mm=2.5,
                           directions=directions)


class StationScene:
    """What the head sees over the station: column 0 reads a tenth of the TCP's true v at the
    trigger (from the fake arm's motion record), column 3 + k the k-th special value, the
    rest a flat face at w = 0; the encoder input counts the sync output's rising edges."""

    def __init__(self, arm: FakeXArm, io: int) -> None:
        self.arm, self.io = arm, io

    def encoder_counts(self, times_s: np.ndarray) -> np.ndarray:
        return np.array([self.arm.rising_edges_before(self.io, float(t)) for t in times_s],
                        dtype=np.int32)

    def profiles(self, times_s: np.ndarray, x_mm: np.ndarray, z_center_mm: float,
                 z_range_mm: float) -> np.ndarray:
        out = np.zeros((len(times_s), len(x_mm)), dtype=np.int32)
        out[:, 0] = [round(0.1 * self.arm.pose_at(float(t))[1] / 1e-5) for t in times_s]
        for k in range(len(SPECIALS)):
            out[:, 3 + k] = -0x80000000 + k          # 0x80000000 + k as int32
        return out


def test_scan_sweeps_the_station_and_places_every_row_where_the_arm_was(
        ljx_library: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    port = free_port()
    with FakeXArm(time_factor=0.3, pose=(400.0, 0.0, 450.0, 180.0, 0.0, 0.0)) as fake, \
            LjxSceneServer(StationScene(fake, io=2)) as scene:
        serve_fake_ljx(monkeypatch, port, points=POINTS, x_start=X_START, x_pitch=X_PITCH,
                       scene=scene.endpoint)
        doc = cell_document(
            measurement_arm=arm_section(fake),
            profiler={"backend": "ljx8000", "library_path": str(ljx_library),
                      "host": "127.0.0.1", "command_port": port,
                      "high_speed_port": free_port(), "timeout_ms": 2000})
        doc["poses"]["scan"]["sync_output"] = 2
        cfg = parse_cell_config(doc)
        blobs = MemoryBlobStore()
        arm = OnDemandArm("measurement_arm", cfg.devices.measurement_arm)
        ljx = LjxProfiler("profiler", cfg.devices.profiler)
        plan = scan_plan(directions=2)
        try:
            event = CellProfiler(cfg, arm, ljx, blobs,
                                 face_centre=lambda rev, region: (0, 0)).scan(
                claimed("Scan", {"region": "top", "plan": plan_to_dict(plan),
                                 "specification": "S@1", "part_serial": "P-1"}))
            targets = move_targets(fake)
            edges = fake.output_edges(2)
        finally:
            ljx.close()
            arm.close()
    assert isinstance(event, ev.ScanAcquired) and event.reverse_scan_sha256 is not None
    assert event.backend == "xarm+ljx8000"
    # approach, sweep forward, approach (already there), sweep back; y runs along v
    station_x, z = cfg.poses.scan.start.x, cfg.poses.scan.start.z
    assert [(round(p[0], 3), round(p[1], 3), round(p[2], 3)) for p, _ in targets] == [
        (station_x, -22.5, z), (station_x, 22.5, z), (station_x, 22.5, z), (station_x, -22.5, z)]
    assert [round(s, 3) for _, s in targets][1::2] == [50.0, 50.0]
    # the sync output went on once per sweep, at the patch's leading edge, and off after it
    assert [v for _, v in edges] == [0, 1, 0, 0, 1, 0]
    # the arm's real speed: the fake runs motions in 0.3 of their commanded time
    row_pitch = 50.0 / 0.3 / plan.f_s_hz
    for sha, sweep, direction in zip(event.sweeps, event.provenance["sweeps"], (1, -1),
                                     strict=True):
        hm, extra = scan_from_bytes(blobs.get(sha))
        assert extra["requested_region"] == "top"
        kept = sweep["profiles_kept"]
        assert 100 < kept < sweep["profiles_received"]          # run-up and run-out dropped
        assert sweep["sync"]["output"] == 2
        assert sweep["sync"]["v_mm"] == pytest.approx(-20.05 if direction == 1 else 20.05)
        # the profile spans u -5 .. 14.95 mm; the columns over the patch's -5 .. 5 mm are kept
        assert hm.shape == (kept, 201) and hm.meta.direction == direction
        assert sweep["columns_kept"] == 201 and sweep["head_u_mm"] == 0.0
        assert hm.meta.pitch_u_mm == pytest.approx(X_PITCH * 1e-5)
        assert hm.meta.origin_u_mm == pytest.approx(X_START * 1e-5)
        assert (hm.meta.origin_v_mm, hm.meta.calibration_id) == (-20.0, cfg.cell_id)
        for k, code in enumerate(SPECIALS):
            assert np.all(hm.code[:, 3 + k] == code)
        assert int(np.count_nonzero(hm.code != ReturnCode.VALID)) == 4 * kept
        synced = synchronize_sweep(hm)
        assert synced.v_axis_mm is not None
        assert -20.0 - row_pitch <= synced.v_axis_mm[0] < synced.v_axis_mm[-1] <= 20.0 + row_pitch
        assert synced.v_axis_mm[-1] - synced.v_axis_mm[0] > 39.5
        # every row lies where the arm was when the profiler triggered it, to within the sync
        # edge's phase (half a row pitch) and the height word's 0.1 µm
        truth = 10.0 * hm.height[:, 0]
        error = synced.v_axis_mm - truth
        assert np.abs(error).max() <= 0.5 * row_pitch + 0.002, np.abs(error).max()


# ---- wiring -------------------------------------------------------------------------------


def test_the_sim_cell_config_gives_the_sim_handlers(tmp_path: Path) -> None:
    container = bootstrap(Settings(data_dir=tmp_path))
    try:
        sim = load_cell_config(SIM_CELL)
        for role in ("robot", "profiler", "model"):
            got = cell_handlers(role, sim, container)
            want = handlers_for(role, container)
            assert sorted(got) == sorted(want)
            assert {type(h.__self__) for h in got.values()} == \
                {type(h.__self__) for h in want.values()}  # type: ignore[attr-defined]
    finally:
        container.close()


def test_a_real_cell_config_gives_the_cell_handlers_without_contacting_a_device(
        tmp_path: Path, ljx_library: Path) -> None:
    doc = cell_document(
        manipulator={"backend": "xarm", "host": "127.0.0.9", "gripper": "g2"},
        wrist_camera={"backend": "realsense", "serial": "NOT-ATTACHED"},
        top_camera={"backend": "realsense", "serial": "NOT-ATTACHED-EITHER"},
        vla={"backend": "openpi", "url": f"ws://127.0.0.1:{free_port()}"},
        measurement_arm={"backend": "xarm", "host": "127.0.0.9"},
        profiler={"backend": "ljx8000", "library_path": str(ljx_library)})
    container = bootstrap(Settings(data_dir=tmp_path))
    try:
        cell = parse_cell_config(doc)
        started = time.monotonic()
        robot = cell_handlers("robot", cell, container)
        profiler = handlers_for("profiler", container, cell_config=cell)
        assert time.monotonic() - started < 30.0         # no connect timeout ran out
        assert sorted(robot) == ["Look", "Reorient", "Sort"]
        assert isinstance(robot["Look"].__self__, CellRobot)  # type: ignore[attr-defined]
        handler = robot["Look"].__self__  # type: ignore[attr-defined]
        assert isinstance(handler.wrist, OnDemandCamera)
        assert isinstance(profiler["Scan"].__self__, CellProfiler)  # type: ignore[attr-defined]
        with pytest.raises(ValueError, match="give only the cell configuration"):
            handlers_for("robot", container, "openai", cell_config=cell)
    finally:
        container.close()


@pytest.mark.parametrize(("devices", "named"), [
    ({"manipulator": {"backend": "xarm"}},
     "mixes simulated devices (wrist_camera, top_camera, vla) with real ones (manipulator: xarm)"),
    ({"manipulator": {"backend": "xarm"}, "wrist_camera": {"backend": "realsense"},
      "vla": {"backend": "openpi", "image_keys": {"observation/wrist_image": "wrist"}}},
     None),
    ({"profiler": {"backend": "ljx8000", "library_path": "/nonexistent/libljx.so"}},
     "mixes simulated devices (measurement_arm) with real ones (profiler: ljx8000)"),
])
def test_a_role_mixing_sim_and_real_devices_is_refused_naming_them(
        tmp_path: Path, devices: dict[str, dict[str, Any]], named: str | None) -> None:
    container = bootstrap(Settings(data_dir=tmp_path))
    try:
        cell = parse_cell_config(cell_document(**devices))
        role = "profiler" if "profiler" in devices else "robot"
        if named is None:     # the policy uses no top camera: a sim one is fine
            assert isinstance(cell_handlers(role, cell, container)["Look"].__self__,
                              CellRobot)  # type: ignore[attr-defined]
        else:
            with pytest.raises(ValueError, match=named.replace("(", r"\(").replace(")", r"\)")):
                cell_handlers(role, cell, container)
    finally:
        container.close()


def test_the_face_centre_lies_at_the_station_midpoint_and_the_head_over_the_patch() -> None:
    cfg = load_cell_config(SIM_CELL)   # sweep along +y, so +u runs along +x
    profiler = CellProfiler(cfg, None, None, MemoryBlobStore(),  # type: ignore[arg-type]
                            face_centre=lambda rev, region: (30.0, 25.0), u_offset_mm=1.5)
    plan = replace(scan_plan(1), patch_u_mm=(40.0, 50.0), patch_v_mm=(5.0, 45.0))
    at_centre = profiler.pose_at(25.0, plan, (30.0, 25.0))
    # head X = 0 over u = 45 (the patch centre), 1.5 mm along +u from the TCP: 13.5 mm in +x
    assert (at_centre.x, at_centre.y, at_centre.z) == (413.5, 0.0, 400.0)
    assert profiler.pose_at(45.0, plan, (30.0, 25.0)).y == pytest.approx(20.0)
    assert profiler.v_of(Pose(x=413.5, y=17.5, z=400), (30.0, 25.0)) == pytest.approx(42.5)
    along_x = cfg.model_copy(update={"poses": cfg.poses.model_copy(update={
        "scan": cfg.poses.scan.model_copy(update={
            "start": Pose(x=280, y=0, z=400), "end": Pose(x=520, y=0, z=400),
            "sweep_axis": "x"})})})
    swept_x = CellProfiler(along_x, None, None, MemoryBlobStore(),  # type: ignore[arg-type]
                           face_centre=lambda rev, region: (30.0, 25.0))
    pose = swept_x.pose_at(35.0, plan, (30.0, 25.0))
    assert (pose.x, pose.y) == (pytest.approx(410.0), pytest.approx(-15.0))  # +u is -y


def test_a_sweep_leaving_the_station_is_refused_before_anything_moves() -> None:
    cfg = load_cell_config(SIM_CELL)   # the station reaches 120 mm either side
    profiler = CellProfiler(cfg, None, None, MemoryBlobStore(),  # type: ignore[arg-type]
                            face_centre=lambda rev, region: (0.0, -100.0))
    with pytest.raises(DeviceError, match=r"reaches 122.5 mm from the face centre v = -100 mm"):
        profiler.scan(claimed("Scan", {"region": "top", "plan": plan_to_dict(scan_plan(1)),
                                       "specification": "S@1", "part_serial": "P-1"}))


def test_frame_worker_reads_the_cell_config_from_the_option_or_the_environment(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bad = tmp_path / "cell.yaml"
    doc = cell_document(vla={"backend": "openpi", "url": "http://policy:8000"})
    bad.write_text(yaml.safe_dump(doc), encoding="utf-8")
    runner = CliRunner()
    out = runner.invoke(cli, ["worker", "--role", "robot", "--cell", str(bad),
                              "--data-dir", str(tmp_path)])
    assert out.exit_code == 2
    assert f"{bad}: not a valid cell configuration" in out.output
    assert "devices.vla.url" in out.output and "is not a websocket URL" in out.output
    monkeypatch.setenv("FRAME_CELL_CONFIG", str(bad))
    out = runner.invoke(cli, ["worker", "--role", "robot", "--data-dir", str(tmp_path)])
    assert out.exit_code == 2 and "devices.vla.url" in out.output
    out = runner.invoke(cli, ["worker", "--role", "model", "--backend", "openai",
                              "--data-dir", str(tmp_path)])
    assert out.exit_code == 2 and "drop --backend" in out.output


def test_camera_devices_are_handed_only_to_the_cameras_of_a_cell_config(tmp_path: Path) -> None:
    container = bootstrap(Settings(data_dir=tmp_path))
    try:
        cell = load_cell_config(SIM_CELL)
        with pytest.raises(ValueError, match="camera_devices names arm_camera; the cameras are"):
            cell_handlers("robot", cell, container, camera_devices={"arm_camera": object()})
        with pytest.raises(ValueError, match="need a cell configuration"):
            handlers_for("robot", container, camera_devices={"wrist_camera": object()})
    finally:
        container.close()
