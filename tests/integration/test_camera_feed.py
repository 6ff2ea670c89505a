"""A RealSense camera whose picture another process decides, and the worker launcher using it.

The camera end is the production adapter on the real librealsense pipeline; only the sensor is a
software device (`FedD435i`), which streams whatever a `CameraFeedServer` serves on loopback,
written into the colour pixels. The launcher test runs `python -m tests.fakes.cell_worker` as an
OS process on a real SQLite ledger, with the arm and the policy on their protocol fakes.
"""

from __future__ import annotations

import json
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

from app.cell.config import CameraDevice, load_cell_config
from app.cell.devices import DeviceFault
from app.cell.realsense import RealSenseCamera
from app.cell.robot import encode_png
from app.domain.episode import events as ev
from app.harness import InProcessCell
from app.ledger.heartbeats import WorkerHeartbeat
from app.processes import free_port, service_env, stop
from tests.cell import of_type
from tests.fakes.camera_feed import DEFAULT_SERIAL, HEADER, CameraFeedServer, FedD435i
from tests.fakes.cell_worker import launcher
from tests.fakes.openpi_server import OpenPiServer, ScriptedPolicy
from tests.fakes.sim_frames import decode_observation, decode_png_observation
from tests.fakes.xarm_controller import FakeXArm

REPO = Path(__file__).resolve().parents[2]
SIM_CELL = REPO / "specs" / "cells" / "sim.yaml"
W, H, FPS = 96, 72, 30
SERIAL = "SW-WRIST-7"


def observation(view: str, slots: list[str]) -> bytes:
    """A LOOK observation document as the simulated world would render it."""
    return json.dumps({"view": view, "slots": [{"slot": s, "signature": [0.25, 0.5]}
                                               for s in slots]}, sort_keys=True).encode()


class Scene:
    """What is in view now: the feed server's source, changed by the test."""

    def __init__(self, payload: bytes) -> None:
        self.payload = payload

    def __call__(self) -> bytes:
        return self.payload


def camera_config(**overrides: Any) -> CameraDevice:
    return CameraDevice.model_validate({"backend": "realsense", "width": W, "height": H,
                                        "fps": FPS, **overrides})


def captures_until(camera: RealSenseCamera, wanted: Callable[[bytes | None], bool],
                   limit: int = 150) -> int:
    """Capture until a frame's payload satisfies `wanted`; how many captures it took."""
    for n in range(1, limit + 1):
        if wanted(decode_observation(camera.capture().color)):
            return n
    raise AssertionError(f"no wanted payload in {limit} frames")


@pytest.fixture
def scene() -> Scene:
    return Scene(observation("look_left", ["west", "top"]))


@pytest.fixture
def feed(scene: Scene) -> Iterator[CameraFeedServer]:
    with CameraFeedServer(scene) as server:
        yield server


@pytest.fixture
def fed(feed: CameraFeedServer) -> Iterator[tuple[FedD435i, RealSenseCamera]]:
    device = FedD435i(feed.endpoint, camera_config(serial=SERIAL), name="wrist_camera").start()
    try:
        # frames come from the feed's threads: a generous deadline for captures that succeed
        with RealSenseCamera("wrist_camera", camera_config(serial=SERIAL), device=device.device,
                             capture_timeout_s=10.0) as camera:
            yield device, camera
    finally:
        device.stop()


def test_captured_colour_carries_the_payload_the_feed_serves_now(
        scene: Scene, feed: CameraFeedServer, fed: tuple[FedD435i, RealSenseCamera]) -> None:
    _, camera = fed
    first = camera.capture()
    assert decode_observation(first.color) == scene.payload
    assert camera.serial == SERIAL
    assert first.depth is not None and first.depth.shape == (H, W)
    assert first.depth[first.depth > 0].min() == first.depth.max() == 400   # 400 mm at 1 mm
    assert camera.depth_scale_m == pytest.approx(0.001)
    later = camera.capture()
    assert later.frame_number > first.frame_number
    scene.payload = observation("look_front", ["north"])
    captures_until(camera, lambda p: p == scene.payload)
    assert decode_observation(camera.capture().color) == scene.payload
    assert feed.requests >= 3


def test_the_png_the_robot_stores_decodes_back_to_the_payload(
        scene: Scene, fed: tuple[FedD435i, RealSenseCamera]) -> None:
    _, camera = fed
    png = encode_png(camera.capture().color)
    assert png.startswith(b"\x89PNG")
    assert decode_png_observation(png) == scene.payload


def test_a_lost_feed_times_the_capture_out_and_a_returning_one_is_streamed_again(
        scene: Scene) -> None:
    server = CameraFeedServer(scene).start()
    port = int(server.endpoint.rpartition(":")[2])
    device = FedD435i(server.endpoint, camera_config(), retry_s=0.05).start()
    try:
        with RealSenseCamera("top_camera", camera_config(), device=device.device,
                             capture_timeout_s=10.0) as camera:
            assert camera.serial == DEFAULT_SERIAL
            assert decode_observation(camera.capture().color) == scene.payload
            server.stop()
            camera.capture_timeout_s = 0.5    # now a timeout is what the test waits for
            with pytest.raises(DeviceFault, match="no colour") as caught:
                for _ in range(10):       # frames already queued may still come out first
                    camera.capture()
            assert caught.value.code == "timeout"
            camera.capture_timeout_s = 10.0
            fed_while_lost = device.frames_fed
            scene.payload = observation("look_top", ["top"])
            with CameraFeedServer(scene, port=port):
                captures_until(camera, lambda p: p == scene.payload)
            assert device.frames_fed > fed_while_lost
    finally:
        device.stop()
        server.stop()


