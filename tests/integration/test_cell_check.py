"""`frame cell check`: the preflight over every device of a cell configuration.

The shipped sim cell passes. A cell whose networked devices sit on live fakes of their real
protocols (xArm controllers, the LJX8_IF library, an openpi policy server, an OpenAI-compatible
VLM, the segmentation service) passes too, and with one endpoint wrong fails naming that device
alone. A device that accepts and never answers is cut off at the timeout; configurations no
device could reveal (two arms on one controller, an http segmenter without the table
homography) are misconfigured. The CLI runs through Typer's runner and once as a real
`python -m app` process.
"""

from __future__ import annotations

import copy
import json
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest
import yaml
from typer.testing import CliRunner

# imported here, not first inside a CliRunner: the SDK's log handler keeps the sys.stdout it
# finds at import, and a runner's stream is closed once its command returns
import app.cell.xarm  # noqa: F401
from app.cell.check import CONFIG_ROW, check_cell, look_views_of, render_table, static_check
from app.cell.config import ArmDevice, parse_cell_config
from app.cell.devices import DeviceReport
from app.cli import cli
from app.processes import free_port
from tests.fakes.ljx import build_fake_ljx
from tests.fakes.openpi_server import openpi_server
from tests.fakes.segmentation_server import fake_segmenter
from tests.fakes.xarm_controller import FakeXArm, free_loopback_host
from tests.vlm_fake import fake_chat_server

REPO = Path(__file__).resolve().parents[2]
SIM_CELL = REPO / "specs" / "cells" / "sim.yaml"
DEVICES = ("manipulator", "measurement_arm", "profiler", "wrist_camera", "top_camera", "vla",
           "vlm", "segmenter")


def sim_document() -> dict[str, Any]:
    """The shipped sim cell as a mutable document."""
    document: dict[str, Any] = yaml.safe_load(SIM_CELL.read_text(encoding="utf-8"))
    return document


def with_devices(**devices: dict[str, Any]) -> dict[str, Any]:
    """The sim cell with some device sections updated."""
    document = copy.deepcopy(sim_document())
    for name, fields in devices.items():
        document["devices"][name].update(fields)
    return document


