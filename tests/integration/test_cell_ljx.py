"""The LJ-X8000 binding against a fake of the vendor library compiled here from C.

tests/fakes/ljx8_fake.c exports the LJX8IF functions with the layouts app/cell/ljx_library.py
declares and returns synthetic profiles computed from the Z window and frequency it was
configured with; `expected_heights` below is the same pattern written independently in numpy,
so every decoded height, special value and counter is compared exactly. The library is loaded
into this process, as a profiler worker would load the vendor's, and its environment variables
steer it.
"""

from __future__ import annotations

import ctypes
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from app.cell.check import check_cell
from app.cell.config import ProfilerDevice, load_cell_config
from app.cell.devices import DeviceFault, DeviceUnreachable
from app.cell.ljx import LjxProfiler, TimedLjxBatch, probe
from app.domain.metrology.ljx import ljx_height_map
from app.domain.metrology.scan import ReturnCode
from app.processes import free_port
from tests.fakes.ljx import build_fake_ljx, serve_fake_ljx

SIM_CELL = Path(__file__).resolve().parents[2] / "specs" / "cells" / "sim.yaml"
POINTS, X_START, X_PITCH = 800, -1_000_000, 2_500      # 0.01 µm: X from -10 mm, 25 µm pitch
FULL_RANGE = 6_800_000                                  # the fake's LJ-X8200 head, 0.01 µm
SPECIALS = (ReturnCode.ALARM, ReturnCode.INVALID, ReturnCode.DEAD_ZONE,
            ReturnCode.NOT_PROCESSED)


@pytest.fixture(scope="module")
def library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The fake compiled as a shared library."""
    return build_fake_ljx(tmp_path_factory.mktemp("ljx"))


@pytest.fixture
def calls(library: Path) -> ctypes._CFuncPtr:
    """FakeLjx_Count(name): how often the fake's function `name` was called."""
    count = ctypes.CDLL(str(library)).FakeLjx_Count
    count.argtypes, count.restype = [ctypes.c_char_p], ctypes.c_long
    return count


def called(calls: ctypes._CFuncPtr, function: str) -> int:
    """How often LJX8IF_<function> has been called so far."""
    return int(calls(function.encode()))


@pytest.fixture
def device(library: Path, monkeypatch: pytest.MonkeyPatch) -> ProfilerDevice:
    """A profiler section whose endpoint the fake accepts."""
    port = free_port()
    serve_fake_ljx(monkeypatch, port, points=POINTS, x_start=X_START, x_pitch=X_PITCH)
    return ProfilerDevice(backend="ljx8000", library_path=library, host="127.0.0.1",
                          command_port=port, high_speed_port=free_port(), timeout_ms=2000)


@pytest.fixture
def profiler(device: ProfilerDevice) -> Iterator[LjxProfiler]:
    """An open profiler with a 4.25 mm window centred at device Z 1.5 mm, sampling at 8 kHz."""
    with LjxProfiler("profiler", device) as p:
        p.configure(z_center_mm=1.5, z_range_mm=4.25, frequency_hz=8000)
        yield p


