"""The Keyence LJ-X8000 profiler through the vendor's LJX8_IF library, loaded with ctypes.

The library is the user's own licensed copy (``devices.profiler.library_path``), never shipped.
:class:`LjxLibrary` loads it and declares every function used; :class:`LjxProfiler` opens the
controller, writes the Z window and sampling frequency the acquisition planner chose, and
acquires either a batch (``StartMeasure`` + ``GetBatchProfile`` reads of at most 255 profiles,
decoded by ``app.domain.metrology.ljx``) or a high-speed stream (the library calls back from its
own thread; each profile keeps its header's trigger and encoder counts, which date it for the
pose-synchronised sweep, and its callback's host arrival time, which does not). Every nonzero
return code becomes a ``DeviceFault`` naming the function, the code's meaning and, for a
controller-side refusal, the controller's own errors (``LJX8IF_GetError``); a failed open is a
``DeviceUnreachable`` naming host:port.

The library's declarations (structs, signatures, return codes, setting addresses) are in
:mod:`app.cell.ljx_library`, with what must be checked against the vendor's headers.
"""

from __future__ import annotations

import ctypes
import math
import threading
import time
from contextlib import suppress
from dataclasses import dataclass, field, fields
from pathlib import Path
from types import TracebackType

import numpy as np

from app.cell.config import ProfilerDevice
from app.cell.devices import DeviceFault, DeviceReport, DeviceUnreachable
from app.cell.ljx_library import (
    BATCH_POS_CURRENT,
    BATCH_POS_SPEC,
    BYTE,
    DEPTH_RUNNING,
    DWORD,
    LINK_CODES,
    LONG,
    MAX_POINTS,
    NOTIFY_BATCH_END,
    POLL_S,
    PROFILE_OVERHEAD,
    SAMPLING_HZ,
    SEND_POSITION_NEXT,
    SETTINGS,
    WORD,
    BatchRequest,
    BatchResponse,
    Callback,
    EthernetConfig,
    LjxLibrary,
    PreStartRequest,
    ProfileInfo,
    TargetSetting,
    ethernet_config,
    meaning,
)
from app.domain.acquisition import LJX8200_RANGES
from app.domain.metrology.ljx import (
    MAX_PROFILES_PER_READ,
    UNIT_MM,
    LjxBatch,
    LjxFormatError,
    read_ljx_batch,
)


@dataclass(frozen=True, eq=False)
class TimedLjxBatch(LjxBatch):
    """A high-speed batch with ``host_time_s`` ``(N,)``: each profile's callback arrival on
    the host's monotonic clock (s); profiles of one callback share the stamp. It tells how far
    delivery lagged, never where a profile was taken: rows are dated by their trigger counts
    and the encoder count's sync edge (app/cell/profiler.py)."""

    host_time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))


@dataclass(frozen=True)
class ProfilerSettings:
    """What the controller holds: Z window in device Z (mm) and sampling frequency (Hz)."""

    z_center_mm: float
    z_range_mm: float
    frequency_hz: float


