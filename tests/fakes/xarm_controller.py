"""A fake xArm controller that speaks the wire protocol `xarm-python-sdk` 1.18 talks.

The SDK cannot be pointed at other ports (it connects to 502 for commands and 30001/30002/30003
for the report streams, see `xarm.core.config.x_config.XCONF.SocketConf`), so each fake binds
the real ports on an address of its own in 127/8 (`free_loopback_host`), and the adapter under
test connects to that address exactly as it would to a controller on the cell network.

Command port 502: the SDK's private Modbus-TCP framing. Request: transaction id (u16), protocol
id (u16: 2, or 3 once the SDK switches to heartbeat framing), length (u16, = 1 + params),
register (u8), params. Response: the same ids and register, length = 2 + data, a status byte
(0x40 error, 0x20 warning, 0x10 not ready, 0x08 invalid) and the data. Integers are big-endian,
floats little-endian, angles in radians. The gripper (an xArm Gripper G2, Modbus-RTU slave 8) sits
behind the RS485 agent register 124, as on the real tool flange.

Report ports 30001 (normal, 145 bytes) and 30002 (rich, 245 bytes): a frame is a u32 length
followed by state | mode << 4, the command count, joint angles, TCP pose, torques, motor
brake/enable bits, error and warning codes, and so on, as `Base._handle_report_data` parses it.
Port 30000 (firmware 2.1.0 and later): the real-time report, 804 bytes at 200 Hz, laid out as
UFactory's "Data Description of TCP port" table has it (u32 length, u64 controller timestamp in
µs, both big-endian; state | mode << 4 at byte 12; the actual TCP pose in mm and rad,
little-endian fp32, at bytes 472..496; the controller's digital outputs, big-endian, at 786).
Frame n of a connection is the controller's state at `t_c + n / 200` on the fake's clock (t_c:
when the connection was accepted), stamped with that instant, however late the thread that
writes it runs: a real-time controller samples on its own clock, and a busy host only delays
delivery.

Position-triggered outputs (register 144, `set_cgpio_digital_with_xyz`): the output switches
the instant the TCP first comes within the tolerance radius of the point, computed from the
motion model rather than noticed by a thread; `output_edges(io)` lists when each output
changed. Register 134 (`set_cgpio_digital`) sets outputs at once.

Time comes from `clock` (default `time.monotonic`); every instant the fake models (a motion's
start, a pose answered, a report frame's stamp, an output edge) is on it.

The kinematic model is a straight line at the commanded speed v and acceleration a (the
trapezoidal profile a controller plans): a move of d mm takes (d / v + v / a) * time_factor
seconds (2 sqrt(d / a) if it is too short to reach v), during which the reports show the pose
moving and state 1. Every motion is kept, so `pose_at(t)` tells where the arm was at a past
instant, and a pose read answers for the instant the request arrived (kernel receive stamp).

Error injection: `fail_next_motion(code)` (the motion stops part-way, state 4, the code in the
reports and in GET_ERROR), `refuse()` (listeners closed: connection refused), `drop_connections()`,
`silent_reports` (report connections accepted but never written to), `mute_commands` (commands
read but never answered).
"""

from __future__ import annotations

import logging
import math
import random
import socket
import struct
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

log = logging.getLogger(__name__)

COMMAND_PORT = 502
REPORT_PORTS = {30001: "normal", 30002: "rich"}
REALTIME_PORT, REALTIME_HZ, REALTIME_SIZE = 30000, 200.0, 804

# registers (xarm.core.config.x_config.XCONF.UxbusReg)
REGISTERS = {
    1: "GET_VERSION", 2: "GET_ROBOT_SN", 11: "MOTION_EN", 12: "SET_STATE", 13: "GET_STATE",
    14: "GET_CMDNUM", 15: "GET_ERROR", 16: "CLEAN_ERR", 17: "CLEAN_WAR", 19: "SET_MODE",
    21: "MOVE_LINE", 41: "GET_TCP_POSE", 42: "GET_JOINT_POS", 124: "RS485_RTU",
    127: "TGPIO_W16B", 128: "TGPIO_R16B", 134: "CGPIO_SET_DIGIT", 144: "POSITION_CGPIO_SET",
}
MOTION_REGISTERS = {21}
BAUDRATES = (4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600, 1000000, 1500000,
             2000000, 2500000)