def write(tmp_path: Path, document: dict[str, Any], name: str = "cell.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(document, sort_keys=False), encoding="utf-8")
    return path


def xarm_at(host: str) -> dict[str, Any]:
    """An xArm section for a controller at `host` (the SDK's fixed ports 502 and 30001)."""
    return {"backend": "xarm", "host": host, "connect_timeout_s": 2.0}


@contextmanager
def silent_server() -> Iterator[int]:
    """A TCP server on loopback that accepts every connection and never sends a byte: the
    device that hangs. Yields its port; closing drops the held connections."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(8)
    listener.settimeout(0.1)
    held: list[socket.socket] = []
    stop = threading.Event()

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = listener.accept()
            except TimeoutError:
                continue
            except OSError:
                return
            held.append(conn)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield int(listener.getsockname()[1])
    finally:
        stop.set()
        thread.join(2)
        listener.close()
        for conn in held:
            conn.close()


def by_device(reports: list[DeviceReport]) -> dict[str, DeviceReport]:
    return {r.device: r for r in reports}


def by_device_json(rows: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {r["device"]: r for r in rows}


# ---- the shipped sim cell ---------------------------------------------------------------------


def test_the_shipped_sim_cell_passes_with_every_device_simulated() -> None:
    result = CliRunner().invoke(cli, ["cell", "check", str(SIM_CELL), "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)
    assert [r["device"] for r in rows] == [*DEVICES, CONFIG_ROW]
    assert all(r["ok"] for r in rows)
    assert {r["device"]: r["state"] for r in rows if r["backend"] == "sim"} == {
        d: "simulated" for d in DEVICES if d != "segmenter"}
    assert by_device_json(rows)["segmenter"]["state"] == "not used"
    assert result.stderr == ""


def test_the_table_lists_every_device_and_a_summary() -> None:
    result = CliRunner().invoke(cli, ["cell", "check", str(SIM_CELL)])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0].split() == ["DEVICE", "BACKEND", "ENDPOINT", "OK", "STATE", "VERSION",
                                "DETAIL"]
    assert [line.split()[0] for line in lines[1:-1]] == [*DEVICES, CONFIG_ROW]
    assert lines[-1] == "cell sim: all 8 devices ok"


def test_the_sim_cell_warns_about_families_without_look_poses() -> None:
    config = parse_cell_config(sim_document())
    row = static_check(config, look_views_of())
    assert row.ok and row.state == "warnings"
    # the sim cell calibrates the cube family only; the shipped specs use four families
    assert "no LOOK poses for the part families bracket, cylinder, stepped_block" in row.detail
    assert "poses.look.cube lacks the views look_back, look_right" in row.detail


def test_look_views_come_from_the_shipped_specifications_only() -> None:
    views = look_views_of()
    assert set(views) == {"cube", "cylinder", "bracket", "stepped_block"}
    assert {"look_top", "look_left", "look_front"} <= views["cube"]


def test_a_config_covering_every_family_has_no_warnings() -> None:
    document = sim_document()
    pose = {"x": 400, "y": 0, "z": 450}
    document["poses"]["look"] = {family: {view: pose for view in views}
                                 for family, views in look_views_of().items()}
    row = static_check(parse_cell_config(document), look_views_of())
    assert (row.ok, row.state, row.detail) == (True, "consistent", "")


# ---- unreachable and hung devices ------------------------------------------------------------


def test_an_arm_nobody_answers_for_fails_naming_the_arm_and_its_endpoint(
        tmp_path: Path) -> None:
    host = free_loopback_host()     # a loopback address whose port 502 is closed
    path = write(tmp_path, with_devices(manipulator=xarm_at(host)))
    result = CliRunner().invoke(cli, ["cell", "check", str(path), "--timeout", "3"])
    assert result.exit_code == 1, result.output
    last = result.stderr.strip().splitlines()
    assert last[-1].startswith(f"FAIL manipulator (xarm at {host}:502): unreachable: ")
    assert "Connection refused" in last[-1]
    assert len([line for line in last if line.startswith("FAIL")]) == 1
    row = next(line for line in result.stdout.splitlines() if line.startswith("manipulator"))
    assert "FAIL" in row.split()


def test_an_arm_command_port_the_sdk_cannot_dial_is_named(tmp_path: Path) -> None:
    port = free_port()
    path = write(tmp_path, with_devices(
        manipulator={"backend": "xarm", "host": "127.0.0.1", "command_port": port}))
    result = CliRunner().invoke(cli, ["cell", "check", str(path), "--timeout", "3", "--json"])
    assert result.exit_code == 1, result.output
    row = by_device_json(json.loads(result.stdout))["manipulator"]
    assert (row["ok"], row["endpoint"]) == (False, f"127.0.0.1:{port}")
    assert f"command_port {port}" in row["detail"]


def test_the_real_command_exits_non_zero_naming_the_wrong_endpoint(
        live_cell: dict[str, Any], tmp_path: Path) -> None:
    """`python -m app cell check` as an integrator runs it, on the live fakes with one arm
    pointed at an address where no controller answers."""
    host = free_loopback_host()
    document = copy.deepcopy(live_cell)
    document["devices"]["manipulator"]["host"] = host
    path = write(tmp_path, document)
    done = subprocess.run([sys.executable, "-m", "app", "cell", "check", str(path),
                           "--timeout", "3"], capture_output=True, text=True, timeout=60,
                          cwd=REPO, check=False)
    assert done.returncode == 1, done.stdout + done.stderr
    failing = [line for line in done.stderr.splitlines() if line.startswith("FAIL")]
    assert len(failing) == 1
    assert failing[0].startswith(f"FAIL manipulator (xarm at {host}:502): unreachable")
    assert done.stderr.rstrip().splitlines()[-1] == failing[0]
    table = {line.split()[0]: line.split()[3] for line in done.stdout.splitlines()[1:]}
    assert table == {"manipulator": "FAIL", **{d: "ok" for d in DEVICES if d != "manipulator"},
                     CONFIG_ROW: "ok"}


def test_a_device_that_never_answers_is_cut_off_at_the_timeout(tmp_path: Path) -> None:
    with silent_server() as port:
        url = f"ws://127.0.0.1:{port}"
        path = write(tmp_path, with_devices(vla={"backend": "openpi", "url": url}))
        started = time.monotonic()
        result = CliRunner().invoke(cli, ["cell", "check", str(path), "--timeout", "1",
                                          "--json"])
        elapsed = time.monotonic() - started
    assert result.exit_code == 1, result.output
    vla = by_device_json(json.loads(result.stdout))["vla"]
    assert (vla["ok"], vla["endpoint"]) == (False, url)
    failing = [line for line in result.stderr.splitlines() if line.startswith("FAIL")]
    assert failing == [f"FAIL vla (openpi at {url}): {vla['state']}: {vla['detail']}"]
    assert elapsed < 1 + 29.0           # cut off while the device still hangs


def test_a_hung_probe_cannot_stall_the_others() -> None:
    """A probe blocked in a read with no timeout is abandoned at the deadline; the rest report."""
    config = parse_cell_config(with_devices(
        manipulator=xarm_at(free_loopback_host()), measurement_arm=xarm_at(free_loopback_host())))

    def arm_probe(name: str, cfg: Any) -> DeviceReport:
        assert isinstance(cfg, ArmDevice)
        if name == "measurement_arm":
            with socket.create_connection(("127.0.0.1", hung_port)) as s:
                s.settimeout(None)
                s.recv(1)           # blocks until the silent server closes
        return DeviceReport(device=name, backend="xarm", endpoint=f"{cfg.host}:"
                            f"{cfg.command_port}", ok=True, state="ready", version="fake 1")

    with silent_server() as hung_port:
        started = time.monotonic()
        reports = by_device(check_cell(config, timeout_s=0.5, look_views={},
                                       probes={"xarm": arm_probe}))
        elapsed = time.monotonic() - started
    assert elapsed < 0.5 + 29.5         # returned while the hung probe still blocks
    assert reports["manipulator"].ok and reports["manipulator"].state == "ready"
    hung = reports["measurement_arm"]
    assert (hung.ok, hung.state) == (False, "timeout")
    assert hung.detail == f"no answer within 0.5 s at {hung.endpoint}"


def test_a_probe_that_raises_or_returns_garbage_is_its_own_failed_row() -> None:
    config = parse_cell_config(with_devices(
        manipulator=xarm_at(free_loopback_host()), measurement_arm=xarm_at(free_loopback_host())))

    def arm_probe(name: str, cfg: Any) -> Any:
        if name == "manipulator":
            raise ConnectionResetError("controller reset the connection")
        return {"ok": True}

    reports = by_device(check_cell(config, timeout_s=2, look_views={},
                                   probes={"xarm": arm_probe}))
    assert (reports["manipulator"].ok, reports["manipulator"].state) == (False, "probe failed")
    assert reports["manipulator"].detail == ("ConnectionResetError: controller reset the "
                                             "connection")
    assert reports["measurement_arm"].detail == "the probe returned dict, not a DeviceReport"
    assert reports["profiler"].ok


def test_each_probe_gets_its_timeout_capped_at_the_preflights() -> None:
    config = parse_cell_config(with_devices(
        manipulator=xarm_at(free_loopback_host()), measurement_arm=xarm_at(free_loopback_host()),
        vla={"backend": "openpi", "url": "ws://127.0.0.1:1", "connect_timeout_s": 30}))
    seen: dict[str, float] = {}

    def probe(name: str, cfg: Any) -> DeviceReport:
        seen[name] = cfg.connect_timeout_s
        return DeviceReport(device=name, backend=cfg.backend, endpoint="x", ok=True,
                            state="ready")

    check_cell(config, timeout_s=1.5, look_views={}, probes={"xarm": probe, "openpi": probe})
    assert seen == {"manipulator": 1.5, "measurement_arm": 1.5, "vla": 1.5}


# ---- misconfiguration -----------------------------------------------------------------------


def test_two_arms_on_one_controller_address_are_misconfigured(tmp_path: Path) -> None:
    host = free_loopback_host()
    path = write(tmp_path, with_devices(manipulator=xarm_at(host),
                                        measurement_arm={**xarm_at(host), "report_port": 30002}))
    result = CliRunner().invoke(cli, ["cell", "check", str(path), "--timeout", "2", "--json"])
    assert result.exit_code == 1, result.output
    row = by_device_json(json.loads(result.stdout))[CONFIG_ROW]
    assert (row["ok"], row["state"]) == (False, "misconfigured")
    assert f"manipulator and measurement_arm share the endpoint {host}" in row["detail"]
    assert any(line.startswith("FAIL config of cell sim: misconfigured: manipulator and "
                               "measurement_arm share") for line in result.stderr.splitlines())


def test_arms_at_distinct_addresses_do_not_clash() -> None:
    config = parse_cell_config(with_devices(
        manipulator=xarm_at("127.0.0.2"), measurement_arm=xarm_at("127.0.0.3")))
    assert static_check(config, {}).state == "consistent"


def test_an_http_segmenter_without_the_table_homography_is_misconfigured() -> None:
    document = with_devices(segmenter={"backend": "http", "url": "http://127.0.0.1:9/v1"})
    del document["calibration"]["table_homography"]
    row = static_check(parse_cell_config(document), {})
    assert not row.ok
    assert row.detail.startswith("calibration.table_homography is missing")


def test_two_realsense_cameras_need_distinct_serials() -> None:
    unnamed = parse_cell_config(with_devices(wrist_camera={"backend": "realsense"},
                                             top_camera={"backend": "realsense"}))
    assert "each needs its serial" in static_check(unnamed, {}).detail
    same = parse_cell_config(with_devices(wrist_camera={"backend": "realsense", "serial": "1"},
                                          top_camera={"backend": "realsense", "serial": "1"}))
    assert static_check(same, {}).detail.startswith(
        "wrist_camera and top_camera have the same serial 1;")
    distinct = parse_cell_config(with_devices(
        wrist_camera={"backend": "realsense", "serial": "1"},
        top_camera={"backend": "realsense", "serial": "2"}))
    assert static_check(distinct, {}).ok


def test_the_vlm_and_the_segmenter_on_one_url_clash() -> None:
    document = with_devices(vlm={"backend": "openai", "base_url": "http://LocalHost/v1"},
                            segmenter={"backend": "http", "url": "http://localhost:80/seg"})
    row = static_check(parse_cell_config(document), {})
    assert row.detail == "vlm and segmenter share the endpoint localhost:80"


def test_an_invalid_config_exits_2_naming_each_bad_path(tmp_path: Path) -> None:
    document = with_devices(vla={"backend": "openpi", "url": "http://policy:8000"},
                            manipulator={"speed_mm_s": -1})
    path = write(tmp_path, document)
    result = CliRunner().invoke(cli, ["cell", "check", str(path)])
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert lines[0] == f"{path}: not a valid cell configuration"
    assert any(line.strip().startswith("devices.vla.url:") and "websocket" in line
               for line in lines)
    assert any(line.strip().startswith("devices.manipulator.speed_mm_s:") for line in lines)


def test_a_pose_outside_the_workspace_is_named_by_its_path(tmp_path: Path) -> None:
    document = sim_document()
    document["poses"]["bins"]["pass"] = {"x": 250, "y": 300, "z": 5}
    result = CliRunner().invoke(cli, ["cell", "show", str(write(tmp_path, document))])
    assert result.exit_code == 2
    assert "poses.bins.pass: z = 5.0 mm is outside [40.0, 600.0]" in result.stderr


def test_a_missing_or_unparsable_file_exits_2(tmp_path: Path) -> None:
    missing = CliRunner().invoke(cli, ["cell", "check", str(tmp_path / "nope.yaml")])
    assert missing.exit_code == 2 and "(file):" in missing.stderr
    broken = tmp_path / "broken.yaml"
    broken.write_text("devices: [unclosed\n", encoding="utf-8")
    assert CliRunner().invoke(cli, ["cell", "check", str(broken)]).exit_code == 2


def test_a_specification_folder_that_does_not_exist_is_refused(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["cell", "check", str(SIM_CELL), "--specs",
                                      str(tmp_path / "nowhere")])
    assert result.exit_code == 2
    assert "--specs" in result.stderr


def test_a_non_positive_timeout_is_refused() -> None:
    result = CliRunner().invoke(cli, ["cell", "check", str(SIM_CELL), "--timeout", "0"])
    assert result.exit_code == 2
    assert "--timeout" in result.stderr
    with pytest.raises(ValueError, match="timeout_s must be positive"):
        check_cell(parse_cell_config(sim_document()), timeout_s=0)


# ---- show and the table -----------------------------------------------------------------------


def test_show_lists_backends_and_endpoints(tmp_path: Path) -> None:
    path = write(tmp_path, with_devices(manipulator=xarm_at("192.168.1.201"),
                                        vla={"backend": "openpi", "url": "ws://10.0.0.5:8000"}))
    result = CliRunner().invoke(cli, ["cell", "show", str(path)])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0] == "cell sim  (D_T = 250 mm)"
    assert lines[2].split() == ["manipulator", "xarm", "192.168.1.201:502"]
    assert lines[7].split() == ["vla", "openpi", "ws://10.0.0.5:8000"]
    assert "LOOK poses: cube (3 views)" in lines
    assert "calibration: wrist_hand_eye, table_homography" in lines


def test_render_table_aligns_columns_and_keeps_the_detail_whole() -> None:
    reports = [DeviceReport("manipulator", "xarm", "127.0.0.1:502", False, "unreachable",
                            detail="connection refused " * 5),
               DeviceReport("vla", "openpi", "ws://h:8000", True, "ready", version="pi05")]
    lines = render_table(reports).splitlines()
    assert lines[1].index("127.0.0.1:502") == lines[0].index("ENDPOINT")
    assert lines[2].index("ws://h:8000") == lines[0].index("ENDPOINT")
    assert lines[1].endswith(("connection refused " * 5).rstrip())
    assert lines[2].split() == ["vla", "openpi", "ws://h:8000", "ok", "ready", "pi05"]


# ---- adapters imported by backend ----------------------------------------------------------


def test_an_adapter_whose_dependency_is_missing_is_reported_not_raised(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # as on a cell computer without pyrealsense2: importing it raises ImportError
    monkeypatch.setitem(sys.modules, "pyrealsense2", None)
    monkeypatch.delitem(sys.modules, "app.cell.realsense", raising=False)
    config = parse_cell_config(with_devices(wrist_camera={"backend": "realsense",
                                                          "serial": "213622070123"}))
    row = by_device(check_cell(config, timeout_s=2, look_views={}))["wrist_camera"]
    assert (row.ok, row.state, row.endpoint) == (False, "adapter unavailable",
                                                 "serial 213622070123")
    assert "pyrealsense2" in row.detail


def test_a_camera_that_is_not_attached_is_unreachable() -> None:
    config = parse_cell_config(with_devices(top_camera={"backend": "realsense",
                                                        "serial": "213622070123"}))
    reports = by_device(check_cell(config, timeout_s=5, look_views={}))
    assert (reports["top_camera"].ok, reports["top_camera"].state) == (False, "unreachable")
    assert "213622070123" in reports["top_camera"].detail
    assert all(r.ok for name, r in reports.items() if name != "top_camera")


def test_real_cameras_without_their_calibration_are_warned_about() -> None:
    document = with_devices(wrist_camera={"backend": "realsense", "serial": "1"},
                            top_camera={"backend": "realsense", "serial": "2"})
    del document["calibration"]["wrist_hand_eye"]
    row = static_check(parse_cell_config(document), {})
    assert (row.ok, row.state) == (True, "warnings")
    assert row.detail == ("warning: calibration.wrist_hand_eye is missing for the realsense "
                          "wrist camera; warning: calibration.top_camera_to_base is missing for "
                          "the realsense top camera")


# ---- a cell on live protocol fakes -----------------------------------------------------------


@pytest.fixture(scope="module")
def ljx_library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The LJX8_IF fake compiled as a shared library, as a cell would hold the vendor's."""
    return build_fake_ljx(tmp_path_factory.mktemp("ljx"))


@pytest.fixture(scope="module")
def live_cell(ljx_library: Path) -> Iterator[dict[str, Any]]:
    """The sim cell with every networked device on a live fake of its real protocol (the
    cameras stay sim: a RealSense software device cannot be enumerated by serial)."""
    profiler_port = free_port()
    with FakeXArm() as manipulator, FakeXArm() as measurement, \
            openpi_server() as policy, fake_chat_server(served=("qwen3-vl",)) as vlm, \
            fake_segmenter({}) as segmenter, pytest.MonkeyPatch.context() as env:
        # the fake library's controller answers at these endpoints only
        env.setenv("FAKE_LJX_ENDPOINTS", f"127.0.0.1:{profiler_port}")
        yield with_devices(
            manipulator=xarm_at(manipulator.host),
            measurement_arm=xarm_at(measurement.host),
            profiler={"backend": "ljx8000", "library_path": str(ljx_library),
                      "host": "127.0.0.1", "command_port": profiler_port,
                      "high_speed_port": free_port(), "timeout_ms": 3000},
            vla={"backend": "openpi", "url": policy.url, "connect_timeout_s": 3.0},
            vlm={"backend": "openai", "base_url": vlm.base_url, "model": "qwen3-vl",
                 "timeout_s": 3.0},
            segmenter={"backend": "http", "url": segmenter.url, "timeout_s": 3.0})


def test_a_cell_on_live_fakes_passes(live_cell: dict[str, Any], tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["cell", "check", str(write(tmp_path, live_cell)),
                                      "--json", "--timeout", "5"])
    assert result.exit_code == 0, result.output
    rows = by_device_json(json.loads(result.stdout))
    assert all(row["ok"] for row in rows.values()), rows
    assert rows["manipulator"]["version"] == "1.12.10"
    assert rows["vla"]["version"] == "pi05_scripted 0.5.1-test"
    assert rows["profiler"]["state"] == "ready"
    assert rows["segmenter"]["version"] == "3.0.0-fake"
    assert rows["vlm"]["state"] == "ready"
    # the xarm SDK's process-wide socket timeout does not outlive the preflight
    assert socket.getdefaulttimeout() is None


WRONG_ENDPOINTS = {
    "manipulator": lambda: {"host": free_loopback_host()},
    "measurement_arm": lambda: {"host": free_loopback_host()},
    "profiler": lambda: {"command_port": free_port()},
    "vla": lambda: {"url": f"ws://127.0.0.1:{free_port()}"},
    "vlm": lambda: {"base_url": f"http://127.0.0.1:{free_port()}/v1"},
    "segmenter": lambda: {"url": f"http://127.0.0.1:{free_port()}"},
}


@pytest.mark.parametrize("wrong", sorted(WRONG_ENDPOINTS))
def test_one_wrong_endpoint_among_live_devices_is_named_alone(
        live_cell: dict[str, Any], tmp_path: Path, wrong: str) -> None:
    document = copy.deepcopy(live_cell)
    document["devices"][wrong].update(WRONG_ENDPOINTS[wrong]())
    result = CliRunner().invoke(cli, ["cell", "check", str(write(tmp_path, document)),
                                      "--timeout", "5"])
    assert result.exit_code == 1, result.output
    failing = [line for line in result.stderr.splitlines() if line.startswith("FAIL")]
    assert len(failing) == 1, result.stderr
    assert failing[0].startswith(f"FAIL {wrong} (")
    assert ": unreachable: " in failing[0]
    assert result.stderr.rstrip().splitlines()[-1] == failing[0]