class LjxProfiler:
    """One LJ-X8000 controller; open, configure, acquire, close (or use ``with``)."""

    def __init__(self, name: str, cfg: ProfilerDevice, *, program: int | None = None,
                 z_ranges: tuple[tuple[float, float], ...] | None = None) -> None:
        if cfg.library_path is None:
            raise ValueError("the profiler's library_path is not set")
        program = cfg.program if program is None else program
        if not 0 <= program <= 15:
            raise ValueError(f"program {program} is not in 0..15")
        self.name, self.cfg, self.program = name, cfg, program
        self.library_path: Path = cfg.library_path
        # (range mm, f_max Hz), full range first; the config knows them only for the LJ-X8200
        self.z_ranges = z_ranges or cfg.z_ranges or (
            LJX8200_RANGES if cfg.head == "LJ-X8200" else None)
        self.endpoint = f"{cfg.host}:{cfg.command_port}"
        self._library: LjxLibrary | None = None
        self._eth = EthernetConfig()
        self._open = False
        self._callback: object = None
        self._chunks: list[tuple[float, int, int, bytes]] = []
        self._chunk_lock = threading.Lock()
        self._notify = 0
        self._callback_error: Exception | None = None
        self._hs_info: ProfileInfo | None = None

    def __enter__(self) -> LjxProfiler:
        self.open()
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    # ---- plumbing ----

    def _lib(self) -> LjxLibrary:
        if self._library is None or not self._open:
            raise DeviceFault(self.name, f"the controller at {self.endpoint} is not open")
        return self._library

    def controller_errors(self) -> list[int]:
        """The controller's pending error codes (LJX8IF_GetError)."""
        count, codes = BYTE(0), (WORD * 16)()
        rc = self._lib().call("GetError", self.cfg.device_id, 16, ctypes.byref(count), codes)
        return [] if rc else list(codes[: count.value])

    def _check(self, function: str, rc: int, extra: str = "") -> None:
        if rc == 0:
            return
        message = f"LJX8IF_{function} failed: {meaning(rc)} (0x{rc:04X}){extra}"
        if rc not in LINK_CODES and self._open:
            errors = self.controller_errors()
            if errors:
                message += "; controller errors " + ", ".join(f"0x{e:04X}" for e in errors)
        raise DeviceFault(self.name, message, code=rc)

    def _call(self, function: str, *args: object) -> None:
        self._check(function, self._lib().call(function, self.cfg.device_id, *args))

    def _target(self, setting: str) -> TargetSetting:
        category, item = SETTINGS[setting]
        return TargetSetting(byType=0x10 + self.program, byCategory=category, byItem=item)

    def _write(self, setting: str, value: int) -> None:
        data, error = LONG(value), DWORD(0)
        rc = self._lib().call("SetSetting", self.cfg.device_id, DEPTH_RUNNING,
                              self._target(setting), ctypes.byref(data), 4, ctypes.byref(error))
        self._check("SetSetting", rc, f" writing {setting} = {value}"
                    + (f", setting error 0x{error.value:08X}" if error.value else ""))

    def _read(self, setting: str) -> int:
        data = LONG(0)
        rc = self._lib().call("GetSetting", self.cfg.device_id, DEPTH_RUNNING,
                              self._target(setting), ctypes.byref(data), 4)
        self._check("GetSetting", rc, f" reading {setting}")
        return int(data.value)

    def _fault(self, message: str, code: int | None = None) -> DeviceFault:
        return DeviceFault(self.name, message, code)

    # ---- lifecycle ----

    def open(self) -> None:
        """Load and initialize the library, open the controller; DeviceUnreachable if not."""
        if self._open:
            return
        try:
            library = LjxLibrary.shared(self.library_path)
        except (OSError, AttributeError) as exc:
            raise self._fault(f"cannot load the LJX8_IF library {self.library_path}: "
                              f"{exc}") from exc
        try:
            eth = ethernet_config(self.cfg.host, self.cfg.command_port)
        except OSError as exc:
            raise DeviceUnreachable(self.name, f"{self.endpoint}: {exc}") from exc
        library.acquire(self.name)
        rc = library.call("EthernetOpen", self.cfg.device_id, ctypes.byref(eth))
        if rc:
            library.release()
            raise DeviceUnreachable(self.name, f"{self.endpoint}: LJX8IF_EthernetOpen failed: "
                                    f"{meaning(rc)} (0x{rc:04X})", code=rc)
        self._library, self._eth, self._open = library, eth, True

    def close(self) -> None:
        """End any high-speed stream, close the controller, release the library (idempotent)."""
        if not self._open or self._library is None:
            return
        library = self._library
        try:
            if self._hs_info is not None:
                self._end_high_speed()
        finally:
            try:
                self._check("CommunicationClose",
                            library.call("CommunicationClose", self.cfg.device_id))
            finally:
                self._open = False
                library.release()

    # ---- settings ----

    def configure(self, z_center_mm: float, z_range_mm: float, frequency_hz: float, *,
                  z_offset_mm: float = 0.0) -> ProfilerSettings:
        """Write the Z window (a range the head offers, mm) and the sampling frequency (one of
        SAMPLING_HZ, within the range's f_max), then read them back (in device Z).

        `z_center_mm` and `z_offset_mm` are those `ljx_height_map` takes: the window centre in
        the region frame (the plan's ``window.center_mm``) and the calibrated w of device Z = 0,
        so the controller's centre is device Z = z_center_mm - z_offset_mm.
        """
        if self.z_ranges is None:
            raise self._fault(f"no Z ranges known for the head {self.cfg.head}")
        ranges = [r for r, _ in self.z_ranges]
        index = next((k for k, r in enumerate(ranges) if math.isclose(r, z_range_mm)), None)
        if index is None:
            raise self._fault(f"Z range {z_range_mm:g} mm is not one of the {self.cfg.head}'s "
                              f"{', '.join(f'{r:g}' for r in ranges)} mm")
        f_max = self.z_ranges[index][1]
        code = next((k for k, f in enumerate(SAMPLING_HZ) if math.isclose(f, frequency_hz)), None)
        if code is None or frequency_hz > f_max:
            offered = ", ".join(f"{f:g}" for f in SAMPLING_HZ if f <= f_max)
            raise self._fault(f"sampling frequency {frequency_hz:g} Hz is not offered with "
                              f"the {z_range_mm:g} mm range (choose from {offered} Hz)")
        device_z = z_center_mm - z_offset_mm
        center = round(device_z / UNIT_MM)
        if abs(device_z) + z_range_mm / 2 > ranges[0] / 2 + 1e-9:
            raise self._fault(f"Z window {device_z:g} ± {z_range_mm / 2:g} mm (device Z) "
                              f"leaves the head's full range ±{ranges[0] / 2:g} mm")
        wanted = {"sampling_cycle": code, "z_range": index, "z_center": center}
        for setting, value in wanted.items():
            self._write(setting, value)
        for setting, value in wanted.items():
            held = self._read(setting)
            if held != value:
                raise self._fault(f"{setting} reads back {held} after writing {value}")
        return self.settings()

    def settings(self) -> ProfilerSettings:
        """The Z window and frequency the controller holds now."""
        if self.z_ranges is None:
            raise self._fault(f"no Z ranges known for the head {self.cfg.head}")
        code, index = self._read("sampling_cycle"), self._read("z_range")
        if not 0 <= code < len(SAMPLING_HZ) or not 0 <= index < len(self.z_ranges):
            raise self._fault(f"the controller holds sampling code {code}, Z range code "
                              f"{index}: not ones this adapter knows")
        return ProfilerSettings(z_center_mm=round(self._read("z_center") * UNIT_MM, 5),
                                z_range_mm=self.z_ranges[index][0],
                                frequency_hz=float(SAMPLING_HZ[code]))

    # ---- batch acquisition ----

    def _get_batch(self, mode: int, batch_no: int, first: int, count: int,
                   buffer: ctypes.Array[ctypes.c_uint32]
                   ) -> tuple[BatchResponse, ProfileInfo]:
        req = BatchRequest(byTargetBank=0, byPositionMode=mode, dwGetBatchNo=batch_no,
                           dwGetProfileNo=first, byGetProfileCount=count, byErase=0)
        rsp, info = BatchResponse(), ProfileInfo()
        self._call("GetBatchProfile", ctypes.byref(req), ctypes.byref(rsp), ctypes.byref(info),
                   buffer, ctypes.sizeof(buffer))
        return rsp, info

    def acquire_batch(self, n_profiles: int) -> LjxBatch:
        """Measure one batch of `n_profiles` at the configured frequency and read it back in
        reads of at most 255 profiles."""
        if n_profiles < 1:
            raise ValueError(f"n_profiles must be at least 1, got {n_profiles}")
        frequency = self.settings().frequency_hz
        self._write("batch_measurement", 1)
        self._write("batch_points", n_profiles)
        self._call("ClearMemory")
        words = MAX_PROFILES_PER_READ * (PROFILE_OVERHEAD + 8 * MAX_POINTS) // 4
        buffer = (DWORD * words)()
        deadline = time.monotonic() + n_profiles / frequency + self.cfg.timeout_ms / 1000
        self._call("StartMeasure")
        try:
            while True:
                rsp, _ = self._get_batch(BATCH_POS_CURRENT, 0, 0, 1, buffer)
                if rsp.byCurrentBatchCommited:
                    break
                if time.monotonic() > deadline:
                    raise self._fault(f"the batch was not complete in time: "
                                      f"{rsp.dwGetBatchProfileCount} of {n_profiles} profiles")
                time.sleep(POLL_S)
            batch_no, total = int(rsp.dwGetBatchNo), int(rsp.dwGetBatchProfileCount)
            if total != n_profiles:
                raise self._fault(f"the batch ended after {total} of {n_profiles} profiles")
            dump, done = bytearray(), 0
            while done < total:
                count = min(MAX_PROFILES_PER_READ, total - done)
                rsp, info = self._get_batch(BATCH_POS_SPEC, batch_no, done, count, buffer)
                if rsp.byGetProfileCount == 0:
                    raise self._fault(f"GetBatchProfile returned no profiles at {done} of "
                                      f"{total}")
                size = _profile_size(info) * rsp.byGetProfileCount
                dump += bytes(rsp) + bytes(info) + ctypes.string_at(buffer, size)
                done += rsp.byGetProfileCount
        finally:
            with suppress(DeviceFault):
                self._call("StopMeasure")
        return self._decode(bytes(dump))

    def _decode(self, dump: bytes) -> LjxBatch:
        try:
            return read_ljx_batch(dump)
        except LjxFormatError as exc:
            raise self._fault(f"the controller delivered an inconsistent batch: {exc}") from exc

    # ---- high-speed acquisition ----

    def _on_profiles(self, buffer: ctypes._Pointer[ctypes.c_uint8], size: int, count: int,
                     notify: int, user: int) -> None:
        try:
            stamp = time.monotonic()
            data = ctypes.string_at(buffer, size * count) if count else b""
            with self._chunk_lock:
                if count:
                    self._chunks.append((stamp, size, count, data))
                self._notify |= notify & ~NOTIFY_BATCH_END
        except Exception as exc:  # noqa: BLE001 - a callback must not raise into the library
            self._callback_error = exc

    def start_high_speed(self, profiles_per_callback: int | None = None) -> None:
        """Stream profiles continuously (batch off); by default ~100 callbacks per second."""
        if self._hs_info is not None:
            raise self._fault("high-speed communication is already running")
        frequency = self.settings().frequency_hz
        count = profiles_per_callback or max(1, math.ceil(frequency / 100))
        self._write("batch_measurement", 0)
        self._chunks, self._notify, self._callback_error = [], 0, None
        self._callback = Callback(self._on_profiles)  # referenced for as long as it may run
        self._call("InitializeHighSpeedDataCommunication", ctypes.byref(self._eth),
                   self.cfg.high_speed_port, self._callback, count, self.cfg.device_id)
        info = ProfileInfo()
        self._hs_info = info
        try:
            req = PreStartRequest(bySendPosition=SEND_POSITION_NEXT)
            self._call("PreStartHighSpeedDataCommunication", ctypes.byref(req),
                       ctypes.byref(info))
            self._call("StartHighSpeedDataCommunication")
        except DeviceFault:
            with suppress(DeviceFault):     # the start's own fault is the one to report
                self._end_high_speed()
            raise

    def _end_high_speed(self) -> None:
        library = self._lib()
        rc = library.call("StopHighSpeedDataCommunication", self.cfg.device_id)
        rc_final = library.call("FinalizeHighSpeedDataCommunication", self.cfg.device_id)
        self._hs_info = None
        self._check("StopHighSpeedDataCommunication", rc)
        self._check("FinalizeHighSpeedDataCommunication", rc_final)

    def stop_high_speed(self) -> TimedLjxBatch:
        """End the stream; the profiles received, with their host arrival times."""
        info = self._hs_info
        if info is None:
            raise self._fault("high-speed communication is not running")
        self._end_high_speed()
        self._callback = None
        if self._callback_error is not None:
            raise self._fault(f"the high-speed callback failed: {self._callback_error}")
        received = sum(c for _, _, c, _ in self._chunks)
        if self._notify:
            raise self._fault(f"high-speed communication interrupted (notification "
                              f"0x{self._notify:X}) after {received} profiles", self._notify)
        if received == 0:
            raise self._fault("no profile arrived during high-speed communication")
        size = _profile_size(info)
        wrong = {s for _, s, _, _ in self._chunks if s != size}
        if wrong:
            raise self._fault(f"callback profile size {sorted(wrong)} B differs from the "
                              f"{size} B the profile info implies")
        data = b"".join(d for _, _, _, d in self._chunks)
        dump = bytearray()
        for top in range(0, received, MAX_PROFILES_PER_READ):
            count = min(MAX_PROFILES_PER_READ, received - top)
            rsp = BatchResponse(dwGetBatchProfileCount=received, dwGetBatchTopProfileNo=top,
                                byGetProfileCount=count, byCurrentBatchCommited=1)
            dump += bytes(rsp) + bytes(info) + data[top * size:(top + count) * size]
        batch = self._decode(bytes(dump))
        stamps = np.repeat([t for t, _, _, _ in self._chunks], [c for _, _, c, _ in self._chunks])
        return TimedLjxBatch(**{f.name: getattr(batch, f.name) for f in fields(LjxBatch)},
                             host_time_s=stamps.astype(np.float64))