def expected_heights(rows: np.ndarray, z_center_mm: float, range_code: int) -> np.ndarray:
    """The fake's profile pattern (see ljx8_fake.c) for 0-based trigger rows, 0.01 µm."""
    z_range = FULL_RANGE >> range_code
    j = np.arange(POINTS)[None, :]
    i = rows.astype(np.int64)[:, None]
    h = round(z_center_mm / 1e-5) + (j - POINTS // 2) + np.where(j >= POINTS // 2, z_range // 8, 0)
    h = h - np.where((j >= POINTS // 8) & (j < POINTS // 4) & ((i // 16) % 2 == 1),
                     z_range // 4, 0)
    h = np.where(j == 3 + i % 4, -0x80000000 + i % 4, h)
    return h.astype(np.int32)


def test_configure_writes_the_window_and_frequency_and_the_controller_holds_them(
        device: ProfilerDevice) -> None:
    with LjxProfiler("profiler", device) as p:
        # the plan's centre w = 8 mm with device Z = 0 calibrated at w = 10 mm: device Z -2 mm
        held = p.configure(z_center_mm=8.0, z_range_mm=8.5, frequency_hz=4000, z_offset_mm=10.0)
        assert (held.z_center_mm, held.z_range_mm, held.frequency_hz) == (-2.0, 8.5, 4000.0)
    with LjxProfiler("profiler", device) as again:            # a new connection reads them
        assert again.settings() == held
        batch = again.acquire_batch(20)
    assert np.array_equal(batch.height_raw, expected_heights(np.arange(20), -2.0, 3))


@pytest.mark.parametrize(("center", "z_range", "frequency", "named"), [
    (0.0, 10.0, 1000, "Z range 10 mm is not one of the LJ-X8200's 68, 34, 17, 8.5, 4.25 mm"),
    (0.0, 8.5, 8000, "8000 Hz is not offered with the 8.5 mm range"),
    (0.0, 4.25, 3000, "3000 Hz is not offered"),
    (33.0, 4.25, 1000, "leaves the head's full range ±34 mm"),
])
def test_configure_refuses_what_the_head_cannot_do(profiler: LjxProfiler, center: float,
                                                   z_range: float, frequency: float,
                                                   named: str) -> None:
    with pytest.raises(DeviceFault, match=named):
        profiler.configure(z_center_mm=center, z_range_mm=z_range, frequency_hz=frequency)
    assert profiler.settings().frequency_hz == 8000.0     # nothing half-written


def test_a_batch_longer_than_one_read_is_reassembled_and_decoded_exactly(
        profiler: LjxProfiler, calls: ctypes._CFuncPtr) -> None:
    before = called(calls, "GetBatchProfile")
    batch = profiler.acquire_batch(600)                    # 75 ms at 8 kHz, three reads
    assert called(calls, "GetBatchProfile") - before >= 4  # a poll, then 255 + 255 + 90
    assert batch.height_raw.shape == (600, POINTS)
    assert np.array_equal(batch.height_raw, expected_heights(np.arange(600), 1.5, 4))
    assert (batch.x_start, batch.x_pitch) == (X_START, X_PITCH)
    assert np.array_equal(batch.trigger_count, np.arange(1, 601))
    assert np.array_equal(batch.encoder_count, 1000 + 4 * np.arange(600))
    assert batch.luminance is None

    hm = ljx_height_map(batch, pitch_v_mm=0.025, origin_v_mm=0.0, z_center_mm=1.5,
                        z_range_mm=4.25, region_id="top", calibration_id="cal-1")
    assert hm.height.shape == hm.code.shape == (600, POINTS)
    rows = np.arange(600)
    special_cols = 3 + rows % 4
    for k, code in enumerate(SPECIALS):
        assert np.all(hm.code[rows[rows % 4 == k], special_cols[rows % 4 == k]] == code)
    assert int(np.count_nonzero(hm.code != ReturnCode.VALID)) == 600    # one per profile
    valid = hm.code == ReturnCode.VALID
    truth = expected_heights(rows, 1.5, 4).astype(np.float64) * 1e-5
    assert np.array_equal(hm.height[valid], truth[valid])               # 0.01 µm -> mm
    assert hm.meta.origin_u_mm == pytest.approx(-10.0)
    assert hm.meta.pitch_u_mm == pytest.approx(0.025)
    step = hm.height[1, POINTS // 2 + 10] - hm.height[1, POINTS // 2 - 10]
    assert step == pytest.approx(4.25 / 8, abs=1e-3)                    # the fake's step


def test_luminance_words_are_decoded_when_the_controller_sends_them(
        profiler: LjxProfiler, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FAKE_LJX_LUMINANCE", "1")
    batch = profiler.acquire_batch(10)
    assert batch.luminance is not None
    assert np.array_equal(batch.luminance, (np.arange(10)[:, None] + np.arange(POINTS)) % 1024)
    assert np.array_equal(batch.height_raw, expected_heights(np.arange(10), 1.5, 4))


def test_high_speed_collects_profiles_dated_by_trigger_count_with_host_arrival_stamps(
        profiler: LjxProfiler) -> None:
    started = time.monotonic()
    profiler.start_high_speed(profiles_per_callback=40)
    time.sleep(0.3)
    batch = profiler.stop_high_speed()
    elapsed = time.monotonic() - started
    assert isinstance(batch, TimedLjxBatch)
    n = batch.height_raw.shape[0]
    assert 1200 <= n <= elapsed * 8000 and n % 40 == 0    # ~2400 at 8 kHz, whole callbacks
    assert np.array_equal(batch.height_raw, expected_heights(np.arange(n), 1.5, 4))
    assert np.array_equal(batch.trigger_count, np.arange(1, n + 1))
    assert np.all(np.diff(batch.encoder_count) == 4)
    stamps = batch.host_time_s
    assert stamps.shape == (n,) and np.all(np.diff(stamps) >= 0)
    assert np.all(np.diff(stamps[::40]) > 0)              # one stamp per callback batch
    assert started < stamps[0] < stamps[-1] < time.monotonic()
    hm = ljx_height_map(batch, pitch_v_mm=0.01, origin_v_mm=0.0, z_center_mm=1.5,
                        z_range_mm=4.25, region_id="top", calibration_id="cal-1",
                        trigger_hz=8000, first_trigger_s=2.0)
    assert hm.row_time_s is not None
    np.testing.assert_allclose(hm.row_time_s, 2.0 + np.arange(n) / 8000, atol=1e-9)
    assert (batch.x_start, batch.x_pitch) == (X_START, X_PITCH)


def test_an_interrupted_high_speed_stream_is_a_fault(
        profiler: LjxProfiler, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FAKE_LJX_HS_INTERRUPT_AFTER", "3")
    profiler.start_high_speed(profiles_per_callback=40)
    time.sleep(0.05)
    with pytest.raises(DeviceFault, match="interrupted .* after 120 profiles") as caught:
        profiler.stop_high_speed()
    assert caught.value.code == 0x1


def test_an_injected_timeout_in_a_batch_read_is_a_fault_naming_the_function(
        profiler: LjxProfiler, calls: ctypes._CFuncPtr,
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FAKE_LJX_FAIL", "GetBatchProfile:0x1004")
    stops = called(calls, "StopMeasure")
    with pytest.raises(DeviceFault, match=r"LJX8IF_GetBatchProfile failed: timeout \(0x1004\)"
                       ) as caught:
        profiler.acquire_batch(600)
    assert caught.value.code == 0x1004 and caught.value.device == "profiler"
    assert called(calls, "StopMeasure") == stops + 1       # the measurement was still stopped


def test_a_controller_refusal_carries_the_controller_errors(
        profiler: LjxProfiler, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FAKE_LJX_FAIL", "StartMeasure:0x8081")
    monkeypatch.setenv("FAKE_LJX_CONTROLLER_ERRORS", "0x0042,0x0107")
    with pytest.raises(DeviceFault, match="StartMeasure failed: the controller refused the "
                       r"command \(0x8081\); controller errors 0x0042, 0x0107") as caught:
        profiler.acquire_batch(10)
    assert caught.value.code == 0x8081


def test_probe_reports_a_reachable_controller_ready_with_its_version(
        device: ProfilerDevice) -> None:
    report = probe("profiler", device)
    assert report.ok and report.state == "ready", report.detail
    assert report.version == "1.7.0.42"
    assert report.endpoint == f"127.0.0.1:{device.command_port}"
    assert "sampling_hz" in report.extra


def test_probe_names_a_wrong_endpoint_unreachable(device: ProfilerDevice) -> None:
    wrong = device.model_copy(update={"command_port": device.command_port + 1})
    report = probe("profiler", wrong)
    assert not report.ok and report.state == "unreachable"
    assert f"127.0.0.1:{device.command_port + 1}" in report.detail
    assert "EthernetOpen failed" in report.detail and "0x1000" in report.detail
    with pytest.raises(DeviceUnreachable, match=f"127.0.0.1:{device.command_port + 1}"):
        LjxProfiler("profiler", wrong).open()


def test_probe_names_a_missing_library(device: ProfilerDevice, tmp_path: Path) -> None:
    missing = tmp_path / "LJX8_IF" / "libljx8if.so"
    report = probe("profiler", device.model_copy(update={"library_path": missing}))
    assert not report.ok and report.state == "library missing"
    assert str(missing) in report.detail


def test_probe_reports_pending_controller_errors(device: ProfilerDevice,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FAKE_LJX_CONTROLLER_ERRORS", "0x0042")
    report = probe("profiler", device)
    assert not report.ok and report.state == "error 0x0042"


def test_the_library_is_initialized_once_and_finalized_once(
        device: ProfilerDevice, calls: ctypes._CFuncPtr) -> None:
    inits, finals = called(calls, "Initialize"), called(calls, "Finalize")
    first = LjxProfiler("profiler", device)
    second = LjxProfiler("profiler-2", device.model_copy(update={"device_id": 1}))
    first.open()
    second.open()
    first.close()
    assert called(calls, "Finalize") == finals             # still in use by the second
    second.close()
    second.close()
    first.close()
    assert called(calls, "Initialize") == inits + 1
    assert called(calls, "Finalize") == finals + 1
    assert called(calls, "CommunicationClose") >= 2
    with pytest.raises(DeviceFault, match="is not open"):
        first.settings()


def test_the_cell_preflight_probes_the_profiler_and_names_a_wrong_endpoint(
        device: ProfilerDevice) -> None:
    sim = load_cell_config(SIM_CELL)
    wrong = device.model_copy(update={"command_port": device.command_port + 1})
    for profiler, ok in ((device, True), (wrong, False)):
        cell = sim.model_copy(update={"devices": sim.devices.model_copy(
            update={"profiler": profiler})})
        row = next(r for r in check_cell(cell, timeout_s=5.0, look_views={})
                   if r.device == "profiler")
        assert row.ok is ok, row.detail
        assert row.endpoint == f"127.0.0.1:{profiler.command_port}"
        if not ok:
            assert row.state == "unreachable" and row.endpoint in row.detail