ROBOT_RS485_HOST_ID = 9
GRIPPER_SLAVE_ID = 8


def free_loopback_host() -> str:
    """A 127/8 address on which the controller's fixed ports (502, 30000-30002) are all free."""
    rng = random.Random()
    for _ in range(200):
        host = f"127.{rng.randint(1, 254)}.{rng.randint(0, 255)}.{rng.randint(1, 254)}"
        probes: list[socket.socket] = []
        try:
            for port in (COMMAND_PORT, REALTIME_PORT, *REPORT_PORTS):
                s = socket.socket()
                probes.append(s)
                s.bind((host, port))
            return host
        except OSError:
            continue
        finally:
            for s in probes:
                s.close()
    raise RuntimeError("no free 127/8 address with ports 502 and 30000-30002 available")


def g2_pulse(mm: float) -> int:
    """The G2 opening in mm as the pulse count the SDK writes (set_gripper_g2_position)."""
    mm = min(max(0.0, mm), 84.0)
    return int((math.degrees(math.asin((mm - 16) / 110)) + 8.33) * 18.28)


@dataclass
class _Motion:
    """A straight move, its path fraction following a trapezoidal speed profile in time."""

    start: list[float]          # x, y, z (mm), roll, pitch, yaw (rad)
    target: list[float]
    t0: float
    duration: float
    fail_code: int = 0
    fail_fraction: float = 1.0
    ramp: float = 0.0           # seconds spent accelerating (and as many decelerating)

    def fraction(self, t: float) -> float:
        """How much of the path is covered at time `t` (0 before the start, 1 after it ends)."""
        if self.duration <= 0 or t >= self.t0 + self.duration:
            return 1.0
        x = max(0.0, t - self.t0)
        r, total = self.ramp, self.duration
        if r <= 0:
            return x / total
        cruise = total - 2 * r                  # the profile's area is total - r (speed 1)
        if x < r:
            covered = 0.5 * x * x / r
        elif x <= r + cruise:
            covered = 0.5 * r + (x - r)
        else:
            left = total - x
            covered = (total - r) - 0.5 * left * left / r
        return min(1.0, covered / (total - r))

    def time_at(self, fraction: float) -> float:
        """The instant the path fraction `fraction` (0..1) is reached: `fraction`'s inverse."""
        f = min(max(fraction, 0.0), 1.0)
        r, total = self.ramp, self.duration
        if total <= 0:
            return self.t0
        if r <= 0:
            return self.t0 + f * total
        covered = f * (total - r)
        if covered <= 0.5 * r:
            x = math.sqrt(2.0 * r * covered)
        elif covered <= total - 1.5 * r:
            x = covered - 0.5 * r + r
        else:
            x = total - math.sqrt(max(0.0, 2.0 * r * ((total - r) - covered)))
        return self.t0 + x


@dataclass
class _PositionTrigger:
    """An output armed to switch when the TCP comes within `radius` mm of `xyz`."""

    io: int
    value: int
    xyz: tuple[float, float, float]
    radius: float


def _entry_fraction(start: list[float], target: list[float], trigger: _PositionTrigger,
                    after: float) -> float | None:
    """The first path fraction >= `after` at which the straight move start -> target comes
    within the trigger's radius of its point, or None if it never does."""
    d = [b - a for a, b in zip(start[:3], target[:3], strict=True)]
    w = [a - c for a, c in zip(start[:3], trigger.xyz, strict=True)]
    a = sum(x * x for x in d)
    b = 2.0 * sum(x * y for x, y in zip(d, w, strict=True))
    c = sum(x * x for x in w) - trigger.radius ** 2
    inside = lambda s: a * s * s + b * s + c <= 1e-12  # noqa: E731
    if inside(after):
        return after
    if a <= 0:
        return None
    disc = b * b - 4 * a * c
    if disc < 0:
        return None
    s = (-b - math.sqrt(disc)) / (2 * a)
    return s if after <= s <= 1.0 else None