def _profile_size(info: ProfileInfo) -> int:
    words = info.wProfileDataCount * (2 if info.byLuminanceOutput else 1)
    return PROFILE_OVERHEAD + 4 * words


def probe(name: str, cfg: ProfilerDevice) -> DeviceReport:
    """Preflight: load the library, read its version, open the controller and read its errors
    and settings; never raises. The library's own connect timeout bounds EthernetOpen (it
    takes none); `frame cell check` cuts off a probe that outlasts its deadline."""
    endpoint = f"{cfg.host}:{cfg.command_port}"

    def report(ok: bool, state: str, detail: str = "", version: str | None = None,
               extra: dict[str, str] | None = None) -> DeviceReport:
        return DeviceReport(device=name, backend=cfg.backend, endpoint=endpoint, ok=ok,
                            state=state, version=version, detail=detail, extra=extra or {})

    if cfg.library_path is None:
        return report(False, "misconfigured", "library_path is not set")
    try:
        version = LjxLibrary.shared(cfg.library_path).version()
    except (OSError, AttributeError) as exc:
        return report(False, "library missing",
                      f"cannot load the LJX8_IF library {cfg.library_path}: {exc}")
    profiler = LjxProfiler(name, cfg)
    try:
        profiler.open()
    except DeviceUnreachable as exc:
        return report(False, "unreachable", str(exc), version)
    except DeviceFault as exc:
        return report(False, "library error", str(exc), version)
    try:
        errors = profiler.controller_errors()
        extra: dict[str, str] = {"library": str(cfg.library_path)}
        if profiler.z_ranges is not None:
            held = profiler.settings()
            extra.update(sampling_hz=f"{held.frequency_hz:g}",
                         z_window_mm=f"{held.z_center_mm:g} ± {held.z_range_mm / 2:g}")
        if errors:
            codes = ", ".join(f"0x{e:04X}" for e in errors)
            return report(False, f"error {codes}", f"{endpoint}: controller errors {codes}",
                          version, extra)
        return report(True, "ready", version=version, extra=extra)
    except DeviceFault as exc:
        return report(False, "error", str(exc), version)
    finally:
        profiler.close()
