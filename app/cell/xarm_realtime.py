"""The xArm's real-time report (TCP port 30000) as a pose log stamped by the controller's clock.

Firmware 2.1.0 and later push one frame every 5 ms (200 Hz) on port 30000, each carrying the
controller's own timestamp (µs) and the actual TCP pose (mm, rad), among much else (UFactory's
"Data Description of TCP port"). The frame is parsed with the SDK's own layout
(`xarm.x3.report.ReportDataStructure.create(30000)`), so a change of layout follows the SDK.

Because every sample is stamped where it was measured, the log is the same however late the
host reads it: a busy host delays delivery (TCP keeps every frame, in order), never the stamps.
This is what the profiler worker places profile rows against (`app/cell/profiler.py`); the
earlier pose log stamped host reads of `get_position` by their round trip, and a loaded host
moved every stamp.

    RealtimeLog(name, host).start()  ->  one motion  ->  .stop() -> (times s, poses)

`stop()` first waits for the frames that show the motion ended (a frame not moving after one
moving), so the log covers the whole motion however far delivery lags.
A connection refused or lost, or a frame of the wrong size, is a `DeviceFault` from `stop()`.
"""

from __future__ import annotations

import socket
import struct
import threading

import numpy as np
from xarm.x3.report import ReportDataStructure

from app.cell.config import Pose
from app.cell.devices import DeviceFault, DeviceUnreachable

REALTIME_PORT = 30000
_LENGTH = struct.Struct(">I")


MOVING = 1


def parse_frame(frame: bytes) -> tuple[float, Pose, int]:
    """One port-30000 frame -> (controller time s, actual TCP pose in mm and degrees, the
    controller state: 1 moving, 2 ready, ...)."""
    report = ReportDataStructure.create(REALTIME_PORT, is_radian=False)
    if len(frame) < len(report):
        raise ValueError(f"a {len(frame)}-byte real-time frame is shorter than the "
                         f"{len(report)} bytes of the SDK's layout")
    report.update(frame)
    x, y, z, roll, pitch, yaw = report.actual_tcp_pose
    return (report.timestamp * 1e-6, Pose(x=x, y=y, z=z, roll=roll, pitch=pitch, yaw=yaw),
            int(report.state))


def probe_realtime(name: str, host: str, *, timeout_s: float = 5.0,
                   port: int = REALTIME_PORT) -> float:
    """Read one frame of the real-time report (the preflight's check that a sweep can be
    logged): the controller's time in s; DeviceUnreachable or DeviceFault naming what failed."""
    log = RealtimeLog(name, host, connect_timeout_s=timeout_s, port=port).start()
    times, _ = log.stop(await_settled=False)
    return float(times[-1])


class RealtimeLog:
    """Reads the real-time report from a thread into (controller time, pose) samples."""

    def __init__(self, name: str, host: str, *, connect_timeout_s: float = 5.0,
                 port: int = REALTIME_PORT) -> None:
        self.name, self.host, self.port = name, host, port
        self.connect_timeout_s = connect_timeout_s
        self.times: list[float] = []
        self.poses: list[Pose] = []
        self._moved = self._settled = False
        self._sock: socket.socket | None = None
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, daemon=True,
                                        name=f"xarm-realtime-{name}")

    def start(self) -> RealtimeLog:
        """Connect and wait for the first frame, then keep reading from the thread."""
        try:
            sock = socket.create_connection((self.host, self.port),
                                            timeout=self.connect_timeout_s)
        except OSError as exc:
            raise DeviceUnreachable(self.name, f"the real-time report {self.host}:{self.port} "
                                               f"(firmware 2.1.0 or later) is unreachable: "
                                               f"{exc}") from exc
        sock.settimeout(self.connect_timeout_s)
        self._sock = sock
        try:
            self._read_one()
        except DeviceFault:
            sock.close()
            raise
        self._thread.start()
        return self

    def _read_exact(self, n: int) -> bytes:
        sock = self._sock
        assert sock is not None
        buf = bytearray()
        while len(buf) < n:
            try:
                chunk = sock.recv(n - len(buf))
            except OSError as exc:
                raise DeviceFault(self.name, f"the real-time report {self.host}:{self.port} "
                                             f"failed: {exc}") from exc
            if not chunk:
                raise DeviceFault(self.name, f"the real-time report {self.host}:{self.port} "
                                             "closed the connection")
            buf += chunk
        return bytes(buf)

    def _read_one(self) -> None:
        head = self._read_exact(_LENGTH.size)
        size = _LENGTH.unpack(head)[0]
        if not _LENGTH.size < size <= 1 << 16:
            raise DeviceFault(self.name, f"a real-time frame announces {size} bytes")
        frame = head + self._read_exact(size - _LENGTH.size)
        try:
            t, pose, state = parse_frame(frame)
        except ValueError as exc:
            raise DeviceFault(self.name, str(exc)) from exc
        with self._lock:
            if not self.times or t > self.times[-1]:
                self.times.append(t)
                self.poses.append(pose)
            if state == MOVING:
                self._moved = True
            elif self._moved:
                self._settled = True

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self._read_one()
            except BaseException as exc:  # re-raised in stop(): the sweep then fails
                if not self._stop.is_set():
                    self._error = exc
                return

    def settled(self) -> bool:
        """Whether a frame has shown the arm still after one showed it moving."""
        with self._lock:
            return self._settled

    def stop(self, *, await_settled: bool = True) -> tuple[np.ndarray, list[Pose]]:
        """End the log ((K,) controller times s, K poses); with `await_settled` (a motion
        has ended), only once the frames showing its end have arrived, else DeviceFault."""
        if await_settled:
            deadline = self.connect_timeout_s
            while self._error is None and not self.settled() and deadline > 0:
                self._stop.wait(0.002)
                deadline -= 0.002
        settled = self.settled()
        self._stop.set()
        sock, self._sock = self._sock, None
        if sock is not None:
            try:
                sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            sock.close()
        if self._thread.is_alive():
            self._thread.join(timeout=self.connect_timeout_s)
        if self._error is not None:
            raise self._error
        if await_settled and not settled:
            raise DeviceFault(self.name, f"the real-time report {self.host}:{self.port} never "
                                         "showed the motion end")
        with self._lock:
            return np.array(self.times, dtype=np.float64), list(self.poses)