def test_the_feed_serves_many_connections_and_drops_a_bad_request(scene: Scene,
                                                                   feed: CameraFeedServer) -> None:
    host, port = feed.endpoint.split(":")
    with socket.create_connection((host, int(port)), timeout=2) as a, \
            socket.create_connection((host, int(port)), timeout=2) as b:
        for conn in (a, b, a):
            conn.sendall(b"?")
            (length,) = HEADER.unpack(conn.recv(HEADER.size, socket.MSG_WAITALL))
            assert conn.recv(length, socket.MSG_WAITALL) == scene.payload
        assert feed.requests == 3
        b.sendall(b"GET /")
        assert b.recv(1) == b""       # closed
        a.sendall(b"?")
        assert len(a.recv(HEADER.size, socket.MSG_WAITALL)) == HEADER.size


# ---- the launcher -------------------------------------------------------------------------


def cell_yaml(folder: Path, arm: FakeXArm, policy: OpenPiServer) -> Path:
    """specs/cells/sim.yaml with the robot role on real devices: xArm, RealSense, openpi."""
    doc = yaml.safe_load(SIM_CELL.read_text(encoding="utf-8"))
    # the feed is a stream from this process to the worker's: a generous capture deadline,
    # so a busy host's scheduling never reads as a camera that sent nothing
    camera = {"backend": "realsense", "width": W, "height": H, "fps": FPS,
              "capture_timeout_s": 20.0}
    doc["devices"].update(
        manipulator={**doc["devices"]["manipulator"], "backend": "xarm", "host": arm.host,
                     "connect_timeout_s": 2.0},
        wrist_camera={**camera, "serial": "SW-WRIST"}, top_camera={**camera, "serial": "SW-TOP"},
        vla={"backend": "openpi", "url": policy.url, "connect_timeout_s": 2.0})
    path = folder / "cell.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def arm_in_view(arm: FakeXArm) -> Callable[[], bytes]:
    """A feed source showing where the manipulator is now (x, y, z to 0.1 mm)."""
    return lambda: json.dumps({"tcp_mm": [round(v, 1) for v in arm.pose[:3]]}).encode()


@pytest.mark.slow
def test_the_launcher_runs_the_robot_worker_looking_through_fed_cameras_until_sigterm(
        tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'ledger.sqlite'}"
    cell = InProcessCell(tmp_path, database_url=url)     # migrates the ledger, as the API does
    episode_id = cell.start("WO-FEED-1")
    assert cell.workers["model"].run_once()        # grounding done: two Looks wait for a robot
    policy = OpenPiServer(ScriptedPolicy())
    policy.start()
    log = tmp_path / "robot.log"
    try:
        with FakeXArm(time_factor=0.01) as arm, CameraFeedServer(arm_in_view(arm)) as wrist, \
                CameraFeedServer(arm_in_view(arm)) as top, open(log, "wb") as out:
            cfg_path = cell_yaml(tmp_path, arm, policy)
            env = service_env(tmp_path, url, {"FRAME_HEARTBEAT_SECONDS": "0.5",
                                              "FRAME_POLL_SECONDS": "0.2"})
            proc = subprocess.Popen(
                [sys.executable, "-m", "tests.fakes.cell_worker", "--role", "robot",
                 "--cell", str(cfg_path), "--feed", f"wrist_camera={wrist.endpoint}",
                 "--feed", f"top_camera={top.endpoint}"],
                cwd=REPO, env=env, stdout=out, stderr=subprocess.STDOUT)
            try:
                deadline = time.monotonic() + 15
                rows: list[WorkerHeartbeat] = []
                looks: list[ev.LookObserved] = []
                while (not rows or len(looks) < 2) and time.monotonic() < deadline:
                    assert proc.poll() is None, log.read_text()
                    rows = [h for h in cell.container.ledger.heartbeats() if h.pid == proc.pid]
                    looks = of_type(cell.container.service.read(episode_id), ev.LookObserved)
                    time.sleep(0.1)
                assert [h.role for h in rows] == ["robot"], log.read_text()
                assert len(looks) == 2, log.read_text()
                assert top.requests > 0           # the top camera streams too (unused by LOOK)
            finally:
                code = stop(proc)
        assert code == 0, log.read_text()
        assert cell.container.ledger.heartbeats() == []   # a clean stop removes its row
        assert "signal 15" in log.read_text()
        poses = load_cell_config(cfg_path).poses.look["cube"]
        for look in looks:
            seen = decode_png_observation(cell.container.blobs.get(look.image_sha256))
            assert seen is not None, f"{look.view}: the stored image carries no payload"
            want = poses[look.view]
            assert json.loads(seen)["tcp_mm"] == pytest.approx([want.x, want.y, want.z],
                                                                abs=0.11)
            assert look.backend == "xarm+realsense"
            assert look.provenance["serial"] == "SW-WRIST"
    finally:
        policy.stop()
        cell.close()


def test_the_launcher_refuses_to_feed_a_camera_the_cell_keeps_simulated(tmp_path: Path) -> None:
    out = CliRunner().invoke(launcher, ["--role", "robot", "--cell", str(SIM_CELL),
                                        "--data-dir", str(tmp_path),
                                        "--feed", f"top_camera=127.0.0.1:{free_port()}"])
    assert out.exit_code == 2
    assert "top_camera is on the 'sim' backend" in out.output
    out = CliRunner().invoke(launcher, ["--role", "robot", "--cell", str(SIM_CELL),
                                        "--feed", "side_camera=127.0.0.1:1"])
    assert out.exit_code == 2 and "NAME one of wrist_camera, top_camera" in out.output