@dataclass
class Request:
    """One command the fake received: its register number and name and raw parameters."""

    register: int
    name: str
    params: bytes
    at: float = field(default=0.0)


class FakeXArm:
    """An xArm 6 controller with a G2 gripper, on its own loopback address."""

    def __init__(self, host: str | None = None, *, time_factor: float = 0.05,
                 report_hz: float = 20.0, version: str = "v1.12.10",
                 pose: tuple[float, ...] = (300.0, 0.0, 400.0, 180.0, 0.0, 0.0),
                 clock: Callable[[], float] = time.monotonic, realtime: bool = True) -> None:
        self.host = host or free_loopback_host()
        self.clock = clock
        self.realtime = realtime       # False: firmware before 2.1.0, no port 30000
        self.time_factor, self.report_period = time_factor, 1.0 / report_hz
        self.version = f"6,6,XI1304,AC1303,{version}"
        self.sn = "XI1304"
        self.gripper_travel_s = 0.3
        self.silent_reports = False
        self.mute_commands = False
        self.requests: list[Request] = []
        self.unknown: list[Request] = []
        self._lock = threading.Lock()
        self._pose = [*pose[:3], *(math.radians(a) for a in pose[3:])]
        self._state, self._mode, self._error, self._warn = 4, 0, 0, 0
        self._enabled = False
        self._motion: _Motion | None = None
        self._history: list[tuple[_Motion, float]] = []   # (motion, fraction it reached)
        self._initial = list(self._pose)
        self._fail_next: tuple[int, float] | None = None
        self._gripper = {"pos": g2_pulse(84), "target": g2_pulse(84), "t0": 0.0, "err": 0}
        self._outputs = 0                                   # CO0-7, DO0-7 as bits 0-15
        self._edges: list[tuple[float, int, int]] = []      # (instant, io, value)
        self._armed: list[_PositionTrigger] = []
        self._scheduled: list[tuple[float, _PositionTrigger]] = []
        self._baud_index = BAUDRATES.index(2000000)
        self._listeners: list[socket.socket] = []
        self._clients: list[socket.socket] = []
        self._threads: list[threading.Thread] = []
        self._alive = False

    # ---- lifecycle ------------------------------------------------------------------------

    def start(self) -> FakeXArm:
        """Bind the command and report ports and serve them from threads."""
        self._alive = True
        self._listen(COMMAND_PORT, self._serve_commands)
        for port, kind in REPORT_PORTS.items():
            self._listen(port, lambda c, k=kind: self._serve_reports(c, k))
        if self.realtime:
            self._listen(REALTIME_PORT, self._serve_realtime)
        return self

    def close(self) -> None:
        """Stop serving and close every socket."""
        self._alive = False
        self.refuse()
        self.drop_connections()
        for t in self._threads:
            t.join(timeout=2)

    def __enter__(self) -> FakeXArm:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def refuse(self) -> None:
        """Close the listening sockets: new connections are refused."""
        for s in self._listeners:
            _close(s)
        self._listeners.clear()

    def drop_connections(self) -> None:
        """Close every open client connection (commands and reports)."""
        with self._lock:
            clients, self._clients = self._clients, []
        for c in clients:
            _close(c)

    # ---- error injection and inspection ---------------------------------------------------

    def fail_next_motion(self, code: int, at_fraction: float = 0.5) -> None:
        """The next accepted motion stops at `at_fraction` of its path with controller error
        `code` (state 4), as a collision or a joint fault would."""
        with self._lock:
            self._fail_next = (code, at_fraction)

    def set_error(self, code: int) -> None:
        """Put the controller in error `code` now (state 4)."""
        with self._lock:
            self._advance(self.clock())
            self._halt()
            self._error, self._state = code, 4

    def output_edges(self, io: int) -> list[tuple[float, int]]:
        """When controller output `io` (0-7 CO, 8-15 DO) switched so far, and to what:
        [(instant on the fake's clock, value)], in order; a scheduled edge counts once its
        instant has passed."""
        with self._lock:
            now = self.clock()
            self._advance(now)
            return [(t, v) for t, i, v in sorted(self._edges) if i == io and t <= now]

    def rising_edges_before(self, io: int, t: float) -> int:
        """How many times output `io` went from 0 to 1 before instant `t` (the count an
        encoder input wired to it holds then); edges scheduled by the motion model count even
        if `t` is ahead of now."""
        with self._lock:
            level, count = 0, 0
            for at, i, v in sorted(self._edges):
                if i != io or at >= t:
                    continue
                if v and not level:
                    count += 1
                level = v
            return count

    def last_motion_end(self) -> float | None:
        """When the latest motion ended (or will end, if still running), on the fake's clock;
        None before any motion."""
        with self._lock:
            self._advance(self.clock())
            if self._motion is not None:
                return self._motion.t0 + self._motion.duration
            if not self._history:
                return None
            m, reached = self._history[-1]
            return m.time_at(reached)

    def names(self) -> list[str]:
        """Register names of every request received, in order."""
        with self._lock:
            return [r.name for r in self.requests]

    def motion_count(self) -> int:
        """How many motion commands (MOVE_LINE) were received."""
        with self._lock:
            return sum(r.register in MOTION_REGISTERS for r in self.requests)

    @property
    def pose(self) -> list[float]:
        """The TCP pose now: x, y, z in mm, roll, pitch, yaw in degrees."""
        with self._lock:
            self._advance(self.clock())
            return [*self._pose[:3], *(math.degrees(a) for a in self._pose[3:])]

    @property
    def state(self) -> int:
        """The controller state (1 moving, 2 ready, 3 paused, 4 stopped)."""
        with self._lock:
            self._advance(self.clock())
            return self._state

    @property
    def gripper_mm(self) -> float:
        """The G2 opening in mm."""
        with self._lock:
            self._advance(self.clock())
            pulse = self._gripper["pos"]
        return math.sin(math.radians(pulse / 18.28 - 8.33)) * 110 + 16

    def pose_at(self, t: float) -> list[float]:
        """The TCP pose at host monotonic time `t` (in the past or now), as `pose` gives it:
        the fake keeps every motion, so a sensor model can ask where the arm was when it
        sampled."""
        with self._lock:
            self._advance(self.clock())
            pose = self._pose_at(t)
        return [*pose[:3], *(math.degrees(a) for a in pose[3:])]

    def _pose_at(self, t: float) -> list[float]:
        """The pose (mm, rad) at time `t`, from the motion record; the lock is held."""
        pose = self._initial
        motions = [*self._history, *(((self._motion, 1.0),) if self._motion else ())]
        for m, reached in motions:
            if m.t0 > t:
                break
            frac = min(reached, m.fraction(t))
            pose = [a + (b - a) * frac for a, b in zip(m.start, m.target, strict=True)]
        return pose

    # ---- model ----------------------------------------------------------------------------

    def _advance(self, now: float) -> None:
        m = self._motion
        if m is not None:
            frac = m.fraction(now)
            if m.fail_code and frac >= m.fail_fraction:
                frac = m.fail_fraction
                self._error, self._state, self._motion = m.fail_code, 4, None
                self._history.append((m, frac))
                self._unschedule(after=m.time_at(frac))
            elif frac >= 1.0:
                self._state, self._motion = 2, None
                self._history.append((m, 1.0))
            self._pose = [a + (b - a) * frac for a, b in zip(m.start, m.target, strict=True)]
        g = self._gripper
        if g["pos"] != g["target"] and now - g["t0"] >= self.gripper_travel_s:
            g["pos"] = g["target"]

    def _halt(self) -> None:
        """Stop the motion in progress where it is (after `_advance` to now); a position
        trigger it had not reached yet stays armed for the next motion."""
        m = self._motion
        if m is not None:
            now = self.clock()
            reached = m.fraction(now)
            self._history.append((m, reached))
            self._motion = None
            self._unschedule(after=now)

    def _unschedule(self, after: float) -> None:
        """Take back the triggered edges scheduled after `after`, re-arming their triggers."""
        for t, trigger in [x for x in self._scheduled if x[0] > after]:
            self._scheduled.remove((t, trigger))
            self._edges.remove((t, trigger.io, trigger.value))
            self._armed.append(trigger)

    def _schedule(self) -> None:
        """Put each armed trigger the motion in progress reaches on the edge record, at the
        instant the motion model reaches its radius (never before now)."""
        m = self._motion
        if m is None:
            return
        now = self.clock()
        done = m.fraction(now)
        for trigger in list(self._armed):
            s = _entry_fraction(m.start, m.target, trigger, done)
            if s is None or (m.fail_code and s > m.fail_fraction):
                continue
            at = max(now, m.time_at(s))
            self._armed.remove(trigger)
            self._scheduled.append((at, trigger))
            self._edges.append((at, trigger.io, trigger.value))

    def _output_bits(self, t: float) -> int:
        """The 16 controller outputs at instant `t` (bit i: CO i, bit 8 + i: DO i)."""
        bits = 0
        for at, io, value in sorted(self._edges):
            if at > t:
                break
            bits = (bits | (1 << io)) if value else (bits & ~(1 << io))
        return bits

    def _set_outputs(self, params: bytes) -> None:
        """Register 134: u16 words, big-endian: high byte the outputs to set, low byte their
        values (CO0-7 in the first word, DO0-7 in the second); applied now."""
        now = self.clock()
        for w in range(min(2, len(params) // 2)):
            word = struct.unpack(">H", params[2 * w:2 * w + 2])[0]
            for bit in range(8):
                if word & (0x0100 << bit):
                    self._edges.append((now, 8 * w + bit, 1 if word & (1 << bit) else 0))

    def _arm_trigger(self, params: bytes) -> None:
        """Register 144: [io u8, value u8, x y z fp32, radius fp32] (little-endian floats)."""
        x, y, z, radius = struct.unpack("<4f", params[2:18])
        self._armed.append(_PositionTrigger(params[0], 1 if params[1] else 0, (x, y, z),
                                            max(radius, 0.0)))
        self._schedule()

    def _move_line(self, params: bytes) -> int:
        values = struct.unpack("<10f", params[:40])
        target, speed = list(values[:6]), max(values[6], 0.1)
        for i in range(6):
            if math.isinf(target[i]):
                target[i] = self._pose[i]
        distance = math.dist(self._pose[:3], target[:3])
        rot = max(abs(math.remainder(b - a, 2 * math.pi))
                  for a, b in zip(self._pose[3:], target[3:], strict=True))
        # speed ramps up and down at the commanded acceleration: t = d / v + v / a, or a
        # triangle 2 sqrt(d / a) for a move too short to reach v
        accel = max(values[7], 1.0)
        if distance >= speed * speed / accel:
            ramp, linear = speed / accel, distance / speed + speed / accel
        else:
            ramp = math.sqrt(distance / accel)
            linear = 2 * ramp
        turning = rot / math.radians(60)
        if turning > linear:         # a turn-dominated move: constant angular rate
            ramp, linear = 0.0, turning
        duration, ramp = linear * self.time_factor, ramp * self.time_factor
        fail = self._fail_next or (0, 1.0)
        self._fail_next = None
        self._halt()   # a new motion replaces the one in progress from where it has got to
        del self._history[:-1000]
        self._motion = _Motion(list(self._pose), target, self.clock(), duration, *fail,
                               ramp=ramp)
        self._state = 1
        self._schedule()
        return 0

    def _status(self) -> int:
        bits = 0x40 if self._error else 0
        bits |= 0x20 if self._warn else 0
        bits |= 0x10 if self._state in (4, 5) else 0
        return bits

    def _handle(self, register: int, params: bytes,
                received: float | None = None) -> tuple[int, bytes]:
        """Answer one command: (status byte, data). `received` is when the kernel took the
        request in: a pose read answers for the midpoint between then and now (the reply goes
        out at once), so the time this thread waited for the interpreter, which a real-time
        controller does not spend, falls evenly on both halves of the round trip the client
        stamps it by, instead of all on the request's half."""
        now = self.clock()
        self._advance(now)
        if register == 1:
            return self._status(), self.version.encode().ljust(40, b"\0")
        if register == 2:
            return self._status(), self.sn.encode().ljust(40, b"\0")
        if register == 11:                      # MOTION_EN [axis, enable]
            self._enabled = bool(params[1]) if len(params) > 1 else True
            if not self._enabled:
                self._halt()
                self._state = 4
            return self._status(), b""
        if register == 12:                      # SET_STATE [state]
            want = params[0] if params else 0
            if want == 0 and self._enabled and not self._error:
                self._state = 1 if self._motion else 2
            elif want == 3 and self._motion:
                self._state = 3
            elif want == 4:
                self._halt()
                self._state = 4
            return self._status(), b""
        if register == 13:
            return self._status(), bytes([self._state])
        if register == 14:
            return self._status(), struct.pack(">H", 1 if self._motion else 0)
        if register == 15:
            return self._status(), bytes([self._error, self._warn])
        if register == 16:
            self._error = 0
            return self._status(), b""
        if register == 17:
            self._warn = 0
            return self._status(), b""
        if register == 19:
            self._mode = params[0] if params else 0
            return self._status(), b""
        if register == 21:                      # MOVE_LINE
            if self._error or self._state in (4, 5) or not self._enabled:
                return self._status(), b"\0\0\0"
            self._move_line(params)
            return self._status(), b"\0\0\0"
        if register == 41:
            pose = self._pose if received is None else \
                self._pose_at(0.5 * (min(received, now) + now))
            return self._status(), struct.pack("<6f", *pose)
        if register == 42:
            return self._status(), struct.pack("<7f", *([0.0] * 7))
        if register == 124:
            return self._status(), self._rs485(params)
        if register == 134:
            self._set_outputs(params)
            return self._status(), b""
        if register == 144:
            if len(params) < 18:
                return self._status() | 0x08, b""
            self._arm_trigger(params)
            return self._status(), b""
        if register == 127:                     # TGPIO_W16B [bid, addr, fp32]
            addr = struct.unpack(">H", params[1:3])[0]
            if addr == 0x1A0B:
                self._baud_index = int(round(struct.unpack("<f", params[3:7])[0]))
            return self._status(), b""
        if register == 128:                     # TGPIO_R16B [bid, addr]
            addr = struct.unpack(">H", params[1:3])[0]
            value = self._baud_index if addr == 0x0A0B else 0
            return self._status(), struct.pack(">i", value)
        return self._status(), b""

    def _rs485(self, params: bytes) -> bytes:
        """A Modbus-RTU request to the tool flange: answer as the G2 gripper (slave 8)."""
        host, slave, func = params[0], params[1], params[2]
        reply = bytes([host, slave, func])
        if slave != GRIPPER_SLAVE_ID:
            return bytes([host, slave, func | 0x80, 0x0B])    # gateway target failed to respond
        g = self._gripper
        if func == 0x03:
            addr, count = struct.unpack(">HH", params[3:7])
            moving = g["pos"] != g["target"]
            regs = {0x0000: 1 if moving else 0, 0x000F: g["err"], 0x0801: 3, 0x0802: 4,
                    0x0803: 3, 0x0702: (g["pos"] >> 16) & 0xFFFF, 0x0703: g["pos"] & 0xFFFF}
            words = [regs.get(addr + i, 0) for i in range(count)]
            return reply + bytes([2 * count]) + struct.pack(f">{count}H", *words)
        if func == 0x10:
            addr, count = struct.unpack(">HH", params[3:7])
            data = params[8:8 + 2 * count]
            if addr == 0x0C00 and count == 5:            # G2: enable, speed, force, position
                g["target"] = struct.unpack(">i", data[6:10])[0]
                g["t0"] = self.clock()
            elif addr == 0x0700 and count == 2:          # xArm gripper target position
                g["target"] = struct.unpack(">i", data[0:4])[0]
                g["t0"] = self.clock()
            elif addr == 0x0109:
                g["err"] = 0
            return reply + struct.pack(">HH", addr, count)
        return bytes([host, slave, func | 0x80, 0x01])        # illegal function

    def _frame(self, kind: str) -> bytes:
        with self._lock:
            self._advance(self.clock())
            size = 145 if kind == "normal" else 245
            enabled = 0xFF if self._enabled else 0x00
            out = struct.pack(">I", size)
            out += bytes([(self._state & 0x0F) | (self._mode << 4)])
            out += struct.pack(">H", 1 if self._motion else 0)
            out += struct.pack("<7f", *([0.0] * 7))
            out += struct.pack("<6f", *self._pose)
            out += struct.pack("<7f", *([0.0] * 7))
            out += bytes([enabled, enabled, self._error, self._warn])
            out += struct.pack("<6f", *([0.0] * 6))
            out += struct.pack("<4f", *([0.0] * 4))
            out += bytes([3, 3])
            out += struct.pack("<3f", 0.0, 0.0, -1.0)
            if kind == "rich":
                out += bytes([6, 6, 0, 0, 0, 0])
                out += self.version.encode()[:30].ljust(30, b"\0")
                out += struct.pack("<5f", 1000.0, 1.0, 50000.0, 0.1, 1000.0)
                out += struct.pack("<5f", 20.0, 0.01, 20.0, 0.0001, 4.0)
                out += struct.pack("<2f", 2.3, 2.7)
                out += bytes(16)
            assert len(out) == size, (kind, len(out))
            return out

    def _realtime_frame(self, t: float) -> bytes:
        """The 30000 report for instant `t` (see the module docstring for the layout)."""
        with self._lock:
            self._advance(self.clock())
            pose = self._pose_at(t)
            motions = [*self._history[-2:], *(((self._motion, 1.0),) if self._motion else ())]
            moving = any(m.t0 <= t < m.time_at(reached) for m, reached in motions)
            state = 1 if moving else (2 if self._state == 1 else self._state)
            bits = self._output_bits(t)
        out = bytearray(REALTIME_SIZE)
        struct.pack_into(">IQ", out, 0, REALTIME_SIZE, max(0, round(t * 1e6)))
        out[12] = (state & 0x0F) | (self._mode << 4)
        struct.pack_into("<6f", out, 424, *pose)          # target TCP pose
        struct.pack_into("<6f", out, 472, *pose)          # actual TCP pose
        struct.pack_into(">H", out, 786, bits)            # controller digital outputs
        return bytes(out)

    def _serve_realtime(self, conn: socket.socket) -> None:
        """Frames at 200 Hz of the fake's clock, each for its own instant: a writer that runs
        late catches up with frames stamped when they were due, not when they are sent."""
        period = 1.0 / REALTIME_HZ
        first = self.clock()
        n = 0
        while self._alive:
            due = first + n * period
            wait = due - self.clock()
            if wait > 0:
                time.sleep(min(wait, period))
                continue
            if not self.silent_reports:
                conn.sendall(self._realtime_frame(due))
            n += 1

    # ---- sockets --------------------------------------------------------------------------

    def _listen(self, port: int, serve: Callable[[socket.socket], None]) -> None:
        s = socket.socket()
        # explicit: the SDK's process-wide setdefaulttimeout(1) would make accept() time out
        s.settimeout(None)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.bind((self.host, port))
        s.listen(8)
        self._listeners.append(s)
        t = threading.Thread(target=self._accept, args=(s, serve), daemon=True,
                             name=f"fake-xarm-{self.host}:{port}")
        t.start()
        self._threads.append(t)

    def _accept(self, listener: socket.socket, serve: Callable[[socket.socket], None]) -> None:
        while self._alive:
            try:
                conn, _ = listener.accept()
            except OSError:
                return
            conn.settimeout(None)
            with self._lock:
                self._clients.append(conn)
            threading.Thread(target=self._guard, args=(serve, conn), daemon=True).start()

    def _guard(self, serve: Callable[[socket.socket], None], conn: socket.socket) -> None:
        try:
            serve(conn)
        except OSError:
            pass
        finally:
            _close(conn)

    def _serve_commands(self, conn: socket.socket) -> None:
        conn.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMPNS, 1)
        while self._alive:
            first = _recv_stamped(conn)
            if first is None:
                return
            rest = _recv_exact(conn, 6 - len(first[0]))
            if rest is None:
                return
            header, received = first[0] + rest, first[1]
            trans_id, prot_id, length = struct.unpack(">HHH", header)
            body = _recv_exact(conn, length)
            if body is None:
                return
            register, params = body[0], body[1:]
            request = Request(register, REGISTERS.get(register, f"REG_{register}"), params,
                              self.clock())
            with self._lock:
                self.requests.append(request)
                if register not in REGISTERS:
                    self.unknown.append(request)
                    log.warning("fake xArm %s: unknown register %d params %s", self.host,
                                register, params.hex())
                if self.mute_commands:
                    continue
                status, data = self._handle(register, params,
                                            received if self.clock is time.monotonic else None)
            conn.sendall(struct.pack(">HHHBB", trans_id, prot_id, len(data) + 2, register,
                                     status) + data)

    def _serve_reports(self, conn: socket.socket, kind: str) -> None:
        while self._alive:
            if not self.silent_reports:
                conn.sendall(self._frame(kind))
            time.sleep(self.report_period)


SO_TIMESTAMPNS = getattr(socket, "SO_TIMESTAMPNS", 35)    # Linux; SCM_TIMESTAMPNS is the same
_TIMESPEC = struct.Struct("@ll")


def _recv_stamped(conn: socket.socket) -> tuple[bytes, float | None] | None:
    """The first bytes (up to 6) of the next request and when the kernel received them, on the
    monotonic clock (None if the kernel gave no stamp); None when the connection ends."""
    try:
        data, ancillary, _, _ = conn.recvmsg(6, socket.CMSG_SPACE(_TIMESPEC.size))
    except OSError:
        return None
    if not data:
        return None
    received = None
    for level, kind, payload in ancillary:
        if level == socket.SOL_SOCKET and kind == SO_TIMESTAMPNS:
            sec, nsec = _TIMESPEC.unpack(payload[:_TIMESPEC.size])
            # the stamp is CLOCK_REALTIME: move it onto the monotonic clock
            offset = time.clock_gettime(time.CLOCK_REALTIME) - time.monotonic()
            received = sec + nsec * 1e-9 - offset
    return data, received


def _recv_exact(conn: socket.socket, n: int) -> bytes | None:
    buf = b""
    while len(buf) < n:
        try:
            chunk = conn.recv(n - len(buf))
        except OSError:
            return None
        if not chunk:
            return None
        buf += chunk
    return buf


def _close(s: socket.socket) -> None:
    try:
        s.shutdown(socket.SHUT_RDWR)
    except OSError:
        pass
    s.close()
